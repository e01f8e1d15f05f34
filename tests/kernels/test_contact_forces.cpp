// Contact force, moments, friction and real area over a slider's control volumes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "solver/contact.hpp"
#include "solver/error.hpp"
#include "tests/kernels/test_contact_reference.hpp"

namespace {
using namespace liftoff;
namespace ref = liftoff::test::contact_ref;

// Node-centred control volumes of a uniform grid (as solver/grid.hpp builds them): nodes
// i L/(n-1), faces midway, half cells at the edges; centres are the CV midpoints.
struct Axis {
  View1D centre, width;
  std::vector<double> c, w;
};
Axis make_axis(int n, double extent) {
  Axis a;
  std::vector<double> f(n + 1);
  f[0] = 0.0;
  f[n] = extent;
  for (int i = 1; i < n; ++i) f[i] = (i - 0.5) * extent / (n - 1);
  a.centre = View1D("c", n);
  a.width = View1D("w", n);
  auto hc = Kokkos::create_mirror_view(a.centre);
  auto hw = Kokkos::create_mirror_view(a.width);
  for (int i = 0; i < n; ++i) {
    a.c.push_back(0.5 * (f[i] + f[i + 1]));
    a.w.push_back(f[i + 1] - f[i]);
    hc(i) = a.c.back();
    hw(i) = a.w.back();
  }
  Kokkos::deep_copy(a.centre, hc);
  Kokkos::deep_copy(a.width, hw);
  return a;
}
template <class F>
View2D make_spacing(const Axis& x, const Axis& y, F f) {
  const int nx = static_cast<int>(x.c.size()), ny = static_cast<int>(y.c.size());
  View2D s("spacing", nx, ny);
  auto h = Kokkos::create_mirror_view(s);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) h(i, j) = f(x.c[i], y.c[j]);
  Kokkos::deep_copy(s, h);
  return s;
}
ContactForces eval(const AsperityContact& m, const View2D& s, const Axis& x, const Axis& y,
                   double xg, double yg, double hcg, double skew, double mu,
                   View2D out = View2D()) {
  return m.evaluate(s, x.centre, y.centre, x.width, y.width, xg, yg, hcg, skew, mu, out);
}

const double L = 1.25e-3, W = 1.0e-3;

// Flat slider at uniform separation: F = L W p_c(d), moments about an off-centre cg exact,
// real area = L W (A_r/A), every cell in contact; the optional pressure output sums to F.
void flat_slider_uniform_separation() {
  for (double w : {0.1, 10.0, -1.0}) {
    const Contact c = w > 0 ? ref::ceb_case(w) : ref::gw_case();
    const AsperityContact m(c);
    const Axis x = make_axis(41, L), y = make_axis(33, W);
    for (double h : {-2.0, 0.5, 3.0}) {
      const double d = h * c.sigma_m;
      const View2D s = make_spacing(x, y, [d](double, double) { return d; });
      const double xg = 0.3 * L, yg = 0.7 * W;
      View2D p("p", 41, 33);
      const ContactForces f = eval(m, s, x, y, xg, yg, 0.0, 0.0, 0.0, p);
      const auto r = ref::ceb(c, d);
      EXPECT_LE(std::fabs(f.force_N / (L * W * r.pressure_Pa) - 1.0), 1e-6) << w << " " << h;
      EXPECT_LE(std::fabs(f.real_area_m2 / (L * W * r.area_fraction) - 1.0), 1e-6);
      // sum w_i (x_g - c_i) = x_g L - L^2/2 exactly
      EXPECT_NEAR(f.pitch_moment_Nm, f.force_N / L * (xg * L - 0.5 * L * L), 1e-12 * f.force_N * L);
      EXPECT_NEAR(f.roll_moment_Nm, f.force_N / W * (yg * W - 0.5 * W * W), 1e-12 * f.force_N * W);
      EXPECT_EQ(f.cells_in_contact, 41 * 33);
      EXPECT_EQ(f.friction_N, 0.0);
      auto hp = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p);
      double sum = 0;
      for (int i = 0; i < 41; ++i)
        for (int j = 0; j < 33; ++j) sum += hp(i, j) * x.w[i] * y.w[j];
      EXPECT_NEAR(sum, f.force_N, 1e-12 * f.force_N);
    }
  }
}

// Tilted slider: the moment equals the analytic integral, computed here by adaptive quadrature
// of p_c along the tilt. The grid sum is the midpoint rule on each CV; its error
// sum w^3/24 |f''| is below 4e-6 of F L for these tilts (G''/G <= h^2 <= 21, 4 sigma over L,
// 2001 nodes), the table's below 1e-6.
void tilted_slider_moments() {
  const Contact c = ref::ceb_case(1.0);
  const AsperityContact m(c);
  const double sig = c.sigma_m;
  const int n = 2001;
  // pitch: spacing 0.5 sigma at the trailing edge, 4.5 sigma at the leading edge
  {
    const Axis x = make_axis(n, L), y = make_axis(3, W);
    auto dfun = [&](double xx) { return sig * (0.5 + 4.0 * (L - xx) / L); };
    const View2D s = make_spacing(x, y, [&](double xx, double) { return dfun(xx); });
    const double xg = 0.5 * L, yg = 0.5 * W;
    const ContactForces f = eval(m, s, x, y, xg, yg, 0.0, 0.0, 0.0);
    const double P = W * L * ref::integrate([&](double u) { return ref::ceb(c, dfun(u * L)).pressure_Pa; }, 0.0, 1.0, 1e-10);
    const double Px = W * L * L * ref::integrate([&](double u) { return u * ref::ceb(c, dfun(u * L)).pressure_Pa; }, 0.0, 1.0, 1e-10);
    const double M = xg * P - Px;
    EXPECT_LE(std::fabs(f.force_N - P), 5e-6 * P);
    EXPECT_LE(std::fabs(f.pitch_moment_Nm - M), 5e-6 * P * L) << f.pitch_moment_Nm << " vs " << M;
    EXPECT_LT(f.pitch_moment_Nm, 0.0);  // load near the trailing edge lowers the pitch
    EXPECT_LE(std::fabs(f.roll_moment_Nm), 1e-12 * P * W);
  }
  // roll: spacing 0.2 sigma at y = W, 10.2 sigma at y = 0 (4001 nodes); part of the slider (beyond
  // h_hi = 8.5 sigma) is out of contact
  {
    const Axis x = make_axis(3, L), y = make_axis(2 * n - 1, W);
    auto dfun = [&](double yy) { return sig * (0.2 + 10.0 * (W - yy) / W); };
    const View2D s = make_spacing(x, y, [&](double, double yy) { return dfun(yy); });
    const double xg = 0.5 * L, yg = 0.4 * W;
    const ContactForces f = eval(m, s, x, y, xg, yg, 0.0, 0.0, 0.0);
    const double P = L * W * ref::integrate([&](double u) { return ref::ceb(c, dfun(u * W)).pressure_Pa; }, 0.0, 1.0, 1e-10);
    const double Py = L * W * W * ref::integrate([&](double u) { return u * ref::ceb(c, dfun(u * W)).pressure_Pa; }, 0.0, 1.0, 1e-10);
    EXPECT_LE(std::fabs(f.force_N - P), 5e-6 * P);
    EXPECT_LE(std::fabs(f.roll_moment_Nm - (yg * P - Py)), 5e-6 * P * W);
    int expect_cells = 0;
    for (double yy : y.c) expect_cells += dfun(yy) / sig < m.table_params().h_hi ? 3 : 0;
    EXPECT_EQ(f.cells_in_contact, expect_cells);
    EXPECT_LT(f.cells_in_contact, 3 * (2 * n - 1));
  }
}

// Friction gamma F along the disk velocity U (cos skew, -sin skew) at the disk plane, a
// distance h_cg + d below the cg: pitch moment -gamma F (h_cg + d) cos skew (it lowers the
// pitch, lifting the trailing edge, as in the paper's start-up), roll moment
// +gamma F (h_cg + d) sin skew.
void friction_moments() {
  const Contact c = ref::ceb_case(1.0);
  const AsperityContact m(c);
  const Axis x = make_axis(21, L), y = make_axis(17, W);
  const double d = 0.5 * c.sigma_m, hcg = 0.215e-3, mu = 0.3;
  const View2D s = make_spacing(x, y, [d](double, double) { return d; });
  const double pi = ref::kPi;
  const ContactForces f0 = eval(m, s, x, y, 0.5 * L, 0.5 * W, hcg, 0.0, mu);
  const double F = f0.force_N, arm = hcg + d;
  ASSERT_GT(F, 0.0);
  EXPECT_NEAR(f0.friction_N, mu * F, 1e-14 * F);
  EXPECT_NEAR(f0.friction_pitch_moment_Nm, -mu * F * arm, 1e-12 * mu * F * arm);
  EXPECT_LT(f0.friction_pitch_moment_Nm, 0.0);
  EXPECT_LE(std::fabs(f0.friction_roll_moment_Nm), 1e-15 * F * arm);
  const ContactForces f90 = eval(m, s, x, y, 0.5 * L, 0.5 * W, hcg, 0.5 * pi, mu);
  EXPECT_NEAR(f90.friction_roll_moment_Nm, mu * F * arm, 1e-12 * mu * F * arm);
  EXPECT_GT(f90.friction_roll_moment_Nm, 0.0);
  EXPECT_LE(std::fabs(f90.friction_pitch_moment_Nm), 1e-15 * F * arm);
  EXPECT_NEAR(f90.force_N, F, 1e-15 * F);
  const ContactForces f30 = eval(m, s, x, y, 0.5 * L, 0.5 * W, hcg, pi / 6.0, mu);
  EXPECT_NEAR(std::hypot(f30.friction_pitch_moment_Nm, f30.friction_roll_moment_Nm), mu * F * arm,
              1e-12 * mu * F * arm);
  EXPECT_NEAR(f30.friction_roll_moment_Nm / -f30.friction_pitch_moment_Nm, std::tan(pi / 6.0),
              1e-12);
  // the arm follows the local separation: interference shortens it
  const double dn = -2.0 * c.sigma_m;
  const View2D sn = make_spacing(x, y, [dn](double, double) { return dn; });
  const ContactForces fn = eval(m, sn, x, y, 0.5 * L, 0.5 * W, hcg, 0.0, mu);
  EXPECT_NEAR(fn.friction_pitch_moment_Nm, -mu * fn.force_N * (hcg + dn),
              1e-12 * mu * fn.force_N * hcg);
}

// Rows that mix every branch of the row loop: deep interference below the table (h < h_lo,
// the second pass), pairs of table cells (the pair path), pairs straddling a table end (cell
// by cell), cells above the table, and an odd last cell. The sums equal those of the
// per-point pressure and area (AsperityContact::pressure_Pa, area_fraction) in any order to
// 1e-13, the pressure output equals them cell by cell, and a row with -inf is reported.
void mixed_rows_with_deep_interference() {
  for (double w : {0.1, 1.0, 10.0, 1e6, -1.0})
    for (int ny : {61, 64}) {
      const Contact c = w > 0 ? ref::ceb_case(w) : ref::gw_case();
      const AsperityContact m(c);
      // the table's cubics are positive on every interval, so the pair path is on
      ASSERT_GT(m.table_params().pair_half, 0.0) << w;
      const double sig = c.sigma_m, lo = m.table_params().h_lo, hi = m.table_params().h_hi;
      const Axis x = make_axis(7, L), y = make_axis(ny, W);
      // along y: from 2 sigma below h_lo (deep) to 2 sigma above h_hi (no contact); x shifts it
      auto dfun = [&](double xx, double yy) {
        return sig * ((lo - 2.0) + (hi - lo + 4.0) * yy / W + 0.3 * xx / L);
      };
      const View2D s = make_spacing(x, y, dfun);
      View2D p("p", 7, ny);
      const double xg = 0.4 * L, yg = 0.6 * W, hcg = 2e-4, mu = 0.25;
      const ContactForces f = eval(m, s, x, y, xg, yg, hcg, 0.0, mu, p);
      double F = 0, Mx = 0, My = 0, A = 0, Fd = 0;
      int cells = 0, deep = 0;
      auto hp = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p);
      for (int i = 0; i < 7; ++i)
        for (int j = 0; j < ny; ++j) {
          const double d = dfun(x.c[i], y.c[j]);
          const double pc = m.pressure_Pa(d), dA = x.w[i] * y.w[j];
          EXPECT_EQ(hp(i, j), pc) << i << " " << j;
          F += pc * dA;
          Mx += pc * dA * (xg - x.c[i]);
          My += pc * dA * (yg - y.c[j]);
          Fd += pc * dA * d;
          A += m.area_fraction(d) * dA;
          cells += pc > 0.0;
          deep += d / sig < lo;
        }
      ASSERT_GT(deep, 7);
      ASSERT_LT(cells, 7 * ny);
      EXPECT_EQ(f.cells_in_contact, cells);
      EXPECT_NEAR(f.force_N, F, 1e-13 * F);
      EXPECT_NEAR(f.pitch_moment_Nm, Mx, 1e-13 * F * L);
      EXPECT_NEAR(f.roll_moment_Nm, My, 1e-13 * F * W);
      EXPECT_NEAR(f.real_area_m2, A, 1e-13 * A);
      EXPECT_NEAR(f.friction_pitch_moment_Nm, -mu * (hcg * F + Fd), 1e-12 * mu * F * hcg);
      // without the pressure output (the other instantiation of the reduction): the same sums
      const ContactForces g = eval(m, s, x, y, xg, yg, hcg, 0.0, mu);
      EXPECT_EQ(g.cells_in_contact, cells);
      EXPECT_NEAR(g.force_N, f.force_N, 1e-15 * F);
      EXPECT_NEAR(g.roll_moment_Nm, f.roll_moment_Nm, 1e-15 * F * W);
      EXPECT_NEAR(g.real_area_m2, f.real_area_m2, 1e-15 * A);
    }
  // a separation of -inf (deep branch) is reported like NaN
  const Contact c = ref::ceb_case(1.0);
  const AsperityContact m(c);
  const Axis x = make_axis(5, L), y = make_axis(5, W);
  const View2D b = make_spacing(x, y, [](double xx, double yy) {
    return xx > 1e-4 && yy > 5e-4 ? -std::numeric_limits<double>::infinity() : 1e-9;
  });
  EXPECT_THROW(eval(m, b, x, y, 0.5 * L, 0.5 * W, 1e-4, 0.0, 0.2), Error);
}

// The row loop's two widths, two and four cells per step (ContactReduceFunctor's Lanes; the
// build uses one of them, kernels/types.hpp kWideHostVectors), run here side by side on rows that
// take every branch: deep, the fast path in two-phase chunks and step by step, mixed steps, above
// the table, chunks that start inside the table and then fail the test in their first, middle or
// last step, and every remainder ny mod 4 with its last step fast, above the table or mixed. Both
// give the pressure bits of m.pressure_Pa cell by cell and the same count, and their sums equal
// those of a cell-by-cell loop here to 1e-13 (only the order of the additions differs). The
// field kernel (pressure_field on 2-D Views, the same line walk) gives the same pressure and area
// bits.
template <class Lanes>
ContactSums reduce_with(const AsperityContact& m, const View2D& s, const Axis& x, const Axis& y,
                        const View2D& p) {
  ContactReduceFunctor<true, Lanes> f;
  f.spacing_m = s;
  f.centre_x_m = x.centre;
  f.centre_y_m = y.centre;
  f.width_x_m = x.width;
  f.width_y_m = y.width;
  f.pressure_Pa = p;
  f.coef = m.table();
  f.p = m.table_params();
  f.s = m.scales();
  f.x_g_m = 0.4 * L;
  f.y_g_m = 0.6 * W;
  ContactSums sums;
  Kokkos::parallel_reduce("test::contact_lanes", RangePolicy(0, static_cast<int>(s.extent(0))), f,
                          sums);
  return sums;
}
void two_and_four_cells_per_step() {
  constexpr int nx = 14;
  for (double w : {0.1, 1.0, 1e6, -1.0}) {
    const Contact c = w > 0 ? ref::ceb_case(w) : ref::gw_case();
    const AsperityContact m(c);
    for (int ny : {2, 3, 5, 61, 62, 63, 64, 129, 130, 131, 132, 197}) {
      const double sig = c.sigma_m, lo = m.table_params().h_lo, hi = m.table_params().h_hi;
      const Axis x = make_axis(nx, L), y = make_axis(ny, W);
      // rows 0-2 span everything from below the table to above it; rows 3-5 lie inside the
      // table (the fast path in every step); rows 6-8 alternate inside / above it cell by cell;
      // rows 9-13 lie inside it but for one cell above it: in the middle of the row (9, 10),
      // the last cell (11), the first (12), the first of the last four (13)
      const View2D s = make_spacing(x, y, [&](double xx, double yy) {
        const int i = static_cast<int>(xx / L * (nx - 1) + 0.5),
                  j = static_cast<int>(yy / W * (ny - 1) + 0.5);
        if (i < 3) return sig * ((lo - 2.0) + (hi - lo + 4.0) * yy / W + 0.3 * xx / L);
        if (i < 6) return sig * (-2.0 + 6.0 * yy / W + 0.1 * i);
        if (i < 9) return sig * (j % 3 == 0 ? hi + 1.0 : 0.5 + 0.01 * j);
        const int out = i < 11    ? (37 * i) % ny
                        : i == 11 ? ny - 1
                        : i == 12 ? 0
                                  : std::max(ny - 4, 0);
        return sig * (j == out ? hi + 1.0 : -2.0 + 6.0 * yy / W + 0.1 * (i - 9));
      });
      View2D p2("p2", nx, ny), p4("p4", nx, ny);
      const ContactSums a = reduce_with<DoublePair>(m, s, x, y, p2);
      const ContactSums b = reduce_with<DoubleQuad>(m, s, x, y, p4);
      // the per-cell field kernel's line walk (pressure_field on 2-D Views), with and without
      // the area: the same bits cell by cell
      View2D pf("pf", nx, ny), af("af", nx, ny), pg("pg", nx, ny);
      m.pressure_field(s, pf, af);
      m.pressure_field(s, pg, View2D());
      auto hpf = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), pf);
      auto haf = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), af);
      auto hpg = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), pg);
      auto h2 = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p2);
      auto h4 = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p4);
      auto hs = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), s);
      ContactSums r;  // cell by cell
      const double xg = 0.4 * L, yg = 0.6 * W;
      for (int i = 0; i < nx; ++i)
        for (int j = 0; j < ny; ++j) {
          const double d = hs(i, j), pc = m.pressure_Pa(d), dA = x.w[i] * y.w[j];
          ASSERT_EQ(h2(i, j), h4(i, j)) << w << " " << ny << " " << i << " " << j;
          ASSERT_EQ(h2(i, j), pc) << w << " " << ny << " " << i << " " << j;
          ASSERT_EQ(hpf(i, j), pc) << w << " " << ny << " " << i << " " << j;
          ASSERT_EQ(hpg(i, j), pc) << w << " " << ny << " " << i << " " << j;
          ASSERT_EQ(haf(i, j), m.area_fraction(d)) << w << " " << ny << " " << i << " " << j;
          r.force_N += pc * dA;
          r.pitch_moment_Nm += pc * dA * (xg - x.c[i]);
          r.roll_moment_Nm += pc * dA * (yg - y.c[j]);
          r.force_spacing_Nm += pc * dA * d;
          r.real_area_m2 += m.area_fraction(d) * dA;
          r.cells_in_contact += pc > 0.0;
        }
      ASSERT_GT(r.force_N, 0.0);
      for (const ContactSums& e : {a, b}) {
        EXPECT_EQ(e.cells_in_contact, r.cells_in_contact) << w << " " << ny;
        EXPECT_EQ(e.bad_cells, 0);
        EXPECT_NEAR(e.force_N, r.force_N, 1e-13 * r.force_N) << w << " " << ny;
        EXPECT_NEAR(e.pitch_moment_Nm, r.pitch_moment_Nm, 1e-13 * r.force_N * L) << w << " " << ny;
        EXPECT_NEAR(e.roll_moment_Nm, r.roll_moment_Nm, 1e-13 * r.force_N * W) << w << " " << ny;
        EXPECT_NEAR(e.force_spacing_Nm, r.force_spacing_Nm, 1e-13 * r.force_N * 20.0 * sig)
            << w << " " << ny;
        EXPECT_NEAR(e.real_area_m2, r.real_area_m2, 1e-13 * r.real_area_m2) << w << " " << ny;
      }
    }
  }
}

// Far above the disk (d > h_hi sigma) nothing is in contact; a non-finite spacing is reported, not summed.
void no_contact_and_bad_spacing() {
  const Contact c = ref::ceb_case(1.0);
  const AsperityContact m(c);
  const Axis x = make_axis(9, L), y = make_axis(9, W);
  const View2D s = make_spacing(x, y, [](double, double) { return 30e-9; });  // 10 sigma
  const ContactForces f = eval(m, s, x, y, 0.5 * L, 0.5 * W, 1e-4, 0.1, 0.2);
  EXPECT_EQ(f.force_N, 0.0);
  EXPECT_EQ(f.cells_in_contact, 0);
  EXPECT_EQ(f.real_area_m2, 0.0);
  EXPECT_EQ(f.friction_pitch_moment_Nm, 0.0);
  const View2D b = make_spacing(x, y, [](double xx, double) { return xx > 1e-4 ? 1e-9 : std::nan(""); });
  EXPECT_THROW(eval(m, b, x, y, 0.5 * L, 0.5 * W, 1e-4, 0.0, 0.2), Error);
  // mismatched Views
  const Axis y2 = make_axis(8, W);
  EXPECT_THROW(eval(m, s, x, y2, 0.5 * L, 0.5 * W, 1e-4, 0.0, 0.2), Error);
}
}  // namespace

TEST(ContactForces, FlatSliderUniformSeparation) { flat_slider_uniform_separation(); }
TEST(ContactForces, TiltedSliderMoments) { tilted_slider_moments(); }
TEST(ContactForces, FrictionMoments) { friction_moments(); }
TEST(ContactForces, NoContactAndBadSpacing) { no_contact_and_bad_spacing(); }
TEST(ContactForces, MixedRowsWithDeepInterference) { mixed_rows_with_deep_interference(); }
TEST(ContactForces, TwoAndFourCellsPerStep) { two_and_four_cells_per_step(); }
