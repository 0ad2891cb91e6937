#include "labmm/drivers/sim/world/wrist_camera.hpp"

#include <cmath>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

#include "labmm/core/vision/image_files.hpp"

namespace labmm::drivers::sim::world {

namespace {

cv::Matx33d to_cv_r(const Eigen::Matrix3d& r) {
  return {r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1), r(2, 2)};
}
cv::Vec3d to_cv_t(const Eigen::Vector3d& t) {
  return {t.x(), t.y(), t.z()};
}

cv::Mat load_texture(const std::string& name) {
  cv::Mat img = core::vision::load_opencv_doc_image(name, cv::IMREAD_COLOR);
  if (img.empty()) {
    throw std::runtime_error("sim: cannot read texture '" + name + "' from " +
                             core::vision::kOpenCvDocData);
  }
  return img;
}

// The central crop of `img` with the aspect width_m : height_m (the cover's), so the template's
// pixels are square on the book.
cv::Mat crop_to_aspect(const cv::Mat& img, double width_m, double height_m) {
  const double want = width_m / height_m;
  const double have = static_cast<double>(img.cols) / img.rows;
  cv::Rect roi(0, 0, img.cols, img.rows);
  if (have > want) {
    roi.width = static_cast<int>(std::lround(img.rows * want));
    roi.x = (img.cols - roi.width) / 2;
  } else {
    roi.height = static_cast<int>(std::lround(img.cols / want));
    roi.y = (img.rows - roi.height) / 2;
  }
  return img(roi).clone();
}

// A flat colour with a faint, smooth grain (no corners for a feature detector).
cv::Mat grain_texture(cv::Vec3b colour, int size, double period_px) {
  cv::Mat t(size, size, CV_8UC3);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const double g =
          6.0 * std::sin(6.283185307179586 * (y + 3.0 * std::sin(x * 0.02)) / period_px);
      cv::Vec3b& p = t.at<cv::Vec3b>(y, x);
      for (int k = 0; k < 3; ++k) {
        p[k] = cv::saturate_cast<unsigned char>(colour[k] + g);
      }
    }
  }
  return t;
}

Eigen::Isometry3d frame(const Eigen::Vector3d& x_axis, const Eigen::Vector3d& y_axis,
                        const Eigen::Vector3d& origin) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear().col(0) = x_axis;
  t.linear().col(1) = y_axis;
  t.linear().col(2) = x_axis.cross(y_axis);
  t.translation() = origin;
  return t;
}

std::uint64_t mix(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31U);
}

}  // namespace

NoiseLevels WristCamera::noise_levels(const CameraSpec& c) {
  const core::vision::DepthModel depth;
  NoiseLevels n;
  n.gain = c.gain;
  n.bias = c.bias;
  n.vignetting = c.vignetting;
  n.read_noise_dn = c.read_noise_dn;
  n.shot_noise_gain = c.shot_noise_gain;
  n.depth_noise = c.depth_noise;
  n.depth_subpixel = c.depth_subpixel;
  n.depth_focal_px = depth.focal_px;
  n.depth_baseline_m = depth.baseline_m;
  n.depth_dropout = c.depth_dropout;
  n.depth_scale_bias = c.depth_scale_bias;
  return n;
}

WristCamera::WristCamera(const Scenario& scenario, const CellGeometry& geometry, std::uint64_t seed)
    : scenario_(scenario), geometry_(geometry) {
  const CameraSpec& c = scenario.camera;
  intrinsics_ = {c.fx_px, c.fy_px, c.cx_px, c.cy_px, c.width_px, c.height_px};
  scene_.camera = intrinsics_;
  scene_.background_normal = {0.0, 0.0, 1.0};  // the floor, z = 0, facing up
  scene_.background_d = 0.0;
  scene_.supersample = c.supersample;
  scene_.photometric.blur_sigma_px = c.blur_sigma_px;
  scene_.photometric.gain = c.gain;
  scene_.photometric.bias = c.bias;
  scene_.photometric.vignetting = c.vignetting;
  // The random parts of the sensor models run in FastSensorNoise (the same models, a faster
  // generator); the renderer keeps the deterministic ones (blur, gain, vignetting, edge band).
  scene_.photometric.read_noise_dn = 0.0;
  scene_.photometric.shot_noise_gain = 0.0;
  scene_.depth.noise = false;
  scene_.depth.dropout = 0.0;
  scene_.depth.edge_band_px = c.depth_edge_band_px;
  // Gain, vignetting and bias run in FastSensorNoise's pass too (one pass over the pixels, not
  // three float passes in the renderer); the scene keeps them for a reference renderer.
  const NoiseLevels noise = noise_levels(c);
  noise_ = std::make_unique<FastSensorNoise>(noise);
  scene_.noise_seed = mix(seed ^ 0xCA3E'7A00'0000'0001ULL);

  const ObjectSpec& o = scenario.object;
  const double hw = o.width_m * 0.5;
  const double hh = o.height_m * 0.5;
  const double ht = o.thickness_m * 0.5;
  const Eigen::Vector3d ux = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d uy = Eigen::Vector3d::UnitY();
  const Eigen::Vector3d uz = Eigen::Vector3d::UnitZ();

  // Planes nearest the camera first (fingers, sheet, book, clutter, instruments, table): the
  // renderer's z-test then rejects hidden pixels of the farther ones before sampling them.
  // The fingers' faces towards the camera (the camera sits on the flange's +x side).
  const cv::Mat finger = grain_texture({45, 45, 50}, 16, 8.0);
  for (int side : {-1, 1}) {
    add_attached(finger, kFingerThicknessM, kFingerLengthM, Body::kTcp,
                 frame(-uy, -uz, {kFingerWidthM * 0.5, 0.0, -kFingerLengthM * 0.5}), kFingerId,
                 side);
  }
  // The occluding sheet: over the cover's -x side, parallel to it.
  const OccluderSpec& oc = scenario.occluder;
  occluder_width_m_ = oc.fraction * o.width_m + 0.10;
  occluder_plane_ = scene_.planes.size();
  add_attached(
      load_texture(oc.texture), occluder_width_m_, o.height_m + 0.06, Body::kObject,
      frame(ux, uy,
            {-hw + oc.fraction * o.width_m - occluder_width_m_ * 0.5, 0.0, oc.height_above_m}),
      kOccluderId);

  // The book: its cover, then its four edges (paper-coloured), in the object frame.
  template_ = crop_to_aspect(load_texture(o.texture), o.width_m, o.height_m);
  cover_plane_ = scene_.planes.size();
  add_attached(template_, o.width_m, o.height_m, Body::kObject, Eigen::Isometry3d::Identity(),
               kObjectId);
  const cv::Mat edge = grain_texture({190, 215, 225}, 32, 4.0);
  add_attached(edge, o.height_m, o.thickness_m, Body::kObject, frame(uy, uz, {hw, 0.0, -ht}), 4);
  add_attached(edge, o.height_m, o.thickness_m, Body::kObject, frame(-uy, uz, {-hw, 0.0, -ht}), 4);
  add_attached(edge, o.width_m, o.thickness_m, Body::kObject, frame(-ux, uz, {0.0, hh, -ht}), 4);
  add_attached(edge, o.width_m, o.thickness_m, Body::kObject, frame(ux, uz, {0.0, -hh, -ht}), 4);

  // The static planes: distractors on the table, the instruments, the table top.
  const TableSpec& t = scenario.table;
  int id = 20;
  for (const DistractorSpec& d : scenario.distractors) {
    const Eigen::Matrix3d r =
        Eigen::AngleAxisd(d.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    add_plane(load_texture(d.texture), d.width_m, d.height_m,
              frame(r.col(0), r.col(1), Eigen::Vector3d(d.x_m, d.y_m, t.height_m + 0.0005)), id++);
  }
  const cv::Mat instrument_top = grain_texture({215, 215, 210}, 64, 16.0);
  const cv::Mat instrument_side = grain_texture({165, 160, 160}, 64, 16.0);
  for (const BoxSpec& b : scenario.instruments) {
    add_box_faces(b, instrument_top, instrument_side);
  }
  add_plane(grain_texture({150, 170, 185}, 256, 40.0), t.size_x_m, t.size_y_m,
            frame(Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                  Eigen::Vector3d(t.x_m, t.y_m, t.height_m)),
            10);

  camera_ = std::make_unique<SimRgbdCamera>(scene_);
  camera_->renderer().set_gain_in_post_process(true);
  camera_->set_post_process([this](core::vision::RenderedFrame& f, std::uint64_t noise_seed) {
    noise_->apply(f, noise_seed);
  });
}

void WristCamera::add_plane(const cv::Mat& texture, double width_m, double height_m,
                            const Eigen::Isometry3d& world_T_plane, int id) {
  core::vision::TexturedPlane p;
  p.texture = texture;
  p.width_m = width_m;
  p.height_m = height_m;
  p.r = to_cv_r(world_T_plane.linear());
  p.t_m = to_cv_t(world_T_plane.translation());
  p.id = id;
  scene_.planes.push_back(p);
}

void WristCamera::add_box_faces(const BoxSpec& b, const cv::Mat& top, const cv::Mat& side) {
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(b.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d c(b.x_m, b.y_m, b.z_m);
  const Eigen::Vector3d x = r.col(0);
  const Eigen::Vector3d y = r.col(1);
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  add_plane(top, b.size_x_m, b.size_y_m, frame(x, y, c + z * (b.size_z_m * 0.5)), 11);
  add_plane(side, b.size_y_m, b.size_z_m, frame(y, z, c + x * (b.size_x_m * 0.5)), 11);
  add_plane(side, b.size_y_m, b.size_z_m, frame(-y, z, c - x * (b.size_x_m * 0.5)), 11);
  add_plane(side, b.size_x_m, b.size_z_m, frame(-x, z, c + y * (b.size_y_m * 0.5)), 11);
  add_plane(side, b.size_x_m, b.size_z_m, frame(x, z, c - y * (b.size_y_m * 0.5)), 11);
}

void WristCamera::add_attached(const cv::Mat& texture, double width_m, double height_m, Body body,
                               const Eigen::Isometry3d& local, int id, int finger_side) {
  attached_.push_back({scene_.planes.size(), body, local, finger_side});
  add_plane(texture, width_m, height_m, local, id);
}

void WristCamera::capture(const Pose& pose, std::int64_t stamp_ns) {
  auto& planes = camera_->world().planes;
  for (const Attached& a : attached_) {
    Eigen::Isometry3d local = a.local;
    if (a.finger_side != 0) {
      local.translation().y() =
          a.finger_side * (pose.finger_opening_m * 0.5 + kFingerThicknessM * 0.5);
    }
    const Eigen::Isometry3d w =
        (a.body == Body::kObject ? pose.world_T_object : pose.world_T_tcp) * local;
    planes[a.plane].r = to_cv_r(w.linear());
    planes[a.plane].t_m = to_cv_t(w.translation());
  }
  const OccluderSpec& oc = scenario_.occluder;
  const bool occluding = oc.end_s > oc.start_s && pose.t_s >= oc.start_s && pose.t_s < oc.end_s;
  planes[occluder_plane_].width_m = occluding ? occluder_width_m_ : 0.0;  // 0: not drawn

  camera_->capture(to_cv_r(pose.world_T_camera.linear()),
                   to_cv_t(pose.world_T_camera.translation()), stamp_ns);
  update_truth(pose);
}

void WristCamera::update_truth(const Pose& pose) {
  const Eigen::Isometry3d cam_T_obj = pose.world_T_camera.inverse() * pose.world_T_object;
  // The cover's full projected area (shoelace), whatever hides it or lies outside the image.
  double area = 0.0;
  bool in_front = true;
  const auto corners = geometry_.cover_corners();
  std::array<Eigen::Vector2d, 4> px;
  for (std::size_t i = 0; i < 4; ++i) {
    const Eigen::Vector3d p = cam_T_obj * corners[i];
    if (p.z() <= 1e-6) {
      in_front = false;
      break;
    }
    px[i] = {intrinsics_.fx_px * p.x() / p.z() + intrinsics_.cx_px,
             intrinsics_.fy_px * p.y() / p.z() + intrinsics_.cy_px};
  }
  if (in_front) {
    for (std::size_t i = 0; i < 4; ++i) {
      const Eigen::Vector2d& a = px[i];
      const Eigen::Vector2d& b = px[(i + 1) % 4];
      area += a.x() * b.y() - b.x() * a.y();
    }
    area = std::abs(area) * 0.5;
  }
  // The cover pixels the frame would show, and whether a finger hides some of the cover, from
  // the capture's view alone (the frame itself renders only if someone reads it).
  const Visibility seen = truth_.measure(camera_->view(), cover_plane_, kFingerId);
  visible_fraction_ = area > 0.0 ? std::min(1.0, static_cast<double>(seen.target_px) / area) : 0.0;
  occluded_by_gripper_ = seen.hidden_by_id;
}

}  // namespace labmm::drivers::sim::world
