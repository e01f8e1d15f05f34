#include "solver/contact.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>

#include "solver/error.hpp"
#include "solver/geometry.hpp"

namespace liftoff {

namespace {

constexpr double kPi = 3.14159265358979323846;
// Table range in h = d/sigma. Below kTableLow the deep-interference asymptote takes over (its
// series is accurate to ~1e-10 there); at kTableHigh p_c has fallen to ~1e-18 of p_c(0).
constexpr double kTableLow = -12.0;
constexpr double kTableHigh = 8.5;

std::string num(double v) {
  std::ostringstream o;
  o.precision(9);
  o << v;
  return o.str();
}

// ---- adaptive Gauss-Kronrod (7, 15) for two integrands at once ---------------------------
const double kXgk[8] = {0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
                        0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
                        0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
                        0.207784955007898467600689403773245, 0.000000000000000000000000000000000};
const double kWgk[8] = {0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
                        0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
                        0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
                        0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
const double kWg[4] = {0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
                       0.381830050505118944950369775488975, 0.417959183673469387755102040816327};

using Pair = std::array<double, 2>;

template <class F>
void gk15(const F& f, double a, double b, Pair& k, Pair& err) {
  const double c = 0.5 * (a + b), hl = 0.5 * (b - a);
  Pair fc = f(c);
  Pair g{fc[0] * kWg[3], fc[1] * kWg[3]};
  k = {fc[0] * kWgk[7], fc[1] * kWgk[7]};
  for (int j = 0; j < 7; ++j) {
    const double dx = hl * kXgk[j];
    const Pair f1 = f(c - dx), f2 = f(c + dx);
    for (int q = 0; q < 2; ++q) {
      k[q] += kWgk[j] * (f1[q] + f2[q]);
      if (j % 2 == 1) g[q] += kWg[j / 2] * (f1[q] + f2[q]);
    }
  }
  for (int q = 0; q < 2; ++q) {
    k[q] *= hl;
    err[q] = std::fabs(k[q] - g[q] * hl);
  }
}

// Integral over [a, b], relative tolerance rel on each component (absolute floor abs_floor).
template <class F>
Pair integrate(const F& f, double a, double b, double rel, double abs_floor) {
  struct Piece {
    double a, b;
    Pair k, e;
  };
  std::vector<Piece> pieces;
  const int n0 = 16;  // start from equal panels so that a narrow peak is not missed
  for (int i = 0; i < n0; ++i) {
    Piece p{a + (b - a) * i / n0, a + (b - a) * (i + 1) / n0, {}, {}};
    gk15(f, p.a, p.b, p.k, p.e);
    pieces.push_back(p);
  }
  for (int iter = 0; iter < 4000; ++iter) {
    // The error of each component is measured against the sum of its pieces' magnitudes: the
    // h-derivative changes sign inside the interval when h < 0, and its signed total can be
    // far smaller than its parts (a relative test on the total then never passes).
    Pair tot{0, 0}, etot{0, 0}, mag{0, 0};
    for (const auto& p : pieces)
      for (int q = 0; q < 2; ++q) {
        tot[q] += p.k[q];
        etot[q] += p.e[q];
        mag[q] += std::fabs(p.k[q]);
      }
    bool ok = true;
    for (int q = 0; q < 2; ++q)
      if (etot[q] > std::max(rel * mag[q], abs_floor)) ok = false;
    if (ok) return tot;
    // split the piece with the largest relative share of the error
    size_t worst = 0;
    double we = -1;
    for (size_t i = 0; i < pieces.size(); ++i) {
      double e = 0;
      for (int q = 0; q < 2; ++q)
        e = std::max(e, pieces[i].e[q] / std::max(mag[q], abs_floor));
      if (e > we) {
        we = e;
        worst = i;
      }
    }
    Piece p = pieces[worst];
    const double m = 0.5 * (p.a + p.b);
    Piece l{p.a, m, {}, {}}, r{m, p.b, {}, {}};
    gk15(f, l.a, l.b, l.k, l.e);
    gk15(f, r.a, r.b, r.k, r.e);
    pieces[worst] = l;
    pieces.push_back(r);
  }
  LIFTOFF_REQUIRE(false, "contact table: quadrature did not converge on [" + num(a) + ", " +
                             num(b) + "]");
}

double pdf(double s) { return 0.39894228040143267794 * std::exp(-0.5 * s * s); }
double f0(double t) { return 0.5 * std::erfc(t * 0.70710678118654752440); }
double f1(double t) { return pdf(t) - t * f0(t); }

// I_e(h) = int_0^w u^{3/2} phi(h+u) du and its h-derivative, with u = v^2 (smooth integrand).
Pair elastic_integral(double h, double w) {
  const double vmax = std::min(std::sqrt(w), std::sqrt(40.0 - h));  // phi(40) underflows
  auto f = [h](double v) -> Pair {
    const double s = h + v * v, g = 2.0 * v * v * v * v * pdf(s);
    return {g, -s * g};
  };
  return integrate(f, 0.0, vmax, 1e-13, 1e-300);
}

}  // namespace

double AsperityContact::critical_interference_m(const Contact& c) {
  const double K = 0.454 + 0.41 * c.poisson_ratio;
  const double H = 2.8 * c.yield_strength_Pa;
  const double r = kPi * K * H / (2.0 * c.elastic_modulus_Pa);
  return r * r * c.asperity_radius_m;
}

double AsperityContact::omega_c_over_sigma() const {
  return p_.greenwood_williamson ? std::numeric_limits<double>::infinity() : p_.w;
}

AsperityContact::AsperityContact(const Contact& c, double accuracy, const std::string& file)
    : c_(c), accuracy_(accuracy) {
  if (c.model == liftoff::ContactModel::None) return;
  auto positive = [&](double v, const char* field, const char* what) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw InputError(file, 0, field, std::string(what) + " must be positive and finite, got " + num(v));
  };
  positive(c.sigma_m, "contact.sigma", "the standard deviation of summit heights");
  positive(c.density_per_m2, "contact.density", "the asperity density");
  positive(c.asperity_radius_m, "contact.asperity_radius", "the asperity radius");
  positive(c.elastic_modulus_Pa, "contact.elastic_modulus", "the composite elastic modulus");
  if (!(c.friction_coefficient >= 0.0) || !std::isfinite(c.friction_coefficient))
    throw InputError(file, 0, "contact.friction_coefficient",
                     "must be >= 0 and finite, got " + num(c.friction_coefficient));
  if (c.model == liftoff::ContactModel::ChangEtsionBogy) {
    positive(c.yield_strength_Pa, "contact.yield_strength", "the yield strength");
    if (!(c.poisson_ratio > -1.0 && c.poisson_ratio <= 0.5))
      throw InputError(file, 0, "contact.poisson_ratio",
                       "must lie in (-1, 0.5], got " + num(c.poisson_ratio));
  }
  if (!(accuracy > 1e-13 && accuracy < 1e-2))
    throw InputError(file, 0, "contact.table_accuracy",
                     "must lie in (1e-13, 1e-2), got " + num(accuracy));
  enabled_ = true;
  p_.greenwood_williamson = c.model == liftoff::ContactModel::GreenwoodWilliamson ? 1 : 0;
  if (!p_.greenwood_williamson) {
    omega_c_m_ = critical_interference_m(c);
    p_.w = omega_c_m_ / c.sigma_m;
    if (!(p_.w > 0.0) || !std::isfinite(p_.w))
      throw InputError(file, 0, "contact.yield_strength",
                       "critical interference omega_c/sigma = " + num(p_.w) +
                           " is not a positive finite number");
    p_.plastic_factor = 1.5 * std::sqrt(p_.w);
  } else {
    omega_c_m_ = std::numeric_limits<double>::infinity();
  }
  s_.inv_sigma = 1.0 / c.sigma_m;
  s_.pressure_scale_Pa = c.density_per_m2 * (4.0 / 3.0) * c.elastic_modulus_Pa *
                         std::sqrt(c.asperity_radius_m) * c.sigma_m * std::sqrt(c.sigma_m);
  s_.area_scale = kPi * c.density_per_m2 * c.asperity_radius_m * c.sigma_m;
  build_table();
}

void AsperityContact::integrals_exact(double h, double& gp, double& ga) const {
  LIFTOFF_REQUIRE(enabled_, "contact model is off");
  const double w = p_.greenwood_williamson ? std::numeric_limits<double>::infinity() : p_.w;
  const Pair ie = elastic_integral(h, w);
  if (p_.greenwood_williamson) {
    gp = ie[0];
    ga = f1(h);
  } else {
    const double t = h + w;
    gp = ie[0] + p_.plastic_factor * (2.0 * f1(t) + w * f0(t));
    ga = f1(h) + f1(t);
  }
}

void AsperityContact::build_table() {
  const bool gw = p_.greenwood_williamson != 0;
  const double w = gw ? std::numeric_limits<double>::infinity() : p_.w;
  // value and derivative of G_p and G_a
  auto exact = [&](double h, double& gp, double& dgp, double& ga, double& dga) {
    const Pair ie = elastic_integral(h, w);
    if (gw) {
      gp = ie[0];
      dgp = ie[1];
      ga = f1(h);
      dga = -f0(h);
    } else {
      const double t = h + w;
      gp = ie[0] + p_.plastic_factor * (2.0 * f1(t) + w * f0(t));
      dgp = ie[1] + p_.plastic_factor * (-2.0 * f0(t) - w * pdf(t));
      ga = f1(h) + f1(t);
      dga = -f0(h) - f0(t);
    }
  };
  p_.h_lo = kTableLow;
  p_.h_hi = kTableHigh;
  const double range = kTableHigh - kTableLow;
  // Cubic Hermite error ~ dh^4 G''''/384; for Gaussian tails G''''/G ~ h^4. Start from a guess
  // and refine on the measured midpoint error (the leading error term peaks at midpoints).
  double dh = std::pow(384.0 * accuracy_ / std::pow(kTableHigh, 4), 0.25);
  std::vector<double> coef;
  for (int attempt = 0; attempt < 12; ++attempt) {
    const int n = std::max(8, static_cast<int>(std::ceil(range / dh)));
    dh = range / n;
    std::vector<double> gp(n + 1), dgp(n + 1), ga(n + 1), dga(n + 1);
    for (int k = 0; k <= n; ++k)
      exact(kTableLow + k * dh, gp[k], dgp[k], ga[k], dga[k]);
    coef.assign(static_cast<size_t>(kContactCoefPerInterval) * n, 0.0);
    // layout [p0, a0, p1, a1, p2, a2, p3, a3] (kernels/contact.hpp): stride 2
    auto hermite = [dh](double y0, double d0, double y1, double d1, double* c) {
      c[0] = y0;
      c[2] = dh * d0;
      c[4] = 3.0 * (y1 - y0) - dh * (2.0 * d0 + d1);
      c[6] = 2.0 * (y0 - y1) + dh * (d0 + d1);
    };
    for (int k = 0; k < n; ++k) {
      double* c = &coef[static_cast<size_t>(kContactCoefPerInterval) * k];
      hermite(gp[k], dgp[k], gp[k + 1], dgp[k + 1], c);
      hermite(ga[k], dga[k], ga[k + 1], dga[k + 1], c + 1);
    }
    // measure at the midpoints
    double err = 0.0;
    for (int k = 0; k < n; ++k) {
      double g, dg, a, da;
      exact(kTableLow + (k + 0.5) * dh, g, dg, a, da);
      const double* c = &coef[static_cast<size_t>(kContactCoefPerInterval) * k];
      const double ig = c[0] + 0.5 * (c[2] + 0.5 * (c[4] + 0.5 * c[6]));
      const double ia = c[1] + 0.5 * (c[3] + 0.5 * (c[5] + 0.5 * c[7]));
      if (g > 0) err = std::max(err, std::fabs(ig - g) / g);
      if (a > 0) err = std::max(err, std::fabs(ia - a) / a);
    }
    p_.n_intervals = n;
    p_.inv_dh = 1.0 / dh;
    table_error_ = err;
    if (err <= accuracy_) break;
    LIFTOFF_REQUIRE(attempt < 11, "contact table: accuracy " + num(accuracy_) +
                                      " not reached (error " + num(err) + ")");
    dh *= std::min(0.9, std::pow(0.7 * accuracy_ / err, 0.25));
  }
  // The reduction's pair path (kernels/contact.hpp) counts every cell inside the table as in
  // contact and adds it without the gp > 0 test: allowed only where both cubics are positive on
  // every interval (their minimum over [0, 1] is at an end or at a root of the derivative).
  bool positive = true;
  for (int k = 0; k < p_.n_intervals && positive; ++k)
    for (int m = 0; m < 2; ++m) {
      const double* c = &coef[static_cast<size_t>(kContactCoefPerInterval) * k + m];
      auto value = [c](double t) { return c[0] + t * (c[2] + t * (c[4] + t * c[6])); };
      double lowest = std::min(value(0.0), value(1.0));
      // c[2] + 2 c[4] t + 3 c[6] t^2 = 0
      const double qa = 3.0 * c[6], qb = 2.0 * c[4], qc = c[2];
      if (qa != 0.0) {
        const double disc = qb * qb - 4.0 * qa * qc;
        if (disc >= 0.0)
          for (double r :
               {(-qb + std::sqrt(disc)) / (2.0 * qa), (-qb - std::sqrt(disc)) / (2.0 * qa)})
            if (r > 0.0 && r < 1.0) lowest = std::min(lowest, value(r));
      } else if (qb != 0.0) {
        const double r = -qc / qb;
        if (r > 0.0 && r < 1.0) lowest = std::min(lowest, value(r));
      }
      // positive by more than the rounding of the kernel's cubic
      const double scale = std::fabs(c[0]) + std::fabs(c[2]) + std::fabs(c[4]) + std::fabs(c[6]);
      if (!(lowest > 1e-12 * scale)) positive = false;
    }
  // |h - mid| < half keeps 1e-9 of the range away from both ends: rounding cannot reach them
  p_.pair_mid = 0.5 * (p_.h_lo + p_.h_hi);
  p_.pair_half = positive ? 0.5 * (p_.h_hi - p_.h_lo) * (1.0 - 1e-9) : -1.0;
  Kokkos::View<double*, MemSpace> dev("liftoff::Contact::table", coef.size());
  coef_host_ = HostView1D("liftoff::Contact::table_host", coef.size());
  for (size_t i = 0; i < coef.size(); ++i) coef_host_(i) = coef[i];
  Kokkos::deep_copy(dev, coef_host_);
  coef_ = dev;
  // the lookups load an interval's coefficients as aligned 16- and 32-byte vectors
  // (contact_table_interval, join_blocks_aligned); Kokkos allocates on 64-byte boundaries
  LIFTOFF_REQUIRE(reinterpret_cast<std::uintptr_t>(coef_.data()) % 32 == 0 &&
                      reinterpret_cast<std::uintptr_t>(coef_host_.data()) % 32 == 0,
                  "contact table: storage is not 32-byte aligned");
}

void AsperityContact::integrals_host(double h, double& gp, double& ga) const {
  if (!enabled_) {
    gp = ga = 0.0;
    return;
  }
  contact_integrals(coef_host_, p_, h, gp, ga);
}

double AsperityContact::pressure_Pa(double d_m) const {
  double gp, ga;
  integrals_host(d_m * s_.inv_sigma, gp, ga);
  return s_.pressure_scale_Pa * gp;
}

double AsperityContact::area_fraction(double d_m) const {
  double gp, ga;
  integrals_host(d_m * s_.inv_sigma, gp, ga);
  return s_.area_scale * ga;
}

ContactForces AsperityContact::evaluate(ConstView2D spacing_m, ConstView1D cx_m, ConstView1D cy_m,
                                     ConstView1D wx_m, ConstView1D wy_m, double x_g_m,
                                     double y_g_m, double cg_height_m, double skew_rad,
                                     double friction_coefficient, View2D pressure_out) const {
  const int nx = static_cast<int>(spacing_m.extent(0));
  const int ny = static_cast<int>(spacing_m.extent(1));
  LIFTOFF_REQUIRE(static_cast<int>(cx_m.extent(0)) == nx && static_cast<int>(wx_m.extent(0)) == nx &&
                      static_cast<int>(cy_m.extent(0)) == ny && static_cast<int>(wy_m.extent(0)) == ny,
                  "contact: control-volume Views do not match the spacing field (" +
                      std::to_string(nx) + " x " + std::to_string(ny) + ")");
  const bool write = pressure_out.extent(0) > 0;
  LIFTOFF_REQUIRE(!write || (static_cast<int>(pressure_out.extent(0)) == nx &&
                             static_cast<int>(pressure_out.extent(1)) == ny),
                  "contact: pressure output must be nx x ny");
  LIFTOFF_REQUIRE(friction_coefficient >= 0.0 && std::isfinite(friction_coefficient),
                  "contact: friction coefficient must be >= 0, got " + num(friction_coefficient));
  ContactForces out;
  if (!enabled_) {
    if (write) Kokkos::deep_copy(pressure_out, 0.0);
    return out;
  }
  ContactSums sums;
  RangePolicy policy(0, nx);  // one grid line per work item (kernels/contact.hpp)
  auto run = [&](auto functor) {
    functor.spacing_m = spacing_m;
    functor.centre_x_m = cx_m;
    functor.centre_y_m = cy_m;
    functor.width_x_m = wx_m;
    functor.width_y_m = wy_m;
    functor.pressure_Pa = pressure_out;
    functor.coef = coef_;
    functor.p = p_;
    functor.s = s_;
    functor.x_g_m = x_g_m;
    functor.y_g_m = y_g_m;
    Kokkos::parallel_reduce("liftoff::Contact::forces", policy, functor, sums);
  };
  if (write)
    run(ContactReduceFunctor<true>());
  else
    run(ContactReduceFunctor<false>());
  if (sums.bad_cells > 0)
    LIFTOFF_REQUIRE(false, "contact: " + std::to_string(sums.bad_cells) +
                               " cells have a non-finite spacing");
  out.force_N = sums.force_N;
  out.pitch_moment_Nm = sums.pitch_moment_Nm;
  out.roll_moment_Nm = sums.roll_moment_Nm;
  out.real_area_m2 = sums.real_area_m2;
  out.cells_in_contact = static_cast<int>(sums.cells_in_contact);
  out.friction_N = friction_coefficient * sums.force_N;
  // Friction gamma p dA acts on the slider along the disk velocity (cos, -sin)(skew) at the disk
  // plane, h_cg + d below the cg: its moments, in the eq. (3) convention, are (docs/contact.md)
  const double arm_sum = cg_height_m * sums.force_N + sums.force_spacing_Nm;  // sum p (h_cg+d) dA
  out.friction_pitch_moment_Nm = -friction_coefficient * std::cos(skew_rad) * arm_sum;
  out.friction_roll_moment_Nm = friction_coefficient * std::sin(skew_rad) * arm_sum;
  return out;
}

ContactForces AsperityContact::evaluate(ConstView2D spacing_m, const Clearance& cl, double x_g_m,
                                     double y_g_m, double cg_height_m, double skew_rad,
                                     double friction_coefficient, View2D pressure_out) const {
  return evaluate(spacing_m, cl.cv_centre_x_m, cl.cv_centre_y_m, cl.cv_width_x_m,
                  cl.cv_width_y_m, x_g_m, y_g_m, cg_height_m, skew_rad, friction_coefficient,
                  pressure_out);
}

void AsperityContact::pressure_field(ConstView2D spacing_m, View2D pressure_Pa,
                                  View2D area_fraction) const {
  const int nx = static_cast<int>(spacing_m.extent(0));
  const int ny = static_cast<int>(spacing_m.extent(1));
  LIFTOFF_REQUIRE(static_cast<int>(pressure_Pa.extent(0)) == nx &&
                      static_cast<int>(pressure_Pa.extent(1)) == ny,
                  "contact: pressure field must be nx x ny");
  const bool area = area_fraction.extent(0) > 0;
  LIFTOFF_REQUIRE(!area || (static_cast<int>(area_fraction.extent(0)) == nx &&
                            static_cast<int>(area_fraction.extent(1)) == ny),
                  "contact: area fraction field must be nx x ny");
  if (!enabled_) {
    Kokkos::deep_copy(pressure_Pa, 0.0);
    if (area) Kokkos::deep_copy(area_fraction, 0.0);
    return;
  }
  ContactPressureFunctor<ConstView2D, View2D> f{spacing_m, pressure_Pa, area_fraction, coef_,
                                                p_,        s_,          area};
  using Rows = typename decltype(f)::Rows;
  Kokkos::parallel_for("liftoff::Contact::pressure_field",
                       Kokkos::RangePolicy<ExecSpace, Rows>(0, nx), f);
}

void AsperityContact::pressure_field(ConstView1D spacing_m, View1D pressure_Pa,
                                  View1D area_fraction) const {
  const int n = static_cast<int>(spacing_m.extent(0));
  LIFTOFF_REQUIRE(static_cast<int>(pressure_Pa.extent(0)) == n,
                  "contact: pressure must have the spacing's length");
  const bool area = area_fraction.extent(0) > 0;
  LIFTOFF_REQUIRE(!area || static_cast<int>(area_fraction.extent(0)) == n,
                  "contact: area fraction must have the spacing's length");
  if (!enabled_) {
    Kokkos::deep_copy(pressure_Pa, 0.0);
    if (area) Kokkos::deep_copy(area_fraction, 0.0);
    return;
  }
  ContactPressureFunctor<ConstView1D, View1D> f{spacing_m, pressure_Pa, area_fraction, coef_,
                                                p_,        s_,          area};
  Kokkos::parallel_for("liftoff::Contact::pressure_points", RangePolicy(0, n), f);
}

}  // namespace liftoff
