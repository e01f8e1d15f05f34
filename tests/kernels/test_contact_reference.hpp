#pragma once
// Independent reference for the contact tests: the CEB / GW integrals of physics-notes.md
// evaluated straight from their definitions (in the summit-height variable s, not the
// substitution the library uses) by adaptive Simpson quadrature with Richardson correction.
#include <cmath>
#include <limits>

#include "solver/case.hpp"

namespace liftoff::test::contact_ref {

constexpr double kPi = 3.14159265358979323846;
inline double pdf(double s) { return std::exp(-0.5 * s * s) / std::sqrt(2.0 * kPi); }
// closed forms (physics-notes): F0 = erfc(h/sqrt2)/2, F1 = phi - h F0, F2 = (1+h^2) F0 - h phi
inline double F0(double h) { return 0.5 * std::erfc(h / std::sqrt(2.0)); }
inline double F1(double h) { return pdf(h) - h * F0(h); }
inline double F2(double h) { return (1.0 + h * h) * F0(h) - h * pdf(h); }

template <class F>
double simpson(const F& f, double a, double b, double fa, double fm, double fb, double whole,
               double tol, int depth) {
  const double m = 0.5 * (a + b), lm = 0.5 * (a + m), rm = 0.5 * (m + b);
  const double flm = f(lm), frm = f(rm);
  const double left = (m - a) / 6.0 * (fa + 4.0 * flm + fm);
  const double right = (b - m) / 6.0 * (fm + 4.0 * frm + fb);
  const double both = left + right;
  if (depth <= 0 || std::fabs(both - whole) <= 15.0 * tol) return both + (both - whole) / 15.0;
  return simpson(f, a, m, fa, flm, fm, left, 0.5 * tol, depth - 1) +
         simpson(f, m, b, fm, frm, fb, right, 0.5 * tol, depth - 1);
}

/// Integral of a non-negative f over [a, b] to relative accuracy rel: panels of width <= 0.125
/// (so a unit-width peak is never missed), absolute tolerance from a composite-Simpson estimate.
template <class F>
double integrate(const F& f, double a, double b, double rel = 1e-12) {
  if (!(b > a)) return 0.0;
  const int n = std::max(8, static_cast<int>(std::ceil((b - a) / 0.125)));
  const double w = (b - a) / n;
  double est = 0.0;
  for (int i = 0; i < n; ++i) {
    const double x0 = a + i * w;
    est += w / 6.0 * (f(x0) + 4.0 * f(x0 + 0.5 * w) + f(x0 + w));
  }
  const double tol = rel * std::fabs(est) / n + 1e-300;
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const double x0 = a + i * w, x1 = x0 + w;
    const double f0 = f(x0), fm = f(0.5 * (x0 + x1)), f1 = f(x1);
    sum += simpson(f, x0, x1, f0, fm, f1, w / 6.0 * (f0 + 4.0 * fm + f1), tol, 40);
  }
  return sum;
}

/// Material parameters of a CEB test case with a chosen w = omega_c / sigma: the yield strength
/// is solved from omega_c = (pi K H/(2E))^2 R, H = 2.8 Y, K = 0.454 + 0.41 nu.
inline Contact ceb_case(double w, double sigma_m = 3e-9) {
  Contact c;
  c.model = ContactModel::ChangEtsionBogy;
  c.sigma_m = sigma_m;
  c.density_per_m2 = 5e14;
  c.asperity_radius_m = 20e-9;
  c.elastic_modulus_Pa = 1.1e11;
  c.poisson_ratio = 0.3;
  const double K = 0.454 + 0.41 * c.poisson_ratio;
  const double H = 2.0 * c.elastic_modulus_Pa / (kPi * K) * std::sqrt(w * sigma_m / c.asperity_radius_m);
  c.yield_strength_Pa = H / 2.8;
  c.friction_coefficient = 0.2;
  return c;
}
inline Contact gw_case(double sigma_m = 3e-9) {
  Contact c = ceb_case(1.0, sigma_m);
  c.model = ContactModel::GreenwoodWilliamson;
  return c;
}

/// Nominal contact pressure (Pa) and real-area fraction at separation d (m), straight from
/// the CEB definition of physics-notes.md (GW when c.model says so).
struct PressureArea {
  double pressure_Pa, area_fraction;
};
inline PressureArea ceb(const Contact& c, double d_m) {
  const double sig = c.sigma_m, R = c.asperity_radius_m, E = c.elastic_modulus_Pa;
  const double K = 0.454 + 0.41 * c.poisson_ratio, H = 2.8 * c.yield_strength_Pa;
  const bool gw = c.model == ContactModel::GreenwoodWilliamson;
  const double wc = gw ? std::numeric_limits<double>::infinity()
                       : std::pow(kPi * K * H / (2.0 * E), 2) * R;
  // in units of sigma: xi = s sigma, interference omega = (s - h) sigma
  const double h = d_m / sig, w = wc / sig;
  const double lo = std::max(h, -40.0), kink = h + w, hi = 40.0;  // phi(+-40) underflows
  const double e_hi = std::min(kink, hi);
  // elastic: (4/3) E sqrt(R) omega^{3/2}, area pi R omega; plastic: K H pi R (2 omega - omega_c)
  const double el_load = integrate([&](double s) { return std::pow(std::max(s - h, 0.0), 1.5) * pdf(s); }, lo, e_hi);
  const double el_area = integrate([&](double s) { return std::max(s - h, 0.0) * pdf(s); }, lo, e_hi);
  double pl = 0.0;
  if (!gw && kink < hi)
    pl = integrate([&](double s) { return (2.0 * (s - h) - w) * pdf(s); }, std::max(kink, lo), hi);
  const double eta = c.density_per_m2;
  PressureArea r;
  r.pressure_Pa = eta * ((4.0 / 3.0) * E * std::sqrt(R) * std::pow(sig, 1.5) * el_load +
                         (gw ? 0.0 : kPi * R * K * H * sig * pl));
  r.area_fraction = eta * kPi * R * sig * (el_area + pl);
  return r;
}

}  // namespace liftoff::test::contact_ref
