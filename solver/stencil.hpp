#pragma once
// A five-point linear system on a structured grid: for every node (i, j)
//   aP x(i,j) = aE x(i+1,j) + aW x(i-1,j) + aN x(i,j+1) + aS x(i,j-1) + b(i,j)
// (Patankar's sign convention: neighbour coefficients >= 0 for an M-matrix, aP > 0).
// Dirichlet nodes have aP = 1, neighbours 0, b = the value. Views are (nx, ny).
#include "kernels/types.hpp"

namespace liftoff {

struct Stencil5 {
  View2D aP, aE, aW, aN, aS, b;
  int nx = 0, ny = 0;
  /// Allocates all six fields (setup only, never inside a solve loop).
  void allocate(int nx_, int ny_, const std::string& label);
};

}  // namespace liftoff
