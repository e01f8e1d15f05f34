// Shared test main: initialises Kokkos once for every test in the executable.
#include <Kokkos_Core.hpp>
#include <cstdlib>
#include <gtest/gtest.h>

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  // The OpenMP runtime has already read its environment: with OMP_PROC_BIND unset it does not
  // bind threads, which is what "false" says. Setting it only silences Kokkos' advice banner.
  setenv("OMP_PROC_BIND", "false", /*overwrite=*/0);
  Kokkos::initialize(argc, argv);
  int rc = RUN_ALL_TESTS();
  Kokkos::finalize();
  return rc;
}
