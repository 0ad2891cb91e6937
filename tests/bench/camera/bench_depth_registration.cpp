// Depth registration, labmm vs OpenCV's rgbd::registerDepth (opencv_contrib), side by side on
// the same data: a D435-like depth camera (640x480, fx 386) 15 mm beside a 640x480 colour
// camera (fx 615), looking at a tilted wall with a nearer box in front of it (an occlusion
// edge). Both register the same 16-bit millimetre image into the colour camera; each result is
// compared with what the colour camera's own rays meet (analytic), inside a margin where both
// fields of view overlap. Figures: time per frame (median of --frames runs), the fraction of
// covered colour pixels left without depth (holes), the fraction more than 10 mm off (pixels
// that took the far side of the box's edge), the mean and p99 absolute error of the others, and
// the time ratios (labmm / OpenCV). The depth image has the colour image's size
// because OpenCV 4.6's registerDepth writes past its buffer when the two sizes differ (valgrind:
// invalid writes inside registerDepth with an 848x480 depth image and a 640x480 output).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/rgbd/depth.hpp>

#include "labmm/drivers/camera/depth_registration.hpp"

namespace {

namespace cam = labmm::drivers::camera;
namespace rt = labmm::core::runtime;

struct Plane {
  Eigen::Vector3d n;
  double d;
  // Only the part with |x| < half_x and |y| < half_y (in the colour frame) exists; 0: infinite.
  double half_x = 0.0, half_y = 0.0;
};

// The nearest plane the ray (x, y, 1) meets (in the plane's frame), 0 when none.
double cast(const Eigen::Vector3d& ray, const std::vector<Plane>& planes,
            const Eigen::Isometry3d& colour_T_frame) {
  double best = 0.0;
  for (const Plane& p : planes) {
    const Eigen::Vector3d n = colour_T_frame.linear().transpose() * p.n;  // n in the ray's frame
    const double d = p.d - p.n.dot(colour_T_frame.translation());
    const double denom = n.dot(ray);
    if (std::abs(denom) < 1e-12) continue;
    const double z = d / denom;
    if (z <= 0.0) continue;
    const Eigen::Vector3d x_colour = colour_T_frame * (z * ray);
    if (p.half_x > 0.0 && (std::abs(x_colour.x()) > p.half_x || std::abs(x_colour.y()) > p.half_y))
      continue;
    if (best == 0.0 || z < best) best = z;
  }
  return best;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

struct Quality {
  double holes = 0.0;  // fraction of covered pixels with no depth
  double mean_mm = 0.0, p99_mm = 0.0;
  double edge = 0.0;  // fraction of measured pixels more than 10 mm off (across a depth edge)
};

Quality judge(const std::vector<std::uint16_t>& out, const std::vector<double>& truth_m, int w,
              int h) {
  Quality q;
  std::vector<double> err;
  int covered = 0, holes = 0, outliers = 0;
  for (int v = 30; v < h - 30; ++v) {
    for (int u = 30; u < w - 30; ++u) {
      const double z = truth_m[static_cast<std::size_t>(v * w + u)];
      if (z <= 0.0) continue;
      ++covered;
      const std::uint16_t d = out[static_cast<std::size_t>(v * w + u)];
      if (d == 0) {
        ++holes;
        continue;
      }
      const double e = std::abs(d * 1e-3 - z) * 1e3;
      // Beyond 10 mm a pixel took the other side of a depth edge (the box against the wall):
      // counted apart, so the surface error is not an average of two kinds of mistake.
      if (e > 10.0) {
        ++outliers;
        continue;
      }
      err.push_back(e);
    }
  }
  q.holes = covered > 0 ? static_cast<double>(holes) / covered : 0.0;
  double sum = 0.0;
  for (double e : err) sum += e;
  q.mean_mm = err.empty() ? 0.0 : sum / static_cast<double>(err.size());
  q.p99_mm = percentile(err, 0.99);
  q.edge = static_cast<double>(outliers) / static_cast<double>(err.size() + outliers);
  return q;
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 50;
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], "--frames") == 0) frames = std::max(1, std::atoi(argv[i + 1]));
  }
  // One thread for both: OpenCV would otherwise spread registerDepth over every core, and the
  // camera thread that runs the registration on the robot is one thread.
  cv::setNumThreads(1);
  cam::DepthRegistrationConfig c;
  c.depth_intrinsics = {386.0, 386.0, 321.5, 239.2};
  c.depth_width_px = 640;
  c.depth_height_px = 480;
  c.colour_intrinsics = {615.0, 615.0, 319.5, 239.5};
  c.colour_width_px = 640;
  c.colour_height_px = 480;
  c.colour_T_depth = Eigen::Translation3d(0.0147, 0.0001, 0.0003) *
                     Eigen::AngleAxisd(0.004, Eigen::Vector3d(0.2, 1.0, 0.1).normalized());

  // A wall tilted 25 degrees at 0.9 m, a box face 0.25 m nearer in front of its centre.
  const std::vector<Plane> scene{
      {Eigen::Vector3d(std::sin(0.44), 0.0, std::cos(0.44)), 0.9},
      {Eigen::Vector3d(0.0, 0.0, 1.0), 0.62, 0.10, 0.07},
  };
  cv::Mat depth_mm(c.depth_height_px, c.depth_width_px, CV_16UC1);
  for (int v = 0; v < c.depth_height_px; ++v) {
    for (int u = 0; u < c.depth_width_px; ++u) {
      const Eigen::Vector3d ray((u - c.depth_intrinsics.cx_px) / c.depth_intrinsics.fx_px,
                                (v - c.depth_intrinsics.cy_px) / c.depth_intrinsics.fy_px, 1.0);
      // The scene is given in the colour frame; the ray is in the depth camera's.
      const double z = cast(ray, scene, c.colour_T_depth);
      depth_mm.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(std::lround(z * 1e3));
    }
  }
  std::vector<double> truth(static_cast<std::size_t>(c.colour_width_px * c.colour_height_px));
  for (int v = 0; v < c.colour_height_px; ++v) {
    for (int u = 0; u < c.colour_width_px; ++u) {
      const Eigen::Vector3d ray((u - c.colour_intrinsics.cx_px) / c.colour_intrinsics.fx_px,
                                (v - c.colour_intrinsics.cy_px) / c.colour_intrinsics.fy_px, 1.0);
      truth[static_cast<std::size_t>(v * c.colour_width_px + u)] =
          cast(ray, scene, Eigen::Isometry3d::Identity());
    }
  }

  // labmm
  cam::DepthRegistration reg(c);
  const rt::DepthView16 view{depth_mm.ptr<std::uint16_t>(), c.depth_width_px, c.depth_height_px,
                             static_cast<std::int32_t>(depth_mm.step), 0.001};
  const cv::Matx33d kd(c.depth_intrinsics.fx_px, 0, c.depth_intrinsics.cx_px, 0,
                       c.depth_intrinsics.fy_px, c.depth_intrinsics.cy_px, 0, 0, 1);
  const cv::Matx33d kc(c.colour_intrinsics.fx_px, 0, c.colour_intrinsics.cx_px, 0,
                       c.colour_intrinsics.fy_px, c.colour_intrinsics.cy_px, 0, 0, 1);
  cv::Matx44d rt_cv;
  for (int r = 0; r < 4; ++r) {
    for (int k = 0; k < 4; ++k) rt_cv(r, k) = c.colour_T_depth.matrix()(r, k);
  }
  const cv::Mat dist = cv::Mat::zeros(1, 5, CV_64F);
  const cv::Size size(c.colour_width_px, c.colour_height_px);
  // Interleaved, frame by frame, so the load of a shared machine falls on all three alike.
  std::vector<double> labmm_ms, cv_ms, cv_dil_ms;
  std::vector<std::uint16_t> labmm_out;
  cv::Mat cv_out, cv_dil_out;
  const auto ms_since = [](std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  };
  for (int i = 0; i < frames; ++i) {
    auto t0 = std::chrono::steady_clock::now();
    const std::vector<std::uint16_t>& out = reg.register_depth(view, 0.001);
    labmm_ms.push_back(ms_since(t0));
    if (i == 0) labmm_out = out;
    t0 = std::chrono::steady_clock::now();
    cv::rgbd::registerDepth(kd, kc, dist, rt_cv, depth_mm, size, cv_out, false);
    cv_ms.push_back(ms_since(t0));
    t0 = std::chrono::steady_clock::now();
    cv::rgbd::registerDepth(kd, kc, dist, rt_cv, depth_mm, size, cv_dil_out, true);
    cv_dil_ms.push_back(ms_since(t0));
  }
  const auto as_vector = [](const cv::Mat& m) {
    std::vector<std::uint16_t> v(m.total());
    for (int y = 0; y < m.rows; ++y) {
      std::memcpy(v.data() + static_cast<std::size_t>(y * m.cols), m.ptr<std::uint16_t>(y),
                  static_cast<std::size_t>(m.cols) * 2);
    }
    return v;
  };
  const Quality ql = judge(labmm_out, truth, c.colour_width_px, c.colour_height_px);
  const Quality qc = judge(as_vector(cv_out), truth, c.colour_width_px, c.colour_height_px);
  const Quality qd = judge(as_vector(cv_dil_out), truth, c.colour_width_px, c.colour_height_px);
  const double l50 = percentile(labmm_ms, 0.5), c50 = percentile(cv_ms, 0.5),
               d50 = percentile(cv_dil_ms, 0.5);
  std::printf("640x480 depth -> 640x480 colour, %d frames each, one thread\n", frames);
  std::printf("%-28s %8s %8s %8s %9s %9s\n", "", "ms p50", "holes", "edge", "err mean", "err p99");
  const auto row = [](const char* name, double ms, const Quality& q) {
    std::printf("%-28s %8.3f %8.5f %8.5f %9.3f %9.3f\n", name, ms, q.holes, q.edge, q.mean_mm,
                q.p99_mm);
  };
  row("labmm DepthRegistration", l50, ql);
  row("OpenCV registerDepth", c50, qc);
  row("OpenCV registerDepth dilated", d50, qd);
  std::printf("RESULT depth_registration_ms_p50 %.3f ms\n", l50);
  std::printf("RESULT opencv_register_depth_ms_p50 %.3f ms\n", c50);
  std::printf("RESULT opencv_register_depth_dilated_ms_p50 %.3f ms\n", d50);
  std::printf("RESULT depth_registration_vs_opencv_time_ratio %.3f x\n", l50 / c50);
  std::printf("RESULT depth_registration_vs_opencv_dilated_time_ratio %.3f x\n", l50 / d50);
  std::printf("RESULT depth_registration_holes %.5f fraction\n", ql.holes);
  std::printf("RESULT opencv_register_depth_holes %.5f fraction\n", qc.holes);
  std::printf("RESULT opencv_register_depth_dilated_holes %.5f fraction\n", qd.holes);
  std::printf("RESULT depth_registration_edge_pixels %.5f fraction\n", ql.edge);
  std::printf("RESULT opencv_register_depth_edge_pixels %.5f fraction\n", qc.edge);
  std::printf("RESULT opencv_register_depth_dilated_edge_pixels %.5f fraction\n", qd.edge);
  std::printf("RESULT depth_registration_error_mm_mean %.4f mm\n", ql.mean_mm);
  std::printf("RESULT opencv_register_depth_error_mm_mean %.4f mm\n", qc.mean_mm);
  std::printf("RESULT opencv_register_depth_dilated_error_mm_mean %.4f mm\n", qd.mean_mm);
  std::printf("RESULT depth_registration_error_mm_p99 %.4f mm\n", ql.p99_mm);
  std::printf("RESULT opencv_register_depth_error_mm_p99 %.4f mm\n", qc.p99_mm);
  std::printf("RESULT opencv_register_depth_dilated_error_mm_p99 %.4f mm\n", qd.p99_mm);
  return 0;
}
