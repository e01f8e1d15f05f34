# Benchmarks: one executable per benchmark, small sizes under ctest (label perf), --full on demand.
function(liftoff_add_perf name)
  cmake_parse_arguments(P "" "" "SOURCES;ARGS" ${ARGN})
  add_executable(${name} ${P_SOURCES})
  target_link_libraries(${name} PRIVATE liftoff::liftoff)
  target_compile_definitions(${name} PRIVATE LIFTOFF_SHARED_DIR="${LIFTOFF_SHARED_DIR}"
                                             LIFTOFF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME ${name} COMMAND ${name} ${P_ARGS})
  set_tests_properties(${name} PROPERTIES LABELS perf TIMEOUT 600
    ENVIRONMENT "OMP_PROC_BIND=false;OMP_WAIT_POLICY=passive" RUN_SERIAL TRUE)
endfunction()

# Geometry rasterisation (reads the CML pico sample, so it needs the rail.dat reader).
get_target_property(_lo_perf_sources liftoff SOURCES)
if(_lo_perf_sources MATCHES "cml_reader\\.cpp")
  liftoff_add_perf(perf_geometry SOURCES perf_geometry.cpp)
endif()
# Contact table kernel vs per-cell quadrature and a plain copy (perf/RESULTS.md).
liftoff_add_perf(perf_contact SOURCES perf_contact.cpp)
# OSMesa renderer frames per second per view (perf/RESULTS.md); says so and passes without OSMesa.
liftoff_add_perf(perf_render SOURCES perf_render.cpp)
# Multigrid vs Eigen SparseLU and single-grid line relaxation (perf/RESULTS.md).
liftoff_add_perf(perf_multigrid SOURCES perf_multigrid.cpp ARGS --threads 2)
# Pico steady Reynolds solve: BiCGStab+multigrid vs SparseLU and line relaxation (perf/RESULTS.md).
liftoff_add_perf(perf_reynolds SOURCES perf_reynolds.cpp ARGS --threads 2)
# Static attitude: pico to convergence vs CML Air's times, nutcracker quasi-static TOV (perf/RESULTS.md).
liftoff_add_perf(perf_static SOURCES perf_static.cpp)
# Sweep throughput: points per minute at --jobs 1 and 2 through the liftoff executable (perf/RESULTS.md).
liftoff_add_perf(perf_sweep SOURCES perf_sweep.cpp ARGS --skip-threads)  # the 2-thread run (slow with passive waits) only on demand
target_compile_definitions(perf_sweep PRIVATE LIFTOFF_CLI="$<TARGET_FILE:liftoff_cli>")
add_dependencies(perf_sweep liftoff_cli)
# Take-off run: time per start-up step (vs CML's dynamic simulator) and the full hybrid take-off (perf/RESULTS.md).
liftoff_add_perf(perf_takeoff SOURCES perf_takeoff.cpp)
