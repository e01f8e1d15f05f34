#pragma once
// Baseline linear solver for five-point systems (solver/stencil.hpp): the Stencil5 is copied to
// an Eigen sparse matrix with a fixed pattern (row/column k = i + nx j) and solved by SparseLU.
// setup() builds the pattern and the symbolic analysis once; solve() refactorises. (Eigen's
// numeric factorisation allocates internally; that is the one exception to "solves never
// allocate", and the reason this is the baseline rather than the production solver.)
// Used by the Reynolds solver until the multigrid is wired in, and by tests to check the
// multigrid to 1e-10.
#include <memory>
#include <vector>

#include "solver/stencil.hpp"

namespace liftoff {

/// What a linear solve reports (the Reynolds solver's view of any linear solver).
struct LinearSolveReport {
  int cycles = 0;                 ///< multigrid cycles (1 for a direct solve)
  double initial_residual = 0.0;  ///< max-norm of b + sum a_nb x_nb - aP x, initial x
  double final_residual = 0.0;
  double seconds = 0.0;
  bool converged = false;
};

class DirectSolver {
 public:
  DirectSolver();
  ~DirectSolver();
  DirectSolver(DirectSolver&&) noexcept;
  DirectSolver& operator=(DirectSolver&&) noexcept;

  /// Builds the sparsity pattern for an nx x ny five-point system (all in-grid neighbours).
  void setup(int nx, int ny);
  /// Solves A x = b exactly (x is overwritten; its input value is only used for the reported
  /// initial residual). Throws liftoff::Error if the matrix is singular.
  LinearSolveReport solve(const Stencil5& A, View2D x);

  /// Max-norm residual of a Stencil5 system at x, computed on the host (test helper).
  static double residual_max(const Stencil5& A, ConstView2D x);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace liftoff
