// Flow-factor models: the Fukui–Kaneko table against the exact formula and the database, its
// behaviour outside the table, continuity across the formula's branch switch, the kernel
// evaluation, and the polynomial slip models.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "solver/flow_factor.hpp"

namespace liftoff {
namespace {

// Database values for full accommodation (physics-notes.md).
const double kDbD[] = {0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1, 2, 5, 10, 20, 50, 100};
const double kDbQ[] = {3.060, 2.707, 2.302, 2.033, 1.808, 1.602, 1.539,
                       1.595, 1.991, 2.768, 4.398, 9.370, 17.693};

double table_qp(const FlowFactor& ff, double D) {
  double q, dq;
  ff.host.fk_poiseuille(D, q, dq);
  return q;
}

void exact_formula_reproduces_quoted_values() {
  // values quoted to 5 decimals: agreement within half a unit of the last digit
  EXPECT_NEAR(fk_poiseuille_exact(0.01), 3.04965, 5e-6);
  EXPECT_NEAR(fk_poiseuille_exact(0.1), 2.03270, 5e-6);
  EXPECT_NEAR(fk_poiseuille_exact(1.0), 1.53842, 5e-6);
  EXPECT_NEAR(fk_poiseuille_exact(10.0), 2.76384, 5e-6);
  EXPECT_NEAR(fk_poiseuille_exact(100.0), 17.68468, 5e-6);
  // the branch values at the formula's own switch, as quoted
  EXPECT_NEAR(fk_poiseuille_series(1.1), 1.537870, 5e-7);
  EXPECT_NEAR(fk_poiseuille_asymptotic(1.1), 1.534396, 5e-7);
}

void table_matches_database() {
  const FlowFactor ff = make_flow_factor(SlipModel::FukuiKaneko, 1.0);
  for (int k = 0; k < 13; ++k) {
    const double q = table_qp(ff, kDbD[k]);
    EXPECT_LT(std::fabs(q - kDbQ[k]) / kDbQ[k], 0.004) << "D = " << kDbD[k] << ": " << q;
  }
}

void table_matches_exact_between_nodes() {
  const FlowFactor ff = make_flow_factor(SlipModel::FukuiKaneko, 1.0);
  const std::vector<double>& s = ff.table_s;
  ASSERT_GT(s.size(), 100u);
  double worst = 0.0, worst_D = 0.0;
  for (size_t k = 0; k + 1 < s.size(); ++k)
    for (double u : {0.25, 0.5, 0.75}) {  // the interpolation error peaks between nodes
      const double D = std::exp(s[k] + u * (s[k + 1] - s[k]));
      const double e = std::fabs(table_qp(ff, D) - fk_poiseuille_exact(D)) / fk_poiseuille_exact(D);
      if (e > worst) {
        worst = e;
        worst_D = D;
      }
    }
  std::printf("FK table: %zu nodes, worst relative error of Q_P between nodes %.2e at D = %.3g\n",
              s.size(), worst, worst_D);
  EXPECT_LT(worst, 1e-6) << "worst relative error at D = " << worst_D;
  // the table's derivative is that of the exact function too (what the Newton Jacobian uses)
  for (double D : {0.003, 0.07, 0.9, 1.1, 2.0, 3.0, 30.0, 3000.0}) {
    double q, dq;
    ff.host.fk_poiseuille(D, q, dq);
    const double h = 1e-5 * D;
    const double fd = (fk_poiseuille_exact(D + h) - fk_poiseuille_exact(D - h)) / (2 * h);
    EXPECT_NEAR(dq, fd, 1e-5 * (std::fabs(fd) + 1.0 / D)) << "D = " << D;
  }
}

void continuous_across_branch_switch_and_table_ends() {
  const FlowFactor ff = make_flow_factor(SlipModel::FukuiKaneko, 1.0);
  // Q_P and its derivative are continuous: the jump over a tiny interval is O(interval).
  for (double Dc : {1.1, kFkBlendLow, kFkBlendHigh, 1e-5, 1e4}) {
    const double e = 1e-9 * Dc;
    double q0, d0, q1, d1;
    ff.host.fk_poiseuille(Dc - e, q0, d0);
    ff.host.fk_poiseuille(Dc + e, q1, d1);
    EXPECT_LT(std::fabs(q1 - q0), 1e-7 * q0) << "Q_P jumps at D = " << Dc;
    EXPECT_LT(std::fabs(d1 - d0), 1e-5 * (std::fabs(d0) + 1.0 / Dc)) << "Q_P' jumps at D = " << Dc;
    // the exact (blended) function itself: its value and slope are continuous as well
    const double qe0 = fk_poiseuille_exact(Dc - e), qe1 = fk_poiseuille_exact(Dc + e);
    EXPECT_LT(std::fabs(qe1 - qe0), 1e-7 * qe0);
  }
  // Derivative continuity of the exact function across the blend window: one-sided slopes agree.
  for (double Dc : {kFkBlendLow, kFkBlendHigh}) {
    const double h = 1e-6 * Dc;
    const double left = (fk_poiseuille_exact(Dc) - fk_poiseuille_exact(Dc - h)) / h;
    const double right = (fk_poiseuille_exact(Dc + h) - fk_poiseuille_exact(Dc)) / h;
    EXPECT_NEAR(left, right, 1e-4) << "kink at D = " << Dc;
  }
}

void small_D_behaviour() {
  const FlowFactor ff = make_flow_factor(SlipModel::FukuiKaneko, 1.0);
  // The exact series stays valid far below D = 0.01 (it converges for all D; the only loss is
  // the cancellation in q - 1/D, ~1e-10 at D = 1e-6). It approaches the free-molecular
  // asymptote Q_P ~ -ln(D)/sqrt(pi) + const: the slope per decade tends to ln(10)/sqrt(pi).
  const double slope = (fk_poiseuille_exact(1e-7) - fk_poiseuille_exact(1e-6)) / std::log(10.0);
  EXPECT_NEAR(slope, 1.0 / std::sqrt(M_PI), 2e-4);
  // Below the table (D_min = 1e-5) the lookup continues linearly in ln D with the end slope
  // (the free-molecular asymptote): within 1e-4 of the exact series down to D = 1e-6.
  for (double D : {3e-6, 1e-6}) {  // (1.4e-4 at D = 1e-7, h ~ 7 pm at P = 1)
    const double q = table_qp(ff, D);
    EXPECT_LT(std::fabs(q - fk_poiseuille_exact(D)) / fk_poiseuille_exact(D), 1e-4) << D << " " << std::fabs(q - fk_poiseuille_exact(D)) / fk_poiseuille_exact(D);
  }
  // Finite and monotone all the way down: Q_P grows and Q̂ = 6 Q_P / D grows as D falls.
  double prev_q = 0.0, prev_qhat = 0.0;
  for (double D = 1.0; D > 1e-300; D *= 0.1) {
    const double q = table_qp(ff, D);
    const double qhat = ff.host.qhat(D / ff.host.D0);
    ASSERT_TRUE(std::isfinite(q));
    EXPECT_GT(q, prev_q);
    if (std::isfinite(qhat)) EXPECT_GT(qhat, prev_qhat);
    prev_q = q;
    prev_qhat = qhat;
  }
  double qh, g;
  ff.host.evaluate(0.0, qh, g);  // zeta = 0 is clamped, not a crash
  EXPECT_TRUE(qh > 0.0);
}

void large_D_behaviour() {
  const FlowFactor ff = make_flow_factor(SlipModel::FukuiKaneko, 1.0);
  // Above the table the continuum asymptote: Q̂ -> 1 with Q̂ - 1 ~ 6 A / D, and close to exact.
  for (double D : {2e4, 1e5}) {
    const double q = table_qp(ff, D);
    EXPECT_LT(std::fabs(q - fk_poiseuille_exact(D)) / q, 1e-7) << D;
  }
  const double qhat = ff.host.qhat(1e9 / ff.host.D0);
  EXPECT_NEAR(qhat, 1.0, 1e-8);
}

void kernel_evaluation_matches_host() {
  const double kappa = 63.5 / 10.0;
  for (SlipModel m : {SlipModel::Continuum, SlipModel::FirstOrder, SlipModel::SecondOrder,
                      SlipModel::FukuiKaneko, SlipModel::UserPolynomial}) {
    const FlowFactor ff = make_flow_factor(m, kappa, 0.8, 5.0, 3.0);
    const int n = 200;
    View1D zeta("zeta", n), q("q", n), g("g", n);
    auto hz = Kokkos::create_mirror_view(zeta);
    for (int k = 0; k < n; ++k) hz(k) = std::pow(10.0, -4.0 + 8.0 * k / (n - 1));
    Kokkos::deep_copy(zeta, hz);
    evaluate_flow_factor(ff, zeta, q, g);
    auto hq = Kokkos::create_mirror_view_and_copy(HostSpace(), q);
    auto hg = Kokkos::create_mirror_view_and_copy(HostSpace(), g);
    for (int k = 0; k < n; ++k) {
      const double z = hz(k);
      double qe = 1.0, ge = 1.0;
      const double K = kappa / z;
      switch (m) {
        case SlipModel::Continuum: break;
        case SlipModel::FirstOrder: qe = 1.0 + 6.0 * (2.0 - 0.8) / 0.8 * K; ge = 1.0; break;
        case SlipModel::SecondOrder: qe = 1.0 + 6.0 * K + 6.0 * K * K; ge = 1.0 - 6.0 * K * K; break;
        case SlipModel::UserPolynomial: qe = 1.0 + 5.0 * K + 3.0 * K * K; ge = 1.0 - 3.0 * K * K; break;
        case SlipModel::FukuiKaneko: {
          const double D = 0.5 * std::sqrt(M_PI) / kappa * z;
          qe = 6.0 * fk_poiseuille_exact(D) / D;
          const double h = 1e-6 * D;
          ge = 6.0 * (fk_poiseuille_exact(D + h) - fk_poiseuille_exact(D - h)) / (2 * h);
          break;
        }
      }
      EXPECT_NEAR(hq(k), qe, 1e-6 * qe) << "model " << static_cast<int>(m) << " zeta " << z;
      EXPECT_NEAR(hg(k), ge, 1e-5 * (std::fabs(ge) + qe)) << "model " << static_cast<int>(m)
                                                         << " zeta " << z;
    }
  }
}

}  // namespace

TEST(FlowFactor, ExactFormulaQuotedValues) { exact_formula_reproduces_quoted_values(); }
TEST(FlowFactor, TableMatchesDatabase) { table_matches_database(); }
TEST(FlowFactor, TableMatchesExactBetweenNodes) { table_matches_exact_between_nodes(); }
TEST(FlowFactor, ContinuousAcrossSwitchAndTableEnds) { continuous_across_branch_switch_and_table_ends(); }
TEST(FlowFactor, SmallDFiniteMonotone) { small_D_behaviour(); }
TEST(FlowFactor, LargeDContinuumAsymptote) { large_D_behaviour(); }
TEST(FlowFactor, KernelMatchesHost) { kernel_evaluation_matches_host(); }

}  // namespace liftoff
