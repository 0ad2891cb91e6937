#pragma once
// Every choice of the detection pipeline, with labmm's defaults. A configuration struct rather
// than constructor arguments, so a benchmark or test changes one field and keeps the rest.
#include <cstdint>

namespace labmm::core::vision {

enum class FeatureType : std::uint8_t { kSift, kOrb, kAkaze, kBrisk };
enum class MatcherType : std::uint8_t {
  kFlannKdTree,  // float descriptors (SIFT)
  kBruteForce,   // L2 for float descriptors, Hamming for binary ones
  kFlannLsh,     // binary descriptors
};
enum class MatchFilter : std::uint8_t {
  kNone,        // ratio test only
  kUnique,      // at most one match per template point and per scene point (the best)
  kCrossCheck,  // kUnique and the template point's own nearest scene point is the match
};
enum class HomographyMethod : std::uint8_t { kRansac, kUsac };
enum class PoseMethod : std::uint8_t {
  kThreePoint,  // (a) the source's: three template points lifted with depth
  kDepthPlane,  // (b) robust plane from depth, inlier rays intersected, 3-D–3-D alignment
  kIppe,        // (c) IPPE on all inliers in metric template coordinates, LM refinement
  kAuto,        // (b) when the depth inside the object is good, else (c)
};

struct GateConfig {
  int min_inliers = 10;                // coarse homography inliers (the refinement verifies)
  double min_inlier_ratio = 0.15;      // of the ratio-test matches
  int min_refined_points = 20;         // template points confirmed by the direct refinement
  double min_refined_ratio = 0.45;     // of the template points tried
  double min_ncc = 0.3;                // warped template vs image inside the quadrilateral
  double min_side_px = 12.0;           // shortest side of the quadrilateral
  double max_area_fraction = 1.5;      // quadrilateral area / image area
  double max_aspect_distortion = 3.0;  // side-ratio change against the template's
  double min_angle_deg = 25.0;         // interior angles of the quadrilateral
};

struct DetectorConfig {
  FeatureType feature = FeatureType::kSift;
  MatcherType matcher = MatcherType::kFlannKdTree;
  MatchFilter filter = MatchFilter::kUnique;
  HomographyMethod homography = HomographyMethod::kUsac;
  PoseMethod pose = PoseMethod::kAuto;
  double ratio = 0.75;  // Lowe's ratio test
  // Features found on the image resized by this factor. SIFT doubles its input for its first
  // octave, so the cost follows scale²: 0.4 costs 0.64 of ½ and, on the benchmark's 600 single
  // frames (seeds 1 and 2), missed one cover more than ½, which the 0.7 retry below finds;
  // 0.36 costs 0.88 of 0.4 and missed none more on the same frames.
  double detect_scale = 0.36;
  // Nothing found at detect_scale < 1: try once more at fallback_scale (a small, far or partly
  // hidden cover). Costs a larger detection only on frames that would otherwise be misses.
  bool full_resolution_fallback = true;
  // 0.7, not 1: it found every cover the full-resolution retry found on those frames (a far
  // cover is often found *only* at 0.7, as SIFT's doubled first octave of a 0.7 image resolves
  // it better than the 3000-feature budget of the full frame does) for half its cost.
  double fallback_scale = 0.7;
  int sift_octave_layers = 3;
  double sift_contrast_threshold = 0.04;  // OpenCV's default (Lowe's 0.03 over 3 layers)
  int max_scene_features = 1500;          // 0: no limit (binary detectors need one)
  int max_template_features = 0;  // 0: all (a capped template keeps only fine-scale features)
  // Template features too fine to ever be seen: at the nearest working distance the template is
  // magnified by m = focal · (metric width / pixel width) / distance, and a template feature of
  // size s appears with size m·s. Below min_feature_image_px (≈ SIFT's finest scale in the ½
  // image, in full-resolution pixels) it is never detected in the scene, yet it fills the search
  // index (83 % of a 752-px painting's features) and only ever yields wrong matches. 0: keep all.
  double min_feature_image_px = 3.0;
  double nearest_distance_m = 0.25;
  double focal_hint_px = 615.0;      // a D435 colour camera at 640×480
  double ransac_threshold_px = 4.0;  // full-resolution pixels
  bool refine = true;                // direct template alignment after the coarse fit
  int refine_iterations = 2;
  bool trim_residuals = true;  // refit without the refined points beyond 3 robust sigmas
  // Leave the pixels that the depth puts in front of the cover's plane (a finger, a jaw) out
  // of the refinement: found from the pose of the first pass (detection) or of the last frame
  // (tracking). Needs depth.
  bool depth_occlusion_mask = true;
  double occlusion_margin = 0.04;  // nearer than the plane by this fraction of Z (≥ 8 mm)
  int max_track_points = 160;      // template points used by refinement and tracking
  int min_depth_samples = 60;      // fewer valid depth pixels: (b) is not used
  int flann_trees = 4;
  // 16 checks (of 4 trees over ≈ 2.5 k template descriptors) lost no detection against 32 on
  // 600 single frames and halve the matching's ≈ 20 % of a detection; 2 trees did lose one.
  int flann_checks = 16;
  std::uint64_t seed = 1;  // FLANN index builds and the depth-plane RANSAC
  GateConfig gates;
};

// The source's pipeline (SIFT on the full frame, FLANN, RANSAC, 3-point pose; "at least ten
// matches"), the baseline of every comparison.
inline DetectorConfig source_method_config() {
  DetectorConfig c;
  c.feature = FeatureType::kSift;
  c.matcher = MatcherType::kFlannKdTree;
  c.filter = MatchFilter::kNone;
  c.homography = HomographyMethod::kRansac;
  c.pose = PoseMethod::kThreePoint;
  c.detect_scale = 1.0;
  c.full_resolution_fallback = false;
  c.max_scene_features = 0;
  c.max_template_features = 0;
  c.min_feature_image_px = 0.0;
  c.ransac_threshold_px = 5.0;
  c.refine = false;
  c.gates.min_inliers = 10;
  c.gates.min_inlier_ratio = 0.0;
  c.gates.min_ncc = -1.0;
  c.gates.min_side_px = 0.0;
  c.gates.max_aspect_distortion = 1e9;
  c.gates.min_angle_deg = 0.0;
  c.gates.max_area_fraction = 1e9;
  return c;
}

}  // namespace labmm::core::vision
