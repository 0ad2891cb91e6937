#pragma once
// What several sim tests and benchmarks build alike: the book resting on the table at the
// scenario's pose, and a flat frame (one grey level, one depth) for the noise models.
#include <cmath>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "labmm/core/vision/render_scene.hpp"
#include "labmm/drivers/sim/world/scenario.hpp"

namespace labmm::test::sim {

// The cover's frame with the book lying at the scenario's rest pose (cover up).
inline Eigen::Isometry3d resting_cover_pose(const drivers::sim::world::Scenario& s) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(s.object.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  t.translation() =
      Eigen::Vector3d(s.object.x_m, s.object.y_m, s.table.height_m + s.object.thickness_m);
  return t;
}

// A 640×480 frame of one grey level at one depth, as the renderer would leave it.
inline core::vision::RenderedFrame flat_frame(int level, double z_m) {
  core::vision::RenderedFrame f;
  f.colour = cv::Mat(480, 640, CV_8UC3, cv::Scalar(level, level, level));
  f.depth_true_m = cv::Mat(480, 640, CV_32FC1, cv::Scalar(z_m));
  f.depth_mm = cv::Mat(480, 640, CV_16UC1, cv::Scalar(std::lround(z_m * 1000.0)));
  return f;
}

}  // namespace labmm::test::sim
