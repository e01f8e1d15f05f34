// PNG writer (read back with libpng's classic API, independently of read_png) and colour map.
#include <gtest/gtest.h>
#include <png.h>
#include <unistd.h>

#include <csetjmp>
#include <cstdio>
#include <filesystem>

#include "render/colormap.hpp"
#include "render/png.hpp"
#include "solver/error.hpp"

namespace liftoff::render {
namespace {

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("liftoff_test_png_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

// Classic libpng read: returns width, height, colour type, bit depth and the raw rows.
struct Raw {
  png_uint_32 w = 0, h = 0;
  int colour = -1, depth = -1;
  std::vector<std::vector<png_byte>> rows;
};

bool read_raw(const std::string& path, Raw& raw) {
  FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return false;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    std::fclose(f);
    return false;
  }
  png_init_io(png, f);
  png_read_info(png, info);
  raw.w = png_get_image_width(png, info);
  raw.h = png_get_image_height(png, info);
  raw.colour = png_get_color_type(png, info);
  raw.depth = png_get_bit_depth(png, info);
  raw.rows.assign(raw.h, std::vector<png_byte>(png_get_rowbytes(png, info)));
  std::vector<png_bytep> ptr(raw.h);
  for (png_uint_32 r = 0; r < raw.h; ++r) ptr[r] = raw.rows[r].data();
  png_read_image(png, ptr.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  std::fclose(f);
  return true;
}

void png_round_trip() {
  ImageRGB8 img(37, 21);  // odd sizes: no row padding assumptions
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const std::uint8_t c[3] = {static_cast<std::uint8_t>(7 * x),
                                 static_cast<std::uint8_t>(11 * y),
                                 static_cast<std::uint8_t>((x * y) % 256)};
      img.set(x, y, c);
    }
  const std::string path = temp_path("round_trip.png");
  write_png(path, img);
  Raw raw;
  ASSERT_TRUE(read_raw(path, raw));
  EXPECT_EQ(raw.w, 37u);
  EXPECT_EQ(raw.h, 21u);
  EXPECT_EQ(raw.colour, PNG_COLOR_TYPE_RGB);
  EXPECT_EQ(raw.depth, 8);
  int mismatches = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      for (int ch = 0; ch < 3; ++ch) mismatches += raw.rows[y][3 * x + ch] != img.at(x, y)[ch];
  EXPECT_EQ(mismatches, 0);
  // Our own reader agrees too.
  const ImageRGB8 back = read_png(path);
  EXPECT_EQ(back.rgb, img.rgb);
  std::filesystem::remove(path);
  EXPECT_THROW(write_png("/nonexistent-dir/x.png", img), Error);
  EXPECT_THROW(read_png(path), Error);
}

double luminance(RGB c) { return 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b; }

void colour_map_ends_and_order() {
  const ColorMap map{-3.0, 5.0};
  const RGB lo = map(-3.0), hi = map(5.0);
  EXPECT_EQ(lo.r, 0x44);
  EXPECT_EQ(lo.g, 0x01);
  EXPECT_EQ(lo.b, 0x54);
  EXPECT_EQ(hi.r, 0xfd);
  EXPECT_EQ(hi.g, 0xe7);
  EXPECT_EQ(hi.b, 0x25);
  // Out of range clamps to the ends.
  EXPECT_EQ(map(-10.0).r, lo.r);
  EXPECT_EQ(map(99.0).g, hi.g);
  // Perceptual ordering: lightness rises monotonically along viridis.
  double prev = -1.0;
  for (int k = 0; k <= 90; ++k) {
    const double l = luminance(viridis(k / 90.0));
    EXPECT_GT(l, prev) << "t = " << k / 90.0;
    prev = l;
  }
  // Mid value sits between anchors 4 and 5 (t = 0.5): teal.
  const RGB mid = map(1.0);
  EXPECT_NEAR(mid.r, (0x26 + 0x1f) / 2.0, 1.0);
  EXPECT_NEAR(mid.g, (0x82 + 0x9e) / 2.0, 1.0);
}

void colour_bar_and_text() {
  ImageRGB8 img(120, 140);
  const ColorMap map{0.0, 1.6e-6};
  const int used = draw_colour_bar(img, 10, 20, 16, 100, map, "recess nm", 1e9, 5);
  EXPECT_GE(used, 16 + 7 + text_width("1600"));
  const RGB top = map(map.hi), bottom = map(map.lo);
  EXPECT_EQ(img.at(15, 20)[0], top.r);
  EXPECT_EQ(img.at(15, 20)[1], top.g);
  EXPECT_EQ(img.at(15, 119)[0], bottom.r);
  EXPECT_EQ(img.at(15, 119)[2], bottom.b);
  // The labels put dark pixels right of the bar; the background elsewhere stays white.
  int dark = 0;
  for (int y = 10; y < 130; ++y)
    for (int x = 33; x < 120; ++x) dark += img.at(x, y)[0] < 128;
  EXPECT_GT(dark, 20);
  EXPECT_EQ(img.at(119, 139)[0], 255);
}

}  // namespace

TEST(Png, RoundTrip) { png_round_trip(); }
TEST(ColorMap, EndsAndOrder) { colour_map_ends_and_order(); }
TEST(ColorMap, ColourBarAndText) { colour_bar_and_text(); }

}  // namespace liftoff::render
