cmake_minimum_required(VERSION 3.16)
project(liftoff VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(LIFTOFF_ENABLE_TESTS "Build the unit and integration tests" ON)
option(LIFTOFF_ENABLE_PERF "Build the benchmarks in perf/" ON)
set(LIFTOFF_ENABLE_RENDER AUTO CACHE STRING "OSMesa renderer: AUTO, ON (required) or OFF")
set(LIFTOFF_ENABLE_MPI AUTO CACHE STRING "MPI sweeps: AUTO, ON (required) or OFF")
option(LIFTOFF_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(LIFTOFF_FUZZ "Build libFuzzer targets (needs clang)" OFF)
set(LIFTOFF_HOST_ARCH native CACHE STRING
    "Host instruction set, as -march=<value> (native: the build machine's; empty: the compiler's default target)")
set(LIFTOFF_SHARED_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared" CACHE PATH
    "Read-only shared material (CML sample inputs); tests that need it skip when absent")

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(LiftoffKokkos)   # defines the Kokkos::kokkos target, sets LIFTOFF_KOKKOS_SUMMARY

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
find_package(PNG REQUIRED)

if(LIFTOFF_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Math functions without errno and floating point without traps, for the host compilers: the
# results are the same (no reassociation, no contraction, no change of any operation), but the
# compiler may evaluate both sides of a branch over floating-point values and so vectorise more
# loops. Not for nvcc_wrapper (device builds keep nvcc's defaults).
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang" AND NOT CMAKE_CXX_COMPILER MATCHES "nvcc_wrapper")
  set(LIFTOFF_HOST_GNU_LIKE ON)
  add_compile_options(-fno-math-errno -fno-trapping-math)
endif()

# Host instruction set. By default the code is compiled for the build machine's CPU
# (-march=native): where it has AVX the contact reduction takes four cells per step instead of
# two (kernels/types.hpp, DoubleQuad), and the compiler may use wider vectors elsewhere.
# -ffp-contract=off: no fused multiply-add unless the code asks for one (only the contact lookup
# does, through fused_mul_add in kernels/types.hpp, where the target has FMA), so that every
# path of a kernel keeps the same bits. -DLIFTOFF_HOST_ARCH= (empty) builds for the compiler's default
# target (a binary for any x86-64); any other value is passed as -march=<value>.
set(LIFTOFF_HOST_ARCH_SUMMARY "compiler default")
if(LIFTOFF_HOST_GNU_LIKE)
  add_compile_options(-ffp-contract=off)
  if(NOT LIFTOFF_HOST_ARCH STREQUAL "")
    include(CheckCXXCompilerFlag)
    string(MAKE_C_IDENTIFIER "LIFTOFF_MARCH_${LIFTOFF_HOST_ARCH}" _march_ok)
    check_cxx_compiler_flag("-march=${LIFTOFF_HOST_ARCH}" ${_march_ok})
    if(NOT ${_march_ok})
      message(FATAL_ERROR "LIFTOFF_HOST_ARCH=${LIFTOFF_HOST_ARCH}: the compiler rejects "
                          "-march=${LIFTOFF_HOST_ARCH} (set -DLIFTOFF_HOST_ARCH= for its default target)")
    endif()
    add_compile_options(-march=${LIFTOFF_HOST_ARCH})
    set(LIFTOFF_HOST_ARCH_SUMMARY "-march=${LIFTOFF_HOST_ARCH}")
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      # GCC 12 warns inside its own AVX-512 intrinsics as Eigen's 512-bit kernels use them (an
      # "uninitialised" undefined vector, a masked tail load "outside" a small fixed-size
      # matrix): false positives in system headers, in these files only (a build with
      # -DLIFTOFF_HOST_ARCH= still checks them with every warning on)
      set_source_files_properties(solver/attitude.cpp solver/direct_solver.cpp solver/takeoff.cpp
                                  solver/suspension.cpp PROPERTIES COMPILE_OPTIONS
                                  "-Wno-maybe-uninitialized;-Wno-uninitialized;-Wno-array-bounds")
    endif()
  endif()
endif()

# ---------------------------------------------------------------- library
add_library(liftoff STATIC)
add_library(liftoff::liftoff ALIAS liftoff)
target_include_directories(liftoff PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/include)
target_link_libraries(liftoff PUBLIC Kokkos::kokkos Eigen3::Eigen nlohmann_json::nlohmann_json
                      PkgConfig::TOMLPP PNG::PNG)
target_compile_options(liftoff PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra>)
configure_file(cmake/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/liftoff_version.hpp @ONLY)

add_subdirectory(kernels)
add_subdirectory(solver)

# Host-only sources (they include no Kokkos header): with a CUDA
# Kokkos they are compiled by the host compiler through nvcc_wrapper --host-only, since some
# Debian headers (toml++) do not compile under nvcc.
set(LIFTOFF_HOST_ONLY_SOURCES
  error.cpp air.cpp case_io.cpp case_toml.cpp case_validate.cpp cml_reader.cpp suspension.cpp file_io.cpp
  sweep_fields.cpp)
list(TRANSFORM LIFTOFF_HOST_ONLY_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/solver/)
if("CUDA" IN_LIST Kokkos_DEVICES AND CMAKE_CXX_COMPILER MATCHES "nvcc_wrapper")
  set_source_files_properties(${LIFTOFF_HOST_ONLY_SOURCES} PROPERTIES COMPILE_OPTIONS "--host-only")
endif()

# optional renderer
set(LIFTOFF_HAVE_RENDER OFF)
if(NOT LIFTOFF_ENABLE_RENDER STREQUAL "OFF")
  pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
  find_package(Freetype)
  if(OSMESA_FOUND)
    set(LIFTOFF_HAVE_RENDER ON)
  elseif(LIFTOFF_ENABLE_RENDER STREQUAL "ON")
    message(FATAL_ERROR "LIFTOFF_ENABLE_RENDER=ON but OSMesa (libosmesa6-dev) was not found")
  endif()
endif()
# render/: PNG writing and colour maps always; the OSMesa renderer when LIFTOFF_HAVE_RENDER.
add_subdirectory(render)
target_compile_definitions(liftoff PUBLIC LIFTOFF_HAVE_RENDER=$<BOOL:${LIFTOFF_HAVE_RENDER}>)

# optional MPI
set(LIFTOFF_HAVE_MPI OFF)
if(NOT LIFTOFF_ENABLE_MPI STREQUAL "OFF")
  find_package(MPI COMPONENTS CXX QUIET)
  if(MPI_CXX_FOUND)
    set(LIFTOFF_HAVE_MPI ON)
    target_link_libraries(liftoff PUBLIC MPI::MPI_CXX)
  elseif(LIFTOFF_ENABLE_MPI STREQUAL "ON")
    message(FATAL_ERROR "LIFTOFF_ENABLE_MPI=ON but no MPI (libopenmpi-dev) was found")
  endif()
endif()
target_compile_definitions(liftoff PUBLIC LIFTOFF_HAVE_MPI=$<BOOL:${LIFTOFF_HAVE_MPI}>)

add_subdirectory(apps)

if(LIFTOFF_ENABLE_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(LIFTOFF_ENABLE_PERF)
  if(NOT LIFTOFF_ENABLE_TESTS)
    enable_testing()
  endif()
  add_subdirectory(perf)
endif()
if(LIFTOFF_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# ---------------------------------------------------------------- summary
message(STATUS "")
message(STATUS "liftoff ${PROJECT_VERSION} configuration")
message(STATUS "  Kokkos        : ${LIFTOFF_KOKKOS_SUMMARY}")
message(STATUS "  host arch     : ${LIFTOFF_HOST_ARCH_SUMMARY}")
message(STATUS "  render (OSMesa): ${LIFTOFF_HAVE_RENDER}")
message(STATUS "  MPI           : ${LIFTOFF_HAVE_MPI}")
message(STATUS "  tests / perf  : ${LIFTOFF_ENABLE_TESTS} / ${LIFTOFF_ENABLE_PERF}")
message(STATUS "  sanitizers    : ${LIFTOFF_SANITIZE}   fuzzers: ${LIFTOFF_FUZZ}")
message(STATUS "  shared data   : ${LIFTOFF_SHARED_DIR}")
message(STATUS "")
