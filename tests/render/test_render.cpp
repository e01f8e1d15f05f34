// OSMesa renderer (render/scene.hpp): stored reference images, colour-map ends read back from
// the pixels, refusal of NaN and empty fields, byte-identical repeated renders. Without OSMesa
// every test here reports a skip with the reason.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <unistd.h>

#include "render/png.hpp"
#include "render/synthetic_run.hpp"
#include "solver/case_io.hpp"
#include "solver/error.hpp"
#include "solver/snapshot.hpp"
#include "tests/test_util.hpp"
#if LIFTOFF_HAVE_RENDER
#include "render/scene.hpp"
#endif

namespace liftoff::render {
namespace {

#if LIFTOFF_HAVE_RENDER
#define LIFTOFF_REQUIRE_RENDER() (void)0
#else
#define LIFTOFF_REQUIRE_RENDER() \
  GTEST_SKIP() << "built without OSMesa (LIFTOFF_HAVE_RENDER=OFF): install libosmesa6-dev and reconfigure"
#endif

[[maybe_unused]] std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("liftoff_test_render_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

[[maybe_unused]] Case nutcracker() { return load_case(test::source_path("examples/nutcracker.toml")); }

#if LIFTOFF_HAVE_RENDER

// Mean absolute difference per channel, in 8-bit units.
double mean_abs_diff(const ImageRGB8& a, const ImageRGB8& b) {
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  if (a.rgb.size() != b.rgb.size()) return 255.0;
  double s = 0;
  for (std::size_t k = 0; k < a.rgb.size(); ++k) s += std::abs(int(a.rgb[k]) - int(b.rgb[k]));
  return s / a.rgb.size();
}

// The known field of the reference images: the synthetic run at 60 % of its duration (the bump
// on the side rails, contact at the trailing edge) on a 65 x 53 grid.
void known_frame(const Case& c, SnapshotFrame& fr, SnapshotFields& f, RunScales& sc) {
  synthetic_frame(c, 65, 53, 0.012, 0.02, fr, f);
  SnapshotFrame fr0;
  SnapshotFields f0;
  synthetic_frame(c, 65, 53, 0.0, 0.02, fr0, f0);  // the run's start widens the scales
  sc.include(fr0, f0, c.slider);
  sc.include(fr, f, c.slider);
}

// A look change is caught: the 96 x 64 render of the known field must match the stored image
// within a mean absolute difference of 2/255 per channel (llvmpipe versions may move a few
// edge pixels; a changed colour map, layout or camera moves far more). Set
// LIFTOFF_UPDATE_RENDER_REFERENCE=1 to rewrite the references (then inspect and commit them).
void reference_image(View view, const std::string& name) {
  const Case c = nutcracker();
  SnapshotFrame fr;
  SnapshotFields f;
  RunScales sc;
  known_frame(c, fr, f, sc);
  FrameRenderer r(c.slider, 96, 64);
  const ImageRGB8 img = r.render(view, fr, f, sc);
  const std::string ref = test::source_path("tests/data/" + name);
  if (std::getenv("LIFTOFF_UPDATE_RENDER_REFERENCE")) {
    write_png(ref, img);
    GTEST_SKIP() << "wrote reference " << ref;
  }
  ASSERT_TRUE(std::filesystem::exists(ref)) << ref;
  const ImageRGB8 want = read_png(ref);
  const double d = mean_abs_diff(img, want);
  EXPECT_LT(d, 2.0) << "mean |difference| " << d << " / 255 against " << ref;
  // The tolerance is meaningful: a field shifted by one tenth of the scale is rejected.
  SnapshotFields g = f;
  for (double& p : g.pressure_ratio) p += 0.1 * (sc.pressure_hi - sc.pressure_lo);
  if (view != View::Attitude) {
    const double d2 = mean_abs_diff(r.render(view, fr, g, sc), want);
    EXPECT_GT(d2, 2.0) << "a shifted field would pass the tolerance";
  }
}

// A simple slider: 2 x 1.6 mm with one small rail in the middle (its outline stays away from
// the plateaus read back below).
Slider plain_slider() {
  Slider s;
  s.length_m = 2e-3, s.width_m = 1.6e-3, s.thickness_m = 0.43e-3;
  s.base_recess_m = 2e-6;
  Rail r;
  r.name = "pad";
  r.vertices_m = {{0.9e-3, 0.7e-3}, {1.1e-3, 0.7e-3}, {1.1e-3, 0.9e-3}, {0.9e-3, 0.9e-3}};
  s.rails.push_back(r);
  return s;
}

SnapshotFields ramp_field(const Slider& s, int nx, int ny, double lo, double hi) {
  SnapshotFields f;
  f.resize(nx, ny);
  for (int i = 0; i < nx; ++i) f.x_m[i] = s.length_m * i / (nx - 1);
  for (int j = 0; j < ny; ++j) f.y_m[j] = s.width_m * j / (ny - 1);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double u = std::clamp((i / double(nx - 1) - 0.3) / 0.4, 0.0, 1.0);  // plateaus
      f.pressure_ratio[f.index(i, j)] = lo + (hi - lo) * u;
      f.spacing_m[f.index(i, j)] = 20e-9;
    }
  return f;
}

void colour_map_ends() {
  const Slider s = plain_slider();
  const double lo = 0.62, hi = 3.7;
  const SnapshotFields f = ramp_field(s, 41, 33, lo, hi);
  SnapshotFrame fr;
  fr.fly_height_te_m = 20e-9, fr.pitch_rad = 1e-4;
  RunScales sc;
  sc.include(fr, f, s);
  EXPECT_EQ(sc.pressure_lo, lo);
  EXPECT_EQ(sc.pressure_hi, hi);
  FrameRenderer r(s, 240, 160);
  const ImageRGB8 img = r.render(View::Pressure, fr, f, sc);
  const PressureLayout& L = r.pressure_layout();
  ASSERT_GT(L.map_w, 20);
  ASSERT_GT(L.bar_h, 20);
  const std::uint8_t* bar_top = img.at(L.bar_x + L.bar_w / 2, L.bar_y);
  const std::uint8_t* bar_bottom = img.at(L.bar_x + L.bar_w / 2, L.bar_y + L.bar_h - 1);
  const RGB v0 = viridis(0.0), v1 = viridis(1.0);
  EXPECT_EQ(bar_bottom[0], v0.r);
  EXPECT_EQ(bar_bottom[1], v0.g);
  EXPECT_EQ(bar_bottom[2], v0.b);
  EXPECT_EQ(bar_top[0], v1.r);
  EXPECT_EQ(bar_top[1], v1.g);
  EXPECT_EQ(bar_top[2], v1.b);
  // The field's minimum plateau (x < 0.3 L) and maximum plateau (x > 0.7 L), read back from the
  // rendered map, have the colours at the ends of the bar (within 1 of 255: GL rounding).
  const int ym = L.map_y + L.map_h / 4;
  for (double fx : {0.05, 0.15, 0.25}) {
    const std::uint8_t* p = img.at(L.map_x + int(fx * L.map_w), ym);
    for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(p[ch], bar_bottom[ch], 1) << "x/L " << fx << " channel " << ch;
  }
  for (double fx : {0.75, 0.85, 0.95}) {
    const std::uint8_t* p = img.at(L.map_x + int(fx * L.map_w), ym);
    for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(p[ch], bar_top[ch], 1) << "x/L " << fx << " channel " << ch;
  }
  // Mid-ramp (x = L/2, the field's mid value) is the bar's middle colour, not an end.
  const std::uint8_t* mid = img.at(L.map_x + L.map_w / 2, ym);
  const RGB vm = viridis(0.5);
  EXPECT_NEAR(mid[0], vm.r, 6);
  EXPECT_NEAR(mid[1], vm.g, 6);
  EXPECT_NEAR(mid[2], vm.b, 6);
}

void expect_refused(const SnapshotFields& f, const std::string& what) {
  const Slider s = plain_slider();
  SnapshotFrame fr;
  RunScales sc;
  try {
    sc.include(fr, f, s, "frame.lfs");
    ADD_FAILURE() << "RunScales accepted a field that should be refused (" << what << ")";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "frame.lfs");
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
  FrameRenderer r(s, 64, 48);
  RunScales ok;
  ok.pressure_lo = 0.5, ok.pressure_hi = 2.0;
  EXPECT_THROW(r.render(View::Both, fr, f, ok), InputError);
}

void nan_and_empty_refused() {
  const Slider s = plain_slider();
  SnapshotFields f = ramp_field(s, 9, 7, 1.0, 2.0);
  f.pressure_ratio[f.index(3, 2)] = std::numeric_limits<double>::quiet_NaN();
  expect_refused(f, "(i, j) = (3, 2)");
  expect_refused(f, "NaN");
  f = ramp_field(s, 9, 7, 1.0, 2.0);
  f.contact_pressure_Pa[f.index(8, 6)] = std::numeric_limits<double>::infinity();
  expect_refused(f, "contact_pressure_Pa");
  expect_refused(SnapshotFields{}, "empty field");
  SnapshotFields g = ramp_field(s, 9, 7, 1.0, 2.0);
  g.spacing_m.clear();
  expect_refused(g, "sizes disagree");
}

void deterministic_bytes() {
  const Case c = nutcracker();
  SnapshotFrame fr;
  SnapshotFields f;
  RunScales sc;
  known_frame(c, fr, f, sc);
  FrameRenderer a(c.slider, 320, 200), b(c.slider, 320, 200);
  const ImageRGB8 i1 = a.render(View::Both, fr, f, sc);
  const ImageRGB8 i2 = a.render(View::Both, fr, f, sc);  // same context again
  const ImageRGB8 i3 = b.render(View::Both, fr, f, sc);  // a fresh context
  EXPECT_TRUE(i1.rgb == i2.rgb);
  EXPECT_TRUE(i1.rgb == i3.rgb);
  const std::string p1 = temp_path("a.png"), p2 = temp_path("b.png");
  write_png(p1, i1);
  write_png(p2, i3);
  std::ifstream s1(p1, std::ios::binary), s2(p2, std::ios::binary);
  const std::string b1((std::istreambuf_iterator<char>(s1)), {}), b2((std::istreambuf_iterator<char>(s2)), {});
  EXPECT_GT(b1.size(), 1000u);
  EXPECT_EQ(b1, b2);
  std::filesystem::remove(p1);
  std::filesystem::remove(p2);
}

// Contact is highlighted: red/orange pixels appear in the attitude view only when the field has
// contact pressure, and the disk-motion arrow (dark blue) is drawn.
void contact_highlighted() {
  const Case c = nutcracker();
  SnapshotFrame fr;
  SnapshotFields f;
  RunScales sc;
  known_frame(c, fr, f, sc);
  ASSERT_GT(sc.contact_hi_Pa, 0.0);
  FrameRenderer r(c.slider, 320, 200);
  auto count = [](const ImageRGB8& img, auto pred) {
    int n = 0;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) n += pred(img.at(x, y));
    return n;
  };
  auto red = [](const std::uint8_t* p) { return p[0] > 180 && p[1] < 150 && p[2] < 80; };
  auto blue = [](const std::uint8_t* p) { return p[0] < 60 && p[1] < 90 && p[2] > 120; };
  const ImageRGB8 with = r.render(View::Attitude, fr, f, sc);
  SnapshotFields g = f;
  std::fill(g.contact_pressure_Pa.begin(), g.contact_pressure_Pa.end(), 0.0);
  RunScales none = sc;
  none.contact_hi_Pa = 0.0;
  const ImageRGB8 without = r.render(View::Attitude, fr, g, none);
  EXPECT_GT(count(with, red), 5);
  EXPECT_EQ(count(without, red), 0);
  EXPECT_GT(count(with, blue), 30);
}

#endif  // LIFTOFF_HAVE_RENDER

}  // namespace

#if LIFTOFF_HAVE_RENDER
TEST(Render, ReferencePressure96x64) { reference_image(View::Pressure, "render_pressure_96x64.png"); }
TEST(Render, ReferenceAttitude96x64) { reference_image(View::Attitude, "render_attitude_96x64.png"); }
TEST(Render, ColourMapEndsReadBack) { colour_map_ends(); }
TEST(Render, NanAndEmptyRefused) { nan_and_empty_refused(); }
TEST(Render, DeterministicBytes) { deterministic_bytes(); }
TEST(Render, ContactHighlighted) { contact_highlighted(); }
#else
TEST(Render, ReferencePressure96x64) { LIFTOFF_REQUIRE_RENDER(); }
TEST(Render, ReferenceAttitude96x64) { LIFTOFF_REQUIRE_RENDER(); }
TEST(Render, ColourMapEndsReadBack) { LIFTOFF_REQUIRE_RENDER(); }
TEST(Render, NanAndEmptyRefused) { LIFTOFF_REQUIRE_RENDER(); }
TEST(Render, DeterministicBytes) { LIFTOFF_REQUIRE_RENDER(); }
TEST(Render, ContactHighlighted) { LIFTOFF_REQUIRE_RENDER(); }
#endif

}  // namespace liftoff::render
