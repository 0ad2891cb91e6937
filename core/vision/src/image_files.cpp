#include "labmm/core/vision/image_files.hpp"

#include <zlib.h>

#include <vector>

#include <opencv2/imgcodecs.hpp>

namespace labmm::core::vision {

namespace {

// zlib reads plain files transparently, so one reader serves both.
bool read_gzip(const std::string& path, std::vector<unsigned char>& out) {
  gzFile g = gzopen(path.c_str(), "rb");
  if (g == nullptr) {
    return false;
  }
  out.clear();
  unsigned char buf[65536];
  for (;;) {
    const int n = gzread(g, buf, sizeof(buf));
    if (n < 0) {
      gzclose(g);
      return false;
    }
    if (n == 0) {
      break;
    }
    out.insert(out.end(), buf, buf + n);
  }
  gzclose(g);
  return true;
}

}  // namespace

cv::Mat load_image(const std::string& path, int flags) {
  std::vector<unsigned char> bytes;
  if (!read_gzip(path, bytes) && !read_gzip(path + ".gz", bytes)) {
    return {};
  }
  if (bytes.empty()) {
    return {};
  }
  return cv::imdecode(bytes, flags);
}

cv::Mat load_opencv_doc_image(const std::string& name, int flags) {
  return load_image(std::string(kOpenCvDocData) + "/" + name, flags);
}

}  // namespace labmm::core::vision
