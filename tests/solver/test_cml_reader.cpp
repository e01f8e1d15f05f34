// CML Air rail.dat/run.dat reader: the two shared samples parse to the numbers written in them,
// standard air matches independent values, CML's rules (grid rounding, hm floor, sorting, slip
// and contact model mapping) hold, CRLF/Latin-1 variants parse identically, and CML -> TOML ->
// case equals CML -> case field by field.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "solver/case_internal.hpp"
#include "solver/case_io.hpp"
#include "solver/error.hpp"
#include "tests/solver/case_compare.hpp"
#include "tests/test_util.hpp"

namespace {

using namespace liftoff;

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
/// Relative closeness.
void expect_rel(double got, double want, double rel, const char* what) {
  EXPECT_LE(std::fabs(got - want), rel * std::fabs(want))
      << what << ": got " << got << ", want " << want;
}
/// `got` rounded to `digits` significant digits is `want` (which has that many digits).
void expect_digits(double got, double want, int digits, const char* what) {
  char a[40], b[40];
  std::snprintf(a, sizeof a, "%.*e", digits - 1, got);
  std::snprintf(b, sizeof b, "%.*e", digits - 1, want);
  EXPECT_STREQ(a, b) << what << ": got " << got;
}
double m(const char* s) { return std::strtod(s, nullptr); }  // the double the file's text denotes
constexpr double kG = 9.80665;
constexpr double kDeg = 3.14159265358979323846 / 180.0;

std::string replace_line(const std::string& text, int line, const std::string& with) {
  std::istringstream in(text);
  std::string l, out;
  for (int k = 1; std::getline(in, l); ++k) out += (k == line ? with : l) + "\n";
  return out;
}

void pico_sample_numbers() {
  LIFTOFF_REQUIRE_SHARED(run, "reference/cml-samples/pico/run.dat");
  LIFTOFF_REQUIRE_SHARED(rail, "reference/cml-samples/pico/rail.dat");
  const Case c = read_cml(run, rail);
  const Slider& s = c.slider;
  EXPECT_EQ(s.length_m, m("8.5000E-004"));
  EXPECT_EQ(s.width_m, m("7.0000E-004"));
  EXPECT_EQ(s.thickness_m, m("2.3000E-004"));
  ASSERT_EQ(s.rails.size(), 8u);
  ASSERT_EQ(s.walls.size(), 4u);
  // rail 1: 40 vertices, wall 3 on every edge, depth 100 nm
  ASSERT_EQ(s.rails[0].vertices_m.size(), 40u);
  EXPECT_EQ(s.rails[0].type, RailType::Step);
  EXPECT_EQ(s.rails[0].depth_m, m("1.0000E-007"));
  EXPECT_EQ(s.rails[0].vertices_m[0].y, m("3.5000E-005"));
  EXPECT_EQ(s.rails[0].vertices_m[6].x, m("8.3790E-004"));
  EXPECT_EQ(s.rails[0].vertices_m[6].y, m("3.2900E-005"));
  EXPECT_EQ(s.rails[0].vertices_m[39].y, m("6.6500E-004"));
  EXPECT_EQ(s.rails[0].edge_wall, std::vector<int>(40, 3));
  // rail 2: 9 vertices, walls 0 4 0 4 4 4 4 4 4, depth 0
  EXPECT_EQ(s.rails[1].edge_wall, (std::vector<int>{0, 4, 0, 4, 4, 4, 4, 4, 4}));
  EXPECT_EQ(s.rails[1].vertices_m[3].x, m("2.1300E-004"));
  EXPECT_EQ(s.rails[1].depth_m, 0.0);
  // rail 5: 16 vertices, wall 1 except edge 8
  ASSERT_EQ(s.rails[4].vertices_m.size(), 16u);
  EXPECT_EQ(s.rails[4].edge_wall[7], 0);
  EXPECT_EQ(s.rails[4].edge_wall[8], 1);
  EXPECT_EQ(s.rails[3].depth_m, m("2.0000E-008"));
  // wall profiles
  EXPECT_EQ(s.walls[0].distance_m,
            (std::vector<double>{0.0, m("2.0E-6"), m("5.0E-6"), m("7.5E-6"), m("1.0E-5")}));
  EXPECT_EQ(s.walls[0].depth_m.back(), m("2.0000E-008"));
  ASSERT_EQ(s.walls[2].distance_m.size(), 9u);
  EXPECT_EQ(s.walls[2].distance_m[8], m("4.4000E-005"));
  EXPECT_EQ(s.walls[2].depth_m[1], m("6.2000E-007"));
  EXPECT_EQ(s.walls[3].depth_m[6], m("1.0000E-007"));
  EXPECT_EQ(s.base_recess_m, m("1.6000E-006"));
  EXPECT_EQ(s.taper_length_m, 0.0);
  EXPECT_EQ(s.crown_m, m("1.5000E-008"));
  EXPECT_EQ(s.camber_m, m("5.0000E-009"));
  EXPECT_EQ(s.twist_m, 0.0);
  ASSERT_EQ(s.poi.size(), 4u);
  EXPECT_EQ(s.poi[0].x_m, m("8.3000E-004"));
  EXPECT_EQ(s.poi[3].x_m, m("7.0000E-004"));
  EXPECT_EQ(s.poi[3].y_m, m("4.0000E-005"));
  // run.dat
  EXPECT_TRUE(c.numerics.compute_stiffness);
  EXPECT_EQ(c.cml.isolv, 1);
  EXPECT_EQ(c.numerics.grid.adapt, 1);
  EXPECT_EQ(c.cml.isave, 1);
  EXPECT_EQ(c.initial.fly_height_m, m("5.0E-9"));
  EXPECT_EQ(c.reference_height_m, m("5.0E-9"));
  EXPECT_EQ(c.initial.pitch_rad, m("1.0E-4"));
  EXPECT_EQ(c.disk.radius_m, std::vector<double>{m("2.7E-2")});
  ASSERT_EQ(c.disk.skew_rad.size(), 1u);
  expect_rel(c.disk.skew_rad[0], 5.5 * kDeg, 1e-15, "skew");
  EXPECT_EQ(c.disk.rpm, std::vector<double>{1e4});
  EXPECT_EQ(c.air.altitude_m, std::vector<double>{0.0});
  expect_rel(c.suspension.preload_N, 8e-4 * kG, 1e-15, "preload");
  EXPECT_EQ(c.suspension.load_x_m, 0.5 * m("8.5E-4") + m("6.3E-5"));
  EXPECT_EQ(c.suspension.load_y_m, 0.5 * m("7.0E-4"));
  EXPECT_EQ(c.suspension.pitch_torque_Nm, m("3.2E-7"));  // 0.32 uN m
  EXPECT_FALSE(c.suspension.use_stiffness);
  EXPECT_EQ(c.suspension.pitch_stiffness_Nm_per_rad, m("1.745E-5"));
  EXPECT_EQ(c.numerics.equilibrium_tolerance, 1e-4);
  EXPECT_EQ(c.numerics.grid.nx, 193);
  EXPECT_EQ(c.numerics.grid.ny, 193);
  EXPECT_EQ(c.cml.nx_rounded, 193);
  EXPECT_TRUE(c.numerics.grid.x_sections.empty());
  EXPECT_EQ(c.numerics.grid.difmax_x, 100.0);
  EXPECT_EQ(c.numerics.grid.decay_x, 50.0);
  EXPECT_EQ(c.numerics.grid.difmax_y, 40.0);
  EXPECT_EQ(c.numerics.grid.adapt_mode_x, 1);
  EXPECT_TRUE(c.numerics.grid.x_regions.empty());
  EXPECT_EQ(c.numerics.scheme, DiffScheme::PowerLaw);
  EXPECT_EQ(c.air.slip, SlipModel::FukuiKaneko);
  EXPECT_EQ(c.numerics.reynolds_tolerance, 1e-7);
  EXPECT_EQ(c.numerics.multigrid_levels, 4);
  EXPECT_EQ(c.contact.model, ContactModel::None);
  EXPECT_EQ(c.contact.sigma_m, m("3.0E-10"));
  EXPECT_EQ(c.contact.density_per_m2, 1e12);
  EXPECT_EQ(c.contact.hamaker_A, m("1.0E-19"));
  EXPECT_EQ(c.contact.hamaker_B, m("1.0E-76"));
  EXPECT_EQ(c.contact.asperity_radius_m, m("1.0E-8"));
  EXPECT_EQ(c.contact.elastic_modulus_Pa, 1e10);
  EXPECT_EQ(c.contact.yield_strength_Pa, 1e12);
  EXPECT_EQ(c.contact.friction_coefficient, 0.3);
  EXPECT_EQ(c.contact.poisson_ratio, 0.3);
  EXPECT_FALSE(c.contact.intermolecular);
  EXPECT_EQ(c.cml.humidity_percent, 50.0);
  EXPECT_EQ(c.air.temperature_C, 25.0);
  // use_standard_air = 1 overrides the file's 1.0135e5 Pa / 55.3 nm / 1.806e-5 Pa s
  EXPECT_TRUE(c.air.standard_air);
  expect_digits(c.air.ambient_pressure_Pa, 101325.0, 6, "p0");
  expect_digits(c.air.mean_free_path_m, 68.63e-9, 4, "lambda");
  expect_digits(c.air.viscosity_Pa_s, 1.8372e-5, 5, "mu");
}

void femto23_sample_numbers() {
  LIFTOFF_REQUIRE_SHARED(run, "reference/cml-samples/femto23/run.dat");
  LIFTOFF_REQUIRE_SHARED(rail, "reference/cml-samples/femto23/rail.dat");
  const Case c = read_cml(run, rail);
  const Slider& s = c.slider;
  EXPECT_EQ(s.length_m, m("8.4350E-004"));
  ASSERT_EQ(s.rails.size(), 23u);
  ASSERT_EQ(s.walls.size(), 28u);
  // rail 1 is a planar ("istep 0") rail with depths at its first three vertices
  EXPECT_EQ(s.rails[0].type, RailType::Plane);
  EXPECT_EQ(s.rails[0].plane_depth_m[0], m("1.5240E-006"));
  EXPECT_EQ(s.rails[0].plane_depth_m[2], m("2.5400E-005"));
  EXPECT_EQ(s.rails[0].vertices_m[0].x, m("1.0000E-007"));
  EXPECT_EQ(s.rails[0].vertices_m[2].y, m("7.0100E-004"));
  EXPECT_TRUE(s.rails[0].edge_wall.empty());  // all edges sharp
  EXPECT_EQ(s.rails[2].vertices_m.size(), 14u);
  EXPECT_EQ(s.rails[2].edge_wall[0], 2);
  EXPECT_EQ(s.rails[2].edge_wall[5], 6);
  EXPECT_EQ(s.rails[22].edge_wall, (std::vector<int>{28, 0, 28, 0}));
  EXPECT_EQ(s.rails[22].depth_m, m("1.3510E-006"));
  const int counts[28] = {2, 3, 5, 3, 2, 2, 2, 3, 3, 2, 2, 2, 2, 5,
                          2, 2, 2, 2, 5, 5, 5, 5, 2, 2, 2, 2, 2, 2};
  for (int w = 0; w < 28; ++w)
    EXPECT_EQ(s.walls[w].distance_m.size(), static_cast<size_t>(counts[w])) << "wall " << w + 1;
  EXPECT_EQ(s.walls[0].distance_m[1], m("1.4665E-009"));
  EXPECT_EQ(s.walls[0].depth_m[1], m("2.5400E-009"));
  EXPECT_EQ(s.walls[27].distance_m[1], m("9.9720E-008"));
  EXPECT_EQ(s.walls[27].depth_m[0], m("1.2497E-006"));
  EXPECT_EQ(s.base_recess_m, m("1.6510E-006"));
  EXPECT_EQ(s.crown_m, 0.0);
  EXPECT_EQ(s.poi[2].x_m, m("8.3500E-004"));
  EXPECT_EQ(c.initial.fly_height_m, m("9.0E-9"));
  EXPECT_EQ(c.reference_height_m, m("9.0E-9"));
  EXPECT_EQ(c.initial.pitch_rad, m("4.5E-5"));
  expect_rel(c.disk.skew_rad[0], 0.943 * kDeg, 1e-15, "skew");
  EXPECT_EQ(c.disk.rpm[0], 5400.0);
  expect_rel(c.suspension.preload_N, 3.7e-3 * kG, 1e-15, "preload");
  EXPECT_EQ(c.suspension.load_x_m, 0.5 * m("8.435E-4"));
  EXPECT_EQ(c.suspension.pitch_torque_Nm, m("6.5E-7"));
  EXPECT_EQ(c.numerics.equilibrium_tolerance, 5e-4);
  EXPECT_FALSE(c.numerics.compute_stiffness);
  EXPECT_EQ(c.numerics.grid.nx, 401);
  EXPECT_EQ(c.cml.ny_rounded, 401);
  ASSERT_EQ(c.numerics.grid.x_regions.size(), 1u);
  EXPECT_EQ(c.numerics.grid.x_regions[0].lower_m, m("0.000785"));
  EXPECT_EQ(c.numerics.grid.x_regions[0].upper_m, m("0.0008435"));
  EXPECT_EQ(c.numerics.grid.x_regions[0].amount, 6.0);
  ASSERT_EQ(c.numerics.grid.y_regions.size(), 1u);
  EXPECT_EQ(c.numerics.grid.y_regions[0].amount, 5.0);
  EXPECT_EQ(c.numerics.grid.difmax_x, 60.0);
  EXPECT_EQ(c.numerics.grid.decay_y, 20.0);
  EXPECT_EQ(c.numerics.reynolds_tolerance, 1e-8);
  EXPECT_EQ(c.contact.sigma_m, m("5.0E-10"));
  EXPECT_EQ(c.contact.density_per_m2, 5e15);
  EXPECT_EQ(c.contact.elastic_modulus_Pa, m("1.1159E+011"));
  EXPECT_EQ(c.contact.asperity_radius_m, m("2.0E-8"));
  EXPECT_FALSE(c.contact.intermolecular);
  expect_digits(c.air.mean_free_path_m, 68.63e-9, 4, "lambda");
}

/// Standard air against values computed here from the 1976 standard atmosphere table.
void standard_air_independent_values() {
  Air a;
  a.temperature_C = 25.0;
  apply_standard_air(a, 0.0);
  expect_rel(a.ambient_pressure_Pa, 101325.0, 1e-12, "p(0 m)");
  // lambda = k T / (sqrt 2 pi d^2 p), mu = B T^1.5 / (T + S), computed independently
  const double T = 298.15;
  expect_rel(a.viscosity_Pa_s, 1.458e-6 * std::pow(T, 1.5) / (T + 110.4), 1e-14, "mu(25 C)");
  expect_rel(a.mean_free_path_m,
             8.314 * T / (std::sqrt(2.0) * M_PI * 3.65e-10 * 3.65e-10 * 6.02214076e23 * 101325.0),
             1e-9, "lambda(25 C)");
  apply_standard_air(a, 1000.0);
  expect_rel(a.ambient_pressure_Pa, 89874.6, 2e-5, "p(1000 m), 1976 table");
  apply_standard_air(a, 5000.0);
  expect_rel(a.ambient_pressure_Pa, 54019.9, 2e-5, "p(5000 m), 1976 table");
  expect_rel(a.mean_free_path_m,
             8.314 * T / (std::sqrt(2.0) * M_PI * 3.65e-10 * 3.65e-10 * 6.02214076e23 * 54019.9),
             5e-5, "lambda scales as 1/p");
}

Case own_cml() {
  return read_cml(test::source_path("examples/own-cml/run.dat"),
                  test::source_path("examples/own-cml/rail.dat"));
}

void own_example_cml_and_toml_agree() {
  const Case a = own_cml();
  const Case b = read_case_toml(test::source_path("examples/own-taper-flat.toml"));
  test::CompareOptions o;
  o.names = false;  // the TOML names its rails; CML has no names
  o.cml = false;    // the hand-written TOML has no [cml] section
  EXPECT_EQ(test::case_differences(a, b, o), "");
  EXPECT_TRUE(a.cml.present);
  EXPECT_FALSE(b.cml.present);
  // the design as specified
  EXPECT_EQ(a.slider.rails.size(), 4u);
  EXPECT_EQ(a.slider.rails[0].type, RailType::Plane);
  EXPECT_EQ(b.slider.rails[3].name, "centre-pad");
  EXPECT_EQ(b.slider.poi[0].name, "read-write");
  EXPECT_FALSE(a.air.standard_air);  // use_standard_air = 0: the file's air values
  EXPECT_EQ(a.air.mean_free_path_m, m("6.35E-8"));
  EXPECT_EQ(a.air.viscosity_Pa_s, m("1.806E-5"));
  EXPECT_EQ(a.contact.model, ContactModel::ChangEtsionBogy);
  // two x sections: CML's nxt = 97 is node index 96; the last ends at the trailing edge
  ASSERT_EQ(a.numerics.grid.x_sections.size(), 2u);
  EXPECT_EQ(a.numerics.grid.x_sections[0].end_index, 96);
  EXPECT_EQ(a.numerics.grid.x_sections[1].end_index, 128);
  EXPECT_EQ(a.numerics.grid.x_sections[1].end_m, a.slider.length_m);
  EXPECT_EQ(a.numerics.grid.x_sections[1].ratio, 0.98);
}

/// CML -> TOML -> case equals CML -> case, every field, bit for bit.
void cml_toml_cml_lossless(const std::string& run, const std::string& rail) {
  const Case a = read_cml(run, rail);
  const std::string toml = write_case_toml(a);
  const Case b = parse_case_toml(toml, "converted.toml");
  EXPECT_EQ(test::case_differences(a, b), "");
  const std::string again = write_case_toml(b);
  EXPECT_EQ(again.substr(again.find("\nname")), toml.substr(toml.find("\nname")));
}
void pico_lossless() {
  LIFTOFF_REQUIRE_SHARED(run, "reference/cml-samples/pico/run.dat");
  LIFTOFF_REQUIRE_SHARED(rail, "reference/cml-samples/pico/rail.dat");
  cml_toml_cml_lossless(run, rail);
}
void femto23_lossless() {
  LIFTOFF_REQUIRE_SHARED(run, "reference/cml-samples/femto23/run.dat");
  LIFTOFF_REQUIRE_SHARED(rail, "reference/cml-samples/femto23/rail.dat");
  cml_toml_cml_lossless(run, rail);
}
void own_lossless() {
  cml_toml_cml_lossless(test::source_path("examples/own-cml/run.dat"),
                        test::source_path("examples/own-cml/rail.dat"));
}

/// The comparison used above does see a one-ulp change of any double it checks.
void comparison_detects_changes() {
  const Case a = own_cml();
  Case b = a;
  b.slider.rails[2].vertices_m[1].y = std::nextafter(b.slider.rails[2].vertices_m[1].y, 1.0);
  EXPECT_NE(test::case_differences(a, b).find("slider.rail2.v1.y"), std::string::npos);
  b = a;
  b.contact.friction_coefficient = std::nextafter(0.3, 1.0);
  EXPECT_NE(test::case_differences(a, b), "");
  b = a;
  b.cml.iwscale = 7;
  EXPECT_NE(test::case_differences(a, b), "");
}

std::string crlf(const std::string& s) {
  std::string out;
  for (char ch : s) {
    if (ch == '\n') out += '\r';
    out += ch;
  }
  return out;
}
/// Latin-1 bytes in every skipped header text (values and the optional section's name lines,
/// which are read, are untouched).
std::string latin1_headers(const std::string& s, bool run) {
  std::istringstream in(s);
  std::string l, out;
  bool optional_section = false;
  for (int k = 1; std::getline(in, l); ++k) {
    bool header = run ? (!optional_section &&
                         l.find_first_of("abcdfghijklmnopqrstuvwxyz*") != std::string::npos &&
                         l.find("E+") == std::string::npos && l.find("E-") == std::string::npos &&
                         l.find("e-") == std::string::npos && l.find("e+") == std::string::npos)
                      : k <= 2;
    if (l.find("dditional") != std::string::npos) optional_section = true;
    out += l +
           (header ? std::string(" \xB5m \xE9t\xE9 \xB0"
                                 "C \xB1")
                   : std::string()) +
           "\n";
  }
  return out;
}

void variants_parse_identically(const std::string& dir) {
  const std::string run = slurp(dir + "/run.dat"), rail = slurp(dir + "/rail.dat");
  const Case a = parse_cml(run, "run.dat", rail, "rail.dat");
  const Case b = parse_cml(crlf(run), "run.dat", crlf(rail), "rail.dat");
  EXPECT_EQ(test::case_differences(a, b), "") << "CRLF";
  const std::string run1 = latin1_headers(run, true), rail1 = latin1_headers(rail, false);
  ASSERT_NE(run1, run);
  const Case c = parse_cml(run1, "run.dat", rail1, "rail.dat");
  EXPECT_EQ(test::case_differences(a, c), "") << "Latin-1";
  const Case d = parse_cml(crlf(run1), "run.dat", crlf(rail1), "rail.dat");
  EXPECT_EQ(test::case_differences(a, d), "") << "CRLF + Latin-1";
}
void pico_variants() {
  LIFTOFF_REQUIRE_SHARED(dir, "reference/cml-samples/pico");
  variants_parse_identically(dir);
}
void femto23_variants() {
  LIFTOFF_REQUIRE_SHARED(dir, "reference/cml-samples/femto23");
  variants_parse_identically(dir);
}

int line_of(const std::string& text, const std::string& needle) {
  size_t pos = text.find(needle);
  if (pos == std::string::npos) return -1;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + pos, '\n'));
}

/// nx/ny: liftoff keeps the requested size, CML's 16k+1 rounding (33..993) is recorded.
void grid_rounding_rule() {
  const std::string run = slurp(test::source_path("examples/own-cml/run.dat"));
  const std::string rail = slurp(test::source_path("examples/own-cml/rail.dat"));
  const int line = line_of(run, " 129     129");
  ASSERT_GT(line, 0);
  struct Want {
    int n, rounded;
  };
  for (Want w : {Want{100, 97}, Want{129, 129}, Want{136, 129}, Want{137, 145}, Want{20, 33},
                 Want{2000, 993}, Want{993, 993}}) {
    // an x section ending at node 97 needs nx > 97; use y for the sizes below that
    const std::string r = replace_line(run, line, " 129 " + std::to_string(w.n));
    const Case c = parse_cml(r, "run.dat", rail, "rail.dat");
    EXPECT_EQ(c.numerics.grid.ny, w.n);
    EXPECT_EQ(c.cml.ny_rounded, w.rounded) << "ny = " << w.n;
    // independent statement of the rule: the largest 16k+1 <= n + 8, clamped to 33..993
    int k = 0;
    while (16 * (k + 1) + 1 <= w.n + 8) ++k;
    EXPECT_EQ(c.cml.ny_rounded, std::min(993, std::max(33, 16 * k + 1))) << "ny = " << w.n;
  }
}

/// hm below 5 nm: the normalisation height is 5 nm, the start height stays as given.
void reference_height_floor() {
  std::string run = slurp(test::source_path("examples/own-cml/run.dat"));
  const std::string rail = slurp(test::source_path("examples/own-cml/rail.dat"));
  const int line = line_of(run, "1.2000E-008    1.5000E-004");
  run = replace_line(run, line, "3.0E-9  1.5000E-004    0.0000E+000");
  const Case c = parse_cml(run, "run.dat", rail, "rail.dat");
  EXPECT_EQ(c.initial.fly_height_m, 3e-9);
  EXPECT_EQ(c.reference_height_m, 5e-9);
  EXPECT_EQ(own_cml().reference_height_m, m("1.2E-8"));
}

/// Runs ordered as CML orders them: by radius with sort = 1, else by |skew|; rpm ascending.
void run_ordering() {
  std::string run = slurp(test::source_path("examples/own-cml/run.dat"));
  const std::string rail = slurp(test::source_path("examples/own-cml/rail.dat"));
  run = replace_line(run, line_of(run, " 2             1"), " 3 2 1 1");
  run = replace_line(run, line_of(run, "   2.0000E-002    4.0000E-002"), "3.0e-2 2.0e-2 4.0e-2");
  run = replace_line(run, line_of(run, "  -5.0000E+000    1.0000E+001"), "-12.0 -5.0 10.0");
  run = replace_line(run, line_of(run, "   7.2000E+003"), "7200 5400");
  Case c = parse_cml(run, "run.dat", rail, "rail.dat");
  EXPECT_EQ(c.disk.radius_m, (std::vector<double>{2e-2, 3e-2, 4e-2}));
  expect_rel(c.disk.skew_rad[0], -5.0 * kDeg, 1e-15, "skew follows its radius");
  expect_rel(c.disk.skew_rad[1], -12.0 * kDeg, 1e-15, "skew follows its radius");
  EXPECT_EQ(c.disk.rpm, (std::vector<double>{5400, 7200}));
  run = replace_line(run, line_of(run, " 3 2 1 1"), " 3 2 1 0");
  c = parse_cml(run, "run.dat", rail, "rail.dat");
  EXPECT_EQ(c.disk.radius_m, (std::vector<double>{2e-2, 4e-2, 3e-2}));  // |skew| 5, 10, 12
}

/// imdoel -> slip model; icmodel and use_imf -> contact and intermolecular flags.
void model_mapping() {
  const std::string run0 = slurp(test::source_path("examples/own-cml/run.dat"));
  const std::string rail = slurp(test::source_path("examples/own-cml/rail.dat"));
  const int rl = line_of(run0, " 2              3             1.0000E-007");
  struct S {
    int imdoel;
    SlipModel m;
    double beta, gamma;
  };
  for (S s :
       {S{0, SlipModel::Continuum, 6, 6}, S{1, SlipModel::FirstOrder, 6, 6},
        S{2, SlipModel::SecondOrder, 6, 6}, S{5, SlipModel::FukuiKaneko, 6, 6},
        S{6, SlipModel::UserPolynomial, 6, 12}, S{8, SlipModel::UserPolynomial, 2.5, 0.5},
        S{11, SlipModel::UserPolynomial, 4, 0}, S{15, SlipModel::UserPolynomial, 6, 8.0 / 3.0},
        S{22, SlipModel::UserPolynomial, 4, 3}}) {
    const std::string r =
        replace_line(run0, rl, " 1 " + std::to_string(s.imdoel) + " 1e-7 2.5 0.5 1.0 4");
    const Case c = parse_cml(r, "run.dat", rail, "rail.dat");
    EXPECT_EQ(c.air.slip, s.m) << "imdoel " << s.imdoel;
    EXPECT_EQ(c.numerics.scheme, DiffScheme::Hybrid);
    if (s.m == SlipModel::UserPolynomial) {
      EXPECT_EQ(c.air.user_beta, s.beta) << "imdoel " << s.imdoel;
      EXPECT_EQ(c.air.user_gamma, s.gamma) << "imdoel " << s.imdoel;
    }
  }
  const int cl = line_of(run0, " 2             1.0000E-009");
  Case c =
      parse_cml(replace_line(run0, cl, " 3 1e-9 5e14 1e-19 2e-76"), "run.dat", rail, "rail.dat");
  EXPECT_EQ(c.contact.model, ContactModel::None);
  EXPECT_TRUE(c.contact.intermolecular);
  EXPECT_EQ(c.contact.hamaker_B, 2e-76);
  c = parse_cml(replace_line(run0, cl, " 1 1e-9 5e14 1e-19 2e-76"), "run.dat", rail, "rail.dat");
  EXPECT_EQ(c.contact.model, ContactModel::GreenwoodWilliamson);
  EXPECT_FALSE(c.contact.intermolecular);
  // use_imf = 1 with contact on: intermolecular on and B set to 0 (CML's rule)
  std::string r = replace_line(run0, cl, " 2 1e-9 5e14 1e-19 2e-76");
  r = replace_line(r, line_of(r, "  0              0              0"), "  0 1 0");
  c = parse_cml(r, "run.dat", rail, "rail.dat");
  EXPECT_TRUE(c.contact.intermolecular);
  EXPECT_EQ(c.contact.hamaker_B, 0.0);
  EXPECT_EQ(c.contact.hamaker_A, 1e-19);
}

/// A rail.dat on its own fills only the slider.
void rail_alone() {
  Slider s;
  read_cml_rail(test::source_path("examples/own-cml/rail.dat"), s);
  EXPECT_EQ(s.length_m, m("1.25E-3"));
  EXPECT_EQ(s.rails.size(), 4u);
  EXPECT_EQ(s.walls[2].distance_m[0], -2e-6);
  EXPECT_EQ(s.taper_angle_rad, 8e-3);
  EXPECT_EQ(s.twist_m, 1e-9);
}

/// Fortran list-directed details: values may continue on the next record, commas separate,
/// r*v repeats, what is left of a record is dropped.
void list_directed_records() {
  std::string rail = slurp(test::source_path("examples/own-cml/rail.dat"));
  const std::string base = rail;
  // the size record split over two lines with a comma
  rail = replace_line(rail, 3, "1.2500E-03,\n 1.0000E-03, 3.0000E-04   extra words are dropped");
  // "3*0.0" for the three plane depths is not used (they differ); repeat in the POI y record
  Slider a, b;
  parse_cml_rail(base, "rail.dat", a);
  parse_cml_rail(rail, "rail.dat", b);
  Case ca, cb;
  ca.slider = a;
  cb.slider = b;
  EXPECT_EQ(test::case_differences(ca, cb), "");
  std::string rep = replace_line(base, line_of(base, " 5.0000E-04  5.0000E-04  1.5000E-04"),
                                 " 2*5.0E-4 1.5000E-04  8.5000E-04");
  Slider c;
  parse_cml_rail(rep, "rail.dat", c);
  EXPECT_EQ(c.poi[1].y_m, 5e-4);
  EXPECT_EQ(c.poi[3].y_m, 8.5e-4);
}

}  // namespace

TEST(CmlReader, PicoSampleNumbers) { pico_sample_numbers(); }
TEST(CmlReader, Femto23SampleNumbers) { femto23_sample_numbers(); }
TEST(CmlReader, StandardAirIndependentValues) { standard_air_independent_values(); }
TEST(CmlReader, OwnExampleCmlAndTomlAgree) { own_example_cml_and_toml_agree(); }
TEST(CmlReader, PicoCmlTomlLossless) { pico_lossless(); }
TEST(CmlReader, Femto23CmlTomlLossless) { femto23_lossless(); }
TEST(CmlReader, OwnCmlTomlLossless) { own_lossless(); }
TEST(CmlReader, ComparisonDetectsChanges) { comparison_detects_changes(); }
TEST(CmlReader, PicoCrlfLatin1Identical) { pico_variants(); }
TEST(CmlReader, Femto23CrlfLatin1Identical) { femto23_variants(); }
TEST(CmlReader, GridRoundingRule) { grid_rounding_rule(); }
TEST(CmlReader, ReferenceHeightFloor) { reference_height_floor(); }
TEST(CmlReader, RunOrdering) { run_ordering(); }
TEST(CmlReader, ModelMapping) { model_mapping(); }
TEST(CmlReader, RailAlone) { rail_alone(); }
TEST(CmlReader, ListDirectedRecords) { list_directed_records(); }
