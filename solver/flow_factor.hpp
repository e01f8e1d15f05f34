#pragma once
// Flow-factor models for the generalized Reynolds equation, built once per run on the host.
//
// Fukui–Kaneko (full accommodation): the exact linearized-Boltzmann closed form of
// physics-notes.md, evaluated in double precision. Its two branches (power series in D with
// logarithms, and an asymptotic expansion in v = 3 (D/2)^(2/3)) disagree by 0.23% at the
// formula's own switch D = 1.1, where the asymptotic branch is the inaccurate one: the series
// stays converged to D ~ 3 (series and asymptote agree to 2e-5 at D = 2.5..3, and by D = 5
// the truncated series is off by 0.5%). fk_poiseuille_exact() therefore uses the series up to
// D = 1.5, the asymptote from D = 4, and a quintic smoothstep in ln D between them, so Q_P is
// C2 everywhere and no kink is left for a Newton solver to notice.
// The quoted values (Q_P(0.01) = 3.04965, (0.1) 2.03270, (1) 1.53842, (10) 2.76384,
// (100) 17.68468) lie outside the blend window and are reproduced exactly.
#include "kernels/flow_factor.hpp"
#include "solver/case.hpp"

namespace liftoff {

/// Series branch of the exact FK formula (accurate for D <~ 3).
double fk_poiseuille_series(double D);
/// Asymptotic branch of the exact FK formula (accurate for D >~ 1.5).
double fk_poiseuille_asymptotic(double D);
/// The blended exact Q_P(D) described above (D > 0).
double fk_poiseuille_exact(double D);
/// Blend window of fk_poiseuille_exact in D.
constexpr double kFkBlendLow = 1.5, kFkBlendHigh = 4.0;

struct FlowFactorTableSpec {
  double D_min = 1e-5;   ///< the table starts at the power of 2 at or below; below it the Knudsen log asymptote (see kernels/)
  double D_max = 1e4;    ///< the table ends at the power of 2 at or above; above it Q_P = D/6 + A + B/D
  int log2_per_octave = 6;  ///< 2^this equal intervals per octave of D (64: relative width 1/64)
};

/// A flow-factor model with its tables (device and host copies of the same data).
struct FlowFactor {
  SlipModel slip = SlipModel::Continuum;
  FlowFactorDevice device;  ///< pass by value into kernels
  FlowFactorHost host;      ///< same model, host memory (host-side evaluation)
  /// Node positions s_k = ln D_k of the FK table (empty for other models; not equally spaced).
  std::vector<double> table_s;
};

/// Builds the model for an air description and normalisation height h_m (m).
/// kappa = mean_free_path / h_m; first order uses a = (2 - alpha)/alpha from air.accommodation.
FlowFactor make_flow_factor(const Air& air, double reference_height_m,
                            const FlowFactorTableSpec& spec = {});

/// Same, from the raw parameters (kappa = lambda_a / h_m).
FlowFactor make_flow_factor(SlipModel slip, double kappa, double accommodation = 1.0,
                            double user_beta = 6.0, double user_gamma = 6.0,
                            const FlowFactorTableSpec& spec = {});

/// Q̂ for each zeta = P H, computed in a Kokkos kernel ("liftoff::FlowFactor::evaluate").
void evaluate_flow_factor(const FlowFactor& ff, ConstView1D zeta, View1D qhat, View1D g);

}  // namespace liftoff
