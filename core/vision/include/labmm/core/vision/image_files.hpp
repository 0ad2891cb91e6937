#pragma once
// Reading images for templates, tests and the benchmark: plain files or gzip-compressed ones
// (Debian compresses some of opencv-doc's larger example files as *.gz).
#include <string>

#include <opencv2/core.hpp>

namespace labmm::core::vision {

// Debian's opencv-doc example images.
inline constexpr const char* kOpenCvDocData = "/usr/share/doc/opencv-doc/examples/data";

// `path`, or `path`.gz when only the compressed file exists; empty Mat when neither decodes.
cv::Mat load_image(const std::string& path, int flags);

// An opencv-doc example image by name (e.g. "box.png"); empty when not installed.
cv::Mat load_opencv_doc_image(const std::string& name, int flags);

}  // namespace labmm::core::vision
