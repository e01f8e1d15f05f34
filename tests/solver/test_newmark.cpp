// Newmark-beta (solver/newmark.hpp) on analytic single-degree-of-freedom oscillators, the
// suspension structure (solver/suspension.hpp) and the spin-up profiles (solver/takeoff.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "solver/case_io.hpp"
#include "solver/error.hpp"
#include "solver/newmark.hpp"
#include "solver/suspension.hpp"
#include "solver/takeoff.hpp"
#include "tests/test_util.hpp"

namespace liftoff {
namespace {

Eigen::MatrixXd m1(double v) { return Eigen::MatrixXd::Constant(1, 1, v); }

/// Damped, forced oscillator m x'' + c x' + k x = F0 cos(w t) from x0, v0 = 0 to time T with
/// n steps; returns x(T).
double integrate(const NewmarkParams& p, double m, double c, double k, double F0, double w, double T,
                 int n) {
  NewmarkState s;
  s.x = Eigen::VectorXd::Constant(1, 1.0);
  s.v = Eigen::VectorXd::Zero(1);
  s.a = Eigen::VectorXd::Constant(1, (F0 - k * 1.0) / m);
  const double dt = T / n;
  for (int i = 1; i <= n; ++i)
    s = newmark_linear_step(p, m1(m), m1(c), m1(k), Eigen::VectorXd::Constant(1, F0 * std::cos(w * i * dt)), s, dt);
  return s.x[0];
}

/// The exact solution of the same problem (underdamped, c^2 < 4 m k).
double exact(double m, double c, double k, double F0, double w, double t) {
  const double wn = std::sqrt(k / m), z = c / (2.0 * std::sqrt(k * m)), wd = wn * std::sqrt(1.0 - z * z);
  // particular solution X cos(w t - phi)
  const double den = std::hypot(k - m * w * w, c * w);
  const double X = F0 / den, phi = std::atan2(c * w, k - m * w * w);
  const double xp0 = X * std::cos(-phi), vp0 = -X * w * std::sin(-phi);
  const double A = 1.0 - xp0, B = (0.0 - vp0 + z * wn * A) / wd;
  return std::exp(-z * wn * t) * (A * std::cos(wd * t) + B * std::sin(wd * t)) + X * std::cos(w * t - phi);
}

void second_order_convergence() {
  const NewmarkParams p;  // 1/4, 1/2
  const double m = 2.0, c = 0.3, k = 50.0, F0 = 3.0, w = 3.7, T = 4.0;
  const double xe = exact(m, c, k, F0, w, T);
  double prev = 0.0;
  for (int n : {200, 400, 800, 1600}) {
    const double err = std::fabs(integrate(p, m, c, k, F0, w, T, n) - xe);
    if (prev > 0.0) {
      const double order = std::log2(prev / err);
      EXPECT_NEAR(order, 2.0, 0.1) << "n = " << n;
    }
    prev = err;
  }
  // and the size: the average-acceleration rule lengthens the period by (w dt)^2 / 12, a phase
  // error of w T (w dt)^2 / 12 = 2.6e-4 rad for the free part at n = 1600
  const double wn = std::sqrt(k / m), dt = T / 1600;
  EXPECT_LT(prev, 1.5 * wn * T * (wn * dt) * (wn * dt) / 12.0);
}

void undamped_energy_conserved() {
  // beta = 1/4, gamma = 1/2 conserves the energy of an undamped linear oscillator exactly
  // (up to round-off): 1e4 steps, about 16 steps per period, relative drift <= 1e-10.
  const NewmarkParams p;
  const double m = 1.3, k = 7.0, dt = 2.0 * M_PI * std::sqrt(m / k) / 16.0;
  NewmarkState s;
  s.x = Eigen::VectorXd::Constant(1, 0.7);
  s.v = Eigen::VectorXd::Constant(1, -0.2);
  s.a = Eigen::VectorXd::Constant(1, -k * 0.7 / m);
  auto energy = [&](const NewmarkState& q) { return 0.5 * m * q.v[0] * q.v[0] + 0.5 * k * q.x[0] * q.x[0]; };
  const double e0 = energy(s);
  double worst = 0.0;
  for (int i = 0; i < 10000; ++i) {
    s = newmark_linear_step(p, m1(m), m1(0.0), m1(k), Eigen::VectorXd::Zero(1), s, dt);
    worst = std::max(worst, std::fabs(energy(s) - e0) / e0);
  }
  EXPECT_LE(worst, 1e-10);
  // and a dissipative choice (gamma > 1/2) does lose energy: the check can fail
  NewmarkParams d{0.3025, 0.6};
  NewmarkState q;
  q.x = Eigen::VectorXd::Constant(1, 0.7);
  q.v = Eigen::VectorXd::Constant(1, -0.2);
  q.a = Eigen::VectorXd::Constant(1, -k * 0.7 / m);
  for (int i = 0; i < 1000; ++i) q = newmark_linear_step(d, m1(m), m1(0.0), m1(k), Eigen::VectorXd::Zero(1), q, dt);
  EXPECT_LT(energy(q), 0.9 * e0);
}

void error_estimate_tracks_the_local_error() {
  // One step from the exact state of x'' = -x: the estimate dt^2 (beta - 1/6)(a1 - a0) is within
  // a factor 2 of the true local error and both scale as dt^3.
  const NewmarkParams p;
  for (double dt : {0.02, 0.01}) {
    NewmarkState s;
    s.x = Eigen::VectorXd::Constant(1, std::cos(1.0));
    s.v = Eigen::VectorXd::Constant(1, -std::sin(1.0));
    s.a = -s.x;
    const NewmarkState s1 = newmark_linear_step(p, m1(1.0), m1(0.0), m1(1.0), Eigen::VectorXd::Zero(1), s, dt);
    const double true_err = std::fabs(s1.x[0] - std::cos(1.0 + dt));
    const double est = std::fabs(newmark_error(p, dt, s.a, s1.a)[0]);
    EXPECT_GT(est, 0.5 * true_err) << dt;
    EXPECT_LT(est, 2.0 * true_err) << dt;
  }
}

void lumped_structure_about_the_load_point() {
  Case c = load_case(test::source_path("examples/nutcracker.toml"));
  c.suspension.load_x_m = 1.2e-3;  // 0.2 mm behind the centre of gravity
  const Eigen::Vector3d q0(200e-9, 150e-6, 0.0);
  const StructureModel s = build_structure(c, q0);
  ASSERT_EQ(s.n, 3);
  const double L = c.slider.length_m, W = c.slider.width_m, T = c.slider.thickness_m;
  const double m = 4300.0 * L * W * T;
  EXPECT_NEAR(s.M(0, 0), m, 1e-12 * m);
  EXPECT_NEAR(s.M(1, 1), m * (L * L + T * T) / 12.0, 1e-20);
  // preload at x_l = 1.2 mm, cg at 1.0 mm: pitch moment -F (x_cg - x_l) = +0.2 mm F (raises pitch)
  const double F = c.suspension.preload_N;
  EXPECT_NEAR(s.f0[0], -F, 1e-15);
  EXPECT_NEAR(s.f0[1], -F * (1.0e-3 - 1.2e-3) + c.suspension.pitch_torque_Nm, 1e-15);
  // vertical stiffness on the load point's height couples pitch: K = k a a^T
  const double kz = c.suspension.vertical_stiffness_N_per_m;
  EXPECT_NEAR(s.K(0, 1), kz * (-0.2e-3), 1e-15);
  EXPECT_NEAR(s.K(1, 1), kz * 0.04e-6, 1e-15);
  // q <-> attitude round trip and the meaning of h_cg
  Attitude a;
  a.fly_height_m = 12e-9;
  a.pitch_rad = 140e-6;
  a.roll_rad = -3e-6;
  const Eigen::Vector3d q = attitude_to_q(a, L, W, 1.0e-3, 0.8e-3);
  EXPECT_NEAR(q[0], 12e-9 + 140e-6 * 1.0e-3, 1e-18);
  const Attitude b = q_to_attitude(q, L, W, 1.0e-3, 0.8e-3);
  EXPECT_NEAR(b.fly_height_m, a.fly_height_m, 1e-20);
  EXPECT_EQ(b.pitch_rad, a.pitch_rad);
}

void modal_file_read_and_checked() {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "liftoff_test_modal";
  fs::create_directories(dir);
  const fs::path good = dir / "modes.toml";
  {
    std::ofstream f(good);
    f << "[[mode]]\nname = \"bounce\"\nmodal_mass_kg = 6e-6\nfrequency_Hz = 300.0\ndamping_ratio = 0.02\n"
         "participation = [1.0, 0.0, 0.0]\n"
         "[[mode]]\nmodal_mass_kg = 2e-12\nfrequency_Hz = 800.0\nparticipation = [0.0, 1.0, 0.0]\n"
         "[[mode]]\nmodal_mass_kg = 1.5e-12\nfrequency_Hz = 900.0\nparticipation = [0.0, 0.0, 1.0]\n"
         "[[mode]]\nmodal_mass_kg = 1e-6\nfrequency_Hz = 5000.0\ndamping_ratio = 0.01\n"
         "participation = [0.2, 1e-3, 0.0]\n";
  }
  Case c = load_case(test::source_path("examples/nutcracker.toml"));
  c.suspension.modal_file = good.string();
  const StructureModel s = build_structure(c, Eigen::Vector3d(2e-7, 1e-4, 0.0));
  ASSERT_EQ(s.n, 4);
  EXPECT_NEAR(s.K(0, 0), 6e-6 * std::pow(2 * M_PI * 300.0, 2), 1e-9);
  EXPECT_NEAR(s.C(0, 0), 2 * 0.02 * 6e-6 * 2 * M_PI * 300.0, 1e-15);
  EXPECT_DOUBLE_EQ(s.G(0, 3), 0.2);
  // generalized preload on mode 4: its participation times the slider's load vector
  EXPECT_NEAR(s.f0[3], 0.2 * -c.suspension.preload_N + 1e-3 * c.suspension.pitch_torque_Nm, 1e-15);
  // errors name the file, line and field
  const fs::path bad = dir / "bad.toml";
  {
    std::ofstream f(bad);
    f << "[[mode]]\nmodal_mass_kg = 6e-6\nfrequency_Hz = 300.0\nparticipation = [1.0, 0.0]\n";
  }
  try {
    read_modal_file(bad.string());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.toml:4"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("mode[1].participation"), std::string::npos) << e.what();
  }
  // modes that cannot hold roll are refused
  {
    std::ofstream f(bad);
    f << "[[mode]]\nmodal_mass_kg = 6e-6\nfrequency_Hz = 300.0\nparticipation = [1.0, 0.0, 0.0]\n"
         "[[mode]]\nmodal_mass_kg = 6e-12\nfrequency_Hz = 300.0\nparticipation = [0.0, 1.0, 0.0]\n";
  }
  c.suspension.modal_file = bad.string();
  EXPECT_THROW(build_structure(c, Eigen::Vector3d(2e-7, 1e-4, 0.0)), InputError);
  fs::remove_all(dir);
}

void spinup_profiles() {
  SpinUp r;
  r.kind = SpinUp::Kind::Ramp;
  r.acceleration_rpm_per_s = 2000.0;
  r.final_rpm = 5400.0;
  EXPECT_DOUBLE_EQ(spinup_rpm(r, 0.5), 1000.0);
  EXPECT_DOUBLE_EQ(spinup_rpm(r, 10.0), 5400.0);
  EXPECT_DOUBLE_EQ(spinup_rpm(r, -1.0), 0.0);
  EXPECT_NEAR(spinup_time_for_rpm(r, 362.0), 0.181, 1e-12);
  SpinUp e;
  e.kind = SpinUp::Kind::Exponential;
  e.final_rpm = 5400.0;
  e.time_constant_s = 2.0;
  EXPECT_NEAR(spinup_rpm(e, 2.0), 5400.0 * (1.0 - std::exp(-1.0)), 1e-9);
  EXPECT_NEAR(spinup_time_for_rpm(e, 2700.0), 2.0 * std::log(2.0), 1e-9);
  SpinUp t;
  t.kind = SpinUp::Kind::Table;
  t.table_time_s = {0.0, 1.0, 3.0};
  t.table_rpm = {0.0, 100.0, 500.0};
  EXPECT_DOUBLE_EQ(spinup_rpm(t, 2.0), 300.0);
  EXPECT_NEAR(spinup_time_for_rpm(t, 50.0), 0.5, 1e-12);
}

TEST(Newmark, SecondOrderOnAForcedDampedOscillator) { second_order_convergence(); }
TEST(Newmark, UndampedEnergyConservedOverTenThousandSteps) { undamped_energy_conserved(); }
TEST(Newmark, ErrorEstimateTracksTheLocalError) { error_estimate_tracks_the_local_error(); }
TEST(Suspension, LumpedStructureAboutTheLoadPoint) { lumped_structure_about_the_load_point(); }
TEST(Suspension, ModalFileReadAndChecked) { modal_file_read_and_checked(); }
TEST(SpinUp, Profiles) { spinup_profiles(); }

}  // namespace
}  // namespace liftoff
