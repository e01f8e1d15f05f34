# ctest driver for `liftoff sweep` (tests/CMakeLists.txt):
#   cmake -DLIFTOFF=exe -DCASE=case.toml -DOUT=dir -DMODE=jobs|mpi [-DMPIEXEC=...] -P sweep_check.cmake
# jobs: a 2-point sweep at --jobs 1 and --jobs 2 writes the documented CSV header, one "ok" row per
#       point in point order, the same numbers both ways; a rerun with another spec is refused.
# mpi:  the same sweep under `mpiexec -n 2` writes the same table as the serial run.
# Tables are compared without the wall_time_s column (the only one that may differ).
set(_args sweep ${CASE} --set crown_nm=0,20 --nx 25 --ny 17 --steps 4 --max-speed 4 --no-plots --fresh)
set(_header "crown_nm,take_off_velocity_m_s,take_off_fly_height_nm,status,wall_time_s,take_off_rpm,max_te_fly_height_startup_nm,min_te_fly_height_nm,min_te_fly_height_speed_m_s,point")

# run_sweep(DIR [PREFIX launcher...] [EXTRA sweep options...])
function(run_sweep dir)
  cmake_parse_arguments(R "" "" "PREFIX;EXTRA" ${ARGN})
  execute_process(COMMAND ${R_PREFIX} ${LIFTOFF} ${_args} ${R_EXTRA} -o ${dir}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "sweep into ${dir} failed (${rc}):\n${out}\n${err}")
  endif()
  message(STATUS "${out}")
endfunction()

# The table's lines with the wall_time_s column (the 5th) blanked.
function(read_table dir var)
  file(STRINGS ${dir}/sweep.csv lines)
  list(GET lines 0 header)
  if(NOT header STREQUAL _header)
    message(FATAL_ERROR "${dir}/sweep.csv header\n  '${header}'\nexpected\n  '${_header}'")
  endif()
  list(LENGTH lines n)
  if(NOT n EQUAL 3)
    message(FATAL_ERROR "${dir}/sweep.csv: expected 2 rows, got ${n} lines")
  endif()
  set(out "")
  foreach(line IN LISTS lines)
    string(REGEX REPLACE "^([^,]*,[^,]*,[^,]*,[^,]*,)[^,]*" "\\1" line "${line}")
    string(APPEND out "${line}\n")
  endforeach()
  list(GET lines 1 r1)
  list(GET lines 2 r2)
  if(NOT r1 MATCHES "^0,[0-9.]+,[0-9.]+,ok,.*,0$" OR NOT r2 MATCHES "^20,[0-9.]+,[0-9.]+,ok,.*,1$")
    message(FATAL_ERROR "${dir}/sweep.csv rows not 'ok' in point order:\n${r1}\n${r2}")
  endif()
  set(${var} "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${OUT})
run_sweep(${OUT}/serial)
read_table(${OUT}/serial serial)
if(MODE STREQUAL "jobs")
  run_sweep(${OUT}/jobs EXTRA --jobs 2)
  read_table(${OUT}/jobs other)
  # another spec in a folder holding a sweep: refused, naming what differs
  execute_process(COMMAND ${LIFTOFF} sweep ${CASE} --set crown_nm=0,10 --nx 25 --ny 17 --steps 4 --max-speed 4
                          --no-plots -o ${OUT}/serial RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc EQUAL 0 OR NOT err MATCHES "refusing to resume")
    message(FATAL_ERROR "a different spec was not refused (${rc}):\n${out}\n${err}")
  endif()
elseif(MODE STREQUAL "mpi")
  run_sweep(${OUT}/mpi PREFIX ${MPIEXEC} --oversubscribe --allow-run-as-root -n 2)
  read_table(${OUT}/mpi other)
else()
  message(FATAL_ERROR "MODE must be jobs or mpi")
endif()
if(NOT serial STREQUAL other)
  message(FATAL_ERROR "tables differ:\n${serial}\nvs\n${other}")
endif()
message(STATUS "tables agree: ${serial}")
