# solver/: the numerics and the host side. Keep the list explicit (one line per file).
target_sources(liftoff PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/error.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/file_io.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/air.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/case_io.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/case_toml.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/case_validate.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/cml_reader.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/flow_factor.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/bearing.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/direct_solver.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/reynolds.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/contact.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/stencil.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/multigrid_setup.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/multigrid_solve.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/multigrid_relax.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/multigrid_transfer.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/grid.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/geometry.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/vtk.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/attitude.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/adapt.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/summary_json.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/takeoff_qs.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/suspension.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/takeoff.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/sweep.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/sweep_fields.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/snapshot.cpp
)
# Quad precision (libquadmath) for the exact Fukui-Kaneko formula in flow_factor.cpp; long double otherwise.
include(CheckCXXSourceCompiles)
set(CMAKE_REQUIRED_LIBRARIES quadmath)
check_cxx_source_compiles("extern \"C\" {\n#include <quadmath.h>\n}\nint main() { __float128 x = 2; return logq(x) > 0 ? 0 : 1; }" LIFTOFF_HAVE_QUADMATH)
unset(CMAKE_REQUIRED_LIBRARIES)
if(LIFTOFF_HAVE_QUADMATH)
  target_link_libraries(liftoff PRIVATE quadmath)
  target_compile_definitions(liftoff PRIVATE LIFTOFF_HAVE_QUADMATH=1)
endif()
