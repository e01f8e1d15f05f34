// Line plots (render/plot.hpp): tick rules, pixel mapping, and what lands where in the image.
// Pixel checks use series colours that nothing else in a plot uses.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>

#include "render/plot.hpp"
#include "solver/error.hpp"

namespace liftoff::render {
namespace {

const RGB kRed{210, 20, 40};
const RGB kGreen{20, 170, 60};
const RGB kMagenta{190, 30, 190};
const double kNaN = std::numeric_limits<double>::quiet_NaN();

bool has(const ImageRGB8& img, int x, int y, RGB c) {
  if (x < 0 || y < 0 || x >= img.width || y >= img.height) return false;
  const std::uint8_t* p = img.at(x, y);
  return p[0] == c.r && p[1] == c.g && p[2] == c.b;
}
// Colour c somewhere within `r` pixels (Chebyshev) of (x, y).
bool near(const ImageRGB8& img, int x, int y, RGB c, int r = 1) {
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx)
      if (has(img, x + dx, y + dy, c)) return true;
  return false;
}
bool inside(const PanelFrame& f, int x, int y) {
  return x >= f.left && x < f.left + f.width && y >= f.top && y < f.top + f.height;
}
int count_outside(const ImageRGB8& img, const PanelFrame& f, RGB c) {
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) n += has(img, x, y, c) && !inside(f, x, y);
  return n;
}
int count_in_column(const ImageRGB8& img, const PanelFrame& f, int x, RGB c) {
  int n = 0;
  for (int y = f.top; y < f.top + f.height; ++y) n += has(img, x, y, c);
  return n;
}

PlotPanel unit_panel() {
  PlotPanel p;
  p.title = "test panel";
  p.x_label = "x (m)";
  p.y_label = "y (m)";
  p.x_lo = 0.0, p.x_hi = 1.0, p.y_lo = 0.0, p.y_hi = 1.0;
  return p;
}

Series line_series(const std::vector<double>& x, const std::vector<double>& y, RGB c,
                   const std::string& label = "") {
  Series s;
  s.x = x, s.y = y, s.colour = c, s.label = label;
  return s;
}

// ---------------------------------------------------------------- ticks

void check_ticks(double lo, double hi) {
  SCOPED_TRACE("range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  const std::vector<double> t = nice_ticks(lo, hi);
  ASSERT_GE(t.size(), 3u);
  ASSERT_LE(t.size(), 13u);
  // Tick values carry rounding of order eps * |tick|: at [1, 1 + 1e-12] that is 1e-3 of a step.
  const double noise = 8 * std::numeric_limits<double>::epsilon() * std::max(std::abs(lo), std::abs(hi));
  const double measured = t[1] - t[0];
  ASSERT_GT(measured, 0.0);
  // 1, 2 or 5 times a power of ten.
  const double p = std::pow(10.0, std::floor(std::log10(measured) + 1e-9));
  double step = 0.0;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (std::abs(measured - m * p) <= 1e-6 * measured + 2 * noise) step = m * p;
  ASSERT_GT(step, 0.0) << "step " << measured << " is not 1, 2 or 5 times a power of ten";
  for (size_t k = 0; k < t.size(); ++k) {
    EXPECT_GE(t[k], lo);
    EXPECT_LE(t[k], hi);
    if (k > 0) {
      EXPECT_NEAR(t[k] - t[k - 1], step, 1e-6 * step + 2 * noise);
    }
    // Each tick is a multiple of the step (up to the rounding of the range ends).
    EXPECT_NEAR(t[k], std::round(t[k] / step) * step, 1e-6 * step + noise);
  }
  // Covers the range: no more than one step uncovered at either end.
  EXPECT_LT(t.front() - lo, step * (1 + 1e-9));
  EXPECT_LT(hi - t.back(), step * (1 + 1e-9));
}

void nice_ticks_steps() {
  check_ticks(0.0, 1.0);
  check_ticks(0.0, 7.0);
  check_ticks(0.0, 3.0);
  check_ticks(123.4, 5678.9);
  check_ticks(-3.0, -1.0);
  check_ticks(-7.3e-3, -1.1e-4);
  check_ticks(-5.0, 5.0);
  check_ticks(-1e-3, 2e-3);
  check_ticks(0.0, 1e-12);
  check_ticks(1.0, 1.0 + 1e-12);
  check_ticks(-1e-12, 0.0);
  check_ticks(2e7, 9e7);
  // 0..1 with the default target: steps of 0.2 from 0 to 1.
  const std::vector<double> t = nice_ticks(0.0, 1.0);
  ASSERT_EQ(t.size(), 6u);
  EXPECT_EQ(t.front(), 0.0);
  EXPECT_NEAR(t.back(), 1.0, 1e-15);
  // Reversed arguments give the same ticks.
  EXPECT_EQ(nice_ticks(5678.9, 123.4), nice_ticks(123.4, 5678.9));
}

void nice_ticks_degenerate() {
  for (double v : {0.0, 5.0, -2.5, 1e-9, 3e12}) {
    SCOPED_TRACE(v);
    const std::vector<double> t = nice_ticks(v, v);
    ASSERT_GE(t.size(), 2u);
    EXPECT_LE(t.front(), v);  // widened around the value
    EXPECT_GE(t.back(), v);
    for (size_t k = 1; k < t.size(); ++k) EXPECT_GT(t[k], t[k - 1]);
  }
  // Narrower than the rounding of its values: no nice ticks fit, just the ends.
  EXPECT_EQ(nice_ticks(1e6, 1e6 + 1e-8), (std::vector<double>{1e6, 1e6 + 1e-8}));
  EXPECT_TRUE(nice_ticks(kNaN, 1.0).empty());
  EXPECT_TRUE(nice_ticks(0.0, std::numeric_limits<double>::infinity()).empty());
}

// Labels of the ticks of [lo, hi]: all different, each reading back as its tick.
void check_labels(double lo, double hi) {
  SCOPED_TRACE("range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  const std::vector<double> t = nice_ticks(lo, hi);
  ASSERT_GE(t.size(), 2u);
  const double step = t[1] - t[0];
  std::vector<std::string> labels;
  for (double v : t) labels.push_back(tick_label(v, step));
  for (size_t k = 0; k < t.size(); ++k) {
    EXPECT_NEAR(std::strtod(labels[k].c_str(), nullptr), t[k], 0.01 * step) << labels[k];
    EXPECT_LE(labels[k].size(), 16u) << labels[k];
    if (k > 0) {
      EXPECT_NE(labels[k], labels[k - 1]);
    }
  }
}

void tick_label_rules() {
  EXPECT_EQ(tick_label(0.0, 0.1), "0");
  EXPECT_EQ(tick_label(-0.0, 0.1), "0");
  EXPECT_EQ(tick_label(3 * 0.1 - 0.3, 0.1), "0");  // rounding noise at zero
  EXPECT_EQ(tick_label(0.1, 0.1), "0.1");
  EXPECT_EQ(tick_label(0.2, 0.1), "0.2");
  EXPECT_EQ(tick_label(0.1 + 0.2, 0.1), "0.3");  // 0.30000000000000004
  EXPECT_EQ(tick_label(-0.5, 0.5), "-0.5");
  EXPECT_EQ(tick_label(250.0, 50.0), "250");
  EXPECT_EQ(tick_label(1.5, 0.5), "1.5");
  EXPECT_EQ(tick_label(1e-9, 1e-9), "1e-9");
  EXPECT_EQ(tick_label(2e-9, 1e-9), "2e-9");
  // The same value needs more digits when its neighbours are closer.
  EXPECT_EQ(tick_label(1.0, 0.5), "1");
  EXPECT_EQ(tick_label(1.25, 0.05), "1.25");
  check_labels(0.0, 1.0);
  check_labels(0.0, 5e-9);
  check_labels(-3e-9, 4e-9);
  check_labels(1.0, 1.0 + 1e-12);
  check_labels(123.4, 5678.9);
  check_labels(2e7, 9e7);
  check_labels(-7.3e-3, -1.1e-4);
}

// ---------------------------------------------------------------- layout

void frame_ends_map_to_edges() {
  PlotPanel a = unit_panel();
  a.x_lo = -2.0, a.x_hi = 3.0, a.y_lo = 10.0, a.y_hi = 20.0;
  PlotPanel b = unit_panel();
  b.x_lo = 0.0, b.x_hi = 1e-3, b.y_lo = 1e-3, b.y_hi = 1e3, b.log_y = true;
  PlotOptions o;
  o.width = 640, o.panel_height = 200, o.caption = "caption";
  const std::vector<PanelFrame> fr = layout_panels({a, b}, o);
  ASSERT_EQ(fr.size(), 2u);
  const ImageRGB8 img = plot_panels({a, b}, o);
  EXPECT_EQ(img.width, 640);
  for (size_t k = 0; k < 2; ++k) {
    const PanelFrame& f = fr[k];
    const PlotPanel& p = k == 0 ? a : b;
    EXPECT_EQ(f.px(p.x_lo), f.left);
    EXPECT_EQ(f.px(p.x_hi), f.left + f.width - 1);
    EXPECT_EQ(f.py(p.y_lo), f.top + f.height - 1);
    EXPECT_EQ(f.py(p.y_hi), f.top);
    EXPECT_EQ(f.x_lo, p.x_lo);
    EXPECT_EQ(f.y_hi, p.y_hi);
    EXPECT_GT(f.width, 400);
    EXPECT_GT(f.height, 100);
    EXPECT_GT(f.left, 0);
    EXPECT_LT(f.left + f.width, img.width);
    EXPECT_GT(f.top, 0);
    EXPECT_LT(f.top + f.height, img.height);
    // The frame is drawn just outside the plot area.
    EXPECT_TRUE(has(img, f.left - 1, f.top + f.height / 2, RGB{0, 0, 0}));
    EXPECT_TRUE(has(img, f.left + f.width, f.top + f.height / 2, RGB{0, 0, 0}));
    EXPECT_TRUE(has(img, f.left + f.width / 3, f.top - 1, RGB{0, 0, 0}));
    EXPECT_TRUE(has(img, f.left + f.width / 3, f.top + f.height, RGB{0, 0, 0}));
  }
  // Panels stack: the second starts below the first panel's slot, all inside the image.
  EXPECT_GE(fr[1].top, fr[0].top + fr[0].height + 1);
  EXPECT_GT(img.height, 2 * o.panel_height);  // the caption adds a row
  EXPECT_LE(img.height, 2 * o.panel_height + 40);
  // Midpoint maps to the middle.
  EXPECT_NEAR(fr[0].px(0.5), fr[0].left + 0.5 * (fr[0].width - 1), 1.0);
  EXPECT_NEAR(fr[0].py(15.0), fr[0].top + 0.5 * (fr[0].height - 1), 1.0);
}

void auto_ranges() {
  // y in [0, 1] over x in [0, 10] plus a marker at 12: padded y, rounded out to the tick step.
  PlotPanel p;
  std::vector<double> x, y;
  for (int i = 0; i <= 10; ++i) x.push_back(i), y.push_back(0.1 * i);
  p.series.push_back(line_series(x, y, kRed));
  p.markers.push_back(Marker{12.0, "m", RGB{100, 100, 100}});
  const PanelFrame f = layout_panels({p})[0];
  EXPECT_LE(f.x_lo, 0.0);
  EXPECT_GE(f.x_hi, 12.0);
  EXPECT_LT(f.y_lo, 0.0);   // 5 % padding below 0 ...
  EXPECT_GT(f.y_hi, 1.0);   // ... and above 1
  EXPECT_GE(f.y_lo, -0.25);  // but not much more than a step
  EXPECT_LE(f.y_hi, 1.25);
  const std::vector<double> ty = nice_ticks(f.y_lo, f.y_hi);
  ASSERT_GE(ty.size(), 2u);
  const double sy = ty[1] - ty[0];
  EXPECT_NEAR(f.y_lo / sy, std::round(f.y_lo / sy), 1e-6);  // ends on the tick grid
  EXPECT_NEAR(f.y_hi / sy, std::round(f.y_hi / sy), 1e-6);
  EXPECT_NEAR(ty.front(), f.y_lo, 1e-9 * sy);  // so the ends carry ticks
  EXPECT_NEAR(ty.back(), f.y_hi, 1e-9 * sy);

  // Whatever the data, the auto ranges end on ticks (here bars whose first rounding step, 0.5,
  // coarsens to 1 on the rounded-out range).
  const std::vector<std::vector<double>> data = {
      {7.875, 11.625}, {0.0, 0.37}, {-13.2, 101.0}, {2.0e-9, 2.7e-9}, {1.0, 1.0 + 1e-12}, {-5.5, -5.1}};
  for (const auto& d : data) {
    PlotPanel q;
    q.series.push_back(line_series(d, d, kRed));
    const PanelFrame g = layout_panels({q})[0];
    SCOPED_TRACE("data " + std::to_string(d[0]) + " .. " + std::to_string(d[1]));
    for (const auto& [lo, hi] : {std::pair{g.x_lo, g.x_hi}, std::pair{g.y_lo, g.y_hi}}) {
      const std::vector<double> t = nice_ticks(lo, hi);
      ASSERT_GE(t.size(), 2u);
      const double st = t[1] - t[0];
      const double noise = 8 * std::numeric_limits<double>::epsilon() * std::abs(hi);
      EXPECT_NEAR(t.front(), lo, 1e-6 * st + noise);
      EXPECT_NEAR(t.back(), hi, 1e-6 * st + noise);
    }
    EXPECT_LE(g.x_lo, d[0]);  // and cover the data
    EXPECT_GE(g.x_hi, d[1]);
    EXPECT_LT(g.y_lo, d[0]);  // y with padding
    EXPECT_GT(g.y_hi, d[1]);
  }

  // No finite point anywhere (or no series at all): [0, 1] on both axes, and it draws.
  PlotPanel none;
  none.series.push_back(line_series({kNaN, 1.0, 2.0}, {1.0, kNaN, std::nan("")}, kRed, "empty"));
  for (const PlotPanel& q : {none, PlotPanel{}}) {
    const PanelFrame g = layout_panels({q})[0];
    EXPECT_EQ(g.x_lo, 0.0);
    EXPECT_EQ(g.x_hi, 1.0);
    EXPECT_EQ(g.y_lo, 0.0);
    EXPECT_EQ(g.y_hi, 1.0);
    const ImageRGB8 img = plot_panels({q});
    EXPECT_EQ(img.height, PlotOptions{}.panel_height);
  }
  // A constant series: a widened, non-empty range around the value.
  PlotPanel flat;
  flat.series.push_back(line_series({0.0, 1.0, 2.0}, {3.0, 3.0, 3.0}, kRed));
  const PanelFrame g = layout_panels({flat})[0];
  EXPECT_LT(g.y_lo, 3.0);
  EXPECT_GT(g.y_hi, 3.0);
  EXPECT_TRUE(std::isfinite(g.y_lo) && std::isfinite(g.y_hi));
  // Log axis: 0.05 .. 30 rounds out to whole decades 0.01 .. 100; zeros are ignored.
  PlotPanel lg;
  lg.log_y = true;
  lg.series.push_back(line_series({0.0, 1.0, 2.0, 3.0}, {0.05, 0.0, -1.0, 30.0}, kRed));
  const PanelFrame h = layout_panels({lg})[0];
  EXPECT_NEAR(h.y_lo, 0.01, 1e-15);
  EXPECT_NEAR(h.y_hi, 100.0, 1e-12);
}

// ---------------------------------------------------------------- drawing

void straight_line_lands_where_frame_predicts() {
  // y = x from -0.5 to 1.5 on [0, 1]^2: the ends leave the plot area and must be clipped.
  PlotPanel p = unit_panel();
  std::vector<double> x, y;
  for (int i = 0; i <= 20; ++i) x.push_back(-0.5 + 0.1 * i), y.push_back(-0.5 + 0.1 * i);
  p.series.push_back(line_series(x, y, kRed));
  const PanelFrame f = layout_panels({p})[0];
  const ImageRGB8 img = plot_panels({p});
  for (double t : {0.05, 0.1, 0.25, 0.333, 0.5, 0.75, 0.9, 0.97}) {
    SCOPED_TRACE(t);
    EXPECT_TRUE(near(img, f.px(t), f.py(t), kRed, 1));
    // In that column the colour sits only next to the line (2 px thick, diagonal).
    const int col = f.px(t);
    for (int yy = f.top; yy < f.top + f.height; ++yy)
      if (has(img, col, yy, kRed)) {
        EXPECT_LE(std::abs(yy - f.py(t)), 3) << "row " << yy;
      }
  }
  // Clipped, not dropped: the line reaches both corners of the plot area ...
  EXPECT_TRUE(near(img, f.left, f.top + f.height - 1, kRed, 2));
  EXPECT_TRUE(near(img, f.left + f.width - 1, f.top, kRed, 2));
  // ... and nothing of it outside.
  EXPECT_EQ(count_outside(img, f, kRed), 0);
}

void long_segment_is_clipped_not_dropped() {
  // One segment from the middle to far outside: its visible half must be drawn.
  PlotPanel p = unit_panel();
  p.series.push_back(line_series({0.5, 10.0}, {0.5, 10.0}, kRed));
  p.series.push_back(line_series({-50.0, 50.0}, {0.2, 0.2}, kGreen));  // both ends outside
  const PanelFrame f = layout_panels({p})[0];
  const ImageRGB8 img = plot_panels({p});
  for (double t : {0.55, 0.75, 0.95}) EXPECT_TRUE(near(img, f.px(t), f.py(t), kRed, 1)) << t;
  for (double t : {0.01, 0.5, 0.99}) EXPECT_TRUE(near(img, f.px(t), f.py(0.2), kGreen, 1)) << t;
  EXPECT_EQ(count_outside(img, f, kRed), 0);
  EXPECT_EQ(count_outside(img, f, kGreen), 0);
  // Nothing at the start side of the red segment (below 0.5).
  EXPECT_FALSE(near(img, f.px(0.3), f.py(0.3), kRed, 3));
}

void nan_breaks_the_line() {
  PlotPanel p = unit_panel();
  std::vector<double> x, y;
  for (int i = 0; i <= 10; ++i) x.push_back(0.1 * i), y.push_back(0.1 * i);
  y[5] = kNaN;                                      // gap between x = 0.4 and x = 0.6
  x[8] = std::numeric_limits<double>::infinity();  // gap between x = 0.7 and x = 0.9
  p.series.push_back(line_series(x, y, kRed));
  const PanelFrame f = layout_panels({p})[0];
  const ImageRGB8 img = plot_panels({p});
  for (int col = f.px(0.4) + 2; col <= f.px(0.6) - 2; ++col)
    EXPECT_EQ(count_in_column(img, f, col, kRed), 0) << "column " << col;
  for (int col = f.px(0.7) + 2; col <= f.px(0.9) - 2; ++col)
    EXPECT_EQ(count_in_column(img, f, col, kRed), 0) << "column " << col;
  // The rest of the line is there.
  for (double t : {0.15, 0.35, 0.65}) EXPECT_TRUE(near(img, f.px(t), f.py(t), kRed, 1)) << t;
  EXPECT_GT(count_in_column(img, f, f.px(0.25), kRed), 0);
}

void log_y_decades_equal() {
  PlotPanel p = unit_panel();
  p.log_y = true;
  p.x_lo = -3.0, p.x_hi = 3.0, p.y_lo = 1e-3, p.y_hi = 1e3;
  std::vector<double> x, y;
  for (int i = 0; i <= 12; ++i) x.push_back(-3.0 + 0.5 * i), y.push_back(std::pow(10.0, x.back()));
  p.series.push_back(line_series(x, y, kRed));
  const PanelFrame f = layout_panels({p})[0];
  const double decade = (f.height - 1) / 6.0;
  for (int k = -3; k < 3; ++k) {
    const int d = f.py(std::pow(10.0, k)) - f.py(std::pow(10.0, k + 1));
    EXPECT_NEAR(d, decade, 1.0) << "decade " << k;
  }
  EXPECT_NEAR(f.py(std::sqrt(10.0)), f.py(1.0) - decade / 2, 1.0);  // half a decade
  EXPECT_LT(f.py(0.0), -1000);                                       // no place on a log axis
  // y = 10^x is a straight line on the image.
  const ImageRGB8 img = plot_panels({p});
  for (double t : {-2.7, -1.2, 0.0, 0.4, 2.2}) {
    const int px = f.px(t);
    const double linear = f.top + f.height - 1 - (t + 3.0) * decade;
    EXPECT_TRUE(near(img, px, static_cast<int>(std::lround(linear)), kRed, 1)) << t;
  }
  EXPECT_EQ(count_outside(img, f, kRed), 0);
  // A non-positive value is a gap, like NaN.
  p.series[0].y[6] = 0.0;  // x = 0: gap between x = -0.5 and 0.5
  const ImageRGB8 gap = plot_panels({p});
  for (int col = f.px(-0.5) + 2; col <= f.px(0.5) - 2; ++col)
    EXPECT_EQ(count_in_column(gap, f, col, kRed), 0) << "column " << col;
}

void bars_fill_their_columns() {
  PlotPanel p = unit_panel();
  p.x_lo = -0.5, p.x_hi = 3.5, p.y_lo = 0.0, p.y_hi = 5.0;
  Series s = line_series({0.0, 1.0, 2.0, 3.0}, {1.0, 2.0, 3.0, 4.0}, kGreen);
  s.bars = true;
  p.series.push_back(s);
  const PanelFrame f = layout_panels({p})[0];
  const ImageRGB8 img = plot_panels({p});
  for (int i = 0; i < 4; ++i) {
    SCOPED_TRACE(i);
    const double c = i, h = i + 1.0;
    const int x0 = f.px(c - 0.5), x1 = f.px(c + 0.5);
    for (int col = x0 + 1; col <= x1 - 2; ++col) {
      // Filled from the axis (y = 0, the bottom row) up to the bar's height.
      EXPECT_TRUE(has(img, col, f.py(0.0), kGreen)) << col;
      EXPECT_TRUE(has(img, col, f.py(h / 2), kGreen)) << col;
      EXPECT_TRUE(has(img, col, f.py(h) + 1, kGreen)) << col;
      EXPECT_FALSE(has(img, col, f.py(h) - 2, kGreen)) << col;
    }
    // Bar i covers its own pixel columns: its height in the column of its centre.
    const int filled = count_in_column(img, f, f.px(c), kGreen);
    EXPECT_NEAR(filled, f.py(0.0) - f.py(h) + 1, 1.0);
  }
  EXPECT_EQ(count_outside(img, f, kGreen), 0);
  // Auto ranges: the bars' full width on x, and they stand on y = 0 (no padding below).
  PlotPanel q;
  q.series.push_back(s);
  const PanelFrame g = layout_panels({q})[0];
  EXPECT_LE(g.x_lo, -0.5);
  EXPECT_GE(g.x_hi, 3.5);
  EXPECT_EQ(g.y_lo, 0.0);
  EXPECT_GE(g.y_hi, 4.0);
}

void legend_lists_labelled_series() {
  // Both series stay in the lower-left quarter; only the labelled one reaches the legend,
  // which sits in the top-right corner of the plot area.
  PlotPanel p = unit_panel();
  p.series.push_back(line_series({0.0, 0.3}, {0.0, 0.3}, kRed, "labelled"));
  p.series.push_back(line_series({0.0, 0.3}, {0.3, 0.0}, kGreen));
  const PanelFrame f = layout_panels({p})[0];
  const ImageRGB8 img = plot_panels({p});
  int red = 0, green = 0;
  for (int y = f.top; y < f.top + f.height / 3; ++y)
    for (int x = f.left + 2 * f.width / 3; x < f.left + f.width; ++x)
      red += has(img, x, y, kRed), green += has(img, x, y, kGreen);
  EXPECT_GE(red, 18);  // the sample line: 18 px long, 2 px thick
  EXPECT_EQ(green, 0);
  // No label, no legend.
  p.series[0].label.clear();
  const ImageRGB8 bare = plot_panels({p});
  int red2 = 0;
  for (int y = f.top; y < f.top + f.height / 3; ++y)
    for (int x = f.left + 2 * f.width / 3; x < f.left + f.width; ++x) red2 += has(bare, x, y, kRed);
  EXPECT_EQ(red2, 0);
}

void marker_is_a_vertical_line() {
  PlotPanel p = unit_panel();
  p.markers.push_back(Marker{0.4, "take-off", kMagenta});
  p.markers.push_back(Marker{1.7, "outside", kRed});  // beyond x_hi: not drawn
  const PanelFrame f = layout_panels({p})[0];
  const ImageRGB8 img = plot_panels({p});
  const int col = f.px(0.4);
  EXPECT_GE(count_in_column(img, f, col, kMagenta), f.height * 2 / 3);  // dashed
  EXPECT_EQ(count_in_column(img, f, col - 2, kMagenta), 0);
  // Its label is written at the top, to the right of the line.
  int label = 0;
  for (int y = f.top; y < f.top + 16; ++y)
    for (int x = col + 2; x < col + 2 + text_width("take-off"); ++x) label += has(img, x, y, kMagenta);
  EXPECT_GT(label, 20);
  int red = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) red += has(img, x, y, kRed);
  EXPECT_EQ(red, 0);
}

// ---------------------------------------------------------------- files and errors

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("liftoff_test_plot_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

void png_round_trip() {
  PlotPanel a = unit_panel();
  a.series.push_back(line_series({0.0, 0.5, 1.0}, {0.2, 0.9, 0.4}, kRed, "a"));
  PlotPanel b = unit_panel();
  b.log_y = true;
  b.y_lo = 1e-2, b.y_hi = 1e2;
  b.series.push_back(line_series({0.0, 1.0}, {0.1, 10.0}, kGreen, "b"));
  PlotOptions o;
  o.width = 500, o.panel_height = 180, o.caption = "round trip";
  const std::string dir = temp_path("dir");
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/plot.png";
  write_plot_png(path, {a, b}, o);
  write_plot_png(path, {a, b}, o);  // replaces an existing file
  const ImageRGB8 back = read_png(path);
  const ImageRGB8 drawn = plot_panels({a, b}, o);
  EXPECT_EQ(back.width, 500);
  EXPECT_EQ(back.height, drawn.height);
  EXPECT_EQ(back.rgb, drawn.rgb);
  // Only the plot is left in the directory: the temporary file was renamed.
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) ++files, (void)e;
  EXPECT_EQ(files, 1);
  std::filesystem::remove_all(dir);
  // An unwritable path is an Error naming it.
  const std::string bad = temp_path("no-such-dir") + "/plot.png";
  try {
    write_plot_png(bad, {a}, o);
    ADD_FAILURE() << "no error for " << bad;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
  }
}

void bad_input_is_an_error() {
  PlotPanel p = unit_panel();
  p.series.push_back(line_series({0.0, 1.0, 2.0}, {0.0, 1.0}, kRed, "short"));
  EXPECT_THROW(plot_panels({p}), Error);
  PlotPanel q = unit_panel();
  q.log_y = true;
  q.y_lo = 0.0, q.y_hi = 10.0;
  EXPECT_THROW(layout_panels({q}), Error);
  PlotOptions tiny;
  tiny.width = 30, tiny.panel_height = 30;
  EXPECT_THROW(plot_panels({unit_panel()}, tiny), Error);
  EXPECT_THROW(plot_panels({}), Error);
}

}  // namespace

TEST(PlotTicks, NiceSteps) { nice_ticks_steps(); }
TEST(PlotTicks, DegenerateRange) { nice_ticks_degenerate(); }
TEST(PlotTicks, Labels) { tick_label_rules(); }
TEST(PlotLayout, FrameEndsMapToEdges) { frame_ends_map_to_edges(); }
TEST(PlotLayout, AutoRanges) { auto_ranges(); }
TEST(PlotDraw, StraightLine) { straight_line_lands_where_frame_predicts(); }
TEST(PlotDraw, LongSegmentClipped) { long_segment_is_clipped_not_dropped(); }
TEST(PlotDraw, NaNGap) { nan_breaks_the_line(); }
TEST(PlotDraw, LogY) { log_y_decades_equal(); }
TEST(PlotDraw, Bars) { bars_fill_their_columns(); }
TEST(PlotDraw, Legend) { legend_lists_labelled_series(); }
TEST(PlotDraw, Marker) { marker_is_a_vertical_line(); }
TEST(PlotFile, PngRoundTrip) { png_round_trip(); }
TEST(PlotFile, BadInput) { bad_input_is_an_error(); }

}  // namespace liftoff::render
