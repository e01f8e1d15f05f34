# Tests mirror the library folders. liftoff_add_test(NAME SOURCES a.cpp b.cpp [LABELS x] [ARGS ...])
find_package(GTest REQUIRED)
add_library(liftoff_test_main STATIC test_main.cpp)
target_link_libraries(liftoff_test_main PUBLIC liftoff::liftoff GTest::gtest)
target_compile_definitions(liftoff_test_main PUBLIC
  LIFTOFF_SHARED_DIR="${LIFTOFF_SHARED_DIR}"
  LIFTOFF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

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
    ENVIRONMENT "OMP_PROC_BIND=false;OMP_NUM_THREADS=2")
endfunction()

# CLI tests: run the liftoff executable itself (every app runs in ctest).
function(liftoff_add_cli_test name)
  cmake_parse_arguments(T "" "WILL_FAIL;PASS_REGEX;FAIL_REGEX" "ARGS;LABELS" ${ARGN})
  add_test(NAME ${name} COMMAND $<TARGET_FILE:liftoff_cli> ${T_ARGS})
  set_tests_properties(${name} PROPERTIES LABELS "cli;${T_LABELS}" TIMEOUT 300
    ENVIRONMENT "OMP_PROC_BIND=false;OMP_NUM_THREADS=2")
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
liftoff_add_cli_test(cli_version ARGS --version PASS_REGEX "liftoff [0-9]+\\.[0-9]+")
