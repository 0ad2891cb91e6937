#include "labmm/core/vision/scene_sampler.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "labmm/core/vision/rgbd_renderer.hpp"

namespace labmm::core::vision {

namespace {

constexpr double kDegToRad = 3.141592653589793 / 180.0;
constexpr int kObjectId = 1;
constexpr int kOccluderId = 2;
constexpr int kDistractorId = 10;

cv::Matx33d axis_angle(const cv::Vec3d& axis, double angle_rad) {
  const double n = cv::norm(axis);
  if (n < 1e-12) {
    return cv::Matx33d::eye();
  }
  cv::Matx33d r;
  cv::Rodrigues(cv::Vec3d(axis * (angle_rad / n)), r);
  return r;
}

cv::Vec3d unit_vector(SeededRng& rng) {
  const double z = rng.uniform(-1.0, 1.0);
  const double a = rng.uniform(0.0, 2.0 * 3.141592653589793);
  const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
  return {s * std::cos(a), s * std::sin(a), z};
}

// A pose facing the line of sight `d` (unit), turned by `yaw` about the normal and tilted by
// `tilt` about an in-plane axis at angle `beta`.
cv::Matx33d facing(const cv::Vec3d& d, double yaw, double tilt, double beta) {
  const cv::Vec3d z = -d;
  cv::Vec3d x = cv::Vec3d(1, 0, 0) - z * z[0];
  x /= cv::norm(x);
  const cv::Vec3d y = z.cross(x);
  const cv::Matx33d r0(x[0], y[0], z[0], x[1], y[1], z[1], x[2], y[2], z[2]);
  const cv::Matx33d r1 = r0 * axis_angle({0, 0, 1}, yaw);
  const cv::Vec3d axis = r1 * cv::Vec3d(std::cos(beta), std::sin(beta), 0.0);
  return axis_angle(axis, tilt) * r1;
}

cv::Mat random_crop(SeededRng& rng, const cv::Mat& img, double min_fraction) {
  const double f = rng.uniform(min_fraction, 1.0);
  const int w = std::max(8, static_cast<int>(img.cols * f));
  const int h = std::max(8, static_cast<int>(img.rows * f));
  const int x = static_cast<int>(rng.index(static_cast<std::uint64_t>(img.cols - w + 1)));
  const int y = static_cast<int>(rng.index(static_cast<std::uint64_t>(img.rows - h + 1)));
  cv::Mat out = img(cv::Rect(x, y, w, h)).clone();
  if (rng.chance(0.5)) {
    cv::flip(out, out, 1);
  }
  return out;
}

}  // namespace

SceneSampler::SceneSampler(CameraIntrinsics camera, std::vector<SceneObject> objects,
                           std::vector<cv::Mat> backgrounds, std::vector<cv::Mat> distractors,
                           SamplerConfig config)
    : camera_(camera),
      objects_(std::move(objects)),
      backgrounds_(std::move(backgrounds)),
      distractors_(std::move(distractors)),
      config_(config) {
  // Occluders: a skin-coloured finger and a dark gripper jaw, with a soft gradient so they are
  // not perfectly flat (the detector must not lock onto them either).
  for (const cv::Vec3b& c : {cv::Vec3b(115, 145, 200), cv::Vec3b(55, 58, 62)}) {
    cv::Mat t(64, 64, CV_8UC3);
    for (int y = 0; y < t.rows; ++y) {
      for (int x = 0; x < t.cols; ++x) {
        const int g = (x + y) / 8 - 8;
        t.at<cv::Vec3b>(y, x) = cv::Vec3b(cv::saturate_cast<unsigned char>(c[0] + g),
                                          cv::saturate_cast<unsigned char>(c[1] + g),
                                          cv::saturate_cast<unsigned char>(c[2] + g));
      }
    }
    occluder_textures_.push_back(t);
  }
}

bool SceneSampler::pose_ok(int object, const cv::Matx33d& r, const cv::Vec3d& t) const {
  const SceneObject& o = objects_[static_cast<std::size_t>(object)];
  const double dist = cv::norm(t);
  if (dist < config_.min_distance_m || dist > config_.max_distance_m) {
    return false;
  }
  const cv::Vec3d n(r(0, 2), r(1, 2), r(2, 2));
  const double tilt = std::acos(std::clamp(-n.dot(t) / dist, -1.0, 1.0)) / kDegToRad;
  if (tilt > config_.max_tilt_deg) {
    return false;
  }
  for (const double sx : {-0.5, 0.5}) {
    for (const double sy : {-0.5, 0.5}) {
      const cv::Vec3d p = r * cv::Vec3d(sx * o.width_m, sy * o.height_m, 0.0) + t;
      if (p[2] <= 0.05) {
        return false;
      }
      const double u = camera_.fx_px * p[0] / p[2] + camera_.cx_px;
      const double v = camera_.fy_px * p[1] / p[2] + camera_.cy_px;
      if (u < 2.0 || v < 2.0 || u > camera_.width_px - 3.0 || v > camera_.height_px - 3.0) {
        return false;
      }
    }
  }
  return true;
}

bool SceneSampler::sample_object_pose(SeededRng& rng, int object, cv::Matx33d& r,
                                      cv::Vec3d& t) const {
  for (int attempt = 0; attempt < 500; ++attempt) {
    const double dist = rng.uniform(config_.min_distance_m, config_.max_distance_m);
    const double u = rng.uniform(0.0, camera_.width_px - 1.0);
    const double v = rng.uniform(0.0, camera_.height_px - 1.0);
    cv::Vec3d d = camera_.ray(u, v);
    d /= cv::norm(d);
    const double yaw = rng.uniform(-180.0, 180.0) * kDegToRad;
    const double tilt = rng.uniform(0.0, config_.max_tilt_deg) * kDegToRad;
    const double beta = rng.uniform(0.0, 360.0) * kDegToRad;
    r = facing(d, yaw, tilt, beta);
    t = d * dist;
    if (pose_ok(object, r, t)) {
      return true;
    }
  }
  return false;
}

PhotometricModel SceneSampler::sample_photometric(SeededRng& rng) const {
  PhotometricModel m;
  if (!config_.photometric) {
    return m;
  }
  m.blur_sigma_px = rng.chance(0.5) ? rng.uniform(0.3, 1.2) : 0.0;
  if (rng.chance(0.3)) {
    m.motion_blur_px = rng.uniform(1.5, 6.0);
    m.motion_blur_angle_deg = rng.uniform(0.0, 180.0);
  }
  m.gain = rng.uniform(0.7, 1.3);
  m.bias = rng.uniform(-25.0, 25.0);
  m.vignetting = rng.uniform(0.0, 0.4);
  m.read_noise_dn = rng.uniform(0.5, 3.0);
  m.shot_noise_gain = rng.uniform(0.05, 0.4);
  m.jpeg_quality = rng.chance(0.5) ? 70 + static_cast<int>(rng.index(26)) : 0;
  return m;
}

DepthModel SceneSampler::sample_depth(SeededRng& rng) const {
  DepthModel m;
  if (!config_.depth_noise) {
    return m;
  }
  m.noise = true;
  m.dropout = rng.uniform(0.005, 0.02);
  m.edge_band_px = 2 + static_cast<int>(rng.index(4));
  m.scale_bias = (rng.chance(0.5) ? 1.0 : -1.0) * rng.uniform(0.01, 0.02);
  return m;
}

void SceneSampler::base_scene(SeededRng& rng, RenderScene& s, double behind_m) const {
  s.camera = camera_;
  s.planes.clear();
  // The background surface: a wall or table behind everything, tilted by up to 30°.
  const cv::Vec3d tilt_axis = unit_vector(rng);
  const cv::Matx33d rb =
      axis_angle(cv::Vec3d(tilt_axis[0], tilt_axis[1], 0.0), rng.uniform(0.0, 30.0) * kDegToRad);
  s.background_normal = rb * cv::Vec3d(0, 0, -1);
  s.background_d = s.background_normal.dot(cv::Vec3d(0, 0, behind_m + 0.45));
  if (config_.clutter && !backgrounds_.empty()) {
    s.background = random_crop(rng, backgrounds_[rng.index(backgrounds_.size())], 0.5);
  } else {
    s.background = cv::Mat();
  }
  if (config_.clutter && !distractors_.empty()) {
    const int k =
        static_cast<int>(rng.index(static_cast<std::uint64_t>(config_.max_distractors + 1)));
    for (int i = 0; i < k; ++i) {
      TexturedPlane p;
      p.texture = random_crop(rng, distractors_[rng.index(distractors_.size())], 0.4);
      p.width_m = rng.uniform(0.12, 0.3);
      p.height_m = p.width_m * p.texture.rows / p.texture.cols;
      const double u = rng.uniform(0.0, camera_.width_px - 1.0);
      const double v = rng.uniform(0.0, camera_.height_px - 1.0);
      cv::Vec3d d = camera_.ray(u, v);
      d /= cv::norm(d);
      p.r = facing(d, rng.uniform(-3.14159, 3.14159), rng.uniform(0.0, 50.0) * kDegToRad,
                   rng.uniform(0.0, 6.28318));
      p.t_m = d * (behind_m + rng.uniform(0.0, 0.35));
      p.id = kDistractorId + i;
      s.planes.push_back(p);
    }
  }
  s.photometric = sample_photometric(rng);
  s.depth = sample_depth(rng);
  s.noise_seed = rng.next_u64();
}

void SceneSampler::place_object(int object, const cv::Matx33d& r, const cv::Vec3d& t,
                                SampledScene& out) const {
  const SceneObject& o = objects_[static_cast<std::size_t>(object)];
  TexturedPlane p;
  p.texture = o.texture;
  p.width_m = o.width_m;
  p.height_m = o.height_m;
  p.r = r;
  p.t_m = t;
  p.id = kObjectId;
  out.scene.planes.push_back(p);
  out.truth.present = true;
  out.truth.object_index = object;
  out.truth.r = r;
  out.truth.t_m = t;
  out.truth.h = RgbdRenderer::plane_homography(camera_.k(), p);
}

void SceneSampler::add_occluder(SeededRng& rng, double fraction, int side,
                                SampledScene& out) const {
  const SceneObject& o = objects_[static_cast<std::size_t>(out.truth.object_index)];
  // A strip over `fraction` of the cover from one side, extending past it like a finger or a
  // jaw. It lies on the cover's plane scaled toward the camera by alpha: it projects onto exactly
  // that strip and is nearer (a closer patch), so the hidden fraction is exact.
  const double w = o.width_m;
  const double h = o.height_m;
  double cx = 0.0;
  double cy = 0.0;
  double sw = w * 1.3;
  double sh = h * 1.3;
  const double ext = 0.4;
  switch (side) {
    case 0:  // left
      sw = fraction * w * (1.0 + ext);
      cx = -0.5 * w + fraction * w - 0.5 * sw;
      break;
    case 1:  // right
      sw = fraction * w * (1.0 + ext);
      cx = 0.5 * w - fraction * w + 0.5 * sw;
      break;
    case 2:  // top (object +y)
      sh = fraction * h * (1.0 + ext);
      cy = 0.5 * h - fraction * h + 0.5 * sh;
      break;
    default:  // bottom
      sh = fraction * h * (1.0 + ext);
      cy = -0.5 * h + fraction * h - 0.5 * sh;
      break;
  }
  const double alpha = rng.uniform(0.8, 0.92);
  TexturedPlane p;
  p.texture = occluder_textures_[rng.index(occluder_textures_.size())];
  p.width_m = alpha * sw;
  p.height_m = alpha * sh;
  p.r = out.truth.r;
  p.t_m = alpha * (out.truth.r * cv::Vec3d(cx, cy, 0.0) + out.truth.t_m);
  p.id = kOccluderId;
  out.scene.planes.push_back(p);
  out.truth.occluded_fraction = fraction;
}

SampledScene SceneSampler::sample_frame(SeededRng& rng) const {
  SampledScene out;
  const bool present = !rng.chance(config_.absent_fraction);
  const int object = static_cast<int>(rng.index(objects_.size()));
  cv::Matx33d r;
  cv::Vec3d t;
  const bool posed = present && sample_object_pose(rng, object, r, t);
  const double dist =
      posed ? cv::norm(t) : rng.uniform(config_.min_distance_m, config_.max_distance_m);
  base_scene(rng, out.scene, dist + 0.05);
  if (posed) {
    place_object(object, r, t, out);
    if (rng.chance(config_.occlusion_probability)) {
      add_occluder(rng, rng.uniform(config_.min_occlusion, config_.max_occlusion),
                   static_cast<int>(rng.index(4)), out);
    }
  }
  return out;
}

std::vector<SampledScene> SceneSampler::sample_sequence(SeededRng& rng) const {
  const int n = config_.sequence_frames;
  std::vector<SampledScene> frames;
  frames.reserve(static_cast<std::size_t>(n));
  const int object = static_cast<int>(rng.index(objects_.size()));
  cv::Matx33d r;
  cv::Vec3d t;
  if (!sample_object_pose(rng, object, r, t)) {
    return frames;
  }
  RenderScene base;
  base_scene(rng, base, config_.max_distance_m + 0.05);
  const double dt = 1.0 / config_.fps;
  cv::Vec3d v = unit_vector(rng);
  v[2] *= 0.3;
  v *= rng.uniform(0.03, 0.12) / cv::norm(v);
  cv::Vec3d w_axis = unit_vector(rng);
  double w_rate = rng.uniform(5.0, 25.0) * kDegToRad;
  const int occ_start =
      n / 6 + static_cast<int>(rng.index(static_cast<std::uint64_t>(std::max(1, n / 6))));
  const int occ_len = 8 + static_cast<int>(rng.index(8));
  const double occ_fraction = rng.uniform(config_.min_occlusion, config_.max_occlusion);
  const int occ_side = static_cast<int>(rng.index(4));
  const std::uint64_t occ_seed = rng.next_u64();
  const int gone_start = (2 * n) / 3;
  const int gone_len = 5;
  for (int k = 0; k < n; ++k) {
    if (k > 0) {
      for (int attempt = 0; attempt < 2; ++attempt) {
        const cv::Vec3d t2 = t + v * dt;
        const cv::Matx33d r2 = axis_angle(w_axis, w_rate * dt) * r;
        if (pose_ok(object, r2, t2)) {
          r = r2;
          t = t2;
          break;
        }
        v = -v;  // bounce off the edge of the allowed volume
        w_rate = -w_rate;
      }
    }
    SampledScene f;
    f.scene = base;
    f.scene.noise_seed = rng.next_u64();
    const bool gone = k >= gone_start && k < gone_start + gone_len;
    if (!gone) {
      place_object(object, r, t, f);
      if (k >= occ_start && k < occ_start + occ_len) {
        SeededRng occ_rng(occ_seed);  // the same patch every frame of the event
        add_occluder(occ_rng, occ_fraction, occ_side, f);
      }
    }
    frames.push_back(std::move(f));
  }
  return frames;
}

}  // namespace labmm::core::vision
