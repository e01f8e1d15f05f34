#include "render/colormap.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

namespace liftoff::render {

namespace {

// Ten colours of matplotlib's viridis at t = k / 9 (the map's published values, rounded to
// 8 bits); between them we interpolate linearly in sRGB.
constexpr std::uint8_t kViridis[10][3] = {
    {0x44, 0x01, 0x54}, {0x48, 0x28, 0x78}, {0x3e, 0x49, 0x89}, {0x31, 0x68, 0x8e},
    {0x26, 0x82, 0x8e}, {0x1f, 0x9e, 0x89}, {0x35, 0xb7, 0x79}, {0x6e, 0xce, 0x58},
    {0xb5, 0xde, 0x2b}, {0xfd, 0xe7, 0x25}};

struct Glyph {
  char c;
  std::uint8_t rows[7];  // 5 bits per row, most significant bit on the left
};

constexpr Glyph kFont[] = {
    {'0', {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}},
    {'1', {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'2', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}},
    {'3', {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E}},
    {'4', {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}},
    {'5', {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E}},
    {'6', {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}},
    {'7', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
    {'8', {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}},
    {'9', {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}},
    {'.', {0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C}},
    {',', {0x00, 0x00, 0x00, 0x00, 0x0C, 0x04, 0x08}},
    {'-', {0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00}},
    {'+', {0x00, 0x04, 0x04, 0x1F, 0x04, 0x04, 0x00}},
    {'=', {0x00, 0x00, 0x1F, 0x00, 0x1F, 0x00, 0x00}},
    {':', {0x00, 0x0C, 0x0C, 0x00, 0x0C, 0x0C, 0x00}},
    {'/', {0x00, 0x01, 0x02, 0x04, 0x08, 0x10, 0x00}},
    {'(', {0x02, 0x04, 0x08, 0x08, 0x08, 0x04, 0x02}},
    {')', {0x08, 0x04, 0x02, 0x02, 0x02, 0x04, 0x08}},
    {'[', {0x0E, 0x08, 0x08, 0x08, 0x08, 0x08, 0x0E}},
    {']', {0x0E, 0x02, 0x02, 0x02, 0x02, 0x02, 0x0E}},
    {'_', {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x1F}},
    {'%', {0x18, 0x19, 0x02, 0x04, 0x08, 0x13, 0x03}},
    {' ', {0, 0, 0, 0, 0, 0, 0}},
    {'a', {0x00, 0x00, 0x0E, 0x01, 0x0F, 0x11, 0x0F}},
    {'b', {0x10, 0x10, 0x16, 0x19, 0x11, 0x11, 0x1E}},
    {'c', {0x00, 0x00, 0x0E, 0x10, 0x10, 0x11, 0x0E}},
    {'d', {0x01, 0x01, 0x0D, 0x13, 0x11, 0x11, 0x0F}},
    {'e', {0x00, 0x00, 0x0E, 0x11, 0x1F, 0x10, 0x0E}},
    {'f', {0x06, 0x09, 0x08, 0x1C, 0x08, 0x08, 0x08}},
    {'g', {0x00, 0x00, 0x0F, 0x11, 0x0F, 0x01, 0x0E}},
    {'h', {0x10, 0x10, 0x16, 0x19, 0x11, 0x11, 0x11}},
    {'i', {0x04, 0x00, 0x0C, 0x04, 0x04, 0x04, 0x0E}},
    {'j', {0x02, 0x00, 0x06, 0x02, 0x02, 0x12, 0x0C}},
    {'k', {0x10, 0x10, 0x12, 0x14, 0x18, 0x14, 0x12}},
    {'l', {0x0C, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'m', {0x00, 0x00, 0x1A, 0x15, 0x15, 0x11, 0x11}},
    {'n', {0x00, 0x00, 0x16, 0x19, 0x11, 0x11, 0x11}},
    {'o', {0x00, 0x00, 0x0E, 0x11, 0x11, 0x11, 0x0E}},
    {'p', {0x00, 0x00, 0x1E, 0x11, 0x1E, 0x10, 0x10}},
    {'q', {0x00, 0x00, 0x0D, 0x13, 0x0F, 0x01, 0x01}},
    {'r', {0x00, 0x00, 0x16, 0x19, 0x10, 0x10, 0x10}},
    {'s', {0x00, 0x00, 0x0E, 0x10, 0x0E, 0x01, 0x1E}},
    {'t', {0x08, 0x08, 0x1C, 0x08, 0x08, 0x09, 0x06}},
    {'u', {0x00, 0x00, 0x11, 0x11, 0x11, 0x13, 0x0D}},
    {'v', {0x00, 0x00, 0x11, 0x11, 0x11, 0x0A, 0x04}},
    {'w', {0x00, 0x00, 0x11, 0x11, 0x15, 0x15, 0x0A}},
    {'x', {0x00, 0x00, 0x11, 0x0A, 0x04, 0x0A, 0x11}},
    {'y', {0x00, 0x00, 0x11, 0x11, 0x0F, 0x01, 0x0E}},
    {'z', {0x00, 0x00, 0x1F, 0x02, 0x04, 0x08, 0x1F}},
};

const Glyph* find_glyph(char c) {
  c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const Glyph& g : kFont)
    if (g.c == c) return &g;
  return nullptr;
}

}  // namespace

RGB viridis(double t) {
  if (!(t == t)) return {128, 128, 128};
  t = std::clamp(t, 0.0, 1.0);
  const double u = t * 9.0;
  const int k = std::min(8, static_cast<int>(u));
  const double f = u - k;
  RGB c;
  std::uint8_t* out = &c.r;
  for (int ch = 0; ch < 3; ++ch)
    out[ch] = static_cast<std::uint8_t>(
        std::lround(kViridis[k][ch] + f * (kViridis[k + 1][ch] - kViridis[k][ch])));
  return c;
}

double ColorMap::unit(double v) const {
  if (!(hi != lo)) return 0.5;
  double t;
  if (log_floor > 0.0)
    t = std::log1p(std::max(0.0, v - lo) / log_floor) / std::log1p((hi - lo) / log_floor);
  else
    t = (v - lo) / (hi - lo);
  t = std::clamp(t, 0.0, 1.0);
  return reversed ? 1.0 - t : t;
}

double ColorMap::value_at(double t) const {
  t = std::clamp(t, 0.0, 1.0);
  if (reversed) t = 1.0 - t;
  if (log_floor > 0.0) return lo + log_floor * std::expm1(t * std::log1p((hi - lo) / log_floor));
  return lo + t * (hi - lo);
}

RGB ColorMap::operator()(double v) const {
  if (!(v == v)) return viridis(std::nan(""));
  return viridis(unit(v));
}

int text_width(const std::string& text, int scale) {
  return static_cast<int>(text.size()) * 6 * scale;
}
int text_height(int scale) { return 8 * scale; }

void fill_rect(ImageRGB8& img, int x, int y, int w, int h, RGB colour) {
  for (int yy = std::max(0, y); yy < std::min(img.height, y + h); ++yy)
    for (int xx = std::max(0, x); xx < std::min(img.width, x + w); ++xx)
      img.set(xx, yy, colour.data());
}

void draw_line(ImageRGB8& img, int x0, int y0, int x1, int y1, RGB colour) {
  // Bresenham.
  const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0);
  const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
  int err = dx + dy;
  for (;;) {
    img.set(x0, y0, colour.data());
    if (x0 == x1 && y0 == y1) break;
    const int e2 = 2 * err;
    if (e2 >= dy) err += dy, x0 += sx;
    if (e2 <= dx) err += dx, y0 += sy;
  }
}

void draw_text(ImageRGB8& img, int x, int y, const std::string& text, RGB colour, int scale) {
  for (size_t n = 0; n < text.size(); ++n) {
    const Glyph* g = find_glyph(text[n]);
    const int gx = x + static_cast<int>(n) * 6 * scale;
    for (int r = 0; r < 7; ++r)
      for (int col = 0; col < 5; ++col) {
        const bool on =
            g ? ((g->rows[r] >> (4 - col)) & 1) : (r == 0 || r == 6 || col == 0 || col == 4);
        if (on) fill_rect(img, gx + col * scale, y + r * scale, scale, scale, colour);
      }
  }
}

int draw_colour_bar(ImageRGB8& img, int x, int y, int w, int h, const ColorMap& map,
                    const std::string& title, double label_scale, int ticks, int font_scale) {
  std::vector<double> values;
  for (int k = 0; k < ticks && ticks >= 2; ++k)
    values.push_back(map.value_at(static_cast<double>(k) / (ticks - 1)));
  return draw_colour_bar(img, x, y, w, h, map, title, label_scale, values, font_scale);
}

int draw_colour_bar(ImageRGB8& img, int x, int y, int w, int h, const ColorMap& map,
                    const std::string& title, double label_scale,
                    const std::vector<double>& tick_values, int font_scale) {
  const RGB black{0, 0, 0};
  for (int r = 0; r < h; ++r) {
    const double t = h > 1 ? 1.0 - static_cast<double>(r) / (h - 1) : 0.5;
    fill_rect(img, x, y + r, w, 1, viridis(t));
  }
  draw_line(img, x - 1, y - 1, x + w, y - 1, black);
  draw_line(img, x - 1, y + h, x + w, y + h, black);
  draw_line(img, x - 1, y - 1, x - 1, y + h, black);
  draw_line(img, x + w, y - 1, x + w, y + h, black);
  int width = w;
  const int th = text_height(font_scale);
  const double vmin = std::min(map.lo, map.hi), vmax = std::max(map.lo, map.hi);
  std::vector<int> used_rows;  // labels closer than a text line to a drawn one are skipped
  for (double v : tick_values) {
    if (!(v >= vmin - 1e-12 * (vmax - vmin) && v <= vmax + 1e-12 * (vmax - vmin))) continue;
    const double t = map.unit(v);
    const int ry = y + h - 1 - static_cast<int>(std::lround(t * (h - 1)));
    bool crowded = false;
    for (int u : used_rows) crowded = crowded || std::abs(u - ry) < th + 2;
    if (crowded) continue;
    used_rows.push_back(ry);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", v * label_scale);
    draw_line(img, x + w, ry, x + w + 4, ry, black);
    draw_text(img, x + w + 7, ry - th / 2, buf, black, font_scale);
    width = std::max(width, w + 7 + text_width(buf, font_scale));
  }
  if (!title.empty()) draw_text(img, x, y - th - 6, title, black, font_scale);
  return std::max(width, text_width(title, font_scale));
}

void draw_field(ImageRGB8& img, int x, int y, int w, int h, const std::vector<double>& node_x,
                const std::vector<double>& node_y, const std::function<double(int, int)>& value,
                const ColorMap& map) {
  if (node_x.size() < 2 || node_y.size() < 2 || w <= 0 || h <= 0) return;
  const double x0 = node_x.front(), x1 = node_x.back(), y0 = node_y.front(), y1 = node_y.back();
  auto nearest = [](const std::vector<double>& n, double v) {
    const auto it = std::lower_bound(n.begin(), n.end(), v);
    if (it == n.begin()) return 0;
    if (it == n.end()) return static_cast<int>(n.size()) - 1;
    const int k = static_cast<int>(it - n.begin());
    return (v - n[k - 1] <= n[k] - v) ? k - 1 : k;
  };
  std::vector<int> col(w);
  for (int px = 0; px < w; ++px) col[px] = nearest(node_x, x0 + (px + 0.5) / w * (x1 - x0));
  for (int py = 0; py < h; ++py) {
    const int j = nearest(node_y, y1 - (py + 0.5) / h * (y1 - y0));  // image rows run downward
    for (int px = 0; px < w; ++px) img.set(x + px, y + py, map(value(col[px], j)).data());
  }
}

}  // namespace liftoff::render
