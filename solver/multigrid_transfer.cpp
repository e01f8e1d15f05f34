// Multigrid inter-level transfers: operator-dependent prolongation weights P (from A) and
// restriction weights Q (the same construction on A^T), Petrov-Galerkin coarse operators
// Q^T A P, residual restriction Q^T r, and the prolongation of coarse corrections.
#include <cmath>

#include "kernels/line_smoother.hpp"
#include "solver/multigrid.hpp"

namespace liftoff {

namespace {
template <bool Nine>
void weights_and_operator(const StencilFields& A, StencilFields AT, const View2D& mask,
                          const ProlongationWeights& P, const ProlongationWeights& Q,
                          const View3D& T, const StencilFields& C, int nx, int ny, int cx, int cy, int ncx,
                          int ncy, bool petrov) {
  for_nodes("liftoff::Multigrid::edge_weights", nx, ny, EdgeWeights<Nine>{A, mask, P, nx, ny, cx, cy});
  for_nodes("liftoff::Multigrid::centre_weights", nx, ny,
            CentreWeights<Nine>{A, mask, P, nx, ny, cx, cy});
  if (petrov) {
    AT.aP = A.aP;
    AT.b = A.b;
    for_nodes("liftoff::Multigrid::transpose", nx, ny, TransposeStencil<Nine>{A, AT, nx, ny});
    for_nodes("liftoff::Multigrid::edge_weights_t", nx, ny,
              EdgeWeights<Nine>{AT, mask, Q, nx, ny, cx, cy});
    for_nodes("liftoff::Multigrid::centre_weights_t", nx, ny,
              CentreWeights<Nine>{AT, mask, Q, nx, ny, cx, cy});
  }
  for_nodes("liftoff::Multigrid::operator_times_prolongation", nx, ny,
            OperatorTimesProlongation<Nine>{A, P, T, nx, ny, cx, cy});
  for_nodes("liftoff::Multigrid::galerkin", ncx, ncy,
            GalerkinOperator{petrov ? Q : P, T, C, nx, ny, cx, cy, ncx, ncy});
}
}  // namespace

void Multigrid::coarse_operator(int l) {
  const Level& f = levels_[l];
  const Level& c = levels_[l + 1];
  // Restriction from A^T (docs/multigrid.md: at cell Peclet 10, 129^2, 17 -> 9 cycles) unless
  // the solve fell back to Galerkin.
  const bool petrov = transpose_restriction_;
  if (l == 0)
    weights_and_operator<false>(f.A, f.AT, f.mask, f.P, f.Q, f.AP, c.A, f.nx, f.ny, f.cx, f.cy, c.nx,
                                c.ny, petrov);
  else
    weights_and_operator<true>(f.A, f.AT, f.mask, f.P, f.Q, f.AP, c.A, f.nx, f.ny, f.cx, f.cy, c.nx,
                               c.ny, petrov);
}

void Multigrid::restrict_residual(int l) {
  const Level& f = levels_[l];
  const Level& c = levels_[l + 1];
  RestrictResidual op{f.r, transpose_restriction_ ? f.Q : f.P, c.A.b, c.x, f.nx, f.ny, f.cx, f.cy};
  for_nodes("liftoff::Multigrid::restrict", c.nx, c.ny, op);
}

void Multigrid::prolong(int l, double scale, bool overwrite) {
  const Level& f = levels_[l];
  const Level& c = levels_[l + 1];
  ProlongCorrection op{overwrite ? f.work : f.x, c.x, f.P, scale, f.nx, f.ny, f.cx, f.cy,
                       overwrite};
  for_nodes("liftoff::Multigrid::prolong", f.nx, f.ny, op);
}

// Adds the (scaled) coarse correction of level l+1 to x on level l.
void Multigrid::correct(int l) {
  ProfileRegion region("liftoff::Multigrid::correct");
  prolong(l, options_.correction_scale, false);
}

}  // namespace liftoff
