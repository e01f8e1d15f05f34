#pragma once
// A Reynolds-like model system for the multigrid tests and benchmark (tests/solver/
// test_multigrid.cpp, perf/perf_multigrid.cpp): on the unit square, node-centred control volumes,
//   div(F phi) - d/dx(G dphi/dx) - d/dy(k G dphi/dy) = S,   phi = 1 on the boundary,
// with G = H^3, H = 1 on "rails" and recess_h in the recesses (coefficient jump recess_h^3),
// k = anisotropy, F = u H (the Couette flux of the Reynolds equation, not divergence-free) with
// u given or set so that the largest cell Peclet number is peclet_max, Patankar's power-law
// upwinding, and
// an x-grid optionally graded towards both ends so that the thinnest cell has dy/dx = aspect.
#include <Eigen/Sparse>
#include <algorithm>
#include <cmath>
#include <vector>

#include "solver/stencil.hpp"

namespace liftoff::test {

struct ModelProblem {
  int nx = 65, ny = 65;
  double peclet_max = 1e3;
  double recess_h = 10.0;
  double anisotropy = 0.1;
  double aspect = 1.0;  ///< > 1: graded x grid whose smallest cell is dy / aspect wide
  /// > 0: the Couette velocity u itself (fixed physics as the grid is refined; the cell Peclet
  /// number then falls with the cell size); 0: u from peclet_max on this grid.
  double velocity = 0.0;
};

/// The velocity that gives cell Peclet number `peclet` on the rails of an n-node uniform grid.
inline double model_velocity(double peclet, int n) { return peclet * (n - 1); }

/// Film thickness pattern: side rails, a leading-edge cross rail, a thin centre rail and a
/// trailing pad (H = 1) in a recess (H = recess_h).
inline double model_film(double x, double y, double recess_h) {
  auto in = [](double v, double lo, double hi) { return v >= lo && v <= hi; };
  const bool rail = (in(x, 0.05, 0.95) && (in(y, 0.1, 0.2) || in(y, 0.8, 0.9))) ||
                    (in(x, 0.1, 0.18) && in(y, 0.1, 0.9)) ||
                    (in(x, 0.3, 0.95) && in(y, 0.48, 0.52)) ||
                    (in(x, 0.85, 0.93) && in(y, 0.4, 0.6));
  return rail ? 1.0 : recess_h;
}

/// Node positions on [0, 1]: uniform, or clustered at both ends (tanh) so that the first and
/// last cells are min_width wide.
inline std::vector<double> model_nodes(int n, double min_width) {
  std::vector<double> x(n);
  const double uniform = 1.0 / (n - 1);
  auto map = [n](int i, double beta) {
    const double s = static_cast<double>(i) / (n - 1);
    return beta < 1e-9 ? s : 0.5 * (1.0 + std::tanh(beta * (2.0 * s - 1.0)) / std::tanh(beta));
  };
  double beta = 0.0;
  if (min_width < uniform) {  // bisection on the stretching: first cell width decreases in beta
    double lo = 1e-9, hi = 20.0;
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      (map(1, mid) > min_width ? lo : hi) = mid;
    }
    beta = 0.5 * (lo + hi);
  }
  for (int i = 0; i < n; ++i) x[i] = map(i, beta);
  x[0] = 0.0;
  x[n - 1] = 1.0;
  return x;
}

/// Fills host copies of the model system's coefficients (allocating A) and copies them to A.
inline void build_model_problem(const ModelProblem& mp, Stencil5& A) {
  const int nx = mp.nx, ny = mp.ny;
  A.allocate(nx, ny, "model");
  const std::vector<double> y = model_nodes(ny, 1.0);
  const double dy_uniform = 1.0 / (ny - 1);
  const std::vector<double> x = model_nodes(nx, mp.aspect > 1.0 ? dy_uniform / mp.aspect : 1.0);
  auto face = [](const std::vector<double>& v, int i) {  // CV faces: midway, ends on the edges
    const int n = static_cast<int>(v.size());
    if (i <= 0) return v[0];
    if (i >= n) return v[n - 1];
    return 0.5 * (v[i - 1] + v[i]);
  };
  double dx_max = 0.0;
  for (int i = 0; i + 1 < nx; ++i) dx_max = std::max(dx_max, x[i + 1] - x[i]);
  const double u = mp.velocity > 0.0 ? mp.velocity : mp.peclet_max / dx_max;  // rails: Pe = u dx
  auto hP = Kokkos::create_mirror_view(A.aP);
  auto hE = Kokkos::create_mirror_view(A.aE);
  auto hW = Kokkos::create_mirror_view(A.aW);
  auto hN = Kokkos::create_mirror_view(A.aN);
  auto hS = Kokkos::create_mirror_view(A.aS);
  auto hb = Kokkos::create_mirror_view(A.b);
  auto power_law = [](double pe) { const double t = 1.0 - 0.1 * std::fabs(pe); return t > 0 ? t * t * t * t * t : 0.0; };
  auto harmonic = [](double a, double b) { return 2.0 * a * b / (a + b); };
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      if (i == 0 || j == 0 || i == nx - 1 || j == ny - 1) {
        hP(i, j) = 1.0;
        hE(i, j) = hW(i, j) = hN(i, j) = hS(i, j) = 0.0;
        hb(i, j) = 1.0;
        continue;
      }
      const double dxc = face(x, i + 1) - face(x, i), dyc = face(y, j + 1) - face(y, j);
      const double H = model_film(x[i], y[j], mp.recess_h);
      const double G = H * H * H;
      auto Gat = [&](int ii, int jj) { const double h = model_film(x[ii], y[jj], mp.recess_h); return h * h * h; };
      auto Hat = [&](int ii, int jj) { return model_film(x[ii], y[jj], mp.recess_h); };
      // x faces: diffusion conductance and Couette flux (upwind in the power-law scheme)
      const double De = harmonic(G, Gat(i + 1, j)) * dyc / (x[i + 1] - x[i]);
      const double Dw = harmonic(G, Gat(i - 1, j)) * dyc / (x[i] - x[i - 1]);
      const double Fe = u * 0.5 * (H + Hat(i + 1, j)) * dyc;
      const double Fw = u * 0.5 * (H + Hat(i - 1, j)) * dyc;
      const double Dn = mp.anisotropy * harmonic(G, Gat(i, j + 1)) * dxc / (y[j + 1] - y[j]);
      const double Ds = mp.anisotropy * harmonic(G, Gat(i, j - 1)) * dxc / (y[j] - y[j - 1]);
      hE(i, j) = De * power_law(Fe / De) + std::max(-Fe, 0.0);
      hW(i, j) = Dw * power_law(Fw / Dw) + std::max(Fw, 0.0);
      hN(i, j) = Dn;
      hS(i, j) = Ds;
      hP(i, j) = hE(i, j) + hW(i, j) + hN(i, j) + hS(i, j) + (Fe - Fw);
      hb(i, j) = dxc * dyc * (1.0 + std::sin(3.0 * x[i]) * std::cos(2.0 * y[j])) * u;
    }
  }
  Kokkos::deep_copy(A.aP, hP);
  Kokkos::deep_copy(A.aE, hE);
  Kokkos::deep_copy(A.aW, hW);
  Kokkos::deep_copy(A.aN, hN);
  Kokkos::deep_copy(A.aS, hS);
  Kokkos::deep_copy(A.b, hb);
}

/// The same system as an Eigen sparse matrix (row i * ny + j) and right-hand side.
inline void to_eigen(const Stencil5& A, Eigen::SparseMatrix<double>& M, Eigen::VectorXd& rhs) {
  const int nx = A.nx, ny = A.ny;
  auto hP = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), A.aP);
  auto hE = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), A.aE);
  auto hW = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), A.aW);
  auto hN = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), A.aN);
  auto hS = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), A.aS);
  auto hb = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), A.b);
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(5 * static_cast<size_t>(nx) * ny);
  rhs.resize(static_cast<long>(nx) * ny);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      const int p = i * ny + j;
      t.emplace_back(p, p, hP(i, j));
      if (i > 0 && hW(i, j) != 0.0) t.emplace_back(p, p - ny, -hW(i, j));
      if (i + 1 < nx && hE(i, j) != 0.0) t.emplace_back(p, p + ny, -hE(i, j));
      if (j > 0 && hS(i, j) != 0.0) t.emplace_back(p, p - 1, -hS(i, j));
      if (j + 1 < ny && hN(i, j) != 0.0) t.emplace_back(p, p + 1, -hN(i, j));
      rhs(p) = hb(i, j);
    }
  M.resize(static_cast<long>(nx) * ny, static_cast<long>(nx) * ny);
  M.setFromTriplets(t.begin(), t.end());
  M.makeCompressed();
}

/// Deterministic pseudo-random field in [lo, hi] (a 64-bit LCG), for initial guesses.
inline void fill_random(View2D x, double lo, double hi, unsigned long long seed) {
  auto h = Kokkos::create_mirror_view(x);
  unsigned long long s = seed;
  for (size_t i = 0; i < h.extent(0); ++i)
    for (size_t j = 0; j < h.extent(1); ++j) {
      s = s * 6364136223846793005ULL + 1442695040888963407ULL;
      h(i, j) = lo + (hi - lo) * static_cast<double>(s >> 11) / 9007199254740992.0;
    }
  Kokkos::deep_copy(x, h);
}

}  // namespace liftoff::test
