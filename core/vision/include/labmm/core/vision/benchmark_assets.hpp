#pragma once
// The textures of the synthetic RGB-D benchmark, all real photos from Debian's opencv-doc:
// three planar objects (a graffiti cover, the box of OpenCV's feature tutorial, a painting),
// cluttered backgrounds and distractor photos (disjoint from the objects' own images).
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "labmm/core/vision/scene_sampler.hpp"

namespace labmm::core::vision {

struct BenchmarkAssets {
  std::vector<SceneObject> objects;
  std::vector<std::string> object_names;
  std::vector<cv::Mat> backgrounds;
  std::vector<cv::Mat> distractors;
  std::string missing;  // the first file that could not be read; empty when all were
  bool ok() const { return missing.empty(); }
};

BenchmarkAssets load_benchmark_assets();

class PlanarDetector;
// Each object as a template of `detector`, in order, so a template index is the object index of
// SceneTruth (the benchmarks' and tests' one set-up).
void add_benchmark_templates(const BenchmarkAssets& assets, PlanarDetector& detector);

}  // namespace labmm::core::vision
