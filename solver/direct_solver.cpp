#include "solver/direct_solver.hpp"

#include <Eigen/SparseLU>
#include <Eigen/SparseCore>
#include <chrono>
#include <cmath>
#include <string>

#include "solver/error.hpp"

namespace liftoff {

struct DirectSolver::Impl {
  int nx = 0, ny = 0;
  Eigen::SparseMatrix<double> M;  // column-major, as SparseLU wants
  Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> lu;
  // position in M.valuePtr() of the diagonal and of the E, W, N, S entries of row k (-1: none)
  std::vector<int> pos;  // 5 per row
  Eigen::VectorXd rhs, sol;
  HostView2D haP, haE, haW, haN, haS, hb, hx;
};

DirectSolver::DirectSolver() = default;
DirectSolver::~DirectSolver() = default;
DirectSolver::DirectSolver(DirectSolver&&) noexcept = default;
DirectSolver& DirectSolver::operator=(DirectSolver&&) noexcept = default;

void DirectSolver::setup(int nx, int ny) {
  LIFTOFF_REQUIRE(nx >= 1 && ny >= 1, "DirectSolver: empty grid");
  impl_ = std::make_unique<Impl>();
  Impl& s = *impl_;
  s.nx = nx;
  s.ny = ny;
  const int n = nx * ny;
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(5 * static_cast<size_t>(n));
  auto id = [nx](int i, int j) { return i + nx * j; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int k = id(i, j);
      t.emplace_back(k, k, 1.0);
      if (i + 1 < nx) t.emplace_back(k, id(i + 1, j), 0.0);
      if (i > 0) t.emplace_back(k, id(i - 1, j), 0.0);
      if (j + 1 < ny) t.emplace_back(k, id(i, j + 1), 0.0);
      if (j > 0) t.emplace_back(k, id(i, j - 1), 0.0);
    }
  s.M.resize(n, n);
  s.M.setFromTriplets(t.begin(), t.end());
  s.M.makeCompressed();
  s.pos.assign(5 * static_cast<size_t>(n), -1);
  const double* base = s.M.valuePtr();
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int k = id(i, j);
      s.pos[5 * k + 0] = static_cast<int>(&s.M.coeffRef(k, k) - base);
      if (i + 1 < nx) s.pos[5 * k + 1] = static_cast<int>(&s.M.coeffRef(k, id(i + 1, j)) - base);
      if (i > 0) s.pos[5 * k + 2] = static_cast<int>(&s.M.coeffRef(k, id(i - 1, j)) - base);
      if (j + 1 < ny) s.pos[5 * k + 3] = static_cast<int>(&s.M.coeffRef(k, id(i, j + 1)) - base);
      if (j > 0) s.pos[5 * k + 4] = static_cast<int>(&s.M.coeffRef(k, id(i, j - 1)) - base);
    }
  s.lu.analyzePattern(s.M);
  s.rhs.resize(n);
  s.sol.resize(n);
  s.haP = HostView2D("liftoff::DirectSolver::aP", nx, ny);
  s.haE = HostView2D("liftoff::DirectSolver::aE", nx, ny);
  s.haW = HostView2D("liftoff::DirectSolver::aW", nx, ny);
  s.haN = HostView2D("liftoff::DirectSolver::aN", nx, ny);
  s.haS = HostView2D("liftoff::DirectSolver::aS", nx, ny);
  s.hb = HostView2D("liftoff::DirectSolver::b", nx, ny);
  s.hx = HostView2D("liftoff::DirectSolver::x", nx, ny);
}

namespace {
double host_residual(const HostView2D& aP, const HostView2D& aE, const HostView2D& aW,
                     const HostView2D& aN, const HostView2D& aS, const HostView2D& b,
                     const HostView2D& x) {
  const int nx = static_cast<int>(aP.extent(0)), ny = static_cast<int>(aP.extent(1));
  double r = 0.0;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      double v = b(i, j) - aP(i, j) * x(i, j);
      if (i + 1 < nx) v += aE(i, j) * x(i + 1, j);
      if (i > 0) v += aW(i, j) * x(i - 1, j);
      if (j + 1 < ny) v += aN(i, j) * x(i, j + 1);
      if (j > 0) v += aS(i, j) * x(i, j - 1);
      r = std::fmax(r, std::fabs(v));
    }
  return r;
}
}  // namespace

LinearSolveReport DirectSolver::solve(const Stencil5& A, View2D x) {
  LIFTOFF_REQUIRE(impl_ && A.nx == impl_->nx && A.ny == impl_->ny &&
                      static_cast<int>(x.extent(0)) == A.nx &&
                      static_cast<int>(x.extent(1)) == A.ny,
                  "DirectSolver::solve: system size differs from setup");
  const auto t0 = std::chrono::steady_clock::now();
  Impl& s = *impl_;
  Kokkos::deep_copy(s.haP, A.aP);
  Kokkos::deep_copy(s.haE, A.aE);
  Kokkos::deep_copy(s.haW, A.aW);
  Kokkos::deep_copy(s.haN, A.aN);
  Kokkos::deep_copy(s.haS, A.aS);
  Kokkos::deep_copy(s.hb, A.b);
  Kokkos::deep_copy(s.hx, x);
  LinearSolveReport rep;
  rep.initial_residual = host_residual(s.haP, s.haE, s.haW, s.haN, s.haS, s.hb, s.hx);
  double* v = s.M.valuePtr();
  const int nx = s.nx, ny = s.ny;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int k = i + nx * j;
      const int* p = &s.pos[5 * static_cast<size_t>(k)];
      v[p[0]] = s.haP(i, j);
      if (p[1] >= 0) v[p[1]] = -s.haE(i, j);
      if (p[2] >= 0) v[p[2]] = -s.haW(i, j);
      if (p[3] >= 0) v[p[3]] = -s.haN(i, j);
      if (p[4] >= 0) v[p[4]] = -s.haS(i, j);
      s.rhs[k] = s.hb(i, j);
    }
  s.lu.factorize(s.M);
  if (s.lu.info() != Eigen::Success)
    throw Error("DirectSolver: SparseLU factorisation failed (" + s.lu.lastErrorMessage() + ")");
  s.sol = s.lu.solve(s.rhs);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) s.hx(i, j) = s.sol[i + nx * j];
  rep.final_residual = host_residual(s.haP, s.haE, s.haW, s.haN, s.haS, s.hb, s.hx);
  Kokkos::deep_copy(x, s.hx);
  rep.cycles = 1;
  rep.converged = std::isfinite(rep.final_residual);
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rep;
}

double DirectSolver::residual_max(const Stencil5& A, ConstView2D x) {
  auto c = [](View2D v) { return Kokkos::create_mirror_view_and_copy(HostSpace(), v); };
  auto hx = Kokkos::create_mirror_view_and_copy(HostSpace(), x);
  HostView2D hxx("x", hx.extent(0), hx.extent(1));
  Kokkos::deep_copy(hxx, hx);
  return host_residual(c(A.aP), c(A.aE), c(A.aW), c(A.aN), c(A.aS), c(A.b), hxx);
}

}  // namespace liftoff
