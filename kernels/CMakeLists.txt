# kernels/: portable Kokkos code only (headers plus a few explicit instantiations).
target_sources(liftoff PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/types.cpp
)
