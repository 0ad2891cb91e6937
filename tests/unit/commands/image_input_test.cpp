// The image header reader behind `labmm detect`'s pixel cap: the sizes it reads from real
// encoded files (OpenCV writes them) and from headers that claim more than the file holds, and
// load() refusing an oversized image before decoding it.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "commands/image_input.hpp"

namespace ii = labmm::firmware::image_input;

namespace {

std::vector<unsigned char> encode(const char* ext, int w, int h, int type = CV_8UC3) {
  std::vector<unsigned char> out;
  EXPECT_TRUE(cv::imencode(ext, cv::Mat(h, w, type, cv::Scalar::all(90)), out)) << ext;
  return out;
}

void put_be32(std::vector<unsigned char>& b, std::size_t i, std::uint32_t v) {
  b[i] = static_cast<unsigned char>(v >> 24);
  b[i + 1] = static_cast<unsigned char>(v >> 16);
  b[i + 2] = static_cast<unsigned char>(v >> 8);
  b[i + 3] = static_cast<unsigned char>(v);
}

std::string write_temp(const std::string& name, const std::vector<unsigned char>& bytes) {
  const std::string path = ::testing::TempDir() + "labmm_image_input_" + name;
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
  return path;
}

}  // namespace

TEST(ImageInput, ReadsTheSizeOfEveryAcceptedFormat) {
  for (const char* ext : {".png", ".jpg", ".bmp", ".ppm", ".pgm"}) {
    const int type = std::string(ext) == ".pgm" ? CV_8UC1 : CV_8UC3;
    const auto size = ii::header_size(encode(ext, 37, 23, type));
    ASSERT_TRUE(size.has_value()) << ext;
    EXPECT_EQ(size->width, 37U) << ext;
    EXPECT_EQ(size->height, 23U) << ext;
  }
  const auto depth = ii::header_size(encode(".png", 640, 480, CV_16UC1));
  ASSERT_TRUE(depth.has_value());
  EXPECT_EQ(depth->width * depth->height, 640U * 480U);
}

TEST(ImageInput, UnknownOrCutHeadersGiveNothing) {
  EXPECT_FALSE(ii::header_size({}).has_value());
  EXPECT_FALSE(ii::header_size({'G', 'I', 'F', '8', '9', 'a'}).has_value());
  auto png = encode(".png", 8, 8);
  png.resize(20);
  EXPECT_FALSE(ii::header_size(png).has_value());
  auto jpg = encode(".jpg", 8, 8);
  jpg.resize(6);
  EXPECT_FALSE(ii::header_size(jpg).has_value());
}

TEST(ImageInput, RefusesAnImageAboveTheCapBeforeDecodingIt) {
  // A small file whose IHDR claims 100000 × 100000 pixels (OpenCV alone asserts on it).
  auto png = encode(".png", 16, 16);
  put_be32(png, 16, 100000);
  put_be32(png, 20, 100000);
  const auto claimed = ii::header_size(png);
  ASSERT_TRUE(claimed.has_value());
  EXPECT_EQ(claimed->width, 100000U);
  std::string error;
  const cv::Mat m = ii::load(write_temp("huge.png", png), cv::IMREAD_COLOR, "--scene 'x'", error);
  EXPECT_TRUE(m.empty());
  EXPECT_NE(error.find("--scene 'x'"), std::string::npos) << error;
  EXPECT_NE(error.find("megapixels"), std::string::npos) << error;
  // Just above and at the cap, by header alone (5001 × 5000 > 25 MP >= 5000 × 5000).
  put_be32(png, 16, 5001);
  put_be32(png, 20, 5000);
  ii::load(write_temp("over.png", png), cv::IMREAD_COLOR, "--scene 'x'", error);
  EXPECT_NE(error.find("megapixels"), std::string::npos) << error;
  // A real image within the cap decodes.
  error.clear();
  const cv::Mat ok =
      ii::load(write_temp("ok.png", encode(".png", 64, 48)), cv::IMREAD_COLOR, "--scene", error);
  EXPECT_EQ(ok.cols, 64);
  EXPECT_EQ(ok.rows, 48);
  EXPECT_TRUE(error.empty()) << error;
}

TEST(ImageInput, NamesTheArgumentForAMissingOrForeignFile) {
  std::string error;
  EXPECT_TRUE(ii::load("/nonexistent/x.png", cv::IMREAD_COLOR, "--template 'x'", error).empty());
  EXPECT_NE(error.find("--template 'x': cannot read"), std::string::npos) << error;
  const std::vector<unsigned char> text = {'h', 'e', 'l', 'l', 'o'};
  EXPECT_TRUE(ii::load(write_temp("t.txt", text), cv::IMREAD_COLOR, "--scene 'y'", error).empty());
  EXPECT_NE(error.find("--scene 'y': not a PNG"), std::string::npos) << error;
}
