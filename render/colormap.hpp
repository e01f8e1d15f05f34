#pragma once
// A perceptual colour map (viridis-like: linear interpolation in sRGB between ten anchor colours
// of matplotlib's viridis, tabulated here), a tiny built-in 5x7 bitmap font and a labelled
// vertical colour bar, for the PNG pictures. Host code only.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "render/png.hpp"

namespace liftoff::render {

struct RGB {
  std::uint8_t r = 0, g = 0, b = 0;
  const std::uint8_t* data() const { return &r; }
};

/// Viridis-like colour at t in [0, 1] (clamped; NaN gives mid grey).
RGB viridis(double t);

/// Maps [lo, hi] onto the colour map: lo -> viridis(0), hi -> viridis(1) (reversed: the other
/// way round). With log_floor > 0 the scale is logarithmic in the distance from lo,
/// t = ln(1 + (v - lo)/floor) / ln(1 + (hi - lo)/floor), which resolves small differences near lo
/// (recess levels of 0, 20 and 100 nm beside a 1.6 um base recess).
struct ColorMap {
  double lo = 0.0, hi = 1.0;
  bool reversed = false;
  double log_floor = 0.0;
  RGB operator()(double v) const;
  /// Position of v in [0, 1] along the colour map (clamped); lo == hi maps everything to 0.5.
  double unit(double v) const;
  /// The value at position t in [0, 1] (inverse of unit).
  double value_at(double t) const;
};

/// Text in the built-in 5x7 font (digits, lower-case letters, " .,-+=:/()[]_%"; upper case is
/// drawn as lower case). (x, y) is the top-left corner; each glyph is 6 x 8 pixels times scale.
void draw_text(ImageRGB8& img, int x, int y, const std::string& text, RGB colour, int scale = 1);
int text_width(const std::string& text, int scale = 1);
int text_height(int scale = 1);

/// Filled rectangle, clipped to the image.
void fill_rect(ImageRGB8& img, int x, int y, int w, int h, RGB colour);
/// Line from (x0, y0) to (x1, y1), clipped to the image.
void draw_line(ImageRGB8& img, int x0, int y0, int x1, int y1, RGB colour);

/// Vertical colour bar at (x, y), w x h pixels, colour-map start at the bottom, with `ticks` labels
/// (values times label_scale, printed with %g) to its right and a title above it.
/// Returns the total width used, labels included.
int draw_colour_bar(ImageRGB8& img, int x, int y, int w, int h, const ColorMap& map,
                    const std::string& title, double label_scale = 1.0, int ticks = 5,
                    int font_scale = 1);
/// The same with labels at the given values (those outside [lo, hi] are skipped).
int draw_colour_bar(ImageRGB8& img, int x, int y, int w, int h, const ColorMap& map,
                    const std::string& title, double label_scale,
                    const std::vector<double>& tick_values, int font_scale = 1);

/// Paints a node field on a (possibly graded) tensor-product grid into the w x h pixel rectangle
/// at (x, y): x along the image's width, y upward; each pixel takes the value of the node nearest
/// to its centre. value(i, j) for node (i, j).
void draw_field(ImageRGB8& img, int x, int y, int w, int h, const std::vector<double>& node_x,
                const std::vector<double>& node_y, const std::function<double(int, int)>& value,
                const ColorMap& map);

}  // namespace liftoff::render
