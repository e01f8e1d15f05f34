#include "render/scene.hpp"

#include <GL/gl.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "render/osmesa_context.hpp"
#include "solver/error.hpp"
#include "solver/geometry.hpp"

namespace liftoff::render {

namespace {

using Mat4 = std::array<double, 16>;  // column-major, as glLoadMatrixd wants
struct Vec3 {
  double x, y, z;
};
Vec3 sub(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Vec3 cross(Vec3 a, Vec3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
Vec3 normalized(Vec3 a) {
  const double n = std::sqrt(dot(a, a));
  return n > 0 ? Vec3{a.x / n, a.y / n, a.z / n} : a;
}

Mat4 ortho(double l, double r, double b, double t, double n, double f) {
  Mat4 m{};
  m[0] = 2 / (r - l), m[5] = 2 / (t - b), m[10] = -2 / (f - n);
  m[12] = -(r + l) / (r - l), m[13] = -(t + b) / (t - b), m[14] = -(f + n) / (f - n), m[15] = 1;
  return m;
}

struct Rect {
  int x = 0, y = 0, w = 0, h = 0;  // image pixels, top-left origin
};

// Sets the GL viewport and scissor to an image rectangle (GL counts rows from the bottom).
void viewport(const Rect& r, int image_h) {
  glViewport(r.x, image_h - r.y - r.h, r.w, r.h);
  glScissor(r.x, image_h - r.y - r.h, r.w, r.h);
}

// Node indices 0, step, 2 step, ..., always ending at n - 1: at most about `max_count` of them.
std::vector<int> sample_indices(int n, int max_count) {
  const int step = std::max(1, (n - 1 + max_count - 1) / std::max(1, max_count - 1));
  std::vector<int> idx;
  for (int i = 0; i < n - 1; i += step) idx.push_back(i);
  idx.push_back(n - 1);
  return idx;
}

// 1-2-5 steps, rounded down: the exaggerations print as round numbers.
double round_down_125(double v) {
  if (!(v > 0) || !std::isfinite(v)) return 1.0;
  const double p = std::pow(10.0, std::floor(std::log10(v)));
  const double m = v / p;
  return (m >= 5 ? 5 : m >= 2 ? 2 : 1) * p;
}

double max_recess(const Slider& s) {
  double r = std::max(0.0, s.base_recess_m);
  for (const Rail& rail : s.rails) {
    if (rail.type == RailType::Step) r = std::max(r, rail.depth_m);
    else
      for (double d : rail.plane_depth_m) r = std::max(r, d);
  }
  r = std::max(r, s.taper_angle_rad * s.taper_length_m);
  return r;
}

std::string fmt(const char* f, double v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

const RGB kBlack{0, 0, 0}, kWhite{255, 255, 255};

}  // namespace

View parse_view(const std::string& name) {
  if (name == "pressure") return View::Pressure;
  if (name == "attitude") return View::Attitude;
  if (name == "both") return View::Both;
  throw InputError("", 0, "--view", "'" + name + "' is not one of pressure, attitude, both");
}

const char* view_name(View v) {
  return v == View::Pressure ? "pressure" : v == View::Attitude ? "attitude" : "both";
}

void check_renderable(const SnapshotFields& f, const std::string& label) {
  if (f.nx < 2 || f.ny < 2)
    throw InputError(label, 0, "fields", "empty field: " + std::to_string(f.nx) + " x " +
                                             std::to_string(f.ny) + " nodes (need at least 2 x 2)");
  const std::size_t n = static_cast<std::size_t>(f.nx) * f.ny;
  if (f.x_m.size() != static_cast<std::size_t>(f.nx) || f.y_m.size() != static_cast<std::size_t>(f.ny) ||
      f.pressure_ratio.size() != n || f.spacing_m.size() != n || f.contact_pressure_Pa.size() != n)
    throw InputError(label, 0, "fields", "field sizes disagree with the " + std::to_string(f.nx) +
                                             " x " + std::to_string(f.ny) + " grid (empty field?)");
  const std::pair<const char*, const std::vector<double>*> fields[] = {
      {"p/p_a", &f.pressure_ratio}, {"spacing_m", &f.spacing_m}, {"contact_pressure_Pa", &f.contact_pressure_Pa}};
  for (const auto& [name, v] : fields)
    for (std::size_t k = 0; k < n; ++k)
      if (!std::isfinite((*v)[k]))
        throw InputError(label, 0, name, fmt("%g", (*v)[k]) + " at node (i, j) = (" +
                                             std::to_string(k % f.nx) + ", " + std::to_string(k / f.nx) +
                                             "): cannot render a field with NaN or infinite values");
  for (double x : f.x_m)
    if (!std::isfinite(x)) throw InputError(label, 0, "x_m", "non-finite node coordinate");
  for (double y : f.y_m)
    if (!std::isfinite(y)) throw InputError(label, 0, "y_m", "non-finite node coordinate");
}

void RunScales::include(const SnapshotFrame& frame, const SnapshotFields& f, const Slider& s,
                        const std::string& label) {
  check_renderable(f, label);
  const auto [plo, phi] = std::minmax_element(f.pressure_ratio.begin(), f.pressure_ratio.end());
  if (frames == 0) pressure_lo = *plo, pressure_hi = *phi;
  pressure_lo = std::min(pressure_lo, *plo);
  pressure_hi = std::max(pressure_hi, *phi);
  for (double pc : f.contact_pressure_Pa) contact_hi_Pa = std::max(contact_hi_Pa, pc);
  for (double x : {0.0, s.length_m})
    for (double y : {0.0, s.width_m})
      plane_spacing_hi_m = std::max(plane_spacing_hi_m, frame.fly_height_te_m + frame.pitch_rad * (s.length_m - x) -
                                                            frame.roll_rad * (y - 0.5 * s.width_m));
  ++frames;
}

void FrameRenderer::exaggerations(const Slider& s, const RunScales& sc, double& spacing_x, double& relief_x) {
  spacing_x = sc.plane_spacing_hi_m > 0 ? round_down_125(0.12 * s.length_m / sc.plane_spacing_hi_m) : 1.0;
  const double r = max_recess(s);
  relief_x = r > 0 ? round_down_125(0.04 * s.length_m / r) : 1.0;
}

// ------------------------------------------------------------------------------ renderer

struct FrameRenderer::Impl {
  Slider slider;
  SliderShape shape;
  OsmesaContext ctx;
  // Recess at the nodes of the last grid seen (grids rarely change within a run).
  std::vector<double> cache_x, cache_y, recess;
  // Scratch arrays for the vertex buffers (reused between frames).
  std::vector<float> pos, nrm;
  std::vector<unsigned char> col;
  std::vector<unsigned> tri;
  // Text drawn on the read-back image: GL draws the scene, the bitmap font the words.
  struct Label {
    int x, y;
    std::string text;
    RGB colour;
  };
  std::vector<Label> pending_text;

  Impl(const Slider& s, int w, int h) : slider(s), shape(s), ctx(w, h) {}

  const std::vector<double>& recess_at_nodes(const SnapshotFields& f) {
    if (f.x_m != cache_x || f.y_m != cache_y) {
      cache_x = f.x_m, cache_y = f.y_m;
      recess.assign(static_cast<std::size_t>(f.nx) * f.ny, 0.0);
      SliderShape::RowScratch scratch;
      scratch.reserve(f.nx, shape.max_vertices());
      for (int j = 0; j < f.ny; ++j)
        shape.recess_row(f.y_m[j], f.x_m.data(), f.nx, &recess[f.index(0, j)], nullptr, scratch);
    }
    return recess;
  }

  void draw_arrays(GLenum mode, bool normals, bool colours_alpha = false) {
    glEnableClientState(GL_VERTEX_ARRAY);
    glVertexPointer(3, GL_FLOAT, 0, pos.data());
    if (normals) {
      glEnableClientState(GL_NORMAL_ARRAY);
      glNormalPointer(GL_FLOAT, 0, nrm.data());
    }
    glEnableClientState(GL_COLOR_ARRAY);
    glColorPointer(colours_alpha ? 4 : 3, GL_UNSIGNED_BYTE, 0, col.data());
    glDrawElements(mode, static_cast<GLsizei>(tri.size()), GL_UNSIGNED_INT, tri.data());
    glDisableClientState(GL_VERTEX_ARRAY);
    glDisableClientState(GL_NORMAL_ARRAY);
    glDisableClientState(GL_COLOR_ARRAY);
  }
  void clear_arrays() {
    pos.clear(), nrm.clear(), col.clear(), tri.clear();
  }
  void add_vertex(double x, double y, double z, RGB c) {
    pos.push_back(float(x)), pos.push_back(float(y)), pos.push_back(float(z));
    col.push_back(c.r), col.push_back(c.g), col.push_back(c.b);
  }

  PressureLayout pressure_panel(ImageRGB8& img, const Rect& r, const SnapshotFields& f,
                                const RunScales& sc, int fs);
  void attitude_panel(ImageRGB8& img, const Rect& r, const SnapshotFrame& fr, const SnapshotFields& f,
                      const RunScales& sc, int fs);
};

FrameRenderer::FrameRenderer(const Slider& slider, int width, int height)
    : impl_(std::make_unique<Impl>(slider, width, height)) {
  LIFTOFF_REQUIRE(slider.length_m > 0 && slider.width_m > 0, "slider size must be positive");
}
FrameRenderer::~FrameRenderer() = default;
int FrameRenderer::width() const { return impl_->ctx.width(); }
int FrameRenderer::height() const { return impl_->ctx.height(); }

// GL part of the pressure panel: the map drawn into the map rectangle. The annotations are
// added on the read-back image (pressure_annotate).
PressureLayout FrameRenderer::Impl::pressure_panel(ImageRGB8& img, const Rect& r, const SnapshotFields& f,
                                                   const RunScales& sc, int fs) {
  (void)img;
  const Slider& s = slider;
  PressureLayout L;
  const int th = text_height(fs);
  const bool titled = r.h >= 120;
  const int margin = std::max(2, r.w / 40);
  const int bar_w = std::max(4, r.w / 40);
  const int label_w = text_width("0.0000", fs) + 8;
  const int top = r.y + margin + (titled ? 2 * th + 8 : th / 2 + 2);
  const int bottom = r.y + r.h - margin - (titled ? th + 6 : th / 2 + 2);
  const int avail_w = r.w - 2 * margin - 2 * margin - bar_w - label_w;
  const int avail_h = bottom - top;
  int mw = std::max(2, avail_w), mh = static_cast<int>(std::lround(mw * s.width_m / s.length_m));
  if (mh > avail_h) mh = std::max(2, avail_h), mw = static_cast<int>(std::lround(mh * s.length_m / s.width_m));
  L.map_w = mw, L.map_h = mh;
  L.map_x = r.x + margin + (avail_w - mw) / 2;
  L.map_y = top + (avail_h - mh) / 2;
  L.bar_w = bar_w, L.bar_h = mh;
  L.bar_x = L.map_x + mw + 2 * margin;
  L.bar_y = L.map_y;
  L.map = ColorMap{sc.pressure_lo, sc.pressure_hi};

  const int H = ctx.height();
  viewport({L.map_x, L.map_y, L.map_w, L.map_h}, H);
  glMatrixMode(GL_PROJECTION);
  const Mat4 P = ortho(0.0, s.length_m, 0.0, s.width_m, -1.0, 1.0);
  glLoadMatrixd(P.data());
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  glDisable(GL_LIGHTING);
  glDisable(GL_DEPTH_TEST);
  glShadeModel(GL_SMOOTH);
  // The field on its own nodes (sub-sampled to about one node per pixel).
  const std::vector<int> ix = sample_indices(f.nx, std::max(2, mw + 1)), iy = sample_indices(f.ny, std::max(2, mh + 1));
  clear_arrays();
  for (int j : iy)
    for (int i : ix) add_vertex(f.x_m[i], f.y_m[j], 0.0, L.map(f.pressure_ratio[f.index(i, j)]));
  const unsigned nxs = static_cast<unsigned>(ix.size());
  for (unsigned b = 0; b + 1 < iy.size(); ++b)
    for (unsigned a = 0; a + 1 < nxs; ++a) {
      const unsigned v = b * nxs + a;
      tri.insert(tri.end(), {v, v + 1, v + nxs + 1, v, v + nxs + 1, v + nxs});
    }
  draw_arrays(GL_TRIANGLES, false);
  // Rail outlines.
  glLineWidth(static_cast<float>(fs));
  glColor3ub(255, 255, 255);
  for (const Rail& rail : s.rails) {
    glBegin(GL_LINE_LOOP);
    for (const Vec2& v : rail.vertices_m) glVertex2d(v.x, v.y);
    glEnd();
  }
  glLineWidth(1.0f);
  return L;
}

void pressure_annotate(ImageRGB8& img, const Rect& r, const PressureLayout& L, const Slider& s, int fs) {
  const int th = text_height(fs);
  const bool titled = r.h >= 120;
  // Frame around the map and the read/write element.
  draw_line(img, L.map_x - 1, L.map_y - 1, L.map_x + L.map_w, L.map_y - 1, kBlack);
  draw_line(img, L.map_x - 1, L.map_y + L.map_h, L.map_x + L.map_w, L.map_y + L.map_h, kBlack);
  draw_line(img, L.map_x - 1, L.map_y - 1, L.map_x - 1, L.map_y + L.map_h, kBlack);
  draw_line(img, L.map_x + L.map_w, L.map_y - 1, L.map_x + L.map_w, L.map_y + L.map_h, kBlack);
  if (!s.poi.empty()) {
    const int px = L.map_x + static_cast<int>(std::lround(s.poi[0].x_m / s.length_m * (L.map_w - 1)));
    const int py = L.map_y + L.map_h - 1 - static_cast<int>(std::lround(s.poi[0].y_m / s.width_m * (L.map_h - 1)));
    const int a = 2 * fs + 1;
    draw_line(img, px - a, py, px + a, py, kBlack);
    draw_line(img, px, py - a, px, py + a, kBlack);
  }
  std::vector<double> ticks;
  const int nt = std::clamp(L.bar_h / (th + 6), 2, 6);
  for (int k = 0; k < nt; ++k) ticks.push_back(L.map.value_at(double(k) / (nt - 1)));
  if (L.map.lo < 1.0 && L.map.hi > 1.0) ticks.push_back(1.0);  // ambient
  draw_colour_bar(img, L.bar_x, L.bar_y, L.bar_w, L.bar_h, L.map, "", 1.0, ticks, fs);
  if (titled) draw_text(img, L.bar_x, L.bar_y - 2 * th - 4, "p/p_a", kBlack, fs);
  if (titled) {
    draw_text(img, r.x + std::max(2, r.w / 40), r.y + 6, "air pressure p/p_a (rails outlined, + r/w element)", kBlack, fs);
    draw_text(img, L.map_x, L.map_y + L.map_h + 4, "leading edge", kBlack, fs);
    draw_text(img, L.map_x + L.map_w - text_width("trailing edge", fs), L.map_y + L.map_h + 4, "trailing edge", kBlack, fs);
  }
}

void FrameRenderer::Impl::attitude_panel(ImageRGB8& img, const Rect& r, const SnapshotFrame& fr,
                                         const SnapshotFields& f, const RunScales& sc, int fs) {
  const Slider& s = slider;
  const double L = s.length_m, W = s.width_m;
  double ex_s, ex_r;
  FrameRenderer::exaggerations(s, sc, ex_s, ex_r);
  const double thick = (s.thickness_m > 0 ? s.thickness_m : 0.2 * L) / L;
  const std::vector<double>& rec = recess_at_nodes(f);
  auto plane = [&](double x, double y) {
    return fr.fly_height_te_m + fr.pitch_rad * (L - x) - fr.roll_rad * (y - 0.5 * W);
  };
  // Scene units: slider lengths. z: exaggerated plane spacing plus exaggerated recess.
  auto zabs = [&](int i, int j) {
    return (ex_s * plane(f.x_m[i], f.y_m[j]) + ex_r * rec[f.index(i, j)]) / L;
  };
  auto ztop = [&](double x, double y) { return ex_s * plane(x, y) / L + thick; };

  // Camera: orthographic, from below the disk plane (the air-bearing surface faces the disk),
  // behind the trailing edge on the ID side; fitted to the run's largest extent so it stays put.
  const double el = -14.0 * M_PI / 180.0, az = -62.0 * M_PI / 180.0;
  const Vec3 cdir{std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
  const Vec3 fwd{-cdir.x, -cdir.y, -cdir.z};
  const Vec3 right = normalized(cross(fwd, {0, 0, 1}));
  const Vec3 up = cross(right, fwd);
  const double zmax = ex_s * sc.plane_spacing_hi_m / L + thick + 0.02;
  const double X0 = -0.25, X1 = 1.25, Y0 = -0.25, Y1 = W / L + 0.45;
  double rl = 1e300, rh = -1e300, ul = 1e300, uh = -1e300, dl = 1e300, dh = -1e300;
  // Fit the slider and the arrow (the disk plane may run out of the picture).
  for (double x : {-0.05, 1.05})
    for (double y : {-0.05, W / L + 0.32})
      for (double z : {-0.01, zmax}) {
        const Vec3 p{x, y, z};
        rl = std::min(rl, dot(p, right)), rh = std::max(rh, dot(p, right));
        ul = std::min(ul, dot(p, up)), uh = std::max(uh, dot(p, up));
        dl = std::min(dl, dot(p, fwd)), dh = std::max(dh, dot(p, fwd));
      }
  const int H = ctx.height();
  const int th = text_height(fs);
  const bool titled = r.h >= 120;
  Rect vp{r.x + 4, r.y + (titled ? 2 * th + 10 : 2), r.w - 8, r.h - (titled ? 4 * th + 20 : 4)};
  vp.w = std::max(2, vp.w), vp.h = std::max(2, vp.h);
  const double ppu = 0.96 * std::min(vp.w / (rh - rl), vp.h / (uh - ul));  // pixels per unit
  const double rc = 0.5 * (rl + rh), uc = 0.5 * (ul + uh);
  const double hw = 0.5 * vp.w / ppu, hh = 0.5 * vp.h / ppu;
  const Mat4 P = ortho(rc - hw, rc + hw, uc - hh, uc + hh, dl - 1.0, dh + 1.0);
  Mat4 V{};  // rows: right, up, -forward (eye looks down -z)
  V[0] = right.x, V[4] = right.y, V[8] = right.z;
  V[1] = up.x, V[5] = up.y, V[9] = up.z;
  V[2] = -fwd.x, V[6] = -fwd.y, V[10] = -fwd.z;
  V[15] = 1;
  auto to_pixel = [&](Vec3 p, int& px, int& py) {
    const double a = dot(p, right), b = dot(p, up);
    px = vp.x + static_cast<int>(std::lround((a - (rc - hw)) * ppu));
    py = vp.y + vp.h - static_cast<int>(std::lround((b - (uc - hh)) * ppu));
  };

  viewport(vp, H);
  glClearColor(0.93f, 0.94f, 0.96f, 1.0f);
  glEnable(GL_SCISSOR_TEST);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glMatrixMode(GL_PROJECTION);
  glLoadMatrixd(P.data());
  glMatrixMode(GL_MODELVIEW);
  glLoadMatrixd(V.data());
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glShadeModel(GL_SMOOTH);
  glEnable(GL_LIGHTING);
  glEnable(GL_LIGHT0);
  glEnable(GL_NORMALIZE);
  glEnable(GL_COLOR_MATERIAL);
  glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);
  const GLfloat light_dir[4] = {0.35f, -0.55f, -1.0f, 0.0f};  // from below, ID side, trailing edge
  const GLfloat ambient[4] = {0.38f, 0.38f, 0.38f, 1.0f}, diffuse[4] = {0.72f, 0.72f, 0.72f, 1.0f};
  glLightfv(GL_LIGHT0, GL_POSITION, light_dir);
  glLightfv(GL_LIGHT0, GL_AMBIENT, ambient);
  glLightfv(GL_LIGHT0, GL_DIFFUSE, diffuse);

  // ---- air-bearing surface: relief shaded, contact highlighted
  const std::vector<int> ix = sample_indices(f.nx, 200), iy = sample_indices(f.ny, 200);
  const double rmax = std::max(1e-12, max_recess(s));
  clear_arrays();
  for (int j : iy)
    for (int i : ix) {
      const std::size_t k = f.index(i, j);
      const double t = std::clamp(rec[k] / rmax, 0.0, 1.0);
      RGB c{static_cast<std::uint8_t>(205 - 110 * t), static_cast<std::uint8_t>(210 - 110 * t),
            static_cast<std::uint8_t>(222 - 95 * t)};
      const double pc = f.contact_pressure_Pa[k];
      if (pc > 0 && sc.contact_hi_Pa > 0) {
        const double u = std::sqrt(std::clamp(pc / sc.contact_hi_Pa, 0.0, 1.0));
        c = RGB{static_cast<std::uint8_t>(255 - 35 * u), static_cast<std::uint8_t>(190 - 190 * u), 0};
      }
      add_vertex(f.x_m[i] / L, f.y_m[j] / L, zabs(i, j), c);
    }
  const int nxs = static_cast<int>(ix.size()), nys = static_cast<int>(iy.size());
  nrm.resize(pos.size());
  for (int b = 0; b < nys; ++b)
    for (int a = 0; a < nxs; ++a) {
      const int a0 = std::max(0, a - 1), a1 = std::min(nxs - 1, a + 1);
      const int b0 = std::max(0, b - 1), b1 = std::min(nys - 1, b + 1);
      auto P3 = [&](int aa, int bb) {
        const std::size_t v = 3 * (static_cast<std::size_t>(bb) * nxs + aa);
        return Vec3{pos[v], pos[v + 1], pos[v + 2]};
      };
      const Vec3 n = normalized(cross(sub(P3(a1, b), P3(a0, b)), sub(P3(a, b1), P3(a, b0))));
      const std::size_t v = 3 * (static_cast<std::size_t>(b) * nxs + a);
      nrm[v] = float(-n.x), nrm[v + 1] = float(-n.y), nrm[v + 2] = float(-n.z);  // facing the disk
    }
  for (int b = 0; b + 1 < nys; ++b)
    for (int a = 0; a + 1 < nxs; ++a) {
      const unsigned v = static_cast<unsigned>(b * nxs + a), n1 = static_cast<unsigned>(nxs);
      tri.insert(tri.end(), {v, v + 1, v + n1 + 1, v, v + n1 + 1, v + n1});
    }
  draw_arrays(GL_TRIANGLES, true);

  // ---- body: side walls from the ABS edge up to the back, and the back face
  const RGB body{150, 156, 170};
  glColor3ub(body.r, body.g, body.b);
  auto wall = [&](int count, auto point_at, Vec3 normal) {
    glNormal3d(normal.x, normal.y, normal.z);
    glBegin(GL_QUAD_STRIP);
    for (int k = 0; k < count; ++k) {
      int i, j;
      point_at(k, i, j);
      glVertex3d(f.x_m[i] / L, f.y_m[j] / L, zabs(i, j));
      glVertex3d(f.x_m[i] / L, f.y_m[j] / L, ztop(f.x_m[i], f.y_m[j]));
    }
    glEnd();
  };
  wall(nxs, [&](int k, int& i, int& j) { i = ix[k], j = 0; }, {0, -1, 0});
  wall(nxs, [&](int k, int& i, int& j) { i = ix[k], j = f.ny - 1; }, {0, 1, 0});
  wall(nys, [&](int k, int& i, int& j) { i = 0, j = iy[k]; }, {-1, 0, 0});
  wall(nys, [&](int k, int& i, int& j) { i = f.nx - 1, j = iy[k]; }, {1, 0, 0});
  glNormal3d(0, 0, 1);
  glBegin(GL_QUADS);
  glVertex3d(0, 0, ztop(0, 0));
  glVertex3d(1, 0, ztop(L, 0));
  glVertex3d(1, W / L, ztop(L, W));
  glVertex3d(0, W / L, ztop(0, W));
  glEnd();
  glDisable(GL_LIGHTING);

  // ---- disk plane (translucent: we look at the slider through it), contact footprints, arrow
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glDepthMask(GL_FALSE);
  glColor4ub(110, 130, 165, 80);
  glBegin(GL_QUADS);
  glVertex3d(X0, Y0, 0), glVertex3d(X1, Y0, 0), glVertex3d(X1, Y1, 0), glVertex3d(X0, Y1, 0);
  glEnd();
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
  // Disk-plane grid lines every 0.25 slider lengths (motion reads against them).
  glColor3ub(95, 110, 140);
  glBegin(GL_LINES);
  for (double x = X0; x <= X1 + 1e-9; x += 0.25) glVertex3d(x, Y0, -1e-3), glVertex3d(x, Y1, -1e-3);
  for (double y = Y0; y <= Y1 + 1e-9; y += 0.25) glVertex3d(X0, y, -1e-3), glVertex3d(X1, y, -1e-3);
  glEnd();
  if (sc.contact_hi_Pa > 0) {
    glColor3ub(215, 0, 0);
    glBegin(GL_QUADS);
    for (int b = 0; b + 1 < nys; ++b)
      for (int a = 0; a + 1 < nxs; ++a) {
        const int i = ix[a], j = iy[b], i1 = ix[a + 1], j1 = iy[b + 1];
        if (f.contact_pressure_Pa[f.index(i, j)] <= 0) continue;
        glVertex3d(f.x_m[i] / L, f.y_m[j] / L, -2e-3), glVertex3d(f.x_m[i1] / L, f.y_m[j] / L, -2e-3);
        glVertex3d(f.x_m[i1] / L, f.y_m[j1] / L, -2e-3), glVertex3d(f.x_m[i] / L, f.y_m[j1] / L, -2e-3);
      }
    glEnd();
  }
  // The disk surface moves from the leading edge to the trailing edge (+x) under the slider.
  const double ay = W / L + 0.22, aw = 0.035;  // beyond the OD side: clear of the slider
  glColor3ub(25, 55, 150);
  glBegin(GL_TRIANGLES);
  glVertex3d(0.05, ay - aw, -3e-3), glVertex3d(0.8, ay - aw, -3e-3), glVertex3d(0.8, ay + aw, -3e-3);
  glVertex3d(0.05, ay - aw, -3e-3), glVertex3d(0.8, ay + aw, -3e-3), glVertex3d(0.05, ay + aw, -3e-3);
  glVertex3d(0.8, ay - 2.5 * aw, -3e-3), glVertex3d(1.0, ay, -3e-3), glVertex3d(0.8, ay + 2.5 * aw, -3e-3);
  glEnd();
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_SCISSOR_TEST);

  // Annotations are drawn after read-back; remember where.
  int lx, ly;
  to_pixel({0.05, ay - 2 * aw, -3e-3}, lx, ly);
  pending_text.push_back({lx, ly + 4, "disk motion",
                          RGB{25, 55, 150}});
  to_pixel({0.0, 0.5 * W / L, zabs(0, f.ny / 2)}, lx, ly);
  pending_text.push_back({lx - text_width("le", fs) - 4, ly, "le", kBlack});
  to_pixel({1.0, 0.5 * W / L, zabs(f.nx - 1, f.ny / 2)}, lx, ly);
  pending_text.push_back({lx + 4, ly, "te", kBlack});
  if (titled) {
    pending_text.push_back({r.x + std::max(2, r.w / 40), r.y + 6, "slider attitude, seen from below the disk", kBlack});
    char buf[160];
    std::snprintf(buf, sizeof buf, "vertical exaggeration: spacing x%g, abs relief x%g", ex_s, ex_r);
    pending_text.push_back({r.x + std::max(2, r.w / 40), r.y + r.h - 2 * th - 10, buf, kBlack});
    pending_text.push_back({r.x + std::max(2, r.w / 40), r.y + r.h - th - 4,
                            sc.contact_hi_Pa > 0 ? "contact: orange to red (sqrt scale), footprint red" : "no contact in this run",
                            kBlack});
  }
  (void)img;
}

ImageRGB8 FrameRenderer::render(View view, const SnapshotFrame& fr, const SnapshotFields& f,
                                const RunScales& sc) {
  check_renderable(f, "");
  Impl& m = *impl_;
  const Slider& s = m.slider;
  const double tol = 1e-6 * s.length_m;
  if (std::fabs(f.x_m.front()) > tol || std::fabs(f.x_m.back() - s.length_m) > tol ||
      std::fabs(f.y_m.front()) > tol || std::fabs(f.y_m.back() - s.width_m) > tol)
    throw InputError("", 0, "x_m, y_m",
                     "the snapshot grid spans " + fmt("%.6g", f.x_m.back() * 1e3) + " x " +
                         fmt("%.6g", f.y_m.back() * 1e3) + " mm but the slider is " +
                         fmt("%.6g", s.length_m * 1e3) + " x " + fmt("%.6g", s.width_m * 1e3) + " mm");
  m.ctx.make_current();
  const int W = m.ctx.width(), H = m.ctx.height();
  const int fs = std::max(1, std::min(W / 640, H / 360));
  const bool overlay = W >= 320 && H >= 200;
  const int line_h = text_height(fs) + 6;
  const int band = overlay ? 2 * line_h + 8 : 0;
  glDisable(GL_SCISSOR_TEST);
  glViewport(0, 0, W, H);
  glClearColor(1.0f, 1.0f, 1.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  m.pending_text.clear();
  const Rect full{0, band, W, H - band};
  const Rect left{0, band, W / 2, H - band}, right{W / 2, band, W - W / 2, H - band};
  Rect prect;
  bool have_pressure = false;
  if (view == View::Pressure) {
    ImageRGB8 dummy;
    pressure_layout_ = m.pressure_panel(dummy, full, f, sc, fs);
    prect = full, have_pressure = true;
  } else if (view == View::Attitude) {
    ImageRGB8 dummy;
    m.attitude_panel(dummy, full, fr, f, sc, fs);
  } else {
    ImageRGB8 dummy;
    pressure_layout_ = m.pressure_panel(dummy, left, f, sc, fs);
    prect = left, have_pressure = true;
    m.attitude_panel(dummy, right, fr, f, sc, fs);
  }
  ImageRGB8 img = m.ctx.read_rgb();
  if (have_pressure) pressure_annotate(img, prect, pressure_layout_, s, fs);
  for (const Impl::Label& l : m.pending_text) draw_text(img, l.x, l.y, l.text, l.colour, fs);
  if (view == View::Both) draw_line(img, W / 2, band, W / 2, H - 1, RGB{160, 160, 160});
  if (overlay) {
    char l1[256], l2[256];
    std::snprintf(l1, sizeof l1, "t = %.3f ms    disk %.0f rpm, %.2f m/s    contact force %.4g mN    air force %.4g mN",
                  fr.time_s * 1e3, fr.disk_rpm, fr.disk_speed_m_per_s, fr.contact_force_N * 1e3,
                  fr.air_force_N * 1e3);
    std::snprintf(l2, sizeof l2, "te fly height %.2f nm    r/w spacing %.2f nm    pitch %.2f urad    roll %.3f urad",
                  fr.fly_height_te_m * 1e9, fr.fly_height_rw_m * 1e9, fr.pitch_rad * 1e6, fr.roll_rad * 1e6);
    const int x0 = std::max(4, W / 80);
    draw_text(img, x0, 4, l1, kBlack, fs);
    draw_text(img, x0, 4 + line_h, l2, kBlack, fs);
    draw_line(img, 0, band - 2, W - 1, band - 2, RGB{160, 160, 160});
  }
  return img;
}

}  // namespace liftoff::render
