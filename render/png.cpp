// PNG through libpng's simplified API (libpng >= 1.6): no setjmp plumbing.
#include "render/png.hpp"

#include <png.h>

#include <cstring>

#include "solver/error.hpp"

namespace liftoff::render {

void write_png(const std::string& path, const ImageRGB8& image) {
  LIFTOFF_REQUIRE(image.width > 0 && image.height > 0 &&
                      image.rgb.size() == static_cast<size_t>(image.width) * image.height * 3,
                  "write_png: bad image size");
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGB;
  if (!png_image_write_to_file(&png, path.c_str(), 0, image.rgb.data(), 0, nullptr)) {
    const std::string msg = png.message;
    png_image_free(&png);
    throw Error("cannot write PNG '" + path + "': " + msg);
  }
}

ImageRGB8 read_png(const std::string& path) {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str()))
    throw Error("cannot read PNG '" + path + "': " + png.message);
  png.format = PNG_FORMAT_RGB;
  ImageRGB8 img(static_cast<int>(png.width), static_cast<int>(png.height));
  if (!png_image_finish_read(&png, nullptr, img.rgb.data(), 0, nullptr)) {
    const std::string msg = png.message;
    png_image_free(&png);
    throw Error("cannot decode PNG '" + path + "': " + msg);
  }
  return img;
}

}  // namespace liftoff::render
