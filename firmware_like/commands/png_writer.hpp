#pragma once
// A minimal PNG encoder (8-bit RGB, zlib "stored" blocks, CRC-32 and Adler-32 written out), for
// plots written by commands without pulling an image library into their targets.
#include <cstdint>
#include <string>
#include <vector>

namespace labmm::firmware {

// rgb holds width·height·3 bytes, rows top to bottom. Returns false when the file cannot be
// written.
bool write_png_rgb(const std::string& path, int width, int height,
                   const std::vector<std::uint8_t>& rgb);

}  // namespace labmm::firmware
