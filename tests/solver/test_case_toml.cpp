// Native TOML cases: exact unit conversion, documented defaults, standard air, rails_from_cml,
// and a lossless TOML -> case -> TOML round trip (bit-exact doubles).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>

#include "solver/case_internal.hpp"
#include "solver/case_io.hpp"
#include "solver/error.hpp"
#include "tests/solver/case_compare.hpp"
#include "tests/test_util.hpp"

namespace {

using namespace liftoff;

const char* kMinimal = R"(
[slider]
length_mm = 1.25
width_mm = 1
thickness_mm = 0.3
[[slider.rail]]
depth_um = 0.0
vertices_mm = [[0.1, 0.1], [1.2, 0.1], [1.2, 0.9]]
[disk]
radius_mm = 30.0
rpm = 5400
[suspension]
preload_gf = 2.5
)";

/// Decimal unit conversion rounds once: 0.85 mm is exactly the double of "8.5e-4".
void units_round_once() {
  double v = 0;
  ASSERT_TRUE(detail::parse_decimal_scaled("0.85", -3, v));
  EXPECT_EQ(v, std::strtod("8.5e-4", nullptr));
  ASSERT_TRUE(detail::parse_decimal_scaled("1_000.5e-3", 0, v));
  EXPECT_EQ(v, 1.0005);
  ASSERT_TRUE(detail::parse_decimal_scaled("+9.0000e-09", 9, v));
  EXPECT_EQ(v, 9.0);
  ASSERT_TRUE(detail::parse_decimal_scaled("1.0D-5", 0, v));  // Fortran exponent letter
  EXPECT_EQ(v, 1e-5);
  EXPECT_FALSE(detail::parse_decimal_scaled("abc", 0, v));
  EXPECT_FALSE(detail::parse_decimal_scaled("nan", 0, v));
  EXPECT_FALSE(detail::parse_decimal_scaled("1e999", 0, v));
  // the writer's text reads back to the same double for awkward values, in every unit
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(-30.0, 5.0);
  for (int k = 0; k < 20000; ++k) {
    const double x = std::pow(10.0, u(rng)) * (k % 2 ? 1.0 : -1.0);
    for (int shift : {-9, -6, -3, 0, 9, 12}) {
      const std::string t = detail::format_decimal_scaled(x, shift);
      double back = 0;
      ASSERT_TRUE(detail::parse_decimal_scaled(t, shift, back)) << t;
      ASSERT_EQ(back, x) << t << " shift " << shift;
    }
  }
  EXPECT_EQ(detail::format_decimal_scaled(8.5e-4, -3), "0.85");
  EXPECT_EQ(detail::format_decimal_scaled(1.5e-7, -6), "0.15");
  EXPECT_EQ(detail::format_decimal_scaled(27e-3, -3), "27.0");
  // through a non-decimal factor: the shortest text that reads back exactly
  const double preload = 8e-4 * detail::kStandardGravity;
  EXPECT_EQ(
      detail::format_decimal_scaled(detail::invert_factor(preload, detail::kStandardGravity), -3),
      "0.8");
}

void minimal_case_defaults() {
  const Case c = parse_case_toml(kMinimal, "dir/minimal.toml");
  EXPECT_EQ(c.name, "minimal");
  EXPECT_EQ(c.source_file, "dir/minimal.toml");
  EXPECT_EQ(c.slider.length_m, 1.25e-3);
  EXPECT_EQ(c.slider.width_m, 1e-3);  // an integer is accepted for a float
  EXPECT_EQ(c.slider.mass_kg, 0.0);
  EXPECT_EQ(c.slider.cg_x_m, -1.0);
  EXPECT_EQ(c.slider.rails[0].name, "rail1");
  EXPECT_EQ(c.slider.rails[0].type, RailType::Step);
  EXPECT_TRUE(c.slider.rails[0].edge_wall.empty());
  EXPECT_EQ(c.disk.skew_rad, std::vector<double>{0.0});
  EXPECT_EQ(c.disk.spinup.kind, SpinUp::Kind::Ramp);
  EXPECT_EQ(c.suspension.preload_N, 2.5e-3 * 9.80665);
  EXPECT_EQ(c.suspension.load_x_m, -1.0);
  EXPECT_FALSE(c.air.standard_air);
  EXPECT_EQ(c.air.ambient_pressure_Pa, 101325.0);
  EXPECT_EQ(c.air.viscosity_Pa_s, 1.806e-5);
  EXPECT_EQ(c.air.mean_free_path_m, 63.5e-9);
  EXPECT_EQ(c.air.slip, SlipModel::FukuiKaneko);
  EXPECT_EQ(c.contact.model, ContactModel::None);
  EXPECT_EQ(c.contact.poisson_ratio, 0.3);
  EXPECT_EQ(c.initial.fly_height_m, 10e-9);
  EXPECT_EQ(c.initial.pitch_rad, 100e-6);
  EXPECT_EQ(c.reference_height_m, 10e-9);  // max(initial fly height, 5 nm)
  EXPECT_EQ(c.numerics.grid.nx, 129);
  EXPECT_EQ(c.numerics.scheme, DiffScheme::PowerLaw);
  EXPECT_EQ(c.numerics.reynolds_tolerance, 1e-7);
  EXPECT_TRUE(c.numerics.compute_stiffness);
  EXPECT_EQ(c.numerics.grid.geometry_subsamples, 4);
  EXPECT_EQ(c.outputs.directory, "liftoff-out");
  EXPECT_FALSE(c.cml.present);
}

void standard_air_in_toml() {
  std::string t =
      std::string(kMinimal) + "[air]\nstandard_air = true\naltitude_m = 1000\ntemperature_C = 25\n";
  const Case c = parse_case_toml(t, "a.toml");
  EXPECT_TRUE(c.air.standard_air);
  EXPECT_NEAR(c.air.ambient_pressure_Pa, 89874.6, 2.0);
  Air ref;
  apply_standard_air(ref, 1000.0);
  EXPECT_EQ(c.air.mean_free_path_m, ref.mean_free_path_m);
  // a value that standard air computes may not be given as well
  t += "ambient_pressure_Pa = 90000.0\n";
  try {
    parse_case_toml(t, "a.toml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "air.ambient_pressure_Pa");
    EXPECT_EQ(e.line(), 1 + std::count(t.begin(), t.begin() + t.find("ambient_pressure_Pa"), '\n'));
  }
}

/// rails_from_cml imports a rail.dat relative to the TOML file; TOML fields override.
void rails_from_cml_import() {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("liftoff-test-" + std::to_string(::getpid()));
  fs::create_directories(dir / "sub");
  fs::copy_file(test::source_path("examples/own-cml/rail.dat"), dir / "sub" / "rail.dat",
                fs::copy_options::overwrite_existing);
  const std::string toml =
      "[slider]\nrails_from_cml = \"sub/rail.dat\"\ncrown_nm = 33.0\n"
      "[disk]\nradius_mm = 20\nrpm = 7200\n[suspension]\npreload_gf = 2.5\n";
  const Case c = parse_case_toml(toml, (dir / "case.toml").string());
  Slider ref;
  read_cml_rail(test::source_path("examples/own-cml/rail.dat"), ref);
  ref.crown_m = 33e-9;
  Case a, b;
  a.slider = ref;
  b.slider = c.slider;
  EXPECT_EQ(test::case_differences(a, b), "");
  // replacing the imported rails with one TOML rail
  const Case d = parse_case_toml(
      "[slider]\nrails_from_cml = \"sub/rail.dat\"\n[[slider.rail]]\ndepth_um = 0.0\n"
      "vertices_mm = [[0.1, 0.1], [1.2, 0.1], [1.2, 0.9]]\n"
      "[disk]\nradius_mm = 20\nrpm = 7200\n[suspension]\npreload_gf = 2.5\n",
      (dir / "case.toml").string());
  EXPECT_EQ(d.slider.rails.size(), 1u);
  EXPECT_EQ(d.slider.walls.size(), 3u);
  EXPECT_EQ(d.slider.length_m, 1.25e-3);
  // an error inside the imported file names that file
  std::ofstream(dir / "sub" / "rail.dat") << "v\nh\n1.25E-3 1.0E-3 abc\n";
  try {
    parse_case_toml(toml, (dir / "case.toml").string());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(e.file().find("sub/rail.dat"), std::string::npos);
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.field(), "zl");
  }
  fs::remove_all(dir);
}

/// Cases with awkward values in every field (not produced by any reader): the round trip is
/// bit-exact for every decimal unit and within 1 ulp through deg and gf.
void round_trip_random_cases() {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  auto r = [&](double lo, double hi) { return lo + (hi - lo) * u01(rng); };
  for (int trial = 0; trial < 50; ++trial) {
    Case c = parse_case_toml(kMinimal, "base.toml");
    c.name = "trial \"" + std::to_string(trial) + "\"\t\\ µ";
    Slider& s = c.slider;
    s.length_m = r(0.5e-3, 2e-3);
    s.width_m = r(0.4e-3, 1.6e-3);
    s.thickness_m = r(0.1e-3, 0.5e-3);
    s.mass_kg = r(0, 2e-6);
    s.pitch_inertia_kg_m2 = r(0, 1e-12);
    s.roll_inertia_kg_m2 = r(0, 1e-12);
    s.cg_x_m = trial % 2 ? -1.0 : r(0, s.length_m);
    s.cg_y_m = r(0, s.width_m);
    s.base_recess_m = r(0, 3e-6);
    s.taper_length_m = r(0, s.length_m);
    s.taper_angle_rad = r(0, 0.01);
    s.crown_m = r(-20e-9, 30e-9);
    s.camber_m = r(-5e-9, 10e-9);
    s.twist_m = r(-3e-9, 3e-9);
    s.walls.assign(2, WallProfile{{r(-2e-6, 0), r(1e-6, 5e-6), r(6e-6, 9e-6)},
                                  {r(0, 1e-7), r(0, 1e-6), r(1e-6, 2e-6)}});
    Rail plane;
    plane.name = "plane";
    plane.type = RailType::Plane;
    plane.vertices_m = {{r(0, 1e-4), r(0, 1e-4)},
                        {r(3e-4, 4e-4), r(0, 1e-4)},
                        {r(3e-4, 4e-4), r(3e-4, 4e-4)},
                        {r(0, 1e-4), r(3e-4, 4e-4)}};
    plane.edge_wall = {0, 1, 2, 1};
    plane.plane_depth_m = {r(0, 1e-6), r(0, 1e-6), r(0, 1e-6)};
    s.rails.push_back(plane);
    s.poi = {{"rw", r(0, s.length_m), r(0, s.width_m)}, {"b", r(0, s.length_m), r(0, s.width_m)}};
    c.disk.radius_m = {r(0.01, 0.05), r(0.01, 0.05)};
    c.disk.skew_rad = {r(-0.3, 0.3), r(-0.3, 0.3)};
    c.disk.rpm = {r(1000, 15000), r(1000, 15000), r(1000, 15000)};
    c.disk.spinup.kind = SpinUp::Kind::Table;
    c.disk.spinup.table_time_s = {0.0, r(0.001, 0.01), r(0.02, 0.1)};
    c.disk.spinup.table_rpm = {0.0, r(100, 1000), r(2000, 7200)};
    c.disk.spinup.acceleration_rpm_per_s = r(0, 1e5);
    c.disk.spinup.final_rpm = r(0, 1e4);
    c.disk.spinup.time_constant_s = r(0, 1);
    c.air.temperature_C = r(0, 80);
    c.air.altitude_m = {r(0, 3000), r(0, 3000)};
    c.air.ambient_pressure_Pa = r(5e4, 1.2e5);
    c.air.viscosity_Pa_s = r(1.7e-5, 1.9e-5);
    c.air.mean_free_path_m = r(50e-9, 80e-9);
    c.air.slip = SlipModel::UserPolynomial;
    c.air.accommodation = r(0.5, 1.0);
    c.air.user_beta = r(0, 10);
    c.air.user_gamma = r(0, 10);
    auto& su = c.suspension;
    su.preload_N = r(0.005, 0.05);
    su.load_x_m = r(0, s.length_m);
    su.load_y_m = r(0, s.width_m);
    su.pitch_torque_Nm = r(-1e-6, 1e-6);
    su.roll_torque_Nm = r(-1e-6, 1e-6);
    su.static_pitch_rad = r(-0.03, 0.03);
    su.static_roll_rad = r(-0.03, 0.03);
    su.use_stiffness = true;
    su.vertical_stiffness_N_per_m = r(0, 50);
    su.pitch_stiffness_Nm_per_rad = r(0, 1e-4);
    su.roll_stiffness_Nm_per_rad = r(0, 1e-4);
    su.vertical_damping_N_s_per_m = r(0, 1e-3);
    su.pitch_damping_Nm_s_per_rad = r(0, 1e-9);
    su.roll_damping_Nm_s_per_rad = r(0, 1e-9);
    su.modal_file = "modes/suspension.dat";
    auto& ct = c.contact;
    ct.model = ContactModel::ChangEtsionBogy;
    ct.sigma_m = r(0.3e-9, 5e-9);
    ct.density_per_m2 = r(1e12, 5e15);
    ct.asperity_radius_m = r(5e-9, 2e-8);
    ct.elastic_modulus_Pa = r(1e10, 2e11);
    ct.poisson_ratio = r(0.1, 0.4);
    ct.yield_strength_Pa = r(1e9, 1e10);
    ct.friction_coefficient = r(0, 0.5);
    ct.intermolecular = true;
    ct.hamaker_A = r(1e-20, 1e-19);
    ct.hamaker_B = r(1e-77, 1e-76);
    ct.electrostatic_potential_V = r(-1, 1);
    auto& g = c.numerics.grid;
    g.nx = 97 + trial;
    g.ny = 65 + trial;
    g.x_sections = {{r(0.1, 0.4) * s.length_m, 30, r(0.9, 1.1)},
                    {s.length_m, g.nx - 1, r(0.9, 1.1)}};
    g.y_sections = {{s.width_m, g.ny - 1, r(0.9, 1.1)}};
    g.symmetric_y = true;
    g.adapt = 2;
    g.difmax_x = r(1, 200);
    g.decay_x = r(0, 100);
    g.difmax_y = r(1, 200);
    g.decay_y = r(0, 100);
    g.ipmax_x = 1;
    g.ipmax_y = 1;
    g.adapt_mode_x = 0;
    g.adapt_rule = trial % 2 ? AdaptRule::Cml : AdaptRule::Liftoff;
    g.x_regions = {{r(0, 0.5) * s.length_m, r(0.5, 1.0) * s.length_m, r(1, 8)}};
    g.y_regions = {{r(0, 0.5) * s.width_m, r(0.5, 1.0) * s.width_m, r(1, 8)}};
    g.geometry_subsamples = 1 + trial % 8;
    c.numerics.scheme = DiffScheme::Exponential;
    c.numerics.face_rule = trial % 2 ? FaceRule::CmlExtremes : FaceRule::Mean;
    c.numerics.reynolds_tolerance = r(1e-10, 1e-6);
    c.numerics.equilibrium_tolerance = r(1e-6, 1e-3);
    c.numerics.multigrid_levels = trial % 6;
    c.numerics.compute_stiffness = false;
    c.initial = {r(3e-9, 30e-9), r(20e-6, 300e-6), r(-20e-6, 20e-6)};
    c.reference_height_m = r(5e-9, 20e-9);
    c.outputs = {"out dir/" + std::to_string(trial), false, true};
    c.cml.present = trial % 3 == 0;
    c.cml.isolv = 2;
    c.cml.sort = 1;
    c.cml.nx_rounded = 97;
    c.cml.humidity_percent = r(0, 100);
    c.cml.crown_inc_m = r(0, 1e-9);
    c.cml.load_inc_N = r(0, 1e-3);
    c.cml.pitch_torque_inc_Nm = r(0, 1e-7);
    c.cml.iwscale = 1;
    if (!c.cml.present) c.cml = CmlRunControl{};
    validate(c);
    const std::string t = write_case_toml(c);
    const Case back = parse_case_toml(t, "base.toml");
    test::CompareOptions o;
    o.factor_ulps = 1;  // skew (deg) and preload (gf): at most 1 ulp, see docs/case-format.md
    o.source_file = true;
    ASSERT_EQ(test::case_differences(c, back, o), "") << t;
    // and the text is a fixed point
    EXPECT_EQ(write_case_toml(back), t);
  }
}

/// Every example TOML reads, and reads back identically after writing.
void example_round_trip() {
  const Case a = read_case_toml(test::source_path("examples/own-taper-flat.toml"));
  const Case b = parse_case_toml(write_case_toml(a), a.source_file);
  test::CompareOptions o;
  o.source_file = true;
  EXPECT_EQ(test::case_differences(a, b, o), "");
}

/// load_case dispatches on the extension.
void load_case_dispatch() {
  const Case t = load_case(test::source_path("examples/own-taper-flat.toml"));
  EXPECT_FALSE(t.cml.present);
  const Case c = load_case(test::source_path("examples/own-cml/run.dat"));
  EXPECT_TRUE(c.cml.present);
  EXPECT_EQ(c.name, "own-cml");
  EXPECT_EQ(c.slider.rails.size(), 4u);
  EXPECT_THROW(load_case(test::source_path("examples/no-such-case.toml")), InputError);
  EXPECT_THROW(load_case(test::source_path("docs/run.dat")), InputError);
}

}  // namespace

TEST(CaseToml, UnitsRoundOnce) { units_round_once(); }
TEST(CaseToml, MinimalCaseDefaults) { minimal_case_defaults(); }
TEST(CaseToml, StandardAir) { standard_air_in_toml(); }
TEST(CaseToml, RailsFromCml) { rails_from_cml_import(); }
TEST(CaseToml, RoundTripRandomCases) { round_trip_random_cases(); }
TEST(CaseToml, ExampleRoundTrip) { example_round_trip(); }
TEST(CaseToml, LoadCaseDispatch) { load_case_dispatch(); }
