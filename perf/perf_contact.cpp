// perf_contact: cells per second of the contact table kernel (force/moment reduction and the
// per-cell pressure field) against, in the same run, (a) a kernel doing the CEB integral by
// quadrature in every cell and (b) a plain copy of the spacing field (the memory-bound limit).
// Default 257^2 (ctest); --full adds 1025^2; --sizes a,b,c replaces both. Fence before every timer read.
#include <Kokkos_Core.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "kernels/contact.hpp"
#include "kernels/types.hpp"
#include "perf/perf_args.hpp"
#include "solver/contact.hpp"

namespace {
using namespace liftoff;

// G_p(h) and G_a(h) by composite 8-point Gauss-Legendre on v in [0, vmax] (u = v^2 removes the
// u^{3/2} endpoint behaviour), plastic part and area in closed form: what one would do per cell
// without a table. n_panels is chosen in main() so that its accuracy matches the table's.
struct QuadratureReduce {
  using value_type = double;
  ConstView2D spacing_m;
  ConstView1D width_x_m, width_y_m;
  ContactTableParams p;
  ContactScales s;
  int n_panels = 16;

  KOKKOS_INLINE_FUNCTION static void integrals(const ContactTableParams& p, int n_panels, double h,
                                               double& gp, double& ga) {
    const double x[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267,
                         0.9602898564975363};
    const double wt[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745,
                          0.1012285362903763};
    if (!(h < p.h_hi)) {
      gp = ga = 0.0;
      return;
    }
    const double vmax = kmath::fmin(p.greenwood_williamson ? 1e300 : kmath::sqrt(p.w),
                                    kmath::sqrt(40.0 - h));
    const double dv = vmax / n_panels;
    double ie = 0.0;
    for (int k = 0; k < n_panels; ++k) {
      const double c = (k + 0.5) * dv, hw = 0.5 * dv;
      for (int q = 0; q < 4; ++q)
        for (int sgn = -1; sgn <= 1; sgn += 2) {
          const double v = c + sgn * hw * x[q];
          const double v2 = v * v;
          ie += wt[q] * hw * 2.0 * v2 * v2 * std_normal_pdf(h + v2);
        }
    }
    if (p.greenwood_williamson) {
      gp = ie;
      ga = gaussian_f1(h);
    } else {
      const double t = h + p.w;
      gp = ie + p.plastic_factor * (2.0 * gaussian_f1(t) + p.w * gaussian_f0(t));
      ga = gaussian_f1(h) + gaussian_f1(t);
    }
  }
  KOKKOS_INLINE_FUNCTION void operator()(const int i, const int j, double& force) const {
    double gp, ga;
    integrals(p, n_panels, spacing_m(i, j) * s.inv_sigma, gp, ga);
    force += s.pressure_scale_Pa * gp * width_x_m(i) * width_y_m(j);
  }
};

struct CopyField {
  ConstView2D src;
  View2D dst;
  KOKKOS_INLINE_FUNCTION void operator()(const int i, const int j) const { dst(i, j) = src(i, j); }
};

// Max relative error of the quadrature kernel's G_p against the table over h in [-3, 6].
struct QuadratureError {
  using value_type = double;
  TableView coef;
  ContactTableParams p;
  int n_panels;
  KOKKOS_INLINE_FUNCTION void operator()(const int k, double& e) const {
    const double h = -3.0 + 9.0 * k / 900.0;
    double gq, aq, gt, at;
    QuadratureReduce::integrals(p, n_panels, h, gq, aq);
    contact_integrals(coef, p, h, gt, at);
    const double r = kmath::fabs(gq - gt) / gt;
    if (r > e) e = r;
  }
};

struct Result {
  int n;
  int cells_in_contact;
  double table_s, table_store_s, field_s, quad_s, copy_s;
  double quad_err;
  int panels;
};

Result run(const AsperityContact& model, int n, const Contact& c, bool all_in_contact) {
  const double L = 1.25e-3, W = 1.0e-3;
  View1D cx("cx", n), cy("cy", n), wx("wx", n), wy("wy", n);
  auto hcx = Kokkos::create_mirror_view(cx), hwx = Kokkos::create_mirror_view(wx);
  auto hcy = Kokkos::create_mirror_view(cy), hwy = Kokkos::create_mirror_view(wy);
  for (int i = 0; i < n; ++i) {
    const double f0 = i == 0 ? 0.0 : (i - 0.5) / (n - 1), f1 = i == n - 1 ? 1.0 : (i + 0.5) / (n - 1);
    hcx(i) = 0.5 * (f0 + f1) * L;
    hwx(i) = (f1 - f0) * L;
    hcy(i) = 0.5 * (f0 + f1) * W;
    hwy(i) = (f1 - f0) * W;
  }
  Kokkos::deep_copy(cx, hcx);
  Kokkos::deep_copy(wx, hwx);
  Kokkos::deep_copy(cy, hcy);
  Kokkos::deep_copy(wy, hwy);
  // Every cell inside the table (worst case: each cell does a lookup and adds to the sums):
  // separations from -3 sigma to 8 sigma across the slider.
  View2D spacing("spacing", n, n), copy("copy", n, n), pressure("pressure", n, n);
  const double sigma = c.sigma_m;
  if (all_in_contact) {
    Kokkos::parallel_for("perf_contact::fill", MDPolicy2D({0, 0}, {n, n}),
                         KOKKOS_LAMBDA(const int i, const int j) {
                           spacing(i, j) = sigma * (-3.0 + 11.0 * (i + j) / (2.0 * (n - 1)));
                         });
  } else {
    // take-off-like: a crowned, cambered slider touching near the trailing-edge centre;
    // about 5% of the cells lie within the table (d < 8.5 sigma), the rest take the early exit
    Kokkos::parallel_for("perf_contact::fill", MDPolicy2D({0, 0}, {n, n}),
                         KOKKOS_LAMBDA(const int i, const int j) {
                           const double u = double(i) / (n - 1), v = double(j) / (n - 1);
                           spacing(i, j) = sigma * (0.5 + 400.0 * (1.0 - u) * (1.0 - u) +
                                                    200.0 * (v - 0.5) * (v - 0.5));
                         });
  }
  Kokkos::fence();
  Result r{};
  r.n = n;
  Kokkos::Timer timer;
  // The shared 2-core machine is often oversubscribed: report the fastest of the repetitions
  // (each fenced), which filters out time slices lost to other processes.
  auto time_it = [&](int reps, auto&& body) {
    body();  // warm-up
    Kokkos::fence();
    double best = 1e300;
    for (int k = 0; k < reps; ++k) {
      timer.reset();
      body();
      Kokkos::fence();
      best = std::min(best, timer.seconds());
    }
    return best;
  };
  const double cells = double(n) * n;
  const int reps = static_cast<int>(std::max(30.0, 2e8 / cells / 5));
  ContactForces f{};
  r.table_s = time_it(reps, [&] {
    f = model.evaluate(spacing, cx, cy, wx, wy, 0.5 * L, 0.5 * W, 0.2e-3, 0.1, 0.2);
  });
  // the same with the per-cell pressure stored as well (the take-off's snapshot steps)
  r.table_store_s = time_it(reps, [&] {
    model.evaluate(spacing, cx, cy, wx, wy, 0.5 * L, 0.5 * W, 0.2e-3, 0.1, 0.2, pressure);
  });
  View2D none;
  r.field_s = time_it(reps, [&] { model.pressure_field(spacing, pressure, none); });
  CopyField cp{spacing, copy};
  r.copy_s = time_it(reps, [&] {
    Kokkos::parallel_for("perf_contact::copy", MDPolicy2D({0, 0}, {n, n}), cp);
  });
  // quadrature: the fewest panels (powers of 2) that match the table's accuracy
  QuadratureReduce q{spacing, wx, wy, model.table_params(), model.scales(), 4};
  for (q.n_panels = 1; q.n_panels <= 256; q.n_panels *= 2) {
    double e = 0;
    Kokkos::parallel_reduce("perf_contact::quadrature_error", RangePolicy(0, 901),
                            QuadratureError{model.table(), model.table_params(), q.n_panels},
                            Kokkos::Max<double>(e));
    r.quad_err = e;
    if (e <= 2.0 * model.table_error()) break;
  }
  r.panels = q.n_panels;
  double fq = 0;
  r.quad_s = time_it(n > 500 ? 2 : 3, [&] {
    Kokkos::parallel_reduce("perf_contact::quadrature", MDPolicy2D({0, 0}, {n, n}), q, fq);
  });
  r.cells_in_contact = f.cells_in_contact;
  const double dev = std::fabs(fq / f.force_N - 1.0);
  std::printf("  n = %d: table force %.6e N, quadrature force %.6e N (rel diff %.1e)\n", n,
              f.force_N, fq, dev);
  if (dev > 1e-6) {
    std::printf("ERROR: quadrature and table forces disagree\n");
    std::exit(1);
  }
  return r;
}
}  // namespace

int main(int argc, char** argv) {
  bool full = false;
  std::vector<int> sizes_arg;  // --sizes a,b,c (perf/gpu-check.sh)
  liftoff::perf::ArgReader args(argc, argv, "perf_contact");
  while (args.next()) {
    if (args.is("--full")) full = true;
    else if (args.is("--sizes"))
      for (int n : args.int_list())
        if (n >= 3) sizes_arg.push_back(n);
  }
  Kokkos::initialize(argc, argv);
  // Two CEB parameter sets: Y = 15 GPa (omega_c/sigma ~ 0.8: the elastic integral spans a
  // short range, the cheapest case for per-cell quadrature) and Y = 1e12 Pa as in the public
  // CML samples (omega_c/sigma ~ 4e3: GW-like, the quadrature must resolve the whole tail).
  for (double yield : {1.5e10, 1e12}) {
    Contact c;
    c.model = ContactModel::ChangEtsionBogy;
    c.sigma_m = 3e-9;
    c.density_per_m2 = 5e14;
    c.asperity_radius_m = 20e-9;
    c.elastic_modulus_Pa = 1.1e11;
    c.poisson_ratio = 0.3;
    c.yield_strength_Pa = yield;
    c.friction_coefficient = 0.2;
    Kokkos::Timer build;
    const AsperityContact model(c);
    const double build_s = build.seconds();
    std::printf("perf_contact: %s, CEB Y = %.3g Pa, omega_c/sigma = %.4g, table %d intervals, spacing %.4g sigma, "
                "error %.2e (target %.0e), built in %.3f s\n",
                execution_space_description().c_str(), yield, model.omega_c_over_sigma(),
                model.table_params().n_intervals, model.table_spacing(), model.table_error(),
                model.accuracy_target(), build_s);
    std::vector<int> sizes{257};
    if (full) sizes.push_back(1025);
    if (!sizes_arg.empty()) sizes = sizes_arg;
    for (int n : sizes)
      for (bool all : {true, false}) {
        const Result r = run(model, n, c, all);
        const double cells = double(n) * n;
        std::printf(
            "  %4d^2 %s (%.1f%% of cells in contact) cells/s: table+reduce %.3e (%.3f ms), "
            "pressure field %.3e, copy %.3e, quadrature %.3e (%d panels x 8 points, err %.1e), "
            "table+reduce+store %.3e\n",
            n, all ? "all-in-table" : "take-off-like", 100.0 * r.cells_in_contact / cells,
            cells / r.table_s, 1e3 * r.table_s, cells / r.field_s, cells / r.copy_s,
            cells / r.quad_s, r.panels, r.quad_err, cells / r.table_store_s);
        const double speedup = r.quad_s / r.table_s, vs_copy = r.table_s / r.copy_s;
        std::printf("  %4d^2 %s: table+reduce %.0fx faster than quadrature (target >= 100x: %s); "
                    "table+reduce / copy time %.2f (target <= 3: %s); pressure field / copy %.2f\n",
                    n, all ? "all-in-table" : "take-off-like", speedup,
                    speedup >= 100 ? "met" : "MISSED", vs_copy, vs_copy <= 3.0 ? "met" : "MISSED",
                    r.field_s / r.copy_s);
      }
  }
  Kokkos::finalize();
  return 0;
}
