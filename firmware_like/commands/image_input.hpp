#pragma once
// Image files as `labmm detect` reads them: plain or gzip-compressed (like vision::load_image),
// with the size checked before anything is decoded. The dimensions come from the file's header
// (PNG, JPEG, BMP, PNM: the formats accepted); an image above kMaxImagePixels, or a file that
// decompresses to more than kMaxImageFileBytes, is refused, so that a small file claiming
// 100000 × 100000 pixels cannot make the decoder ask for gigabytes.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace labmm::firmware::image_input {

// 25 megapixels (a 6000 × 4000 photo): detection at full resolution then needs about 0.4 GB.
inline constexpr std::uint64_t kMaxImagePixels = 25'000'000;
inline constexpr std::size_t kMaxImageFileBytes = 256U << 20;

struct ImageSize {
  std::uint64_t width = 0;
  std::uint64_t height = 0;
};

// The dimensions the header declares, or nothing when the bytes are not a PNG, JPEG, BMP or PNM
// image (or the header is cut short).
std::optional<ImageSize> header_size(const std::vector<unsigned char>& bytes);

// The decoded image (cv::imdecode with `flags`); empty with `error` set otherwise. `error` starts
// with `what`, e.g. "--scene 'x.png'".
cv::Mat load(const std::string& path, int flags, const std::string& what, std::string& error);

}  // namespace labmm::firmware::image_input
