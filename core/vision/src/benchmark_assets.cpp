#include "labmm/core/vision/benchmark_assets.hpp"

#include <opencv2/imgcodecs.hpp>

#include "labmm/core/vision/image_files.hpp"
#include "labmm/core/vision/planar_detector.hpp"

namespace labmm::core::vision {

BenchmarkAssets load_benchmark_assets() {
  BenchmarkAssets a;
  struct ObjectFile {
    const char* name;
    double width_m;
  };
  // Widths near the source's book cover (0.24 × 0.17 m); heights keep the image's aspect.
  for (const ObjectFile& o : {ObjectFile{"graf1.png", 0.24}, ObjectFile{"box.png", 0.20},
                              ObjectFile{"starry_night.jpg", 0.22}}) {
    cv::Mat img = load_opencv_doc_image(o.name, cv::IMREAD_COLOR);
    if (img.empty()) {
      a.missing = o.name;
      return a;
    }
    a.objects.push_back({img, o.width_m, o.width_m * img.rows / img.cols});
    a.object_names.emplace_back(o.name);
  }
  for (const char* n : {"home.jpg", "building.jpg", "fruits.jpg", "aero3.jpg", "board.jpg",
                        "stuff.jpg", "left01.jpg", "pic1.png", "leuvenA.jpg"}) {
    cv::Mat img = load_opencv_doc_image(n, cv::IMREAD_COLOR);
    if (img.empty()) {
      a.missing = n;
      return a;
    }
    a.backgrounds.push_back(img);
  }
  for (const char* n : {"messi5.jpg", "baboon.jpg", "HappyFish.jpg", "orange.jpg", "smarties.png",
                        "butterfly.jpg", "blox.jpg", "apple.jpg"}) {
    cv::Mat img = load_opencv_doc_image(n, cv::IMREAD_COLOR);
    if (img.empty()) {
      a.missing = n;
      return a;
    }
    a.distractors.push_back(img);
  }
  return a;
}

void add_benchmark_templates(const BenchmarkAssets& assets, PlanarDetector& detector) {
  for (std::size_t i = 0; i < assets.objects.size(); ++i) {
    const SceneObject& o = assets.objects[i];
    detector.add_template(PlanarTemplate(assets.object_names[i], o.texture, o.width_m, o.height_m));
  }
}

}  // namespace labmm::core::vision
