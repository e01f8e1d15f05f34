#include "solver/stencil.hpp"

#include "solver/error.hpp"

namespace liftoff {

void Stencil5::allocate(int nx_, int ny_, const std::string& label) {
  LIFTOFF_REQUIRE(nx_ >= 1 && ny_ >= 1, "Stencil5 '" + label + "': grid " + std::to_string(nx_) +
                                            " x " + std::to_string(ny_) + " is empty");
  nx = nx_;
  ny = ny_;
  aP = View2D(label + ".aP", nx, ny);
  aE = View2D(label + ".aE", nx, ny);
  aW = View2D(label + ".aW", nx, ny);
  aN = View2D(label + ".aN", nx, ny);
  aS = View2D(label + ".aS", nx, ny);
  b = View2D(label + ".b", nx, ny);
}

}  // namespace liftoff
