// Sweeps (solver/sweep.hpp): --set / --vary parsing, grid and zip points, case fields set by their
// TOML path against the reader's own parse of the edited file, the result table and its resume
// (with a fake point function), Monte Carlo reproducibility and moments, the statistics against
// hand-computed values, and one dynamic point against the quasi-static one (the only solver runs).
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "solver/case_io.hpp"
#include "solver/error.hpp"
#include "solver/sweep.hpp"
#include "tests/solver/case_compare.hpp"
#include "tests/test_util.hpp"

namespace liftoff {
namespace {

std::string read_text(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

// ---------------------------------------------------------------- spec parsing

void ranges_are_inclusive_and_rounding_free() {
  const SweepAxis a = parse_set_spec("crown_nm=0:30:5");
  EXPECT_EQ(a.name, "crown_nm");
  EXPECT_EQ(a.path, "slider.crown_nm");
  EXPECT_EQ(a.values, (std::vector<std::string>{"0", "5", "10", "15", "20", "25", "30"}));
  // 0.005 + 5 * 0.005 = 0.030000000000000002 in doubles: the range still ends at 0.03, exactly
  const SweepAxis t = parse_set_spec("taper_angle_rad=0.005:0.03:0.005");
  EXPECT_EQ(t.path, "slider.taper_angle_rad");
  EXPECT_EQ(t.values, (std::vector<std::string>{"0.005", "0.01", "0.015", "0.02", "0.025", "0.03"}));
  // 0.1 + 2 * 0.1 = 0.30000000000000004
  EXPECT_EQ(parse_set_spec("friction_coefficient=0.1:0.5:0.1").values,
            (std::vector<std::string>{"0.1", "0.2", "0.3", "0.4", "0.5"}));
  EXPECT_EQ(parse_set_spec("twist_nm=-10:10:5").values, (std::vector<std::string>{"-10", "-5", "0", "5", "10"}));
  EXPECT_EQ(parse_set_spec("x=30:0:-10").values, (std::vector<std::string>{"30", "20", "10", "0"}));
  // a range whose end is not on the step stops before it
  EXPECT_EQ(parse_set_spec("x=0:1:0.3").values, (std::vector<std::string>{"0", "0.3", "0.6", "0.9"}));
  EXPECT_EQ(parse_set_spec("x=2:2:1").values, (std::vector<std::string>{"2"}));
}

void lists_keep_words_and_normalise_numbers() {
  const SweepAxis a = parse_set_spec("camber_nm=5, 10,15.0");
  EXPECT_EQ(a.path, "slider.camber_nm");
  EXPECT_EQ(a.values, (std::vector<std::string>{"5", "10", "15"}));
  const SweepAxis m = parse_set_spec("contact.model=ceb,greenwood-williamson");
  EXPECT_EQ(m.path, "contact.model");
  EXPECT_EQ(m.values, (std::vector<std::string>{"ceb", "greenwood-williamson"}));
  EXPECT_EQ(parse_set_spec("sigma_nm=3").path, "contact.sigma_nm");
  EXPECT_EQ(format_value(0.1), "0.1");
  EXPECT_EQ(format_value(10.0), "10");
  EXPECT_EQ(format_value(-250.0), "-250");
  EXPECT_EQ(format_value(1.5e-7), "1.5e-07");
  EXPECT_EQ(format_value(1.0 / 3.0), "0.3333333333333333");  // 16 digits suffice
  EXPECT_EQ(std::strtod(format_value(1.0 / 3.0).c_str(), nullptr), 1.0 / 3.0);
}

void bad_specs_name_the_set_text() {
  for (const char* bad : {"crown_nm=1:2", "crown_nm=1:2:0", "crown_nm=1:2:-1", "crown_nm=a:2:1", "crown_nm=",
                          "=1,2", "crown_nm", "crown_nm=1,,2", "crown nm=1"}) {
    const std::string msg = error_of([&] { parse_set_spec(bad); });
    EXPECT_NE(msg.find(std::string("--set ") + bad), std::string::npos) << bad << " -> " << msg;
  }
  for (const char* bad : {"crown_nm=normal(15)", "crown_nm=gauss(1,2)", "crown_nm=normal(1,-2)",
                          "crown_nm=uniform(5,1)", "crown_nm=normal(1,x)", "crown_nm=15"}) {
    const std::string msg = error_of([&] { parse_vary_spec(bad); });
    EXPECT_NE(msg.find(std::string("--vary ") + bad), std::string::npos) << bad << " -> " << msg;
  }
  const SweepDistribution d = parse_vary_spec("crown_nm=normal(15,2)");
  EXPECT_EQ(d.path, "slider.crown_nm");
  EXPECT_EQ(d.kind, SweepDistribution::Kind::Normal);
  EXPECT_EQ(d.a, 15.0);
  EXPECT_EQ(d.b, 2.0);
}

// ---------------------------------------------------------------- points

void grid_and_zip_points() {
  SweepSpec s;
  s.axes = {parse_set_spec("a=1,2,3"), parse_set_spec("b=10,20")};
  const auto g = sweep_points(s);
  // full grid, the last field fastest
  const std::vector<std::vector<std::string>> want = {{"1", "10"}, {"1", "20"}, {"2", "10"},
                                                      {"2", "20"}, {"3", "10"}, {"3", "20"}};
  EXPECT_EQ(g, want);
  EXPECT_EQ(sweep_columns(s), (std::vector<std::string>{"a", "b"}));
  s.zip = true;
  const std::string msg = error_of([&] { sweep_points(s); });
  EXPECT_NE(msg.find("equal lengths"), std::string::npos) << msg;
  s.axes[1] = parse_set_spec("b=10,20,30");
  EXPECT_EQ(sweep_points(s), (std::vector<std::vector<std::string>>{{"1", "10"}, {"2", "20"}, {"3", "30"}}));
  // the same field twice is refused
  SweepSpec twice;
  twice.axes = {parse_set_spec("crown_nm=1,2"), parse_set_spec("slider.crown_nm=3")};
  EXPECT_NE(error_of([&] { sweep_points(twice); }).find("twice"), std::string::npos);
}

// ---------------------------------------------------------------- case fields

/// The example file with one line edited as a user would: the reader's parse is the reference.
Case parse_edited(const std::string& from, const std::string& to, const std::string& after = "") {
  std::string text = read_text(test::source_path("examples/nutcracker.toml"));
  if (!after.empty()) {
    const size_t p = text.find(after);
    EXPECT_NE(p, std::string::npos) << after;
    text.insert(p + after.size(), "\n" + to);
  } else {
    const size_t p = text.find(from);
    EXPECT_NE(p, std::string::npos) << from;
    text.replace(p, from.size(), to);
  }
  return parse_case_toml(text, "edited.toml");
}

void set_changes_exactly_that_field() {
  const Case base = load_case(test::source_path("examples/nutcracker.toml"));
  test::CompareOptions o;
  o.names = true;
  struct Edit {
    std::string path, value, from, to, after;
  };
  const std::vector<Edit> edits = {
      {"slider.crown_nm", "22.5", "crown_nm = 15.0", "crown_nm = 22.5", ""},
      {"contact.sigma_nm", "4.25", "sigma_nm = 3.0", "sigma_nm = 4.25", ""},
      {"suspension.preload_gf", "2.75", "preload_gf = 3.5", "preload_gf = 2.75", ""},
      {"contact.friction_coefficient", "0.45", "friction_coefficient = 0.2", "friction_coefficient = 0.45", ""},
      {"slider.taper_angle_rad", "0.0175", "taper_angle_rad = 0.01", "taper_angle_rad = 0.0175", ""},
      // a field the writer leaves out (a commented default) is inserted into its section
      {"slider.cg_x_mm", "0.9", "", "cg_x_mm = 0.9", "[slider]"},
      // 1-based array index, as the reader's messages count rails
      {"slider.rail[4].depth_um", "0.05", "name = \"centre-rail\"        # carries the read/write element; reaches the trailing edge\ntype = \"step\"\ndepth_um = 0.0",
       "name = \"centre-rail\"\ntype = \"step\"\ndepth_um = 0.05", ""},
      {"contact.model", "greenwood-williamson", "model = \"ceb\"", "model = \"greenwood-williamson\"", ""},
  };
  for (const Edit& e : edits) {
    const Case got = set_case_fields(base, {e.path}, {e.value}, {"--set " + e.path});
    const Case want = parse_edited(e.from, e.to, e.after);
    EXPECT_EQ(test::case_differences(got, want, o), "") << e.path;
    // and something did change
    EXPECT_NE(test::case_differences(got, base, o), "") << e.path;
  }
  // the short names set the same fields
  const Case s = set_case_fields(base, {resolve_field_path("camber_nm")}, {"12"}, {"--set camber_nm"});
  EXPECT_EQ(s.slider.camber_m, 12e-9);
  EXPECT_EQ(test::case_differences(s, parse_edited("camber_nm = 10.0", "camber_nm = 12", ""), o), "");
  // two fields at once
  const Case two = set_case_fields(base, {"slider.crown_nm", "slider.camber_nm"}, {"5", "20"},
                                   {"--set crown_nm", "--set camber_nm"});
  EXPECT_EQ(two.slider.crown_m, 5e-9);
  EXPECT_EQ(two.slider.camber_m, 20e-9);
  EXPECT_EQ(two.slider.twist_m, base.slider.twist_m);
}

void set_errors_name_the_option_and_value() {
  const Case base = load_case(test::source_path("examples/nutcracker.toml"));
  auto msg = [&](const std::string& path, const std::string& value) {
    return error_of([&] { set_case_fields(base, {path}, {value}, {"--set " + path}); });
  };
  std::string m = msg("slider.crown_um", "5");  // no such key: the reader's strict-key error
  EXPECT_NE(m.find("--set slider.crown_um=5"), std::string::npos) << m;
  EXPECT_NE(m.find("crown_um"), std::string::npos) << m;
  m = msg("slider.crown_nm", "abc");  // a word for a number
  EXPECT_NE(m.find("--set slider.crown_nm=abc"), std::string::npos) << m;
  m = msg("contact.sigma_nm", "-1");  // the validator's range check
  EXPECT_NE(m.find("--set contact.sigma_nm=-1"), std::string::npos) << m;
  m = msg("nosuchsection.x", "1");
  EXPECT_NE(m.find("nosuchsection"), std::string::npos) << m;
  m = msg("slider.rail", "1");
  EXPECT_NE(m.find("section, not a field"), std::string::npos) << m;
}

// ---------------------------------------------------------------- table and resume

std::string temp_dir(const std::string& name) {
  const auto p = std::filesystem::temp_directory_path() / ("liftoff_test_sweep_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(p);
  return p.string();
}

/// A fake TOV: linear in crown and camber, read back from the case the sweep built.
SweepPointResult fake_point(const Case& c, int) {
  SweepPointResult r;
  r.status = "ok";
  r.take_off_velocity_m_s = 1.0 - 0.01 * c.slider.crown_m * 1e9 + 0.03 * c.slider.camber_m * 1e9;
  r.take_off_fly_height_m = (5.0 + 0.1 * c.slider.crown_m * 1e9) * 1e-9;
  r.take_off_rpm = 100.0;
  r.wall_time_s = 0.001;
  return r;
}

void resume_skips_finished_points() {
  const Case base = load_case(test::source_path("examples/nutcracker.toml"));
  const std::string dir = temp_dir("resume");
  SweepSpec spec;
  spec.axes = {parse_set_spec("crown_nm=0:20:5"), parse_set_spec("camber_nm=5,10")};
  std::vector<int> calls;
  auto counting = [&](const Case& c, int i) {
    calls.push_back(i);
    return fake_point(c, i);
  };
  {
    SweepRun run(spec, base, dir);
    EXPECT_EQ(run.points().size(), 10u);
    run_sweep_serial(run, counting);
  }
  EXPECT_EQ(calls.size(), 10u);
  // the CSV: the documented header, one row per point in point order
  {
    std::ifstream f(dir + "/sweep.csv");
    std::string header, line;
    std::getline(f, header);
    EXPECT_EQ(header.rfind("crown_nm,camber_nm,take_off_velocity_m_s,take_off_fly_height_nm,status,wall_time_s", 0), 0u)
        << header;
    int rows = 0;
    while (std::getline(f, line)) ++rows;
    EXPECT_EQ(rows, 10);
  }
  // drop point 3 (crown 5, camber 10) from the JSON, as if the sweep had been killed before it
  nlohmann::json j = nlohmann::json::parse(read_text(dir + "/sweep.json"));
  ASSERT_EQ(j["points"].size(), 10u);
  EXPECT_EQ(j["points"][3]["values"]["crown_nm"].get<double>(), 5.0);
  EXPECT_EQ(j["points"][3]["values"]["camber_nm"].get<double>(), 10.0);
  EXPECT_NEAR(j["points"][3]["take_off_velocity_m_s"].get<double>(), 1.0 - 0.05 + 0.3, 1e-12);
  j["points"].erase(3);
  write_file_atomic(dir + "/sweep.json", j.dump());
  calls.clear();
  {
    SweepRun run(spec, base, dir);
    EXPECT_EQ(run.resumed_count(), 9);
    EXPECT_EQ(run.pending(), std::vector<int>{3});
    run_sweep_serial(run, counting);
  }
  EXPECT_EQ(calls, std::vector<int>{3});
  j = nlohmann::json::parse(read_text(dir + "/sweep.json"));
  EXPECT_TRUE(j["complete"].get<bool>());
  EXPECT_NEAR(j["points"][3]["take_off_velocity_m_s"].get<double>(), 1.25, 1e-12);
  // a finished sweep resumed: nothing to do
  calls.clear();
  {
    SweepRun run(spec, base, dir, SweepRun::Resume::Require);
    run_sweep_serial(run, counting);
  }
  EXPECT_TRUE(calls.empty());
  // a different spec in the same folder is refused, naming what differs
  SweepSpec other = spec;
  other.axes[0] = parse_set_spec("crown_nm=0:30:5");
  std::string m = error_of([&] { SweepRun run(other, base, dir); });
  EXPECT_NE(m.find("refusing to resume"), std::string::npos) << m;
  EXPECT_NE(m.find("'axes'"), std::string::npos) << m;
  // so is the same spec on a changed case
  Case finer = base;
  finer.numerics.grid.nx = 65;
  m = error_of([&] { SweepRun run(spec, finer, dir); });
  EXPECT_NE(m.find("case_digest"), std::string::npos) << m;
  // --fresh starts over
  calls.clear();
  {
    SweepRun run(other, base, dir, SweepRun::Resume::Fresh);
    EXPECT_EQ(run.pending().size(), 14u);  // 7 crowns x 2 cambers
  }
  // --resume without a table is an error
  const std::string none = temp_dir("none");
  m = error_of([&] { SweepRun run(spec, base, none, SweepRun::Resume::Require); });
  EXPECT_NE(m.find("nothing to resume"), std::string::npos) << m;
  std::filesystem::remove_all(none);
  std::filesystem::remove_all(dir);
}

void a_failing_point_is_recorded_and_the_sweep_goes_on() {
  const Case base = load_case(test::source_path("examples/nutcracker.toml"));
  const std::string dir = temp_dir("fail");
  SweepSpec spec;
  spec.axes = {parse_set_spec("crown_nm=0,10,20")};
  SweepRun run(spec, base, dir);
  run_sweep_serial(run, [](const Case& c, int i) {
    if (i == 1) throw Error("diverged on purpose");
    return fake_point(c, i);
  });
  ASSERT_EQ(run.results().size(), 3u);
  EXPECT_EQ(run.results()[0].status, "ok");
  EXPECT_EQ(run.results()[1].status, "failed");
  EXPECT_NE(run.results()[1].message.find("diverged on purpose"), std::string::npos);
  EXPECT_EQ(run.results()[2].status, "ok");
  const nlohmann::json j = nlohmann::json::parse(read_text(dir + "/sweep.json"));
  EXPECT_EQ(j["points"][1]["message"].get<std::string>(), "diverged on purpose");
  EXPECT_TRUE(j["points"][1]["take_off_velocity_m_s"].is_null());
  EXPECT_EQ(j["statistics"]["failed_points"].get<int>(), 1);
  // a failed point is finished: a rerun does not repeat it
  SweepRun again(spec, base, dir);
  EXPECT_TRUE(again.pending().empty());
  std::filesystem::remove_all(dir);
}

// ---------------------------------------------------------------- Monte Carlo

void monte_carlo_is_reproducible() {
  SweepSpec s;
  s.vary = {parse_vary_spec("crown_nm=normal(15,2)"), parse_vary_spec("camber_nm=uniform(5,15)")};
  s.monte_carlo_samples = 50;
  s.seed = 42;
  const auto a = sweep_points(s), b = sweep_points(s);
  EXPECT_EQ(a, b);
  s.seed = 43;
  const auto c = sweep_points(s);
  int same = 0;
  for (size_t k = 0; k < a.size(); ++k) same += a[k] == c[k];
  EXPECT_EQ(same, 0);
  for (const auto& row : a) {
    const double camber = std::strtod(row[1].c_str(), nullptr);
    EXPECT_GE(camber, 5.0);
    EXPECT_LT(camber, 15.0);
  }
  // the generator alone: the same stream for the same seed, 53-bit uniforms in [0, 1)
  Xoshiro256 g1(7), g2(7), g3(8);
  bool differs = false;
  for (int k = 0; k < 100; ++k) {
    const std::uint64_t x = g1.next();
    EXPECT_EQ(x, g2.next());
    differs |= x != g3.next();
  }
  EXPECT_TRUE(differs);
  // a Monte Carlo study takes --vary only
  s.axes = {parse_set_spec("twist_nm=0,1")};
  EXPECT_NE(error_of([&] { sweep_points(s); }).find("--vary only"), std::string::npos);
}

void sample_moments_within_statistical_tolerance() {
  const int n = 20000;
  SweepSpec s;
  s.vary = {parse_vary_spec("a=normal(15,2)"), parse_vary_spec("b=uniform(5,15)")};
  s.monte_carlo_samples = n;
  s.seed = 2026;
  const auto pts = sweep_points(s);
  std::vector<double> a, b;
  for (const auto& r : pts) a.push_back(std::strtod(r[0].c_str(), nullptr)), b.push_back(std::strtod(r[1].c_str(), nullptr));
  const SampleStats sa = sample_stats(a), sb = sample_stats(b);
  // 5 standard errors: the mean's sigma/sqrt(n); the std's sigma/sqrt(2n) for a normal and
  // sqrt((mu4 - sigma^4) / n) / (2 sigma) = sigma sqrt(0.8 / n) / 2 for a uniform (mu4 = 1.8 sigma^4)
  EXPECT_NEAR(sa.mean, 15.0, 5 * 2.0 / std::sqrt(n));
  EXPECT_NEAR(sa.std, 2.0, 5 * 2.0 / std::sqrt(2.0 * n));
  const double su = 10.0 / std::sqrt(12.0);
  EXPECT_NEAR(sb.mean, 10.0, 5 * su / std::sqrt(n));
  EXPECT_NEAR(sb.std, su, 5 * su * std::sqrt(0.8 / n) / 2.0);
  // normal percentiles 15 -+ 1.6449 * 2; a quantile's standard error is sigma sqrt(p (1 - p) / n)
  // / pdf(z_p): 0.030 at p = 0.05, 0.018 at the median; 5 of them as the tolerance
  EXPECT_NEAR(sa.p5, 15.0 - 1.6449 * 2.0, 0.15);
  EXPECT_NEAR(sa.p50, 15.0, 0.1);
  EXPECT_NEAR(sa.p95, 15.0 + 1.6449 * 2.0, 0.15);
  EXPECT_NEAR(sb.p5, 5.5, 0.1);
  EXPECT_NEAR(sb.p95, 14.5, 0.1);
  // the uniform never leaves its interval
  EXPECT_GE(sb.min, 5.0);
  EXPECT_LT(sb.max, 15.0);
  // the two fields are drawn independently
  EXPECT_LT(std::fabs(linear_sensitivity(a, b).correlation), 5.0 / std::sqrt(n));
}

void statistics_match_hand_computed_values() {
  std::vector<double> v;
  for (int k = 101; k >= 1; --k) v.push_back(k);
  const SampleStats s = sample_stats(v);
  EXPECT_EQ(s.n, 101);
  EXPECT_DOUBLE_EQ(s.mean, 51.0);
  EXPECT_DOUBLE_EQ(s.p5, 6.0);
  EXPECT_DOUBLE_EQ(s.p50, 51.0);
  EXPECT_DOUBLE_EQ(s.p95, 96.0);
  // sum of (k - 51)^2 for k = 1..101 is 2 * 50 * 51 * 101 / 6 = 85850
  EXPECT_NEAR(s.std, std::sqrt(85850.0 / 100.0), 1e-12);
  EXPECT_DOUBLE_EQ(sample_stats({1.0, 2.0}).p5, 1.05);
  // y = 0.034 x + 0.5 exactly, then with a symmetric perturbation orthogonal to x
  std::vector<double> x = {5, 10, 15, 20, 25}, y, z;
  for (double xi : x) y.push_back(0.034 * xi + 0.5);
  const Sensitivity e = linear_sensitivity(x, y);
  EXPECT_NEAR(e.slope, 0.034, 1e-14);
  EXPECT_NEAR(e.intercept, 0.5, 1e-13);
  EXPECT_NEAR(e.correlation, 1.0, 1e-12);
  const double d[] = {0.01, -0.02, 0.02, -0.02, 0.01};  // sum 0, sum x d = 0
  for (size_t k = 0; k < x.size(); ++k) z.push_back(y[k] + d[k]);
  const Sensitivity p = linear_sensitivity(x, z);
  EXPECT_NEAR(p.slope, 0.034, 1e-14);
  // r^2 = explained / total: explained 0.034^2 * 250, residual 0.0014
  const double expl = 0.034 * 0.034 * 250.0;
  EXPECT_NEAR(p.correlation, std::sqrt(expl / (expl + 0.0014)), 1e-12);
}

// ---------------------------------------------------------------- dynamic points

/// A --dynamic point (hybrid take-off run: dynamic start-up, then the quasi-static continuation)
/// on a coarse nutcracker: its TOV is the quasi-static point's (the continuation uses the same
/// criterion and the start-up transient has decayed), it reports the start-up maximum of the
/// trailing-edge fly height, and its history starts at rest (pitch change 0) and runs forward.
void dynamic_point_agrees_with_the_quasi_static_one() {
  Case c = load_case(test::source_path("examples/nutcracker.toml"));
  set_uniform_grid(c.numerics.grid, 33, 33);
  c.dynamics.startup_duration_s = 2e-4;
  SweepSpec qs, dyn;
  dyn.dynamic = true;
  const SweepPointResult a = compute_sweep_point(c, qs), b = compute_sweep_point(c, dyn);
  ASSERT_EQ(a.status, "ok") << a.message;
  ASSERT_EQ(b.status, "ok") << b.message;
  std::printf("quasi-static TOV %.5f m/s (%.1f s), hybrid %.5f m/s (%.1f s), start-up TE max %.3f nm\n",
              a.take_off_velocity_m_s, a.wall_time_s, b.take_off_velocity_m_s, b.wall_time_s,
              b.max_te_fly_height_startup_m * 1e9);
  // both locate the TOV to 0.1 % (speed_tolerance); allow 0.5 % for the different start states
  EXPECT_NEAR(b.take_off_velocity_m_s, a.take_off_velocity_m_s, 5e-3 * a.take_off_velocity_m_s);
  EXPECT_NEAR(b.take_off_fly_height_m, a.take_off_fly_height_m, 2e-2 * a.take_off_fly_height_m);
  EXPECT_LT(a.max_te_fly_height_startup_m, 0.0);  // quasi-static: not computed
  ASSERT_TRUE(b.history.contains("time_ms"));
  const auto t = b.history["time_ms"].get<std::vector<double>>();
  const auto h = b.history["te_fly_height_nm"].get<std::vector<double>>();
  const auto p = b.history["pitch_change_urad"].get<std::vector<double>>();
  ASSERT_GE(t.size(), 10u);
  EXPECT_LE(t.size(), 401u);
  EXPECT_EQ(h.size(), t.size());
  EXPECT_EQ(p[0], 0.0);
  for (size_t k = 1; k < t.size(); ++k) EXPECT_GT(t[k], t[k - 1]);
  EXPECT_GE(t.back(), 0.2 - 1e-9);  // the start-up lasts at least startup_duration_s
  double hmax = 0.0;
  for (double x : h) hmax = std::max(hmax, x);
  // the reported maximum is over every step, the history a subsample of them
  EXPECT_GE(b.max_te_fly_height_startup_m * 1e9, hmax - 1e-9);
  EXPECT_LT(b.max_te_fly_height_startup_m * 1e9, hmax * 1.05);
  // and it survives the result JSON (what worker processes and MPI ranks send)
  const SweepPointResult back = point_result_from_json(point_result_json(b));
  EXPECT_DOUBLE_EQ(back.max_te_fly_height_startup_m, b.max_te_fly_height_startup_m);
  EXPECT_EQ(back.take_off_velocity_m_s, b.take_off_velocity_m_s);
  EXPECT_EQ(back.history, b.history);
  EXPECT_DOUBLE_EQ(back.min_te_fly_height_m, b.min_te_fly_height_m);  // stored in nm: a rounding
  // the least TE fly height before take-off (the paper's 5.1 nm dip at 0.44 m/s) lies below the
  // start-up maximum and at a speed below the TOV
  EXPECT_GT(b.min_te_fly_height_m, 0.0);
  EXPECT_LT(b.min_te_fly_height_m, b.max_te_fly_height_startup_m);
  EXPECT_GE(b.min_te_fly_height_speed_m_s, 0.0);
  EXPECT_LE(b.min_te_fly_height_speed_m_s, b.take_off_velocity_m_s);
}

TEST(Sweep, RangesAreInclusiveAndRoundingFree) { ranges_are_inclusive_and_rounding_free(); }
TEST(Sweep, ListsKeepWordsAndNormaliseNumbers) { lists_keep_words_and_normalise_numbers(); }
TEST(Sweep, BadSpecsNameTheSetText) { bad_specs_name_the_set_text(); }
TEST(Sweep, GridAndZipPoints) { grid_and_zip_points(); }
TEST(Sweep, SetChangesExactlyThatField) { set_changes_exactly_that_field(); }
TEST(Sweep, SetErrorsNameTheOptionAndValue) { set_errors_name_the_option_and_value(); }
TEST(Sweep, ResumeSkipsFinishedPoints) { resume_skips_finished_points(); }
TEST(Sweep, AFailingPointIsRecordedAndTheSweepGoesOn) { a_failing_point_is_recorded_and_the_sweep_goes_on(); }
TEST(Sweep, MonteCarloIsReproducible) { monte_carlo_is_reproducible(); }
TEST(Sweep, SampleMomentsWithinStatisticalTolerance) { sample_moments_within_statistical_tolerance(); }
TEST(Sweep, StatisticsMatchHandComputedValues) { statistics_match_hand_computed_values(); }
TEST(Sweep, DynamicPointAgreesWithTheQuasiStaticOne) { dynamic_point_agrees_with_the_quasi_static_one(); }

}  // namespace
}  // namespace liftoff
