# Tests mirror the library folders. liftoff_add_test(NAME SOURCES a.cpp b.cpp [LABELS x] [ARGS ...])
find_package(GTest REQUIRED)
add_library(liftoff_test_main STATIC test_main.cpp)
target_link_libraries(liftoff_test_main PUBLIC liftoff::liftoff GTest::gtest)
target_compile_definitions(liftoff_test_main PUBLIC
  LIFTOFF_SHARED_DIR="${LIFTOFF_SHARED_DIR}"
  LIFTOFF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# ctest runs test executables side by side (-j2 on 2 cores), so each gets one OpenMP thread:
# two 2-thread tests on 2 cores spend most of their time in OpenMP barriers. Tests that compare
# thread counts set OMP_NUM_THREADS themselves.
set(LIFTOFF_TEST_THREADS 1 CACHE STRING "OpenMP threads per test executable under ctest")
set(LIFTOFF_TEST_ENV "OMP_PROC_BIND=false;OMP_NUM_THREADS=${LIFTOFF_TEST_THREADS};OMP_WAIT_POLICY=passive")

function(liftoff_add_test name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LABELS;ARGS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE liftoff_test_main)
  add_test(NAME ${name} COMMAND ${name} ${T_ARGS})
  set(_labels unit ${T_LABELS})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  set_tests_properties(${name} PROPERTIES LABELS "${_labels}" TIMEOUT ${T_TIMEOUT}
    ENVIRONMENT "${LIFTOFF_TEST_ENV}")
endfunction()

# CLI tests: run the liftoff executable itself (every app runs in ctest).
function(liftoff_add_cli_test name)
  cmake_parse_arguments(T "" "WILL_FAIL;PASS_REGEX;FAIL_REGEX" "ARGS;LABELS" ${ARGN})
  add_test(NAME ${name} COMMAND $<TARGET_FILE:liftoff_cli> ${T_ARGS})
  set_tests_properties(${name} PROPERTIES LABELS "cli;${T_LABELS}" TIMEOUT 300
    ENVIRONMENT "${LIFTOFF_TEST_ENV}")
  if(T_WILL_FAIL)
    set_tests_properties(${name} PROPERTIES WILL_FAIL TRUE)
  endif()
  if(T_PASS_REGEX)
    set_tests_properties(${name} PROPERTIES PASS_REGULAR_EXPRESSION "${T_PASS_REGEX}")
  endif()
  if(T_FAIL_REGEX)
    set_tests_properties(${name} PROPERTIES FAIL_REGULAR_EXPRESSION "${T_FAIL_REGEX}")
  endif()
endfunction()

liftoff_add_test(test_errors SOURCES solver/test_errors.cpp)
liftoff_add_test(test_tridiag SOURCES kernels/test_tridiag.cpp)
liftoff_add_test(test_multigrid SOURCES solver/test_multigrid.cpp TIMEOUT 600)
liftoff_add_test(test_reynolds_mg SOURCES solver/test_reynolds_mg.cpp LABELS slow TIMEOUT 600)
# Multigrid determinism: the same solve with 1 and 2 OpenMP threads must give the same bits.
foreach(_mg_threads 1 2)
  add_test(NAME test_multigrid_bits_${_mg_threads}
           COMMAND test_multigrid --gtest_filter=Multigrid.SolutionBitsChecksum)
  set_tests_properties(test_multigrid_bits_${_mg_threads} PROPERTIES LABELS unit
    FIXTURES_SETUP multigrid_bits ENVIRONMENT
    "OMP_PROC_BIND=false;OMP_NUM_THREADS=${_mg_threads};LIFTOFF_MG_CHECKSUM=${CMAKE_CURRENT_BINARY_DIR}/multigrid_bits_${_mg_threads}.txt")
endforeach()
add_test(NAME test_multigrid_bits_compare COMMAND ${CMAKE_COMMAND} -E compare_files
         ${CMAKE_CURRENT_BINARY_DIR}/multigrid_bits_1.txt ${CMAKE_CURRENT_BINARY_DIR}/multigrid_bits_2.txt)
set_tests_properties(test_multigrid_bits_compare PROPERTIES LABELS unit FIXTURES_REQUIRED multigrid_bits)
liftoff_add_test(test_contact_table SOURCES kernels/test_contact_table.cpp)
liftoff_add_test(test_contact_forces SOURCES kernels/test_contact_forces.cpp)
liftoff_add_test(test_flow_factor SOURCES solver/test_flow_factor.cpp)
liftoff_add_test(test_reynolds_1d SOURCES solver/test_reynolds_1d.cpp)
liftoff_add_test(test_reynolds_2d SOURCES solver/test_reynolds_2d.cpp)
liftoff_add_test(test_grid SOURCES solver/test_grid.cpp)
liftoff_add_test(test_geometry SOURCES solver/test_geometry.cpp)
liftoff_add_test(test_png SOURCES render/test_png.cpp)
liftoff_add_test(test_plot SOURCES render/test_plot.cpp)
liftoff_add_test(test_snapshot SOURCES solver/test_snapshot.cpp)
# OSMesa renderer: reference images (tests/data/render_*.png), colour-map ends, determinism;
# skips with the reason when built without OSMesa.
liftoff_add_test(test_render SOURCES render/test_render.cpp)
# liftoff render on a synthetic run (the take-off driver's snapshots have the same format).
if(LIFTOFF_HAVE_RENDER)
  foreach(_t 1 3)
    liftoff_add_cli_test(cli_render_synthetic_${_t}
      ARGS render ${CMAKE_CURRENT_BINARY_DIR}/cli_render_t${_t} --write-synthetic ${PROJECT_SOURCE_DIR}/examples/nutcracker.toml
           --synthetic-frames 4 --size 160x96 --no-movie
      PASS_REGEX "4 frames of nutcracker-like-50.*rendered 4 frames.*wrote .*frame_00000\\.png")
    set_tests_properties(cli_render_synthetic_${_t} PROPERTIES
      ENVIRONMENT "OMP_PROC_BIND=false;OMP_NUM_THREADS=2;LP_NUM_THREADS=${_t}" FIXTURES_SETUP render_t${_t})
  endforeach()
  # The frames do not depend on llvmpipe's thread count: identical PNG bytes.
  add_test(NAME cli_render_thread_independent
    COMMAND ${CMAKE_COMMAND} -E compare_files ${CMAKE_CURRENT_BINARY_DIR}/cli_render_t1/render/frame_00003.png
            ${CMAKE_CURRENT_BINARY_DIR}/cli_render_t3/render/frame_00003.png)
  set_tests_properties(cli_render_thread_independent PROPERTIES LABELS cli FIXTURES_REQUIRED "render_t1;render_t3")
  liftoff_add_cli_test(cli_render_bad_size
    ARGS render ${CMAKE_CURRENT_BINARY_DIR}/cli_render_t1 --size 12x PASS_REGEX "input error: .*--size.*'12x'")
else()
  liftoff_add_cli_test(cli_render_disabled
    ARGS render ${CMAKE_CURRENT_BINARY_DIR}/cli_render_none PASS_REGEX "built without the OSMesa renderer")
endif()
liftoff_add_cli_test(cli_render_not_a_run
  ARGS render ${CMAKE_CURRENT_BINARY_DIR}/no-such-run PASS_REGEX "no-such-run/snapshots\\.json.*liftoff takeoff|without the OSMesa")
liftoff_add_test(test_vtk SOURCES solver/test_vtk.cpp)
# The pico-sample geometry test needs the CML rail.dat reader; it skips until that is built.
get_target_property(_lo_sources liftoff SOURCES)
if(_lo_sources MATCHES "cml_reader\\.cpp")
  target_compile_definitions(test_geometry PRIVATE LIFTOFF_HAVE_CML_READER=1)
endif()
liftoff_add_cli_test(cli_version ARGS --version PASS_REGEX "liftoff [0-9]+\\.[0-9]+")
# liftoff geometry: the example's ABS level is exactly 0.4248 mm^2 (two 1 x 0.2 mm rails and a
# 0.0248 mm^2 pad); classifying 2-3 um sample boxes along 3.4 mm of edges errs by < 0.011 mm^2.
# A resized grid is uniform; a missing case is an input error.
liftoff_add_cli_test(cli_geometry_own
  ARGS geometry ${PROJECT_SOURCE_DIR}/examples/own-taper-flat.toml -o ${CMAKE_CURRENT_BINARY_DIR}/cli_geometry_own
  PASS_REGEX "  0\\.0 +0\\.4[1-3][0-9]* +[0-9.]+% +3[^0-9].*wrote .*geometry\\.png.*wrote .*geometry\\.vtr")
liftoff_add_cli_test(cli_geometry_resized
  ARGS geometry ${PROJECT_SOURCE_DIR}/examples/own-taper-flat.toml -o ${CMAKE_CURRENT_BINARY_DIR}/cli_geometry_resized
       --nx 65 --ny 49 --subsamples 2
  PASS_REGEX "grid +: 65 x 49 nodes; x uniform.*2x2 samples")
# The rasterisation does not depend on the thread count: 1 and 3 threads give identical files.
foreach(_t 1 3)
  liftoff_add_cli_test(cli_geometry_threads_${_t}
    ARGS geometry ${PROJECT_SOURCE_DIR}/examples/own-taper-flat.toml -o ${CMAKE_CURRENT_BINARY_DIR}/cli_geometry_t${_t}
    PASS_REGEX "wrote .*geometry\\.vtr")
  set_tests_properties(cli_geometry_threads_${_t} PROPERTIES
    ENVIRONMENT "OMP_PROC_BIND=false;OMP_NUM_THREADS=${_t}" FIXTURES_SETUP geometry_t${_t})
endforeach()
add_test(NAME cli_geometry_thread_independent
  COMMAND ${CMAKE_COMMAND} -E compare_files ${CMAKE_CURRENT_BINARY_DIR}/cli_geometry_t1/geometry.vtr
          ${CMAKE_CURRENT_BINARY_DIR}/cli_geometry_t3/geometry.vtr)
set_tests_properties(cli_geometry_thread_independent PROPERTIES LABELS cli
  FIXTURES_REQUIRED "geometry_t1;geometry_t3")
liftoff_add_cli_test(cli_geometry_missing_case
  ARGS geometry ${CMAKE_CURRENT_BINARY_DIR}/no-such-case.toml PASS_REGEX "input error: .*no-such-case\\.toml")
if(EXISTS "${LIFTOFF_SHARED_DIR}/reference/cml-samples/pico/run.dat")
  # Base recess 1.6 um over about half the pico slider (exact: see test_geometry's union area).
  liftoff_add_cli_test(cli_geometry_pico
    ARGS geometry ${LIFTOFF_SHARED_DIR}/reference/cml-samples/pico/run.dat -o ${CMAKE_CURRENT_BINARY_DIR}/cli_geometry_pico
    PASS_REGEX "rails +: 8 \\(8 step, 0 plane\\), 4 wall.*1600\\.0 +0\\.30[0-9]+ +5[01]\\.[0-9]% +0 \\+ base")
endif()
# case input layer (solver/case_*.cpp, solver/cml_reader.cpp, apps/cmd_convert.cpp)
liftoff_add_test(test_case_toml SOURCES solver/test_case_toml.cpp)
liftoff_add_test(test_cml_reader SOURCES solver/test_cml_reader.cpp)
liftoff_add_test(test_case_errors SOURCES solver/test_case_errors.cpp)
liftoff_add_cli_test(cli_convert_own_cml
  ARGS convert ${PROJECT_SOURCE_DIR}/examples/own-cml/run.dat ${PROJECT_SOURCE_DIR}/examples/own-cml/rail.dat
       -o ${CMAKE_CURRENT_BINARY_DIR}/own-cml.toml
  PASS_REGEX "wrote .*own-cml\\.toml.*4 rails, 3 wall profiles")
liftoff_add_cli_test(cli_convert_toml_normalises
  ARGS convert ${PROJECT_SOURCE_DIR}/examples/own-taper-flat.toml -o ${CMAKE_CURRENT_BINARY_DIR}/own-taper-flat.toml
  PASS_REGEX "grid 129 x 129")
liftoff_add_cli_test(cli_convert_malformed_fails
  ARGS convert ${PROJECT_SOURCE_DIR}/tests/data/malformed-cml/run.dat -o ${CMAKE_CURRENT_BINARY_DIR}/malformed.toml
  WILL_FAIL TRUE)
liftoff_add_cli_test(cli_convert_malformed_message
  ARGS convert ${PROJECT_SOURCE_DIR}/tests/data/malformed-cml/run.dat -o ${CMAKE_CURRENT_BINARY_DIR}/malformed.toml
  PASS_REGEX "input error: .*malformed-cml/rail\\.dat:14: field 'rail 2 vertex 3 y': not a number: 'abc'")
# Static attitude (solver/attitude.cpp, apps/cmd_fly.cpp): taper-flat slider on coarse grids.
liftoff_add_test(test_attitude SOURCES solver/test_attitude.cpp)
# Pressure-adapted grids (solver/adapt.cpp): equidistribution rules, interpolation, multigrid on the adapted pico grid.
liftoff_add_test(test_adapt SOURCES solver/test_adapt.cpp)
liftoff_add_test(test_tov SOURCES solver/test_tov.cpp)
# Take-off run: Newmark on analytic oscillators, suspension models, spin-up profiles; then the
# coupled run (settling, resume, the paper's sequence, hybrid vs dynamic) on coarse grids.
liftoff_add_test(test_newmark SOURCES solver/test_newmark.cpp)
liftoff_add_test(test_takeoff SOURCES solver/test_takeoff.cpp TIMEOUT 900)
# Sweeps (solver/sweep.hpp): spec parsing, points, --set on case fields, resume, Monte Carlo.
liftoff_add_test(test_sweep SOURCES solver/test_sweep.cpp)
# The paper's six sweeps, coarse (2 points each at 49 x 49): TOV trend signs (docs/study.md).
liftoff_add_test(test_sweep_trends SOURCES solver/test_sweep_trends.cpp)
# liftoff sweep: the documented CSV header, --jobs 2 gives the table of --jobs 1, another spec in
# the same folder is refused; with MPI, 2 ranks give the serial table; bad --set is an input error.
add_test(NAME cli_sweep_jobs COMMAND ${CMAKE_COMMAND} -DLIFTOFF=$<TARGET_FILE:liftoff_cli>
  -DCASE=${PROJECT_SOURCE_DIR}/examples/taper-flat.toml -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_sweep_jobs -DMODE=jobs
  -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/sweep_check.cmake)
set_tests_properties(cli_sweep_jobs PROPERTIES LABELS cli TIMEOUT 300 ENVIRONMENT "${LIFTOFF_TEST_ENV}")
if(LIFTOFF_HAVE_MPI AND MPIEXEC_EXECUTABLE)
  add_test(NAME cli_sweep_mpi COMMAND ${CMAKE_COMMAND} -DLIFTOFF=$<TARGET_FILE:liftoff_cli>
    -DCASE=${PROJECT_SOURCE_DIR}/examples/taper-flat.toml -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_sweep_mpi -DMODE=mpi
    -DMPIEXEC=${MPIEXEC_EXECUTABLE} -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/sweep_check.cmake)
  set_tests_properties(cli_sweep_mpi PROPERTIES LABELS cli TIMEOUT 300 ENVIRONMENT "${LIFTOFF_TEST_ENV}")
endif()
liftoff_add_cli_test(cli_sweep_bad_set
  ARGS sweep ${PROJECT_SOURCE_DIR}/examples/taper-flat.toml --set crown_nm=1:2 -o ${CMAKE_CURRENT_BINARY_DIR}/cli_sweep_bad
  PASS_REGEX "input error: .*--set crown_nm=1:2.*lo:hi:step")
liftoff_add_cli_test(cli_sweep_bad_field
  ARGS sweep ${PROJECT_SOURCE_DIR}/examples/taper-flat.toml --set slider.crown_um=1,2 -o ${CMAKE_CURRENT_BINARY_DIR}/cli_sweep_badf
  PASS_REGEX "input error: .*--set slider.crown_um=1.*crown_um")
# Agreement with CML Air on the pico sample at 193 x 193 (a few minutes on 2 cores).
liftoff_add_test(test_pico_cml SOURCES solver/test_pico_cml.cpp LABELS slow TIMEOUT 900)
# liftoff fly on a coarse taper-flat case: converges, flies tens of nm high, writes the JSON.
liftoff_add_cli_test(cli_fly_taper_flat
  ARGS fly ${PROJECT_SOURCE_DIR}/examples/taper-flat.toml --nx 33 --ny 25 -o ${CMAKE_CURRENT_BINARY_DIR}/cli_fly_tf
  PASS_REGEX "converged after [0-9]+ iterations.*nominal fly height [1-9][0-9]\\.[0-9]+ nm.*wrote .*summary\\.json")
# --adapt every: each operating point of the own taper-flat case on its pressure-adapted grid.
liftoff_add_cli_test(cli_fly_adapted
  ARGS fly ${PROJECT_SOURCE_DIR}/examples/own-taper-flat.toml --adapt every --nx 65 --ny 49 --no-fields
       -o ${CMAKE_CURRENT_BINARY_DIR}/cli_fly_adapted
  PASS_REGEX "grid 65 x 49, adapted to the pressure.*converged after.*grid 65 x 49, adapted to the pressure.*converged after")
liftoff_add_cli_test(cli_fly_cannot_fly
  ARGS fly ${PROJECT_SOURCE_DIR}/tests/data/cannot-fly.toml --nx 33 --ny 25 --no-fields -o ${CMAKE_CURRENT_BINARY_DIR}/cli_fly_cf
  PASS_REGEX "NOT CONVERGED.*reason: the slider cannot fly")
# liftoff takeoff on a coarse nutcracker: the hybrid run takes off and writes the history, the
# summary, the plots and snapshots; render turns the snapshots into frames; bad input is named.
liftoff_add_cli_test(cli_takeoff_nutcracker
  ARGS takeoff ${PROJECT_SOURCE_DIR}/examples/nutcracker.toml --nx 25 --ny 25 --startup-ms 0.2 -q
       -o ${CMAKE_CURRENT_BINARY_DIR}/cli_takeoff_nc
  PASS_REGEX "take-off velocity [0-9]+\\.[0-9]+ m/s.*wrote .*takeoff_history\\.csv, .*takeoff\\.json, .*takeoff_vs_time\\.png, .*takeoff_vs_speed\\.png, [0-9]+ snapshots")
set_tests_properties(cli_takeoff_nutcracker PROPERTIES FIXTURES_SETUP takeoff_run)
if(LIFTOFF_HAVE_RENDER)
  liftoff_add_cli_test(cli_render_takeoff
    ARGS render ${CMAKE_CURRENT_BINARY_DIR}/cli_takeoff_nc -o ${CMAKE_CURRENT_BINARY_DIR}/cli_takeoff_nc/png
         --size 160x96 --no-movie
    PASS_REGEX "rendered [1-9][0-9]* frames.*wrote .*frame_00000\\.png")
  set_tests_properties(cli_render_takeoff PROPERTIES FIXTURES_REQUIRED takeoff_run)
endif()
liftoff_add_cli_test(cli_takeoff_resume_without_checkpoint
  ARGS takeoff ${PROJECT_SOURCE_DIR}/examples/nutcracker.toml --nx 25 --ny 25 --resume -q
       -o ${CMAKE_CURRENT_BINARY_DIR}/cli_takeoff_nothing
  PASS_REGEX "checkpoint\\.bin: field 'checkpoint': --resume: no checkpoint")
liftoff_add_cli_test(cli_takeoff_bad_dynamics
  ARGS takeoff ${PROJECT_SOURCE_DIR}/tests/data/bad-dynamics.toml -q -o ${CMAKE_CURRENT_BINARY_DIR}/cli_takeoff_bad
  PASS_REGEX "bad-dynamics\\.toml:[0-9]+: field 'dynamics\\.newmark_beta': must be at least gamma / 2")
# liftoff tov on a coarse taper-flat case: finds the take-off speed, writes CSV, JSON and PNG.
liftoff_add_cli_test(cli_tov_taper_flat
  ARGS tov ${PROJECT_SOURCE_DIR}/examples/taper-flat.toml --nx 25 --ny 17 --steps 4 --max-speed 4 -o ${CMAKE_CURRENT_BINARY_DIR}/cli_tov_tf
  PASS_REGEX "take-off velocity [0-9]+\\.[0-9]+ m/s.*wrote .*tov\\.csv, .*tov\\.json, .*tov\\.png")
