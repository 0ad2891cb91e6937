#include <opencv2/calib3d.hpp>

#include "labmm/core/vision/pose_estimators.hpp"

namespace labmm::core::vision {

bool estimate_pose_ippe(const PoseInput& in, ObjectPose& out) {
  if (in.tpl == nullptr || in.template_points == nullptr || in.image_points == nullptr ||
      in.template_points->size() < 4) {
    return false;
  }
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  object.reserve(in.template_points->size());
  image.reserve(in.template_points->size());
  for (std::size_t i = 0; i < in.template_points->size(); ++i) {
    const cv::Point2f& t = (*in.template_points)[i];
    const cv::Point2d m = in.tpl->to_metres(cv::Point2d(t.x, t.y));
    object.emplace_back(m.x, m.y, 0.0);
    image.emplace_back((*in.image_points)[i].x, (*in.image_points)[i].y);
  }
  const cv::Mat k(in.camera.k());
  cv::Mat rvec;
  cv::Mat tvec;
  if (!cv::solvePnP(object, image, k, cv::noArray(), rvec, tvec, false, cv::SOLVEPNP_IPPE)) {
    return false;
  }
  cv::solvePnPRefineLM(object, image, k, cv::noArray(), rvec, tvec);
  cv::Mat rm;
  cv::Rodrigues(rvec, rm);
  out.r = cv::Matx33d(rm);
  out.t_m = cv::Vec3d(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2));
  return out.t_m[2] > 0.0;
}

}  // namespace labmm::core::vision
