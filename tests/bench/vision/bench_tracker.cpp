// bench_tracker: the tracker's per-frame pose update, configuration against configuration, on
// the same frames in the same process (issue 4's pose_update_ms_p50, issue 10's campaign CPU).
//
//   bench_tracker [--sequences M] [--seed S] [--repeat R] [--variants a,b,...] [--stages]
//
// Renders M moving-object sequences of bench_perception's sampler once, then runs every variant
// (its own detector and tracker) over every sequence, frame by frame: on each frame every variant
// updates once, the order rotating frame by frame, and the whole set is replayed `repeat` times
// (trackers reset at each sequence's start). Only frames that every variant tracked (no search
// attempt in any) are timed, so the figure is the tracked-frame pose update and the variants see
// the same frames. Per variant: thread-CPU p50/p90/p99 of one tracked update, the median per-frame
// CPU ratio against the first variant, tracking accuracy (pose within 6 mm), mean and median pose
// error.
// --stages also splits the first variant's tracked update into its parts (grey image, occlusion
// mask, refinement with lk_levels, pose), called one after the other as PlanarTracker::track
// calls them (the full pyramid: an upper bound of the settled frames' refinement).

#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "bench_support.hpp"
#include "labmm/core/vision/benchmark_assets.hpp"
#include "labmm/core/vision/planar_detector.hpp"
#include "labmm/core/vision/planar_tracker.hpp"
#include "labmm/core/vision/rgbd_renderer.hpp"

namespace {

using namespace labmm::core::vision;
using labmm::bench::mean;
using labmm::bench::percentile;
using labmm::bench::thread_cpu_ms;

struct Variant {
  std::string name;
  DetectorConfig detector;
  TrackerConfig tracker;
  RefineOptions refine;  // set on every template's refiner (detection's passes and tracking's)
};

// The configurations this benchmark knows, by name: "main" is the tracker as main had it at
// 04dd8fd (the A/B peer), "default" the tracker as this tree ships it.
std::map<std::string, std::function<void(Variant&)>> variant_table() {
  std::map<std::string, std::function<void(Variant&)>> t;
  t["default"] = [](Variant&) {};
  t["main"] = [](Variant& v) {
    v.refine = RefineOptions::legacy();
    v.tracker.settled_lk_levels = v.tracker.lk_levels;
    v.tracker.region_grey = false;
    v.tracker.track_points = 0;
  };
  t["refiner"] = [](Variant& v) {
    v.tracker.settled_lk_levels = v.tracker.lk_levels;
    v.tracker.region_grey = false;
    v.tracker.track_points = 0;
  };
  // One saving each, on top of main.
  t["box_warp"] = [](Variant& v) {
    v.refine = RefineOptions::legacy();
    v.refine.warp_cover_only = true;
  };
  t["fused"] = [](Variant& v) {
    v.refine = RefineOptions::legacy();
    v.refine.fused_contrast = true;
  };
  t["lk1"] = [](Variant& v) { v.tracker.lk_levels = 1; };
  t["eps05"] = [](Variant& v) { v.refine.lk_epsilon_px = 0.05; };
  t["eps03"] = [](Variant& v) { v.refine.lk_epsilon_px = 0.03; };
  t["pts160"] = [](Variant& v) { v.tracker.track_points = 0; };
  t["pts120"] = [](Variant& v) { v.tracker.track_points = 120; };
  t["iter8"] = [](Variant& v) { v.refine.lk_max_iterations = 8; };
  t["full_grey"] = [](Variant& v) { v.tracker.region_grey = false; };
  t["fit"] = [](Variant& v) {
    v.refine = RefineOptions::legacy();
    v.refine.compact_fit = true;
  };
  return t;
}

struct Frame {
  cv::Mat colour;
  cv::Mat depth;
  SceneTruth truth;
};

struct Run {
  Variant v;
  std::unique_ptr<PlanarDetector> det;
  std::unique_ptr<PlanarTracker> trk;
  std::vector<double> cpu_ms;
  std::vector<double> err_mm;
  int track_frames = 0;
  int track_ok = 0;
  // This pass's last update, and whether it was a tracked one.
  TrackUpdate last;
  double last_cpu = 0.0;
};

}  // namespace

int main(int argc, char** argv) {
  int sequences = 5;
  int repeat = 3;
  std::uint64_t seed = 1;
  bool stages = false;
  std::string names = "main,default";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--stages") {
      stages = true;
    } else if (a == "--variants" && i + 1 < argc) {
      names = argv[++i];
    } else if ((a == "--sequences" || a == "--seed" || a == "--repeat") && i + 1 < argc) {
      const long long v = std::atoll(argv[++i]);
      if (v < 1) {
        std::fprintf(stderr, "bench_tracker: %s must be ≥ 1\n", a.c_str());
        return 2;
      }
      if (a == "--sequences") {
        sequences = static_cast<int>(v);
      } else if (a == "--repeat") {
        repeat = static_cast<int>(v);
      } else {
        seed = static_cast<std::uint64_t>(v);
      }
    } else {
      std::fprintf(stderr,
                   "usage: bench_tracker [--sequences M] [--seed S] [--repeat R] "
                   "[--variants a,b,...] [--stages]\n");
      return 2;
    }
  }
  labmm::bench::run_like_the_perception_task();
  BenchmarkAssets assets;
  if (!labmm::bench::load_assets("bench_tracker", assets)) return 2;
  const auto table = variant_table();
  std::vector<Run> runs;
  std::stringstream ss(names);
  std::string name;
  while (std::getline(ss, name, ',')) {
    const auto it = table.find(name);
    if (it == table.end()) {
      std::fprintf(stderr, "bench_tracker: unknown variant %s\n", name.c_str());
      return 2;
    }
    Run r;
    r.v.name = name;
    it->second(r.v);
    r.det = std::make_unique<PlanarDetector>(r.v.detector);
    add_benchmark_templates(assets, *r.det);
    for (int i = 0; i < r.det->template_count(); ++i) {
      r.det->refiner(i).set_options(r.v.refine);
    }
    r.trk = std::make_unique<PlanarTracker>(*r.det, r.v.tracker);
    runs.push_back(std::move(r));
  }

  const CameraIntrinsics camera;
  SceneSampler sampler(camera, assets.objects, assets.backgrounds, assets.distractors);
  RgbdRenderer renderer;
  RenderedFrame rendered;
  SeededRng rng(seed);
  std::vector<std::vector<Frame>> seqs;
  for (int q = 0; q < sequences; ++q) {
    std::vector<Frame> frames;
    for (const SampledScene& sc : sampler.sample_sequence(rng)) {
      renderer.render(sc.scene, rendered);
      frames.push_back({rendered.colour.clone(), rendered.depth_mm.clone(), sc.truth});
    }
    seqs.push_back(std::move(frames));
  }

  // Per tracked frame, variant k's CPU over variant 0's.
  std::vector<std::vector<double>> ratio(runs.size());
  std::vector<std::vector<double>> stage_ms(4);
  int turn = 0;
  for (int pass = 0; pass < repeat; ++pass) {
    for (std::size_t q = 0; q < seqs.size(); ++q) {
      for (auto& r : runs) {
        r.trk->reset();
      }
      for (const Frame& f : seqs[q]) {
        const FrameView view{f.colour, f.depth, 0.001, camera};
        std::vector<bool> was_tracking;
        for (auto& r : runs) {
          was_tracking.push_back(r.trk->state() == TrackState::kTracking);
        }
        for (std::size_t k = 0; k < runs.size(); ++k) {
          Run& r = runs[(k + static_cast<std::size_t>(turn)) % runs.size()];
          const double c0 = thread_cpu_ms();
          r.last = r.trk->update(view);
          r.last_cpu = thread_cpu_ms() - c0;
        }
        ++turn;
        bool all_tracked = true;
        for (std::size_t k = 0; k < runs.size(); ++k) {
          all_tracked = all_tracked && was_tracking[k] && !runs[k].last.redetected;
        }
        for (auto& r : runs) {
          if (pass == 0 && f.truth.present) {
            ++r.track_frames;
            const PlanarTemplate& tpl = r.det->template_at(f.truth.object_index);
            if (labmm::bench::detection_correct(r.last.detection, f.truth, tpl) &&
                r.last.detection.has_pose) {
              const double e = cv::norm(r.last.detection.pose.t_m - f.truth.t_m) * 1000.0;
              r.err_mm.push_back(e);
              r.track_ok += e <= 6.0 ? 1 : 0;
            }
          }
          if (all_tracked) {
            r.cpu_ms.push_back(r.last_cpu);
          }
        }
        if (all_tracked && runs.size() > 1) {
          for (std::size_t k = 1; k < runs.size(); ++k) {
            ratio[k].push_back(runs[k].last_cpu / std::max(1e-6, runs[0].last_cpu));
          }
        }
        if (stages && all_tracked && runs[0].last.detection.detected) {
          // The parts of a tracked update, on this frame from the pose the first variant had.
          PlanarDetector& det = *runs[0].det;
          const int ti = runs[0].last.detection.template_index;
          const cv::Matx33d h = runs[0].last.detection.h;
          cv::Mat grey;
          double t = thread_cpu_ms();
          cv::cvtColor(f.colour, grey, cv::COLOR_BGR2GRAY);
          double t1 = thread_cpu_ms();
          stage_ms[0].push_back(t1 - t);
          const cv::Mat& occ = det.occlusion_mask(view, ti, h, runs[0].last.detection.pose,
                                                  runs[0].last.detection.depth_scale);
          t = thread_cpu_ms();
          stage_ms[1].push_back(t - t1);
          HomographyRefiner& ref = det.refiner(ti);
          const int pts = runs[0].v.tracker.track_points > 0 ? runs[0].v.tracker.track_points
                                                             : det.config().max_track_points;
          const RefineResult rr = ref.refine(grey, h, runs[0].v.tracker.lk_levels,
                                             runs[0].v.tracker.iterations, false, occ, pts);
          t1 = thread_cpu_ms();
          stage_ms[2].push_back(t1 - t);
          if (rr.ok) {
            Detection d;
            d.inliers = rr.confirmed;
            d.inlier_ratio = 1.0;
            det.finish(view, ti, rr.h, ref.template_points(), ref.image_points(), d);
            stage_ms[3].push_back(thread_cpu_ms() - t1);
          }
        }
      }
    }
  }

  std::printf("sequences %d x %zu frames, seed %llu, %d passes, one core\n", sequences,
              seqs.empty() ? std::size_t{0} : seqs[0].size(), static_cast<unsigned long long>(seed),
              repeat);
  for (const auto& r : runs) {
    std::printf(
        "%-10s tracked updates %zu: cpu p50 %.3f p90 %.3f p99 %.3f ms; tracking %d/%d within "
        "6 mm, error mean %.3f median %.3f mm\n",
        r.v.name.c_str(), r.cpu_ms.size(), percentile(r.cpu_ms, 0.5), percentile(r.cpu_ms, 0.9),
        percentile(r.cpu_ms, 0.99), r.track_ok, r.track_frames, mean(r.err_mm),
        percentile(r.err_mm, 0.5));
  }
  if (stages) {
    const char* labels[] = {"grey", "occlusion_mask", "refine", "finish_pose"};
    for (std::size_t i = 0; i < stage_ms.size(); ++i) {
      std::printf("stage %-15s p50 %.3f mean %.3f ms\n", labels[i], percentile(stage_ms[i], 0.5),
                  mean(stage_ms[i]));
    }
  }
  for (const auto& r : runs) {
    std::printf("RESULT %s_tracked_update_cpu_ms_p50 %.3f ms\n", r.v.name.c_str(),
                percentile(r.cpu_ms, 0.5));
    std::printf("RESULT %s_tracked_update_cpu_ms_p99 %.3f ms\n", r.v.name.c_str(),
                percentile(r.cpu_ms, 0.99));
    std::printf("RESULT %s_tracking_accuracy %.5f fraction\n", r.v.name.c_str(),
                r.track_frames > 0 ? static_cast<double>(r.track_ok) / r.track_frames : 0.0);
    std::printf("RESULT %s_track_error_mm_mean %.4f mm\n", r.v.name.c_str(), mean(r.err_mm));
  }
  for (std::size_t k = 1; k < runs.size(); ++k) {
    std::printf("RESULT %s_vs_%s_tracked_update_cpu_ratio %.4f x\n", runs[k].v.name.c_str(),
                runs[0].v.name.c_str(), percentile(ratio[k], 0.5));
  }
  return 0;
}
