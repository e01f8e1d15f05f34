#pragma once
// Plain 8-bit RGB images and PNG files (libpng), always built: the pictures of every command
// (geometry depth maps, pressure maps) go through here; the OSMesa renderer fills the same type.
#include <cstdint>
#include <string>
#include <vector>

namespace liftoff::render {

/// RGB8 image, rows top to bottom, 3 bytes per pixel.
struct ImageRGB8 {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
  ImageRGB8() = default;
  ImageRGB8(int w, int h, std::uint8_t grey = 255)
      : width(w), height(h), rgb(static_cast<size_t>(w) * h * 3, grey) {}
  std::uint8_t* at(int x, int y) { return &rgb[(static_cast<size_t>(y) * width + x) * 3]; }
  const std::uint8_t* at(int x, int y) const {
    return &rgb[(static_cast<size_t>(y) * width + x) * 3];
  }
  void set(int x, int y, const std::uint8_t c[3]) {
    if (x < 0 || y < 0 || x >= width || y >= height) return;
    std::uint8_t* p = at(x, y);
    p[0] = c[0], p[1] = c[1], p[2] = c[2];
  }
};

/// Writes an 8-bit RGB PNG; throws liftoff::Error naming the path when it cannot.
void write_png(const std::string& path, const ImageRGB8& image);

/// Reads a PNG (any bit depth or colour type, converted to 8-bit RGB; alpha is dropped).
ImageRGB8 read_png(const std::string& path);

}  // namespace liftoff::render
