// Line plots drawn with the colour-map module's primitives (fill_rect, draw_line, the 5x7 font).
// Layout of one panel, top to bottom: title (centred over the plot area) and y label (at the
// left, horizontal: the font cannot rotate) on one row when they fit, else on two; the framed
// plot area; x tick labels; the x label. The left margin fits the widest y tick label.
#include "render/plot.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <system_error>

#include "solver/error.hpp"

namespace liftoff::render {
namespace {

const RGB kBlack{0, 0, 0};
const RGB kGrid{225, 225, 225};
const RGB kLegendFrame{160, 160, 160};
const RGB kWhite{255, 255, 255};

// Ticks need a step well above the rounding of the values (see k_tolerance): ranges narrower
// than ~4.5e-13 of their magnitude are "degenerate".
bool degenerate(double lo, double hi) {
  const double scale = std::max(std::abs(lo), std::abs(hi));
  return !(hi - lo > 2048.0 * std::numeric_limits<double>::epsilon() * scale);
}

// A degenerate range is widened around its centre (by 10 %, or to [-1, 1] around 0).
void widen_if_degenerate(double& lo, double& hi) {
  if (!degenerate(lo, hi)) return;
  const double c = 0.5 * (lo + hi);
  const double half = c == 0.0 ? 1.0 : 0.1 * std::abs(c);
  lo = c - half;
  hi = c + half;
}

// 1, 2 or 5 times a power of ten near `raw` (geometric midpoints between the candidates).
double nice_step(double raw) {
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  const double m = raw / p;
  if (m < std::sqrt(2.0)) return p;
  if (m < std::sqrt(10.0)) return 2.0 * p;
  if (m < std::sqrt(50.0)) return 5.0 * p;
  return 10.0 * p;
}

// How far (in steps) lo / step may sit from an integer and still count as one: the rounding of
// values near |lo|, |hi| is a few ulps, which at [1, 1 + 1e-12] is a thousandth of a step.
double k_tolerance(double lo, double hi, double step) {
  const double scale = std::max(std::abs(lo), std::abs(hi));
  return 1e-6 + 16.0 * std::numeric_limits<double>::epsilon() * scale / step;
}

// The tick spacing nice_ticks uses for [lo, hi] (exact: not a difference of rounded ticks).
double tick_spacing(double lo, double hi, int target) {
  widen_if_degenerate(lo, hi);
  return nice_step((hi - lo) / std::max(2, target));
}

// Trims "e+05" to "e5" and "e-09" to "e-9".
std::string compact_exponent(std::string s) {
  const size_t e = s.find('e');
  if (e == std::string::npos) return s;
  std::string mant = s.substr(0, e), ex = s.substr(e + 1);
  bool neg = false;
  if (!ex.empty() && (ex[0] == '+' || ex[0] == '-')) neg = ex[0] == '-', ex.erase(0, 1);
  while (ex.size() > 1 && ex[0] == '0') ex.erase(0, 1);
  return mant + "e" + (neg ? "-" : "") + ex;
}

bool represents(const std::string& s, double value, double tol) {
  return std::abs(std::strtod(s.c_str(), nullptr) - value) <= tol;
}

// Resolved axes of one panel: ranges and tick positions.
struct Axes {
  double x_lo = 0.0, x_hi = 1.0, y_lo = 0.0, y_hi = 1.0;
  bool log_y = false;
  std::vector<double> x_ticks, y_ticks;
  std::vector<std::string> x_labels, y_labels;  // one per tick
};

// Equal bar width of a bar series: the smallest spacing of its (finite) centres; 1 for one bar.
double bar_width(const Series& s) {
  std::vector<double> c;
  for (double v : s.x)
    if (std::isfinite(v)) c.push_back(v);
  std::sort(c.begin(), c.end());
  double w = std::numeric_limits<double>::infinity();
  for (size_t i = 1; i < c.size(); ++i)
    if (c[i] > c[i - 1]) w = std::min(w, c[i] - c[i - 1]);
  return std::isfinite(w) ? w : 1.0;
}

bool usable_y(double y, bool log_y) { return std::isfinite(y) && (!log_y || y > 0.0); }

// Auto range rounded out to the tick step; empty data gives [0, 1].
void round_out(double& lo, double& hi, bool have) {
  if (!have) {
    lo = 0.0, hi = 1.0;
    return;
  }
  widen_if_degenerate(lo, hi);
  // Rounding out widens the range, which may coarsen the step: repeat until the ends sit on the
  // ticks of the final range (the step only grows, so this settles within a few rounds).
  for (int round = 0; round < 8; ++round) {
    const double step = tick_spacing(lo, hi, 6), tol = k_tolerance(lo, hi, step);
    // min/max: k * step may land an ulp inside the data; the data stays covered.
    const double rlo = std::min(lo, std::floor(lo / step + tol) * step);
    const double rhi = std::max(hi, std::ceil(hi / step - tol) * step);
    if (!(std::isfinite(rlo) && std::isfinite(rhi) && rhi > rlo)) return;
    if (rlo == lo && rhi == hi) return;
    lo = rlo, hi = rhi;
  }
}

// Decades 10^k (every 2nd, 5th... when there are many); a range inside one decade gets linear
// ticks. Labels: a decade is exact at its own magnitude, linear ticks share their step.
void log_ticks(double lo, double hi, int target, std::vector<double>& t,
               std::vector<std::string>& labels) {
  const double llo = std::log10(lo), lhi = std::log10(hi);
  const int k0 = static_cast<int>(std::ceil(llo - 1e-9)), k1 = static_cast<int>(std::floor(lhi + 1e-9));
  t.clear(), labels.clear();
  if (k1 - k0 + 1 >= 2) {
    const double per_tick = std::max(1.0, static_cast<double>(k1 - k0) / std::max(1, target));
    const int stride = std::max(1, static_cast<int>(std::lround(nice_step(per_tick))));
    for (int k = k0; k <= k1; k += stride) {
      const double v = std::pow(10.0, k);
      t.push_back(std::min(hi, std::max(lo, v)));
      labels.push_back(tick_label(v, v));
    }
    return;
  }
  const double step = tick_spacing(lo, hi, target);
  for (double v : nice_ticks(lo, hi, target))
    if (v > 0.0) t.push_back(v), labels.push_back(tick_label(v, step));
}

std::vector<std::string> linear_labels(const std::vector<double>& t, double lo, double hi) {
  const double step = tick_spacing(lo, hi, 6);
  std::vector<std::string> labels;
  for (double v : t) labels.push_back(tick_label(v, step));
  return labels;
}

Axes resolve_axes(const PlotPanel& p) {
  Axes a;
  a.log_y = p.log_y;
  for (const Series& s : p.series)
    LIFTOFF_REQUIRE(s.x.size() == s.y.size(), "plot panel '" + p.title + "': series '" + s.label +
                                                  "' has " + std::to_string(s.x.size()) +
                                                  " x values but " + std::to_string(s.y.size()) +
                                                  " y values");
  // x
  if (p.x_lo < p.x_hi && std::isfinite(p.x_lo) && std::isfinite(p.x_hi)) {
    a.x_lo = p.x_lo, a.x_hi = p.x_hi;
  } else {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const Series& s : p.series) {
      const double half = s.bars ? 0.5 * bar_width(s) : 0.0;
      for (size_t i = 0; i < s.x.size(); ++i)
        if (std::isfinite(s.x[i]) && usable_y(s.y[i], p.log_y))
          lo = std::min(lo, s.x[i] - half), hi = std::max(hi, s.x[i] + half);
    }
    for (const Marker& m : p.markers)
      if (std::isfinite(m.x)) lo = std::min(lo, m.x), hi = std::max(hi, m.x);
    round_out(lo, hi, lo <= hi);
    a.x_lo = lo, a.x_hi = hi;
  }
  a.x_ticks = nice_ticks(a.x_lo, a.x_hi);
  a.x_labels = linear_labels(a.x_ticks, a.x_lo, a.x_hi);
  // y
  const bool manual_y = p.y_lo < p.y_hi && std::isfinite(p.y_lo) && std::isfinite(p.y_hi);
  if (manual_y) {
    if (p.log_y && !(p.y_lo > 0.0))
      throw Error("plot panel '" + p.title + "': a logarithmic y axis needs y_lo > 0, got " +
                  std::to_string(p.y_lo));
    a.y_lo = p.y_lo, a.y_hi = p.y_hi;
  } else {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    bool bars = false;
    for (const Series& s : p.series) {
      bars = bars || s.bars;
      for (size_t i = 0; i < s.y.size(); ++i)
        if (std::isfinite(s.x[i]) && usable_y(s.y[i], p.log_y)) {
          const double v = p.log_y ? std::log10(s.y[i]) : s.y[i];
          lo = std::min(lo, v), hi = std::max(hi, v);
        }
      if (s.bars && !p.log_y && lo <= hi) lo = std::min(lo, 0.0), hi = std::max(hi, 0.0);
    }
    const bool have = lo <= hi;
    if (p.log_y) {
      if (!have) {
        lo = 0.0, hi = 1.0;  // 1 .. 10
      } else {
        const double pad = 0.05 * (hi - lo);
        lo = std::floor(lo - pad + 1e-9), hi = std::ceil(hi + pad - 1e-9);
        if (hi <= lo) hi = lo + 1.0;
      }
      a.y_lo = std::pow(10.0, lo), a.y_hi = std::pow(10.0, hi);
    } else {
      if (have) {  // bars stand on y = 0: no padding below (or above) that baseline
        const double pad = 0.05 * (hi - lo);
        if (!(bars && lo == 0.0)) lo -= pad;
        if (!(bars && hi == 0.0)) hi += pad;
      }
      round_out(lo, hi, have);
      a.y_lo = lo, a.y_hi = hi;
    }
  }
  if (p.log_y) {
    log_ticks(a.y_lo, a.y_hi, 6, a.y_ticks, a.y_labels);
  } else {
    a.y_ticks = nice_ticks(a.y_lo, a.y_hi);
    a.y_labels = linear_labels(a.y_ticks, a.y_lo, a.y_hi);
  }
  return a;
}

// Geometry of one panel in the image, computed once and shared by layout_panels and drawing.
struct Layout {
  Axes axes;
  PanelFrame frame;
  int panel_top = 0;
  int title_y = -1, ylabel_y = -1;  // rows of text above the plot area
  int xlabels_y = 0, xlabel_y = 0;
  int pad = 0, tick_len = 0;
};

int caption_height(const PlotOptions& o) {
  return o.caption.empty() ? 0 : text_height(o.font_scale) + 10 * o.font_scale;
}

Layout layout_one(const PlotPanel& p, const PlotOptions& o, int panel_top) {
  LIFTOFF_REQUIRE(o.font_scale >= 1 && o.font_scale <= 8,
                  "plot: font_scale must be 1..8, got " + std::to_string(o.font_scale));
  Layout L;
  L.axes = resolve_axes(p);
  L.panel_top = panel_top;
  const int s = o.font_scale, th = text_height(s);
  L.pad = 8 * s;
  L.tick_len = 4 * s;
  int label_w = 0;
  for (const std::string& t : L.axes.y_labels) label_w = std::max(label_w, text_width(t, s));
  const int left = L.pad + label_w + L.tick_len + 3 * s;
  int last_x_label = 0;
  if (!L.axes.x_labels.empty()) last_x_label = text_width(L.axes.x_labels.back(), s);
  const int right = std::max(16 * s, last_x_label / 2 + 4 * s);
  // Rows above the plot area: title centred, y label at the left; one row when they do not meet.
  int y = panel_top + 6 * s;
  const int plot_w = o.width - left - right;
  const int title_x = left + (plot_w - text_width(p.title, s)) / 2;
  const bool has_title = !p.title.empty(), has_ylabel = !p.y_label.empty();
  if (has_title && has_ylabel && L.pad + text_width(p.y_label, s) + 12 * s > title_x) {
    L.title_y = y;
    y += th + 4 * s;
    L.ylabel_y = y;
    y += th;
  } else if (has_title || has_ylabel) {
    L.title_y = has_title ? y : -1;
    L.ylabel_y = has_ylabel ? y : -1;
    y += th;
  }
  const int top = y + th / 2 + 6 * s;  // room for the top y tick label
  const int below = 1 + L.tick_len + 3 * s + th + (p.x_label.empty() ? 0 : 4 * s + th) + 6 * s;
  const int plot_h = panel_top + o.panel_height - below - top;
  if (plot_w < 16 || plot_h < 16)
    throw Error("plot: a " + std::to_string(o.width) + " x " + std::to_string(o.panel_height) +
                " pixel panel leaves no room for the plot area of panel '" + p.title + "'");
  L.frame.left = left;
  L.frame.top = top;
  L.frame.width = plot_w;
  L.frame.height = plot_h;
  L.frame.x_lo = L.axes.x_lo, L.frame.x_hi = L.axes.x_hi;
  L.frame.y_lo = L.axes.y_lo, L.frame.y_hi = L.axes.y_hi;
  L.frame.log_y = L.axes.log_y;
  L.xlabels_y = top + plot_h + 1 + L.tick_len + 3 * s;
  L.xlabel_y = L.xlabels_y + th + 4 * s;
  return L;
}

std::vector<Layout> layout_all(const std::vector<PlotPanel>& panels, const PlotOptions& o) {
  LIFTOFF_REQUIRE(!panels.empty(), "plot: no panels to draw");
  LIFTOFF_REQUIRE(o.width > 0 && o.panel_height > 0,
                  "plot: bad image size " + std::to_string(o.width) + " x " +
                      std::to_string(o.panel_height));
  std::vector<Layout> out;
  int top = caption_height(o);
  for (const PlotPanel& p : panels) {
    out.push_back(layout_one(p, o, top));
    top += o.panel_height;
  }
  return out;
}

// Continuous pixel coordinates (the centre of pixel k is k): PanelFrame::px/py round these.
double fx(const PanelFrame& f, double x) {
  return f.left + (x - f.x_lo) / (f.x_hi - f.x_lo) * (f.width - 1);
}
double fy(const PanelFrame& f, double y) {
  double t;
  if (f.log_y)
    t = (std::log10(y) - std::log10(f.y_lo)) / (std::log10(f.y_hi) - std::log10(f.y_lo));
  else
    t = (y - f.y_lo) / (f.y_hi - f.y_lo);
  return f.top + (1.0 - t) * (f.height - 1);
}
int to_pixel(double v) {
  if (!(v > -1e9)) return -1000000000;  // NaN and far below: well outside any image
  if (v > 1e9) return 1000000000;
  return static_cast<int>(std::lround(v));
}

// Liang-Barsky: clips the segment to the plot area's pixel rectangle; false when nothing is left.
bool clip_segment(const PanelFrame& f, double& x0, double& y0, double& x1, double& y1) {
  const double xmin = f.left, xmax = f.left + f.width - 1, ymin = f.top, ymax = f.top + f.height - 1;
  const double dx = x1 - x0, dy = y1 - y0;
  double t0 = 0.0, t1 = 1.0;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {x0 - xmin, xmax - x0, y0 - ymin, ymax - y0};
  for (int k = 0; k < 4; ++k) {
    if (p[k] == 0.0) {
      if (q[k] < 0.0) return false;
      continue;
    }
    const double r = q[k] / p[k];
    if (p[k] < 0.0) {
      if (r > t1) return false;
      t0 = std::max(t0, r);
    } else {
      if (r < t0) return false;
      t1 = std::min(t1, r);
    }
  }
  const double ax = x0 + t0 * dx, ay = y0 + t0 * dy, bx = x0 + t1 * dx, by = y0 + t1 * dy;
  // Rounding cannot leave the rectangle; clamp against the last ulp of the division.
  x0 = std::min(xmax, std::max(xmin, ax)), y0 = std::min(ymax, std::max(ymin, ay));
  x1 = std::min(xmax, std::max(xmin, bx)), y1 = std::min(ymax, std::max(ymin, by));
  return true;
}

void clipped_line(ImageRGB8& img, const PanelFrame& f, double x0, double y0, double x1, double y1,
                  RGB c) {
  if (!std::isfinite(x0) || !std::isfinite(y0) || !std::isfinite(x1) || !std::isfinite(y1)) return;
  if (!clip_segment(f, x0, y0, x1, y1)) return;
  draw_line(img, to_pixel(x0), to_pixel(y0), to_pixel(x1), to_pixel(y1), c);
}

// A 2-pixel line: the segment and a copy one pixel below (shallow) or right of it (steep).
void thick_line(ImageRGB8& img, const PanelFrame& f, double x0, double y0, double x1, double y1,
                RGB c) {
  clipped_line(img, f, x0, y0, x1, y1, c);
  if (std::abs(x1 - x0) >= std::abs(y1 - y0))
    clipped_line(img, f, x0, y0 + 1.0, x1, y1 + 1.0, c);
  else
    clipped_line(img, f, x0 + 1.0, y0, x1 + 1.0, y1, c);
}

// Filled rectangle [x0, x1] x [y0, y1] (inclusive pixel bounds) cut to the plot area.
void clipped_rect(ImageRGB8& img, const PanelFrame& f, int x0, int y0, int x1, int y1, RGB c) {
  x0 = std::max(x0, f.left), y0 = std::max(y0, f.top);
  x1 = std::min(x1, f.left + f.width - 1), y1 = std::min(y1, f.top + f.height - 1);
  if (x1 >= x0 && y1 >= y0) fill_rect(img, x0, y0, x1 - x0 + 1, y1 - y0 + 1, c);
}

void draw_bars(ImageRGB8& img, const PanelFrame& f, const Series& s) {
  const double half = 0.5 * bar_width(s);
  const double base = f.log_y ? f.top + f.height - 1.0 : fy(f, 0.0);
  for (size_t i = 0; i < s.x.size(); ++i) {
    if (!std::isfinite(s.x[i]) || !usable_y(s.y[i], f.log_y)) continue;
    // One background column at each shared edge keeps neighbouring bars apart.
    const int xa = to_pixel(fx(f, s.x[i] - half)) + 1, xb = to_pixel(fx(f, s.x[i] + half)) - 1;
    const int ya = to_pixel(fy(f, s.y[i])), yb = to_pixel(base);
    clipped_rect(img, f, xa, std::min(ya, yb), std::max(xa, xb), std::max(ya, yb), s.colour);
  }
}

void draw_series(ImageRGB8& img, const PanelFrame& f, const Series& s, int scale) {
  if (s.bars) {
    draw_bars(img, f, s);
    return;
  }
  const size_t n = s.x.size();
  auto ok = [&](size_t i) { return std::isfinite(s.x[i]) && usable_y(s.y[i], f.log_y); };
  if (s.line) {
    for (size_t i = 0; i < n; ++i) {
      if (!ok(i)) continue;
      const double ax = fx(f, s.x[i]), ay = fy(f, s.y[i]);
      if (i + 1 < n && ok(i + 1)) {
        thick_line(img, f, ax, ay, fx(f, s.x[i + 1]), fy(f, s.y[i + 1]), s.colour);
      } else if ((i == 0 || !ok(i - 1)) && !s.markers) {
        // A point between two gaps would vanish: a 2 x 2 dot.
        const int px = to_pixel(ax), py = to_pixel(ay);
        clipped_rect(img, f, px, py, px + 1, py + 1, s.colour);
      }
    }
  }
  if (s.markers || !s.line) {
    const int r = 1 + scale;
    for (size_t i = 0; i < n; ++i) {
      if (!ok(i)) continue;
      const double ax = fx(f, s.x[i]), ay = fy(f, s.y[i]);
      if (ax < f.left - r || ax > f.left + f.width - 1 + r || ay < f.top - r ||
          ay > f.top + f.height - 1 + r)
        continue;
      const int px = to_pixel(ax), py = to_pixel(ay);
      clipped_rect(img, f, px - r, py - r, px + r, py + r, s.colour);
    }
  }
}

void draw_markers(ImageRGB8& img, const PanelFrame& f, const PlotPanel& p, int scale) {
  for (const Marker& m : p.markers) {
    if (!std::isfinite(m.x) || m.x < f.x_lo || m.x > f.x_hi) continue;
    const int px = to_pixel(fx(f, m.x));
    for (int y = f.top; y < f.top + f.height; y += 7)  // dashed: 5 on, 2 off
      clipped_rect(img, f, px, y, px, y + 4, m.colour);
    if (m.label.empty()) continue;
    const int w = text_width(m.label, scale);
    int tx = px + 4 * scale;
    if (tx + w > f.left + f.width - 2) tx = px - 3 * scale - w;  // near the right edge: left of it
    draw_text(img, tx, f.top + 3 * scale, m.label, m.colour, scale);
  }
}

void draw_legend(ImageRGB8& img, const PanelFrame& f, const PlotPanel& p, int scale) {
  std::vector<const Series*> entries;
  int label_w = 0;
  for (const Series& s : p.series)
    if (!s.label.empty()) entries.push_back(&s), label_w = std::max(label_w, text_width(s.label, scale));
  if (entries.empty()) return;
  const int th = text_height(scale), row = th + 4 * scale, sample = 18 * scale, m = 6 * scale;
  const int w = m + sample + m + label_w + m, h = m + static_cast<int>(entries.size()) * row - 4 * scale + m;
  const int x0 = f.left + f.width - 1 - 6 * scale - w, y0 = f.top + 6 * scale;
  fill_rect(img, x0, y0, w, h, kWhite);
  draw_line(img, x0, y0, x0 + w - 1, y0, kLegendFrame);
  draw_line(img, x0, y0 + h - 1, x0 + w - 1, y0 + h - 1, kLegendFrame);
  draw_line(img, x0, y0, x0, y0 + h - 1, kLegendFrame);
  draw_line(img, x0 + w - 1, y0, x0 + w - 1, y0 + h - 1, kLegendFrame);
  for (size_t k = 0; k < entries.size(); ++k) {
    const Series& s = *entries[k];
    const int ry = y0 + m + static_cast<int>(k) * row, cy = ry + th / 2;
    const int sx = x0 + m;
    if (s.bars)
      fill_rect(img, sx + sample / 4, ry, sample / 2, th, s.colour);
    else {
      if (s.line) fill_rect(img, sx, cy - 1, sample, 2, s.colour);
      if (s.markers || !s.line) fill_rect(img, sx + sample / 2 - 1 - scale, cy - 1 - scale, 3 + 2 * scale, 3 + 2 * scale, s.colour);
    }
    draw_text(img, sx + sample + m, ry, s.label, kBlack, scale);
  }
}

void draw_panel(ImageRGB8& img, const Layout& L, const PlotPanel& p, const PlotOptions& o) {
  const PanelFrame& f = L.frame;
  const int s = o.font_scale, th = text_height(s);
  const int right = f.left + f.width - 1, bottom = f.top + f.height - 1;
  // Grid.
  for (double t : L.axes.x_ticks) {
    const int px = to_pixel(fx(f, t));
    if (px > f.left && px < right) draw_line(img, px, f.top, px, bottom, kGrid);
  }
  for (double t : L.axes.y_ticks) {
    const int py = to_pixel(fy(f, t));
    if (py > f.top && py < bottom) draw_line(img, f.left, py, right, py, kGrid);
  }
  draw_markers(img, f, p, s);
  for (const Series& ser : p.series)
    if (ser.bars) draw_series(img, f, ser, s);
  for (const Series& ser : p.series)
    if (!ser.bars) draw_series(img, f, ser, s);
  // Frame just outside the plot area, so nothing drawn inside touches it.
  draw_line(img, f.left - 1, f.top - 1, right + 1, f.top - 1, kBlack);
  draw_line(img, f.left - 1, bottom + 1, right + 1, bottom + 1, kBlack);
  draw_line(img, f.left - 1, f.top - 1, f.left - 1, bottom + 1, kBlack);
  draw_line(img, right + 1, f.top - 1, right + 1, bottom + 1, kBlack);
  // x ticks and labels; every n-th label when they would touch.
  const auto& xt = L.axes.x_ticks;
  int max_w = 0;
  for (const std::string& t : L.axes.x_labels) max_w = std::max(max_w, text_width(t, s));
  int x_stride = 1;
  if (xt.size() >= 2) {
    const double spacing = std::abs(fx(f, xt[1]) - fx(f, xt[0]));
    while (x_stride < static_cast<int>(xt.size()) && spacing * x_stride < max_w + 6 * s) ++x_stride;
  }
  for (size_t k = 0; k < xt.size(); ++k) {
    const int px = to_pixel(fx(f, xt[k]));
    draw_line(img, px, bottom + 1, px, bottom + L.tick_len, kBlack);
    if (k % x_stride) continue;
    const std::string& txt = L.axes.x_labels[k];
    draw_text(img, px - text_width(txt, s) / 2, L.xlabels_y, txt, kBlack, s);
  }
  // y ticks and labels (right-aligned against the tick marks).
  const auto& yt = L.axes.y_ticks;
  int y_stride = 1;
  if (yt.size() >= 2) {
    const double spacing = std::abs(fy(f, yt[1]) - fy(f, yt[0]));
    while (y_stride < static_cast<int>(yt.size()) && spacing * y_stride < th + 2 * s) ++y_stride;
  }
  for (size_t k = 0; k < yt.size(); ++k) {
    const int py = to_pixel(fy(f, yt[k]));
    draw_line(img, f.left - L.tick_len, py, f.left - 1, py, kBlack);
    if (k % y_stride) continue;
    const std::string& txt = L.axes.y_labels[k];
    draw_text(img, f.left - L.tick_len - 3 * s - text_width(txt, s), py - th / 2 + s / 2, txt,
              kBlack, s);
  }
  // Titles.
  if (L.title_y >= 0)
    draw_text(img, f.left + (f.width - text_width(p.title, s)) / 2, L.title_y, p.title, kBlack, s);
  if (L.ylabel_y >= 0) draw_text(img, L.pad, L.ylabel_y, p.y_label, kBlack, s);
  if (!p.x_label.empty())
    draw_text(img, f.left + (f.width - text_width(p.x_label, s)) / 2, L.xlabel_y, p.x_label,
              kBlack, s);
  draw_legend(img, f, p, s);
}

}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int target) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return {};
  if (lo > hi) std::swap(lo, hi);
  // Too narrow for nice ticks inside it: just its ends (lo == hi proper is widened).
  if (hi > lo && degenerate(lo, hi)) return {lo, hi};
  widen_if_degenerate(lo, hi);
  const double step = tick_spacing(lo, hi, target);
  // k * step, not repeated additions: no drift over many ticks. A tick just outside the range
  // (by rounding, see k_tolerance) is the range end itself: snap it onto the end.
  const double tol = k_tolerance(lo, hi, step);
  const double k0 = std::ceil(lo / step - tol), k1 = std::floor(hi / step + tol);
  std::vector<double> ticks;
  for (double k = k0; k <= k1 && ticks.size() < 1000; k += 1.0) {
    double t = k * step;
    if (t < lo) t = lo;
    if (t > hi) t = hi;
    if (std::abs(t) < 1e-9 * step) t = 0.0;
    if (ticks.empty() || t > ticks.back()) ticks.push_back(t);
  }
  return ticks;
}

std::string tick_label(double value, double step) {
  if (!std::isfinite(value)) return value != value ? "nan" : (value > 0 ? "inf" : "-inf");
  step = std::abs(step);
  if (!(step > 0.0) || !std::isfinite(step)) step = std::abs(value) > 0.0 ? std::abs(value) : 1.0;
  if (std::abs(value) < 1e-6 * step) return "0";
  // A label is good when it reads back within 1 % of a step: neighbours differ by a whole step.
  const double tol = 0.01 * step;
  char buf[64];
  std::string g;
  for (int prec = 1; prec <= 17; ++prec) {
    std::snprintf(buf, sizeof buf, "%.*g", prec, value);
    if (represents(buf, value, tol)) {
      g = compact_exponent(buf);
      break;
    }
  }
  if (g.empty()) g = compact_exponent(buf);
  std::string fixed;
  for (int dec = 0; dec <= 12; ++dec) {
    std::snprintf(buf, sizeof buf, "%.*f", dec, value);
    if (represents(buf, value, tol)) {
      fixed = buf;
      break;
    }
  }
  // Plain decimals read best; exponents only where the decimals get long (1e-9, 2e7).
  if (!fixed.empty() && (fixed.size() <= 6 || fixed.size() <= g.size())) return fixed;
  return g;
}

int PanelFrame::px(double x) const { return to_pixel(fx(*this, x)); }
int PanelFrame::py(double y) const {
  if (log_y && !(y > 0.0)) return to_pixel(std::numeric_limits<double>::quiet_NaN());
  return to_pixel(fy(*this, y));
}

std::vector<PanelFrame> layout_panels(const std::vector<PlotPanel>& panels,
                                      const PlotOptions& options) {
  std::vector<PanelFrame> frames;
  for (const Layout& L : layout_all(panels, options)) frames.push_back(L.frame);
  return frames;
}

ImageRGB8 plot_panels(const std::vector<PlotPanel>& panels, const PlotOptions& options) {
  const std::vector<Layout> layouts = layout_all(panels, options);
  ImageRGB8 img(options.width,
                caption_height(options) + options.panel_height * static_cast<int>(panels.size()));
  if (!options.caption.empty())
    draw_text(img, 8 * options.font_scale, 5 * options.font_scale, options.caption, kBlack,
              options.font_scale);
  for (size_t k = 0; k < panels.size(); ++k) draw_panel(img, layouts[k], panels[k], options);
  return img;
}

void write_plot_png(const std::string& path, const std::vector<PlotPanel>& panels,
                    const PlotOptions& options) {
  const ImageRGB8 img = plot_panels(panels, options);
  const std::string tmp = path + ".tmp" + std::to_string(::getpid());
  try {
    write_png(tmp, img);
  } catch (const Error& e) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw Error("cannot write plot '" + path + "': " + e.what());
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw Error("cannot write plot '" + path + "': " + ec.message());
  }
}

}  // namespace liftoff::render
