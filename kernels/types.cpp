#include "kernels/types.hpp"

#include <string>

namespace liftoff {
std::string execution_space_description() {
  return std::string(ExecSpace::name()) + " x" + std::to_string(ExecSpace().concurrency());
}
}  // namespace liftoff
