// bench_redetect: one re-detection, configuration against configuration, on the same frames in
// the same process (issue 4's redetect_ms goal and the trackless frames behind the p99).
//
//   bench_redetect [--frames N] [--seed S] [--variants a,b,...] [--mode detect|search]
//
// Renders N single frames of bench_perception's sampler once, then runs every variant on every
// frame (the order rotates frame by frame, so no variant always meets cold caches) and prints,
// per variant, thread-CPU and wall p50/p90/p99 of one call, recall and precision, and the median
// per-frame CPU ratio against the first variant. "a+b" applies both changes. `detect`:
// PlanarDetector::detect (a single image: the ½-scale attempt and, on a miss, the full-resolution
// retry). `search`: one bounded attempt as the tracker runs it without a track (the whole frame at
// the detector's scale).

#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/core/utility.hpp>

#include "bench_support.hpp"
#include "labmm/core/vision/benchmark_assets.hpp"
#include "labmm/core/vision/planar_detector.hpp"
#include "labmm/core/vision/planar_tracker.hpp"
#include "labmm/core/vision/rgbd_renderer.hpp"

namespace {

using namespace labmm::core::vision;
using labmm::bench::percentile;

struct Variant {
  std::string name;
  DetectorConfig detector;
  TrackerConfig tracker;
};

// The configurations this benchmark knows, by name. "main" is the default pipeline as main
// ships it; the others change one thing each, so a ratio names what it buys.
std::map<std::string, std::function<void(Variant&)>> variant_table() {
  std::map<std::string, std::function<void(Variant&)>> t;
  t["main"] = [](Variant&) {};
  t["default"] = [](Variant&) {};
  t["feat800"] = [](Variant& v) {
    v.detector.max_scene_features = 800;
    v.tracker.search_max_features = 800;
  };
  t["feat600"] = [](Variant& v) {
    v.detector.max_scene_features = 600;
    v.tracker.search_max_features = 600;
  };
  t["checks16"] = [](Variant& v) { v.detector.flann_checks = 16; };
  t["checks8"] = [](Variant& v) { v.detector.flann_checks = 8; };
  t["checks24"] = [](Variant& v) { v.detector.flann_checks = 24; };
  t["trees2"] = [](Variant& v) { v.detector.flann_trees = 2; };
  t["trees1"] = [](Variant& v) { v.detector.flann_trees = 1; };
  t["layers2"] = [](Variant& v) { v.detector.sift_octave_layers = 2; };
  t["contrast05"] = [](Variant& v) { v.detector.sift_contrast_threshold = 0.05; };
  t["contrast06"] = [](Variant& v) { v.detector.sift_contrast_threshold = 0.06; };
  t["scale45"] = [](Variant& v) { v.detector.detect_scale = 0.45; };
  t["scale40"] = [](Variant& v) { v.detector.detect_scale = 0.40; };
  t["scale36"] = [](Variant& v) { v.detector.detect_scale = 0.36; };
  t["retry50"] = [](Variant& v) { v.detector.fallback_scale = 0.5; };
  t["retry70"] = [](Variant& v) { v.detector.fallback_scale = 0.7; };
  t["feat400"] = [](Variant& v) {
    v.detector.max_scene_features = 400;
    v.tracker.search_max_features = 400;
  };
  return t;
}

struct Result {
  std::vector<double> cpu_ms;
  std::vector<double> wall_ms;
  int present = 0;
  int detections = 0;
  int correct = 0;
};

}  // namespace

int main(int argc, char** argv) {
  int frames = 120;
  std::uint64_t seed = 1;
  std::string variants_arg = "main,default";
  std::string mode = "detect";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) {
      std::fprintf(stderr, "bench_redetect: %s needs a value\n", a.c_str());
      return 2;
    }
    const std::string v = argv[++i];
    if (a == "--frames") {
      frames = std::atoi(v.c_str());
    } else if (a == "--seed") {
      seed = std::strtoull(v.c_str(), nullptr, 10);
    } else if (a == "--variants") {
      variants_arg = v;
    } else if (a == "--mode" && (v == "detect" || v == "search")) {
      mode = v;
    } else {
      std::fprintf(stderr,
                   "usage: bench_redetect [--frames N] [--seed S] [--variants a,b] "
                   "[--mode detect|search]\n");
      return 2;
    }
  }
  labmm::bench::run_like_the_perception_task();
  BenchmarkAssets assets;
  if (!labmm::bench::load_assets("bench_redetect", assets)) return 2;
  const auto table = variant_table();
  std::vector<Variant> variants;
  std::stringstream ss(variants_arg);
  for (std::string name; std::getline(ss, name, ',');) {
    // "a+b": both changes.
    Variant v{name, DetectorConfig{}, TrackerConfig{}};
    std::stringstream parts(name);
    for (std::string part; std::getline(parts, part, '+');) {
      const auto it = table.find(part);
      if (it == table.end()) {
        std::fprintf(stderr, "bench_redetect: unknown variant %s\n", part.c_str());
        return 2;
      }
      it->second(v);
    }
    variants.push_back(v);
  }
  std::vector<std::unique_ptr<PlanarDetector>> detectors;
  for (const Variant& v : variants) {
    detectors.push_back(std::make_unique<PlanarDetector>(v.detector));
    add_benchmark_templates(assets, *detectors.back());
  }

  const CameraIntrinsics camera;
  SceneSampler sampler(camera, assets.objects, assets.backgrounds, assets.distractors);
  RgbdRenderer renderer;
  SeededRng rng(seed);
  std::vector<RenderedFrame> rendered(static_cast<std::size_t>(frames));
  std::vector<SceneTruth> truth;
  for (int f = 0; f < frames; ++f) {
    const SampledScene sc = sampler.sample_frame(rng);
    renderer.render(sc.scene, rendered[static_cast<std::size_t>(f)]);
    truth.push_back(sc.truth);
  }

  std::vector<Result> results(variants.size());
  std::vector<std::vector<double>> ratio(variants.size());
  const std::size_t n = variants.size();
  for (int f = 0; f < frames; ++f) {
    const RenderedFrame& r = rendered[static_cast<std::size_t>(f)];
    const FrameView view{r.colour, r.depth_mm, 0.001, camera};
    const SceneTruth& gt = truth[static_cast<std::size_t>(f)];
    std::vector<double> cpu(n, 0.0);
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t i = (k + static_cast<std::size_t>(f)) % n;
      PlanarDetector& det = *detectors[i];
      const labmm::bench::Stopwatch sw;
      Detection d;
      if (mode == "detect") {
        d = det.detect(view);
      } else {
        const double s = det.config().detect_scale;
        d = det.detect_region(view, cv::Rect(0, 0, view.image.cols, view.image.rows), s, -1,
                              variants[i].tracker.search_max_features);
      }
      cpu[i] = sw.cpu_ms();
      Result& res = results[i];
      res.cpu_ms.push_back(cpu[i]);
      res.wall_ms.push_back(sw.wall_ms());
      res.present += gt.present ? 1 : 0;
      res.detections += d.detected ? 1 : 0;
      if (gt.present && labmm::bench::detection_correct(d, gt, det.template_at(gt.object_index))) {
        ++res.correct;
      } else if (gt.present || d.detected) {
        std::fprintf(stderr, "%s miss: frame %d present %d distance %.2f occluded %.2f gate %s\n",
                     variants[i].name.c_str(), f, gt.present ? 1 : 0, cv::norm(gt.t_m),
                     gt.occluded_fraction, to_string(d.gate));
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      ratio[i].push_back(cpu[i] / cpu[0]);
    }
  }
  std::printf("frames %d, seed %llu, mode %s, one core\n", frames,
              static_cast<unsigned long long>(seed), mode.c_str());
  for (std::size_t i = 0; i < n; ++i) {
    const Result& res = results[i];
    const char* v = variants[i].name.c_str();
    std::printf("RESULT %s_cpu_ms_p50 %.3f ms\n", v, percentile(res.cpu_ms, 0.5));
    std::printf("RESULT %s_cpu_ms_p90 %.3f ms\n", v, percentile(res.cpu_ms, 0.9));
    std::printf("RESULT %s_cpu_ms_p99 %.3f ms\n", v, percentile(res.cpu_ms, 0.99));
    std::printf("RESULT %s_wall_ms_p50 %.3f ms\n", v, percentile(res.wall_ms, 0.5));
    std::printf("RESULT %s_recall %.5f fraction\n", v,
                res.present > 0 ? static_cast<double>(res.correct) / res.present : 0.0);
    std::printf("RESULT %s_precision %.5f fraction\n", v,
                res.detections > 0 ? static_cast<double>(res.correct) / res.detections : 0.0);
    std::printf("RESULT %s_cpu_vs_%s_ratio_median %.4f x\n", v, variants[0].name.c_str(),
                percentile(ratio[i], 0.5));
  }
  return 0;
}
