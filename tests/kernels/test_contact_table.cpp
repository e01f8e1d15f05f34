// The contact lookup table against an independent quadrature, closed forms, asymptotes,
// continuity, monotonicity and extreme inputs. Values are taken through the device kernel
// (AsperityContact::pressure_field on 1-D Views) unless a test says otherwise.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "solver/contact.hpp"
#include "solver/error.hpp"
#include "tests/kernels/test_contact_reference.hpp"

namespace {
using namespace liftoff;
namespace ref = liftoff::test::contact_ref;

struct Samples {
  std::vector<double> p, a;
};
// Pressure (Pa) and area fraction at separations d (m), through the device kernel.
Samples device_eval(const AsperityContact& m, const std::vector<double>& d_m) {
  const int n = static_cast<int>(d_m.size());
  View1D d("d", n), p("p", n), a("a", n);
  auto hd = Kokkos::create_mirror_view(d);
  for (int i = 0; i < n; ++i) hd(i) = d_m[i];
  Kokkos::deep_copy(d, hd);
  m.pressure_field(ConstView1D(d), p, a);
  auto hp = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p);
  auto ha = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), a);
  Samples s;
  for (int i = 0; i < n; ++i) {
    s.p.push_back(hp(i));
    s.a.push_back(ha(i));
  }
  return s;
}
std::vector<double> h_range(double lo, double hi, int n) {
  std::vector<double> h;
  for (int i = 0; i < n; ++i) h.push_back(lo + (hi - lo) * i / (n - 1));
  return h;
}
double rel(double a, double b) { return std::fabs(a - b) / std::fabs(b); }

// Max relative error of pressure and area against the reference at h (units of sigma).
void expect_matches_reference(const Contact& c, const AsperityContact& m,
                              const std::vector<double>& h, double tol, const char* what) {
  std::vector<double> d;
  for (double x : h) d.push_back(x * c.sigma_m);
  const Samples s = device_eval(m, d);
  double ep = 0, ea = 0, hp = 0, ha = 0;
  for (size_t i = 0; i < h.size(); ++i) {
    const auto r = ref::ceb(c, d[i]);
    ASSERT_GT(r.pressure_Pa, 0.0) << "h = " << h[i];
    const double e1 = rel(s.p[i], r.pressure_Pa), e2 = rel(s.a[i], r.area_fraction);
    if (e1 > ep) { ep = e1; hp = h[i]; }
    if (e2 > ea) { ea = e2; ha = h[i]; }
  }
  EXPECT_LE(ep, tol) << what << ": pressure, worst at h = " << hp;
  EXPECT_LE(ea, tol) << what << ": area, worst at h = " << ha;
}

// 1. Table vs the independent quadrature: rel err <= 1e-6 for h in [-3, 6].
void table_matches_quadrature() {
  const auto h = h_range(-3.0, 6.0, 577);  // 577 points: off the table nodes
  for (double w : {0.1, 1.0, 10.0, 1e6}) {
    const Contact c = ref::ceb_case(w);
    const AsperityContact m(c);
    EXPECT_NEAR(m.omega_c_over_sigma(), w, 1e-9 * w);
    EXPECT_LE(m.table_error(), m.accuracy_target());
    expect_matches_reference(c, m, h, 1e-6, "CEB");
  }
  const Contact g = ref::gw_case();
  expect_matches_reference(g, AsperityContact(g), h, 1e-6, "GW");
}

// 2. Closed forms. GW area = pi eta R sigma F1(h); dF1/dh = -F0; F_{3/2}(0) = 0.43002;
//    omega_c -> inf turns CEB into GW.
void closed_forms_and_gw_limit() {
  const Contact g = ref::gw_case();
  const AsperityContact gw(g);
  const double ascale = ref::kPi * g.density_per_m2 * g.asperity_radius_m * g.sigma_m;
  const double pscale = g.density_per_m2 * (4.0 / 3.0) * g.elastic_modulus_Pa *
                        std::sqrt(g.asperity_radius_m) * std::pow(g.sigma_m, 1.5);
  const auto h = h_range(-3.0, 6.0, 301);
  std::vector<double> d, dp, dm;
  const double dh = 1e-3;
  for (double x : h) {
    d.push_back(x * g.sigma_m);
    dp.push_back((x + dh) * g.sigma_m);
    dm.push_back((x - dh) * g.sigma_m);
  }
  const Samples s = device_eval(gw, d), sp = device_eval(gw, dp), sm = device_eval(gw, dm);
  for (size_t i = 0; i < h.size(); ++i) {
    EXPECT_LE(rel(s.a[i] / ascale, ref::F1(h[i])), 1e-6) << "F1 at h = " << h[i];
    if (h[i] <= 3.0) {
      const double deriv = (sp.a[i] - sm.a[i]) / (2.0 * dh) / ascale;
      EXPECT_LE(rel(-deriv, ref::F0(h[i])), 2e-5) << "F0 at h = " << h[i];
    }
  }
  EXPECT_NEAR(gw.pressure_Pa(0.0) / pscale, 0.43002, 5e-6);
  // Second moment: F2 = int (s-h)^2 phi checks the reference quadrature itself.
  for (double x : {-2.0, 0.0, 1.5, 4.0})
    EXPECT_LE(rel(ref::integrate([x](double s) { return (s - x) * (s - x) * ref::pdf(s); }, x, 40.0),
                  ref::F2(x)), 1e-10);
  // CEB with omega_c/sigma = 1e6 equals GW (both through the kernel)
  const Contact c = ref::ceb_case(1e6);
  const AsperityContact ceb(c);
  const Samples sc = device_eval(ceb, d);
  for (size_t i = 0; i < h.size(); ++i) {
    EXPECT_LE(rel(sc.p[i], s.p[i]), 1e-7) << "h = " << h[i];
    EXPECT_LE(rel(sc.a[i], s.a[i]), 1e-7) << "h = " << h[i];
  }
}

// 3. Continuity (no jump anywhere, in particular where the plastic branch takes over near
//    h = -w and at the table ends) and monotone decrease with separation. A walk with step
//    1e-4 sigma: every relative step must stay below |d ln G/dh| * step <= 14 * 1e-4.
void continuous_and_monotone() {
  for (double w : {0.1, 1.0, 10.0, 1e6, -1.0}) {  // -1: GW
    const Contact c = w > 0 ? ref::ceb_case(w) : ref::gw_case();
    const AsperityContact m(c);
    const double step = 1e-4;
    std::vector<double> h;
    for (double x = -20.0; x < m.table_params().h_hi - 0.01; x += step) h.push_back(x);
    if (w > 20.0)
      for (double x = -w - 6.0; x < -w + 6.0; x += 10 * step) h.push_back(x);
    std::vector<double> d;
    for (double x : h) d.push_back(x * c.sigma_m);
    const Samples s = device_eval(m, d);
    double worst_p = 0, worst_a = 0;
    int increases = 0;
    for (size_t i = 1; i < h.size(); ++i) {
      if (h[i] < h[i - 1]) continue;  // start of the second walk
      const double dx = h[i] - h[i - 1];
      worst_p = std::max(worst_p, std::fabs(s.p[i] - s.p[i - 1]) / s.p[i - 1] / dx);
      worst_a = std::max(worst_a, std::fabs(s.a[i] - s.a[i - 1]) / s.a[i - 1] / dx);
      if (!(s.p[i] < s.p[i - 1]) || !(s.a[i] < s.a[i - 1])) ++increases;
    }
    // |d ln G/dh| <= h + 2.5/h + margin at the top end (h < 8.5): 14 is a safe bound; a jump
    // of even 1e-3 relative would show up as 10.
    EXPECT_LE(worst_p, 14.0) << "w = " << w;
    EXPECT_LE(worst_a, 14.0) << "w = " << w;
    EXPECT_EQ(increases, 0) << "w = " << w;
    // The table ends: asymptote meets table at h_lo; far above, zero.
    const double lo = m.table_params().h_lo, hi = m.table_params().h_hi;
    const Samples e = device_eval(m, {(lo - 1e-9) * c.sigma_m, (lo + 1e-9) * c.sigma_m,
                                      (hi - 1e-9) * c.sigma_m, hi * c.sigma_m, 0.0, 1.0});
    EXPECT_LE(rel(e.p[0], e.p[1]), 1e-7) << "asymptote/table at h_lo, w = " << w;
    EXPECT_LE(rel(e.a[0], e.a[1]), 1e-7) << "asymptote/table at h_lo, w = " << w;
    EXPECT_LE(e.p[2], 1e-16 * e.p[4]) << "cut-off jump at h_hi, w = " << w;
    EXPECT_LE(e.a[2], 1e-15 * e.a[4]) << "cut-off jump at h_hi, w = " << w;
    EXPECT_EQ(e.p[3], 0.0);
    EXPECT_EQ(e.p[5], 0.0);
    EXPECT_EQ(e.a[5], 0.0);
  }
}

// 4. Deep interference below the table: the moment-series asymptote against the quadrature,
//    and its analytic limits: GW F_{3/2}(h) ~ |h|^{3/2} (1 + 3/(8 h^2) + 9/(128 h^4)),
//    fully plastic G_p ~ (3/2) sqrt(w) (-2h - w), area ~ -2h - w.
void deep_interference_asymptote() {
  std::vector<double> h = h_range(-60.0, -12.0001, 97);
  for (double w : {0.1, 1.0, 10.0, 30.0, 1e6}) {
    const Contact c = ref::ceb_case(w);
    expect_matches_reference(c, AsperityContact(c), h, 1e-6, "CEB deep");
  }
  const Contact g = ref::gw_case();
  expect_matches_reference(g, AsperityContact(g), h, 1e-6, "GW deep");

  const AsperityContact gw(g);
  const double pscale = gw.scales().pressure_scale_Pa;
  for (double x : {-1e2, -1e4, -1e8}) {
    const double a = -x;
    const double limit = std::pow(a, 1.5) * (1.0 + 3.0 / (8.0 * a * a) + 9.0 / (128.0 * a * a * a * a));
    EXPECT_LE(rel(gw.pressure_Pa(x * g.sigma_m) / pscale, limit), 1e-12) << "GW h = " << x;
    EXPECT_LE(rel(gw.area_fraction(x * g.sigma_m) / gw.scales().area_scale, a), 1e-14);
  }
  for (double w : {0.1, 10.0}) {
    const Contact c = ref::ceb_case(w);
    const AsperityContact m(c);
    for (double x : {-1e2, -1e4, -1e8}) {
      EXPECT_LE(rel(m.pressure_Pa(x * c.sigma_m) / m.scales().pressure_scale_Pa,
                    1.5 * std::sqrt(w) * (-2.0 * x - w)), 1e-12) << "w = " << w << " h = " << x;
      EXPECT_LE(rel(m.area_fraction(x * c.sigma_m) / m.scales().area_scale, -2.0 * x - w), 1e-12);
    }
  }
}

// 5. Extreme inputs where the CML codes fail: Y = 1e12 Pa (omega_c/sigma up to ~1e7),
//    sigma from 0.1 to 10 nm, negative separations: finite and accurate.
void extreme_inputs() {
  for (double sigma : {0.1e-9, 1e-9, 10e-9}) {
    Contact c = ref::ceb_case(1.0, sigma);
    c.yield_strength_Pa = 1e12;
    c.elastic_modulus_Pa = 1e10;
    const AsperityContact m(c);
    EXPECT_GT(m.omega_c_over_sigma(), 1e4) << sigma;
    std::vector<double> h = h_range(-3.0, 6.0, 37);
    for (double x : {-12.5, -40.0, -1e3, -1e5}) h.push_back(x);
    expect_matches_reference(c, m, h, 1e-6, "Y = 1e12");
    // finite everywhere, including absurd separations
    const Samples s = device_eval(m, {-1.0, -1e-3, -1e-6, 0.0, 1e-6, 1.0, 1e300, -1e300});
    for (size_t i = 0; i < s.p.size(); ++i) {
      EXPECT_TRUE(std::isfinite(s.p[i]) && std::isfinite(s.a[i])) << i;
      EXPECT_GE(s.p[i], 0.0);
    }
  }
}

// 6. The spacing is chosen from the accuracy target: a looser target gives a coarser table that
//    still meets its own target against the independent reference.
void spacing_follows_accuracy() {
  const Contact c = ref::ceb_case(1.0);
  const AsperityContact loose(c, 1e-5), tight(c, 1e-9);
  EXPECT_GT(loose.table_spacing(), 3.0 * tight.table_spacing());
  const auto h = h_range(-3.0, 6.0, 211);
  expect_matches_reference(c, loose, h, 1.5e-5, "accuracy 1e-5");
  expect_matches_reference(c, tight, h, 2e-9, "accuracy 1e-9");
}

// 7. Bad parameters are refused with the field named; contact off gives zero.
void bad_input_and_off() {
  Contact c = ref::ceb_case(1.0);
  c.sigma_m = 0.0;
  try {
    AsperityContact m(c, AsperityContact::kDefaultAccuracy, "case.toml");
    FAIL() << "sigma = 0 accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "contact.sigma");
    EXPECT_EQ(e.file(), "case.toml");
  }
  c = ref::ceb_case(1.0);
  c.yield_strength_Pa = -1.0;
  EXPECT_THROW(AsperityContact{c}, InputError);
  c = ref::ceb_case(1.0);
  c.poisson_ratio = 0.7;
  EXPECT_THROW(AsperityContact{c}, InputError);
  c = ref::ceb_case(1.0);
  c.density_per_m2 = std::nan("");
  EXPECT_THROW(AsperityContact{c}, InputError);
  c = ref::ceb_case(1.0);
  c.model = ContactModel::None;
  const AsperityContact off(c);
  EXPECT_FALSE(off.enabled());
  const Samples s = device_eval(off, {-1e-9, 0.0});
  EXPECT_EQ(s.p[0], 0.0);
  EXPECT_EQ(s.a[1], 0.0);
}
// 1b. The table builds for any omega_c/sigma, not only the four above: a sign change of the
//     h-derivative inside the elastic interval once stalled the set-up quadrature (the
//     Nutcracker-like slider's R = 1 um, Y = 6 GPa gives omega_c/sigma = 7.7).
void table_builds_for_any_plasticity_index() {
  const auto h = h_range(-3.0, 6.0, 41);
  for (int k = 0; k <= 24; ++k) {
    const double w = 0.05 * std::pow(10.0, 7.3 * k / 24.0);  // 0.05 ... 1e6
    const Contact c = ref::ceb_case(w);
    const AsperityContact m(c);
    EXPECT_LE(m.table_error(), m.accuracy_target()) << "omega_c/sigma = " << w;
    expect_matches_reference(c, m, h, 1e-6, "CEB sweep");
  }
  Contact nut;  // the parameters that failed
  nut.model = ContactModel::ChangEtsionBogy;
  nut.sigma_m = 3e-9;
  nut.density_per_m2 = 1e13;
  nut.asperity_radius_m = 1e-6;
  nut.elastic_modulus_Pa = 1e11;
  nut.poisson_ratio = 0.3;
  nut.yield_strength_Pa = 6e9;
  const AsperityContact m(nut);
  EXPECT_NEAR(m.omega_c_over_sigma(), 7.7, 0.1);
  expect_matches_reference(nut, m, h, 1e-6, "R = 1 um");
}

// 8. The lookup's arithmetic helpers (kernels/types.hpp). fused_mul_add rounds once exactly
// where kFusedMultiplyAdd says so, in its scalar, pair and quad forms alike: (1 + e)(1 - e) - 1
// with e = 2^-30 is -2^-60 exactly, and 0 when the product is rounded first. split_whole(u, s)
// gives the interval k = floor(u s) (or the next whole number either way within an ulp of one)
// with tau = u s - k to an ulp of u s, the same bits in every lane form and from split_whole_store,
// for u s from 0 to past the table's size. join_blocks_aligned gives join_pairs_aligned's lanes.
void lookup_arithmetic() {
  const double e = std::ldexp(1.0, -30), a = 1.0 + e, b = 1.0 - e;
  const double want = kFusedMultiplyAdd ? -std::ldexp(1.0, -60) : 0.0;
  EXPECT_EQ(fused_mul_add(a, b, -1.0), want);
  const DoublePair p2 = fused_mul_add(splat(a), splat(b), splat(-1.0));
  EXPECT_EQ(p2.first(), want);
  EXPECT_EQ(p2.second(), want);
  const DoubleQuad q4 =
      fused_mul_add(lanes_of<DoubleQuad>(a), lanes_of<DoubleQuad>(b), lanes_of<DoubleQuad>(-1.0));
  for (int l = 0; l < 4; ++l) EXPECT_EQ(q4.lane(l), want) << "lane " << l;

  const double s = 213.42;  // ~ the default table's 1/spacing
  int bad = 0;
  for (int n = 0; n < 40000; ++n) {
    // whole-number products, their neighbours and points in between
    const double x = 0.25 * n + (n % 7 == 0 ? 1e-13 : 0.0);
    double u[4];
    for (int l = 0; l < 4; ++l) u[l] = (x + 0.37 * l) / s;
    long k1[4], k2[4], k4[4];
    double t1[4];
    for (int l = 0; l < 4; ++l) t1[l] = split_whole(u[l], s, k1[l]);
    const DoublePair ta = split_whole(pair_of(u[0], u[1]), splat(s), k2);
    const DoublePair tb = split_whole(pair_of(u[2], u[3]), splat(s), k2 + 2);
    const DoubleQuad tq = split_whole(load_lanes<DoubleQuad>(u), lanes_of<DoubleQuad>(s), k4);
    long k5[4];
    const DoubleQuad ts = split_whole_store(load_lanes<DoubleQuad>(u), lanes_of<DoubleQuad>(s), k5);
    long k6[2];
    const DoublePair tp = split_whole_store(pair_of(u[0], u[1]), splat(s), k6);
    const double t2[4] = {ta.first(), ta.second(), tb.first(), tb.second()};
    for (int l = 0; l < 4; ++l) {
      const long double exact = static_cast<long double>(u[l]) * s;  // 64-bit mantissa
      const long double ulp = 2.3e-16L * std::max(1.0L, exact);      // of u s
      // k = floor(u s), or the next whole number either way where u s is within an ulp of it
      const bool k_ok = exact - k1[l] >= -ulp && exact - k1[l] <= 1.0L + ulp;
      const bool t_ok = std::fabs(static_cast<long double>(t1[l]) - (exact - k1[l])) <= ulp &&
                        t1[l] >= -ulp && t1[l] <= 1.0L + ulp;
      const bool same = k2[l] == k1[l] && k4[l] == k1[l] && t2[l] == t1[l] && tq.lane(l) == t1[l] &&
                        k5[l] == k1[l] && ts.lane(l) == t1[l] &&
                        (l >= 2 || (k6[l] == k1[l] && tp.lane(l) == t1[l]));
      if (!(k_ok && t_ok && same) && ++bad <= 5)
        ADD_FAILURE() << "u s = " << static_cast<double>(exact) << ": k " << k1[l] << " (pair "
                      << k2[l] << ", quad " << k4[l] << "), tau " << t1[l] << " (pair " << t2[l]
                      << ", quad " << tq.lane(l) << ")";
    }
  }
  EXPECT_EQ(bad, 0);

  // join_blocks_aligned: lane pairs m of two 8-double blocks, as join_pairs_aligned gives them
  alignas(32) double blocks[16];
  for (int i = 0; i < 16; ++i) blocks[i] = 1.0 + i;
  DoubleQuad q[4];
  join_blocks_aligned(blocks, blocks + 8, q);
  for (int m = 0; m < 4; ++m) {
    const DoubleQuad r = join_pairs_aligned(blocks + 2 * m, blocks + 8 + 2 * m);
    for (int l = 0; l < 4; ++l) {
      EXPECT_EQ(q[m].lane(l), blocks[(l < 2 ? 0 : 8) + 2 * m + l % 2]) << m << " " << l;
      EXPECT_EQ(r.lane(l), q[m].lane(l)) << m << " " << l;
    }
  }
}

}  // namespace

TEST(ContactTable, BuildsForAnyPlasticityIndex) { table_builds_for_any_plasticity_index(); }
TEST(ContactTable, MatchesIndependentQuadrature) { table_matches_quadrature(); }
TEST(ContactTable, ClosedFormsAndGreenwoodWilliamsonLimit) { closed_forms_and_gw_limit(); }
TEST(ContactTable, ContinuousAndMonotone) { continuous_and_monotone(); }
TEST(ContactTable, DeepInterferenceAsymptote) { deep_interference_asymptote(); }
TEST(ContactTable, ExtremeInputs) { extreme_inputs(); }
TEST(ContactTable, SpacingFollowsAccuracy) { spacing_follows_accuracy(); }
TEST(ContactTable, BadInputAndOff) { bad_input_and_off(); }
TEST(ContactTable, LookupArithmetic) { lookup_arithmetic(); }
