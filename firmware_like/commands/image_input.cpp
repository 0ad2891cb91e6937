#include "commands/image_input.hpp"

#include <zlib.h>

#include <algorithm>
#include <cctype>

#include <opencv2/imgcodecs.hpp>

namespace labmm::firmware::image_input {

namespace {

std::uint64_t be16(const std::vector<unsigned char>& b, std::size_t i) {
  return (std::uint64_t{b[i]} << 8) | b[i + 1];
}

std::uint64_t be32(const std::vector<unsigned char>& b, std::size_t i) {
  return (be16(b, i) << 16) | be16(b, i + 2);
}

std::int64_t le32_signed(const std::vector<unsigned char>& b, std::size_t i) {
  const std::uint32_t u =
      static_cast<std::uint32_t>(b[i]) | (static_cast<std::uint32_t>(b[i + 1]) << 8) |
      (static_cast<std::uint32_t>(b[i + 2]) << 16) | (static_cast<std::uint32_t>(b[i + 3]) << 24);
  return static_cast<std::int32_t>(u);
}

std::optional<ImageSize> png_size(const std::vector<unsigned char>& b) {
  // Signature, then the IHDR chunk: length, "IHDR", width, height (big-endian).
  if (b.size() < 24 || b[12] != 'I' || b[13] != 'H' || b[14] != 'D' || b[15] != 'R') {
    return std::nullopt;
  }
  return ImageSize{be32(b, 16), be32(b, 20)};
}

std::optional<ImageSize> jpeg_size(const std::vector<unsigned char>& b) {
  // Segments after SOI: 0xFF, marker, then (except the stand-alone markers) a 16-bit length
  // that counts itself. The frame header (SOF0..SOF15 without DHT, JPG, DAC) holds the size.
  std::size_t i = 2;
  while (i + 1 < b.size()) {
    if (b[i] != 0xFF) return std::nullopt;
    const unsigned char marker = b[i + 1];
    if (marker == 0xFF) {  // fill byte
      ++i;
      continue;
    }
    if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD8)) {
      i += 2;
      continue;
    }
    if (marker == 0xD9 || marker == 0xDA) return std::nullopt;  // EOI or scan before a frame
    if (i + 4 > b.size()) return std::nullopt;
    const std::uint64_t length = be16(b, i + 2);
    const bool frame =
        marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (frame) {
      if (i + 9 > b.size()) return std::nullopt;
      return ImageSize{be16(b, i + 7), be16(b, i + 5)};
    }
    if (length < 2) return std::nullopt;
    i += 2 + length;
  }
  return std::nullopt;
}

std::optional<ImageSize> bmp_size(const std::vector<unsigned char>& b) {
  if (b.size() < 26) return std::nullopt;
  const std::int64_t w = le32_signed(b, 18);
  const std::int64_t h = le32_signed(b, 22);  // negative: rows top-down
  if (w < 0) return std::nullopt;
  return ImageSize{static_cast<std::uint64_t>(w), static_cast<std::uint64_t>(h < 0 ? -h : h)};
}

std::optional<ImageSize> pnm_size(const std::vector<unsigned char>& b) {
  // "P1".."P7" is not PAM's header form; P1..P6: magic, width, height as decimal tokens with
  // whitespace and # comments between them.
  std::size_t i = 2;
  std::uint64_t v[2] = {0, 0};
  for (std::uint64_t& x : v) {
    for (;;) {
      while (i < b.size() && std::isspace(b[i]) != 0) ++i;
      if (i < b.size() && b[i] == '#') {
        while (i < b.size() && b[i] != '\n') ++i;
        continue;
      }
      break;
    }
    std::size_t digits = 0;
    while (i < b.size() && std::isdigit(b[i]) != 0) {
      if (++digits > 12) return std::nullopt;  // beyond any size we would accept anyway
      x = x * 10 + static_cast<std::uint64_t>(b[i] - '0');
      ++i;
    }
    if (digits == 0) return std::nullopt;
  }
  return ImageSize{v[0], v[1]};
}

// The whole file through zlib (which reads plain files too), at most kMaxImageFileBytes.
enum class ReadStatus { kOk, kMissing, kTooLarge, kCorrupt };
ReadStatus read_bytes(const std::string& path, std::vector<unsigned char>& out) {
  gzFile g = gzopen(path.c_str(), "rb");
  if (g == nullptr) return ReadStatus::kMissing;
  out.clear();
  unsigned char buf[65536];
  ReadStatus status = ReadStatus::kOk;
  for (;;) {
    const int n = gzread(g, buf, sizeof(buf));
    if (n < 0) {
      status = ReadStatus::kCorrupt;
      break;
    }
    if (n == 0) break;
    if (out.size() + static_cast<std::size_t>(n) > kMaxImageFileBytes) {
      status = ReadStatus::kTooLarge;
      break;
    }
    out.insert(out.end(), buf, buf + n);
  }
  gzclose(g);
  return status;
}

}  // namespace

std::optional<ImageSize> header_size(const std::vector<unsigned char>& b) {
  static constexpr unsigned char kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (b.size() >= 8 && std::equal(kPng, kPng + 8, b.begin())) return png_size(b);
  if (b.size() >= 3 && b[0] == 0xFF && b[1] == 0xD8 && b[2] == 0xFF) return jpeg_size(b);
  if (b.size() >= 2 && b[0] == 'B' && b[1] == 'M') return bmp_size(b);
  if (b.size() >= 3 && b[0] == 'P' && b[1] >= '1' && b[1] <= '6' && std::isspace(b[2]) != 0) {
    return pnm_size(b);
  }
  return std::nullopt;
}

cv::Mat load(const std::string& path, int flags, const std::string& what, std::string& error) {
  std::vector<unsigned char> bytes;
  ReadStatus status = read_bytes(path, bytes);
  if (status == ReadStatus::kMissing) status = read_bytes(path + ".gz", bytes);
  if (status == ReadStatus::kMissing || status == ReadStatus::kCorrupt || bytes.empty()) {
    error = what + ": cannot read the image";
    return {};
  }
  if (status == ReadStatus::kTooLarge) {
    error = what + ": larger than " + std::to_string(kMaxImageFileBytes >> 20) + " MB";
    return {};
  }
  const std::optional<ImageSize> size = header_size(bytes);
  if (!size) {
    error = what + ": not a PNG, JPEG, BMP or PNM image (or its header is damaged)";
    return {};
  }
  // Each side fits in 32 bits, so the product cannot overflow.
  if (size->width == 0 || size->height == 0 || size->width > UINT32_MAX ||
      size->height > UINT32_MAX || size->width * size->height > kMaxImagePixels) {
    error = what + ": " + std::to_string(size->width) + "×" + std::to_string(size->height) +
            " pixels; at most " + std::to_string(kMaxImagePixels / 1'000'000) +
            " megapixels are accepted";
    return {};
  }
  cv::Mat image;
  try {
    image = cv::imdecode(bytes, flags);
  } catch (const cv::Exception&) {
    image.release();
  }
  if (image.empty()) error = what + ": cannot decode the image";
  return image;
}

}  // namespace labmm::firmware::image_input
