// bench_perception: issue 4's deterministic synthetic RGB-D benchmark.
//
// Renders seeded scenes (real opencv-doc photos as objects, backgrounds and distractors; blur,
// noise, JPEG, occlusion; a D435-like depth model) and runs, on the same frames in the same
// process and on one core: labmm's default pipeline (detection, then tracking on the
// sequences), the source's method (SIFT on the full frame + FLANN + RANSAC + 3-point pose, a
// full detection every frame), and ViSP's planar RGB-D pose fed labmm's corners (a pose peer).
//
//   bench_perception [--frames N] [--sequences M] [--seed S] [--baseline]
//
// --baseline also runs, on the same frames, labmm's pipeline as main had it at the start of
// issue 4's third round (½-scale detection, full-resolution retry, 32 FLANN checks, 1500
// search features; since the tracker branch also main's refiner and tracked frames, 04dd8fd:
// RefineOptions::legacy(), the full pyramid every frame, the whole frame to grey) and prints its
// figures with a `baseline_` prefix and the ratios against it: the A/B comparison, side by side in
// one process. The source's method and the baseline each run before labmm on every other frame
// and after it on the others (whoever runs first meets other caches). --no-source skips the
// source's method (quicker runs; then no seed_method_ line and no ratio against it is printed).
// Every latency is also given in thread CPU time (`*_cpu_ms_*`), the figure that a machine shared
// with other builds does not inflate.
//
// Figures (RESULT lines, last): see docs/vision.md.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>

#include "bench_support.hpp"
#include "labmm/core/vision/benchmark_assets.hpp"
#include "labmm/core/vision/planar_detector.hpp"
#include "labmm/core/vision/planar_tracker.hpp"
#include "labmm/core/vision/pose_estimators.hpp"
#include "labmm/core/vision/quad_gate.hpp"
#include "labmm/core/vision/rgbd_renderer.hpp"
#include "labmm/core/vision/scene_sampler.hpp"
#ifdef LABMM_HAVE_VISP
#include "visp_peer.hpp"
#endif

namespace {

using namespace labmm::core::vision;

using labmm::bench::detection_correct;
using labmm::bench::mean;
using labmm::bench::percentile;
using labmm::bench::Stopwatch;

// Counts and errors of one method.
struct Stats {
  int present = 0;
  int detections = 0;
  int correct = 0;
  std::vector<double> pos_mm;
  std::vector<double> rot_deg;
  std::vector<double> redetect_ms;
  std::vector<double> update_ms;
  std::vector<double> redetect_cpu_ms;  // thread CPU time of the same calls
  std::vector<double> update_cpu_ms;
  int track_frames = 0;
  int track_ok = 0;

  double precision() const {
    return detections > 0 ? static_cast<double>(correct) / detections : 0.0;
  }
  double recall() const { return present > 0 ? static_cast<double>(correct) / present : 0.0; }
};

struct PoseErr {
  std::vector<double> pos_mm;
  std::vector<double> rot_deg;
};

void add_pose_error(const ObjectPose& p, const SceneTruth& truth, std::vector<double>& pos_mm,
                    std::vector<double>& rot_deg) {
  pos_mm.push_back(cv::norm(p.t_m - truth.t_m) * 1000.0);
  rot_deg.push_back(rotation_error_deg(p.r, truth.r));
}

// Counts and pose errors of one detection (the baseline's; labmm's own are scored inline with
// the three estimators and the ViSP peer). The pose errors are those of the single frames only,
// as labmm's are (`with_pose` false on the sequences), so the two means compare.
void score_frame(Stats& s, const Detection& d, const SceneTruth& truth, const PlanarTemplate* tpl,
                 bool with_pose = true) {
  s.present += truth.present ? 1 : 0;
  s.detections += d.detected ? 1 : 0;
  if (tpl != nullptr && detection_correct(d, truth, *tpl)) {
    ++s.correct;
    if (d.has_pose && with_pose) {
      add_pose_error(d.pose, truth, s.pos_mm, s.rot_deg);
    }
  }
}

// labmm's pipeline as main had it at the start of issue 4's third round (84e2b78), the A/B
// peer of --baseline: every field this round changed, set back.
DetectorConfig baseline_config() {
  DetectorConfig c;
  c.detect_scale = 0.5;
  c.fallback_scale = 1.0;
  c.flann_checks = 32;
  return c;
}

TrackerConfig baseline_tracker_config() {
  TrackerConfig c;
  c.search_max_features = 1500;
  c.search_budget_fraction = 1.0;
  // The tracked frames as main still had them at 04dd8fd (the tracker branch's savings off;
  // the refiner's own options are set on the baseline detector's refiners below).
  c.settled_lk_levels = c.lk_levels;
  c.region_grey = false;
  c.track_points = 0;
  return c;
}

void print_method(const char* prefix, const Stats& s, bool tracking) {
  const std::vector<double>& upd = tracking ? s.update_ms : s.redetect_ms;
  std::printf("RESULT %spose_update_ms_p50 %.3f ms\n", prefix, percentile(upd, 0.5));
  std::printf("RESULT %spose_update_ms_p99 %.3f ms\n", prefix, percentile(upd, 0.99));
  std::printf("RESULT %sredetect_ms_p50 %.3f ms\n", prefix, percentile(s.redetect_ms, 0.5));
  std::printf("RESULT %sprecision %.5f fraction\n", prefix, s.precision());
  std::printf("RESULT %srecall %.5f fraction\n", prefix, s.recall());
  std::printf("RESULT %spose_error_mm_mean %.3f mm\n", prefix, mean(s.pos_mm));
  std::printf("RESULT %spose_error_mm_median %.3f mm\n", prefix, percentile(s.pos_mm, 0.5));
  std::printf("RESULT %spose_error_mm_p90 %.3f mm\n", prefix, percentile(s.pos_mm, 0.9));
  std::printf("RESULT %srot_error_deg_mean %.3f deg\n", prefix, mean(s.rot_deg));
  std::printf("RESULT %srot_error_deg_median %.3f deg\n", prefix, percentile(s.rot_deg, 0.5));
  std::printf("RESULT %srot_error_deg_p90 %.3f deg\n", prefix, percentile(s.rot_deg, 0.9));
  std::printf("RESULT %stracking_accuracy %.5f fraction\n", prefix,
              s.track_frames > 0 ? static_cast<double>(s.track_ok) / s.track_frames : 0.0);
  std::printf("RESULT %sfps %.2f Hz\n", prefix, 1000.0 / mean(upd));
  const std::vector<double>& cpu = tracking ? s.update_cpu_ms : s.redetect_cpu_ms;
  std::printf("RESULT %spose_update_cpu_ms_p50 %.3f ms\n", prefix, percentile(cpu, 0.5));
  std::printf("RESULT %spose_update_cpu_ms_p99 %.3f ms\n", prefix, percentile(cpu, 0.99));
  std::printf("RESULT %sredetect_cpu_ms_p50 %.3f ms\n", prefix, percentile(s.redetect_cpu_ms, 0.5));
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 300;
  int sequences = -1;
  std::uint64_t seed = 1;
  bool baseline = false;
  bool run_source = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--baseline") {
      baseline = true;
    } else if (a == "--no-source") {
      run_source = false;  // quicker iterations; no seed_method_ lines or ratios are printed
    } else if ((a == "--frames" || a == "--sequences" || a == "--seed") && i + 1 < argc) {
      const long long v = std::atoll(argv[++i]);
      if (v < 0) {
        std::fprintf(stderr, "bench_perception: %s must be ≥ 0\n", a.c_str());
        return 2;
      }
      if (a == "--frames") {
        frames = static_cast<int>(v);
      } else if (a == "--sequences") {
        sequences = static_cast<int>(v);
      } else {
        seed = static_cast<std::uint64_t>(v);
      }
    } else {
      std::fprintf(stderr,
                   "usage: bench_perception [--frames N] [--sequences M] [--seed S] "
                   "[--baseline] [--no-source]\n");
      return 2;
    }
  }
  if (sequences < 0) {
    sequences = std::max(2, frames / 60);
  }
  labmm::bench::run_like_the_perception_task();
  BenchmarkAssets assets;
  if (!labmm::bench::load_assets("bench_perception", assets)) return 2;
  const CameraIntrinsics camera;
  SceneSampler sampler(camera, assets.objects, assets.backgrounds, assets.distractors);

  PlanarDetector labmm_det{DetectorConfig{}};
  PlanarDetector seed_det{source_method_config()};
  PlanarDetector base_det{baseline_config()};
  add_benchmark_templates(assets, labmm_det);
  add_benchmark_templates(assets, seed_det);
  if (baseline) {
    add_benchmark_templates(assets, base_det);
    for (int i = 0; i < base_det.template_count(); ++i) {
      base_det.refiner(i).set_options(RefineOptions::legacy());
    }
  }
  PlanarTracker tracker(labmm_det);
  TrackerConfig base_tracker_config = baseline_tracker_config();
  PlanarTracker base_tracker(base_det, base_tracker_config);
  RgbdRenderer renderer;
  RenderedFrame rendered;

  Stats lab;
  Stats src;
  Stats base;
  PoseErr visp;
  PoseErr visp_trk;
  PoseErr est_a;
  PoseErr est_b;
  PoseErr est_c;
#ifdef LABMM_HAVE_VISP
  int visp_fail = 0;
#endif
  int occluded_present = 0;
  int occluded_correct = 0;
  std::vector<double> depth_scale_err;

  SeededRng rng(seed);
  // Single frames: full detection, every method.
  for (int f = 0; f < frames; ++f) {
    const SampledScene sc = sampler.sample_frame(rng);
    renderer.render(sc.scene, rendered);
    FrameView view{rendered.colour, rendered.depth_mm, 0.001, camera};
    const SceneTruth& gt = sc.truth;

    // The baseline goes first on every other frame: whoever runs first on a fresh frame meets
    // other caches than whoever runs second, and alternating takes that out of the ratios.
    auto run_baseline = [&] {
      const Stopwatch tb;
      const Detection db = base_det.detect(view);
      base.redetect_ms.push_back(tb.wall_ms());
      base.redetect_cpu_ms.push_back(tb.cpu_ms());
      score_frame(base, db, gt, gt.present ? &base_det.template_at(gt.object_index) : nullptr);
    };
    // The source's method alternates with labmm the same way (first on odd frames, last on even).
    Detection ds;
    auto run_source_method = [&] {
      const Stopwatch ts;
      ds = seed_det.detect(view);
      src.redetect_ms.push_back(ts.wall_ms());
      src.redetect_cpu_ms.push_back(ts.cpu_ms());
      src.present += gt.present ? 1 : 0;
      src.detections += ds.detected ? 1 : 0;
    };
    if (run_source && f % 2 == 1) {
      run_source_method();
    }
    if (baseline && f % 2 == 1) {
      run_baseline();
    }
    const Stopwatch t0;
    const Detection d = labmm_det.detect(view);
    lab.redetect_ms.push_back(t0.wall_ms());
    lab.redetect_cpu_ms.push_back(t0.cpu_ms());
    if (baseline && f % 2 == 0) {
      run_baseline();
    }
    if (run_source && f % 2 == 0) {
      run_source_method();
    }

    lab.present += gt.present ? 1 : 0;
    const PlanarTemplate* tpl = gt.present ? &labmm_det.template_at(gt.object_index) : nullptr;
    lab.detections += d.detected ? 1 : 0;
    if (gt.present && gt.occluded_fraction > 0.0) {
      ++occluded_present;
    }
    if (tpl != nullptr && detection_correct(d, gt, *tpl)) {
      ++lab.correct;
      occluded_correct += gt.occluded_fraction > 0.0 ? 1 : 0;
      if (d.has_pose) {
        add_pose_error(d.pose, gt, lab.pos_mm, lab.rot_deg);
      }
      // The three estimators side by side on the same refined homography and inliers.
      PoseInput in;
      in.tpl = tpl;
      in.camera = camera;
      in.h = d.h;
      in.template_points = &d.template_points;
      in.image_points = &d.image_points;
      in.depth = rendered.depth_mm;
      ObjectPose p;
      if (estimate_pose_three_point(in, p)) {
        add_pose_error(p, gt, est_a.pos_mm, est_a.rot_deg);
      }
      SeededRng prng(seed);
      const DepthPlaneResult pr = estimate_pose_depth_plane(in, prng, 60, p);
      if (pr.ok) {
        add_pose_error(p, gt, est_b.pos_mm, est_b.rot_deg);
        depth_scale_err.push_back(std::abs(pr.depth_scale - (1.0 + sc.scene.depth.scale_bias)) *
                                  100.0);
      }
      if (estimate_pose_ippe(in, p)) {
        add_pose_error(p, gt, est_c.pos_mm, est_c.rot_deg);
      }
#ifdef LABMM_HAVE_VISP
      std::array<cv::Point2d, 4> cm{};
      const auto cp = tpl->corner_pixels();
      for (std::size_t i = 0; i < 4; ++i) {
        cm[i] = tpl->to_metres(cp[i]);
      }
      if (labmm::bench::visp_planar_pose(rendered.depth_mm, d.corners, cm, camera, p)) {
        add_pose_error(p, gt, visp.pos_mm, visp.rot_deg);
      } else {
        ++visp_fail;
      }
#endif
    }
    if (tpl != nullptr && detection_correct(ds, gt, *tpl)) {
      ++src.correct;
      if (ds.has_pose) {
        add_pose_error(ds.pose, gt, src.pos_mm, src.rot_deg);
      }
    }
    if ((gt.present && !(tpl != nullptr && detection_correct(d, gt, *tpl))) ||
        (!gt.present && d.detected)) {
      std::fprintf(stderr,
                   "labmm miss: frame %d present %d object %d distance %.2f m occluded %.2f -> "
                   "detected %d template %d gate %s\n",
                   f, gt.present ? 1 : 0, gt.object_index, cv::norm(gt.t_m), gt.occluded_fraction,
                   d.detected ? 1 : 0, d.template_index, to_string(d.gate));
    }
    if (f % 50 == 0) {
      std::fprintf(stderr, "frame %d/%d\n", f, frames);
    }
  }

  // Moving-object sequences: labmm tracks; the source's method detects every frame.
  for (int q = 0; q < sequences; ++q) {
    const std::vector<SampledScene> seq = sampler.sample_sequence(rng);
    tracker.reset();
    base_tracker.reset();
    int frame_index = -1;
    for (const SampledScene& sc : seq) {
      ++frame_index;
      renderer.render(sc.scene, rendered);
      FrameView view{rendered.colour, rendered.depth_mm, 0.001, camera};
      const SceneTruth& gt = sc.truth;
      auto run_baseline = [&] {
        const Stopwatch tb;
        const TrackUpdate ub = base_tracker.update(view);
        base.update_ms.push_back(tb.wall_ms());
        base.update_cpu_ms.push_back(tb.cpu_ms());
        const PlanarTemplate* bt = gt.present ? &base_det.template_at(gt.object_index) : nullptr;
        score_frame(base, ub.detection, gt, bt, false);
        if (gt.present) {
          ++base.track_frames;
          if (bt != nullptr && detection_correct(ub.detection, gt, *bt) && ub.detection.has_pose &&
              cv::norm(ub.detection.pose.t_m - gt.t_m) * 1000.0 <= 6.0) {
            ++base.track_ok;
          }
        }
      };
      Detection ds;
      auto run_source_method = [&] {
        const Stopwatch ts;
        ds = seed_det.detect(view);
        src.update_ms.push_back(ts.wall_ms());
        src.update_cpu_ms.push_back(ts.cpu_ms());
        src.present += gt.present ? 1 : 0;
        src.detections += ds.detected ? 1 : 0;
        src.track_frames += gt.present ? 1 : 0;
      };
      if (run_source && frame_index % 2 == 1) {
        run_source_method();
      }
      if (baseline && frame_index % 2 == 1) {
        run_baseline();
      }
      const Stopwatch t0;
      const TrackUpdate u = tracker.update(view);
      const double ms = t0.wall_ms();
      const double cpu_ms = t0.cpu_ms();
      lab.update_ms.push_back(ms);
      lab.update_cpu_ms.push_back(cpu_ms);
      if (cpu_ms > 20.0) {
        // The frames behind the p99: which state, which search attempt.
        std::fprintf(stderr,
                     "labmm slow frame: sequence %d frame %d %.1f ms (cpu %.1f) present %d state "
                     "%d redetected %d gate %s\n",
                     q, frame_index, ms, cpu_ms, gt.present ? 1 : 0, static_cast<int>(u.state),
                     u.redetected ? 1 : 0, to_string(u.detection.gate));
      }
      if (baseline && frame_index % 2 == 0) {
        run_baseline();
      }
      if (run_source && frame_index % 2 == 0) {
        run_source_method();
      }
      const PlanarTemplate* tpl = gt.present ? &labmm_det.template_at(gt.object_index) : nullptr;
      lab.present += gt.present ? 1 : 0;
      lab.detections += u.detection.detected ? 1 : 0;
      if (gt.present) {
        ++lab.track_frames;
      }
      const bool lab_ok = tpl != nullptr && detection_correct(u.detection, gt, *tpl);
      if ((gt.present && !lab_ok) || (!gt.present && u.detection.detected)) {
        std::fprintf(stderr,
                     "labmm track miss: sequence %d frame %d present %d distance %.2f occluded "
                     "%.2f -> detected %d state %d redetected %d gate %s\n",
                     q, frame_index, gt.present ? 1 : 0, cv::norm(gt.t_m), gt.occluded_fraction,
                     u.detection.detected ? 1 : 0, static_cast<int>(u.state), u.redetected ? 1 : 0,
                     to_string(u.detection.gate));
      }
      if (lab_ok) {
        ++lab.correct;
        if (u.detection.has_pose) {
          const double e = cv::norm(u.detection.pose.t_m - gt.t_m) * 1000.0;
          lab.track_ok += e <= 6.0 ? 1 : 0;
          if (e > 6.0) {
            std::fprintf(
                stderr,
                "labmm track error %.1f mm: sequence %d frame %d distance %.2f occluded %.2f\n", e,
                q, frame_index, cv::norm(gt.t_m), gt.occluded_fraction);
          }
#ifdef LABMM_HAVE_VISP
          std::array<cv::Point2d, 4> cm{};
          const auto cp = tpl->corner_pixels();
          for (std::size_t i = 0; i < 4; ++i) {
            cm[i] = tpl->to_metres(cp[i]);
          }
          ObjectPose p;
          if (labmm::bench::visp_planar_pose(rendered.depth_mm, u.detection.corners, cm, camera,
                                             p)) {
            add_pose_error(p, gt, visp_trk.pos_mm, visp_trk.rot_deg);
          }
#endif
        }
      }
      if (tpl != nullptr && detection_correct(ds, gt, *tpl)) {
        ++src.correct;
        if (ds.has_pose) {
          src.track_ok += cv::norm(ds.pose.t_m - gt.t_m) * 1000.0 <= 6.0 ? 1 : 0;
        }
      }
    }
    std::fprintf(stderr, "sequence %d/%d\n", q + 1, sequences);
  }

  std::printf("frames %d, sequences %d x %d frames, seed %llu, one core\n", frames, sequences,
              SamplerConfig{}.sequence_frames, static_cast<unsigned long long>(seed));
  std::printf(
      "labmm: %d present, %d detections, %d correct; occluded single frames %d/%d correct\n",
      lab.present, lab.detections, lab.correct, occluded_correct, occluded_present);
  std::printf(
      "estimators on labmm's detections: (a) %.2f mm %.2f deg, (b) %.2f mm %.2f deg, (c) %.2f mm "
      "%.2f deg (mean mm, median deg); depth scale error %.3f %% median\n",
      mean(est_a.pos_mm), percentile(est_a.rot_deg, 0.5), mean(est_b.pos_mm),
      percentile(est_b.rot_deg, 0.5), mean(est_c.pos_mm), percentile(est_c.rot_deg, 0.5),
      percentile(depth_scale_err, 0.5));
  print_method("", lab, true);
  // Only what was measured: with --no-source the source's method never ran, so it has no lines.
  if (run_source) {
    print_method("seed_method_", src, true);
    std::printf("RESULT pose_update_vs_seed_method_ratio %.4f x\n",
                percentile(lab.update_ms, 0.5) / percentile(src.update_ms, 0.5));
    std::printf("RESULT redetect_vs_seed_method_ratio %.4f x\n",
                percentile(lab.redetect_ms, 0.5) / percentile(src.redetect_ms, 0.5));
  }
  if (baseline) {
    print_method("baseline_", base, true);
    std::printf("RESULT pose_update_p99_vs_baseline_ratio %.4f x\n",
                percentile(lab.update_ms, 0.99) / percentile(base.update_ms, 0.99));
    std::printf("RESULT pose_update_p50_vs_baseline_ratio %.4f x\n",
                percentile(lab.update_ms, 0.5) / percentile(base.update_ms, 0.5));
    std::printf("RESULT redetect_vs_baseline_ratio %.4f x\n",
                percentile(lab.redetect_ms, 0.5) / percentile(base.redetect_ms, 0.5));
    std::printf("RESULT fps_vs_baseline_ratio %.4f x\n",
                mean(base.update_ms) / mean(lab.update_ms));
    std::printf("RESULT pose_update_cpu_p99_vs_baseline_ratio %.4f x\n",
                percentile(lab.update_cpu_ms, 0.99) / percentile(base.update_cpu_ms, 0.99));
    std::printf("RESULT redetect_cpu_vs_baseline_ratio %.4f x\n",
                percentile(lab.redetect_cpu_ms, 0.5) / percentile(base.redetect_cpu_ms, 0.5));
  }
  std::printf("RESULT three_point_pose_error_mm_mean %.3f mm\n", mean(est_a.pos_mm));
  std::printf("RESULT three_point_rot_error_deg_median %.3f deg\n", percentile(est_a.rot_deg, 0.5));
  std::printf("RESULT depth_plane_pose_error_mm_mean %.3f mm\n", mean(est_b.pos_mm));
  std::printf("RESULT depth_plane_rot_error_deg_median %.3f deg\n", percentile(est_b.rot_deg, 0.5));
  std::printf("RESULT ippe_pose_error_mm_mean %.3f mm\n", mean(est_c.pos_mm));
  std::printf("RESULT ippe_rot_error_deg_median %.3f deg\n", percentile(est_c.rot_deg, 0.5));
#ifdef LABMM_HAVE_VISP
  std::printf("RESULT visp_pose_error_mm_mean %.3f mm\n", mean(visp.pos_mm));
  std::printf("RESULT visp_pose_error_mm_median %.3f mm\n", percentile(visp.pos_mm, 0.5));
  std::printf("RESULT visp_rot_error_deg_median %.3f deg\n", percentile(visp.rot_deg, 0.5));
  std::printf("RESULT visp_tracking_pose_error_mm_mean %.3f mm\n", mean(visp_trk.pos_mm));
  std::printf("RESULT visp_failures %d count\n", visp_fail);
  std::printf("RESULT pose_error_vs_visp_ratio %.4f x\n", mean(lab.pos_mm) / mean(visp.pos_mm));
#endif
  return 0;
}
