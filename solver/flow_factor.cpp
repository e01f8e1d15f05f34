#include "solver/flow_factor.hpp"

#include <cmath>
#include <string>
#include <vector>

#include "solver/error.hpp"

#if LIFTOFF_HAVE_QUADMATH
extern "C" {
#include <quadmath.h>
}
#endif

namespace liftoff {
namespace {

constexpr double kSqrtPi = 1.7724538509055160273;

// The closed form loses many digits to cancellation at small D (c11, c12, c22 all vanish as
// D -> 0 and q - 1/D cancels too: roughly eps / D^4). In double the noise reaches 3e-5 near
// D = 2e-3 and 1e-6 in long double at D = 1e-3, so the branches are evaluated in quad
// precision (__float128, libquadmath) where available: ~1e-14 down to D = 1e-5. Without it
// (LIFTOFF_HAVE_QUADMATH = 0) long double is used and the table below D ~ 0.01 is good to
// ~1e-6 only.
#if LIFTOFF_HAVE_QUADMATH
using Real = __float128;
const Real kSqrtPiL = strtoflt128("1.772453850905516027298167483341145", nullptr);
const Real kEulerGamma = strtoflt128("0.5772156649015328606065120900824024", nullptr);
Real rlog(Real x) { return logq(x); }
#else
using Real = long double;
const Real kSqrtPiL = 1.772453850905516027298167483341145L;
const Real kEulerGamma = 0.5772156649015328606065120900824024L;
Real rlog(Real x) { return std::log(x); }
#endif

struct SeriesCoefficients {
  Real a[12], b[12];
  SeriesCoefficients() {
    a[0] = b[0] = 0.0;
    a[1] = 0.0;
    a[2] = -1.0;
    b[1] = -kSqrtPiL;
    b[2] = 1.5L * (1.0L - kEulerGamma);
    for (int i = 3; i <= 11; ++i) {
      const Real d = static_cast<Real>(i) * (i - 1) * (i - 2);
      a[i] = -2.0L * a[i - 2] / d;
      b[i] = (-2.0L * b[i - 2] - (3.0L * i * i - 6.0L * i + 2.0L) * a[i]) / d;
    }
  }
};

// The closed form shared by both branches, in the precision T of its caller (sp = sqrt(pi) in T).
template <class T>
T closed_form(T D, T f0, T f1, T f2, T sp) {
  const T D2 = D * D;
  const T c11 = 8.0L - D2 * D * (sp / 12.0L - D / 16.0L) - 2.0L * D * (4.0L + D2) * f0 -
                (16.0L + D2 * (8.0L + D2 / 8.0L)) * f1 - D * (16.0L + D2) * f2;
  const T c22 = 1.0L - 2.0L * f1;
  const T c12 = 2.0L - 0.5L * sp * D + D2 / 4.0L - 2.0L * D * f0 - (4.0L + D2 / 2.0L) * f1 -
                2.0L * D * f2;
  const T delta = c11 * c22 - c12 * c12;
  const T q = (sp / delta) * (c11 - D2 * (c12 / 6.0L - D2 * c22 / 144.0L));
  return q - 1.0L / D;
}

Real series_ld(Real D) {
  static const SeriesCoefficients c;
  const Real L = rlog(D);
  Real S0 = 0.0L, S1 = 0.0L, S2 = 0.0L;
  for (int i = 11; i >= 1; --i) {
    const Real ci = Real(1) / (Real(1) + Real(i));
    const Real a = c.a[i], b = c.b[i];
    S0 = ((L * i + 1.0L) * a + i * b + S0) * (i > 1 ? D : 1.0L);
    S1 = (a * L + b + S1) * D;
    S2 = (ci * ((L - ci) * a + b) + S2) * D;
  }
  const Real f0 = -S0 / 2.0L, f1 = (S1 + 1.0L) / 2.0L,
             f2 = kSqrtPiL / 4.0L - (S2 + 1.0L) * D / 2.0L;
  return closed_form(D, f0, f1, f2, kSqrtPiL);
}

// The asymptotic branch in long double (x87, far faster than __float128): it is used from D = 1.5
// up, where the closed form loses only a few digits (its determinant cancels about like 1/D), so
// long double's 64-bit mantissa keeps it within 1.1e-15 of the __float128 evaluation for
// D = 1.5 .. 3e4 (checked when this replaced it; the table ends at 16384).
constexpr long double kSqrtPiLD = 1.772453850905516027298167483341145L;
constexpr long double kPiLD = 3.141592653589793238462643383279503L;

long double asymptotic_l(long double D) {
  const long double v = 3.0L * std::pow(D / 2.0L, 2.0L / 3.0L);
  const long double v1 = 12.0L * v, v2 = 24.0L * v * v1, v3 = 36.0L * v * v2, v4 = 48.0L * v * v3,
                    v5 = 60.0L * v * v4;
  const long double e = std::sqrt(kPiLD / 3.0L) * std::exp(-v);
  const long double f0 =
      e * (1.0L - 1.0L / v1 + 25.0L / v2 - 1225.0L / v3 + 89425.0L / v4 - 7263025.0L / v5);
  const long double f1 = e * std::sqrt(v / 3.0L) *
                         (1.0L + 5.0L / v1 - 35.0L / v2 + 665.0L / v3 + 9625.0L / v4 - 9284275.0L / v5);
  const long double f2 = e * (v / 3.0L) *
                         (1.0L + 17.0L / v1 - 35.0L / v2 + 1925.0L / v3 - 175175.0L / v4 +
                          22247225.0L / v5);
  return closed_form(D, f0, f1, f2, kSqrtPiLD);
}

Real asymptotic_ld(Real D) { return static_cast<Real>(asymptotic_l(static_cast<long double>(D))); }

}  // namespace

double fk_poiseuille_series(double D) {
  LIFTOFF_REQUIRE(D > 0.0 && std::isfinite(D), "FK series needs D > 0, got " + std::to_string(D));
  return static_cast<double>(series_ld(D));
}

double fk_poiseuille_asymptotic(double D) {
  LIFTOFF_REQUIRE(D > 0.0 && std::isfinite(D),
                  "FK asymptote needs D > 0, got " + std::to_string(D));
  return static_cast<double>(asymptotic_ld(D));
}

double fk_poiseuille_exact(double D) {
  LIFTOFF_REQUIRE(D > 0.0 && std::isfinite(D), "FK formula needs D > 0, got " + std::to_string(D));
  if (D <= kFkBlendLow) return static_cast<double>(series_ld(D));
  if (D >= kFkBlendHigh) return static_cast<double>(asymptotic_ld(D));
  const Real t = rlog(static_cast<Real>(D) / kFkBlendLow) /
                 rlog(static_cast<Real>(kFkBlendHigh) / kFkBlendLow);
  const Real w = t * t * t * (10.0L + t * (-15.0L + 6.0L * t));  // C2 smoothstep
  return static_cast<double>((1.0L - w) * series_ld(D) + w * asymptotic_ld(D));
}

FlowFactor make_flow_factor(SlipModel slip, double kappa, double accommodation, double user_beta,
                            double user_gamma, const FlowFactorTableSpec& spec) {
  LIFTOFF_REQUIRE(kappa >= 0.0 && std::isfinite(kappa),
                  "flow factor: lambda/h_m must be >= 0, got " + std::to_string(kappa));
  FlowFactor ff;
  ff.slip = slip;
  FlowFactorHost m;
  m.kappa = kappa;
  switch (slip) {
    case SlipModel::Continuum:
      m.kind = static_cast<int>(FlowFactorKind::Continuum);
      break;
    case SlipModel::FirstOrder:
      LIFTOFF_REQUIRE(accommodation > 0.0 && accommodation <= 2.0,
                      "flow factor: accommodation must be in (0, 2]");
      m.kind = static_cast<int>(FlowFactorKind::Polynomial);
      m.c1 = 6.0 * (2.0 - accommodation) / accommodation;
      break;
    case SlipModel::SecondOrder:
      m.kind = static_cast<int>(FlowFactorKind::Polynomial);
      m.c1 = 6.0;
      m.c2 = 6.0;
      break;
    case SlipModel::UserPolynomial:
      m.kind = static_cast<int>(FlowFactorKind::Polynomial);
      m.c1 = user_beta;
      m.c2 = user_gamma;
      break;
    case SlipModel::FukuiKaneko:
      m.kind = static_cast<int>(FlowFactorKind::FukuiKaneko);
      break;
  }
  if (slip == SlipModel::FukuiKaneko && kappa == 0.0) {
    m.kind = static_cast<int>(FlowFactorKind::Continuum);  // lambda -> 0 is the continuum
  }
  if (m.kind == static_cast<int>(FlowFactorKind::FukuiKaneko)) {
    LIFTOFF_REQUIRE(spec.D_min > 0.0 && spec.D_max > 10.0 * spec.D_min && spec.log2_per_octave >= 1 &&
                        spec.log2_per_octave <= 12,
                    "flow factor: bad table spec");
    m.D0 = 0.5 * kSqrtPi / kappa;
    // whole octaves covering [D_min, D_max]
    const int e_lo = static_cast<int>(std::floor(std::log2(spec.D_min)));
    const int e_hi = static_cast<int>(std::ceil(std::log2(spec.D_max)));
    const int L = spec.log2_per_octave, K = 1 << L;
    m.biased_e_lo = 1023 + e_lo;
    m.n_oct = e_hi - e_lo;
    m.log2_per_octave = L;
    m.u_scale = std::ldexp(1.0, -(52 - L));
    const int intervals = m.n_oct * K;
    // R(s) = Q_P(e^s) - e^s / 6 and dR/ds (4th-order central difference, h = 1e-3: ~1e-14)
    auto Rof = [](double s) {
      const double D = std::exp(s);
      return fk_poiseuille_exact(D) - D / 6.0;
    };
    auto dRof = [&](double s) {
      const double h = 1e-3;
      return (8.0 * (Rof(s + h) - Rof(s - h)) - (Rof(s + 2 * h) - Rof(s - 2 * h))) / (12.0 * h);
    };
    // node n = oct K + k at D_n = 2^(e_lo + oct) (1 + k / K)
    std::vector<double> Rn(intervals + 1), dRn(intervals + 1);  // R and dR/dD
    ff.table_s.resize(intervals + 1);
    for (int n = 0; n <= intervals; ++n) {
      const double D = std::ldexp(1.0 + static_cast<double>(n % K) / K, e_lo + n / K);
      const double sn = std::log(D);
      const double R = Rof(sn), dR = dRof(sn);
      ff.table_s[n] = sn;
      Rn[n] = R;
      dRn[n] = dR / D;
      if (n == 0) {
        m.s_lo = sn;
        m.lo_R = R;
        m.lo_dR = dR;
      }
      if (n == intervals) {
        m.hi_B = -D * dR;
        m.hi_A = R - m.hi_B / D;
      }
    }
    // Each interval's cubic Hermite piece in u, slopes m = w dR/dD with the interval's own
    // width w = 2^e / K: r(u) = R0 + m0 u + (3 dR - 2 m0 - m1) u^2 + (m0 + m1 - 2 dR) u^3.
    Kokkos::View<double*, HostSpace> hcoef("liftoff::FlowFactor::coef_host", 4 * intervals);
    for (int n = 0; n < intervals; ++n) {
      const double w = std::ldexp(1.0 / K, e_lo + n / K);
      const double y0 = Rn[n], y1 = Rn[n + 1], m0 = dRn[n] * w, m1 = dRn[n + 1] * w;
      const double dy = y1 - y0;
      hcoef(4 * n) = y0;
      hcoef(4 * n + 1) = m0;
      hcoef(4 * n + 2) = 3.0 * dy - 2.0 * m0 - m1;
      hcoef(4 * n + 3) = m0 + m1 - 2.0 * dy;
    }
    View1D dcoef("liftoff::FlowFactor::coef", 4 * intervals);
    Kokkos::deep_copy(dcoef, hcoef);
    m.coef = hcoef;
    ff.device.coef = dcoef;
  }
  // the device model: the host model's scalars, with the device copy of the table
  ff.device.kind = m.kind;
  ff.device.kappa = m.kappa;
  ff.device.c1 = m.c1;
  ff.device.c2 = m.c2;
  ff.device.D0 = m.D0;
  ff.device.biased_e_lo = m.biased_e_lo;
  ff.device.n_oct = m.n_oct;
  ff.device.log2_per_octave = m.log2_per_octave;
  ff.device.u_scale = m.u_scale;
  ff.device.s_lo = m.s_lo;
  ff.device.lo_R = m.lo_R;
  ff.device.lo_dR = m.lo_dR;
  ff.device.hi_A = m.hi_A;
  ff.device.hi_B = m.hi_B;
  ff.host = m;
  return ff;
}

FlowFactor make_flow_factor(const Air& air, double reference_height_m,
                            const FlowFactorTableSpec& spec) {
  LIFTOFF_REQUIRE(reference_height_m > 0.0, "flow factor: reference height must be > 0");
  return make_flow_factor(air.slip, air.mean_free_path_m / reference_height_m, air.accommodation,
                          air.user_beta, air.user_gamma, spec);
}

void evaluate_flow_factor(const FlowFactor& ff, ConstView1D zeta, View1D qhat, View1D g) {
  EvaluateFlowFactor f{ff.device, zeta, qhat, g};
  Kokkos::parallel_for("liftoff::FlowFactor::evaluate",
                       RangePolicy(0, static_cast<int>(zeta.extent(0))), f);
  Kokkos::fence();
}

}  // namespace liftoff
