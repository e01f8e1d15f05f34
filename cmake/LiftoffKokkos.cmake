# Finds Kokkos, in this order:
#  1. a Kokkos the user points at (Kokkos_ROOT, Kokkos_DIR or CMAKE_PREFIX_PATH): OpenMP, CUDA, HIP...
#  2. the prefix built by scripts/setup.sh: $LIFTOFF_CACHE or ~/.cache/liftoff/kokkos-3.4.1-openmp
#  3. Debian's binary libtrilinos-kokkos-dev (Serial only); its Kokkos::kokkos target names an
#     include directory that does not exist, so we repair it.
# Sets LIFTOFF_KOKKOS_SUMMARY for the configure summary.

set(_lo_cache "$ENV{LIFTOFF_CACHE}")
if(NOT _lo_cache)
  set(_lo_cache "$ENV{HOME}/.cache/liftoff")
endif()
set(LIFTOFF_KOKKOS_CACHE_PREFIX "${_lo_cache}/kokkos-3.4.1-openmp" CACHE PATH
    "Kokkos prefix built by scripts/setup.sh")

set(_lo_kokkos_origin "")
# 1. the user's own: Kokkos_ROOT, Kokkos_DIR, CMAKE_PREFIX_PATH (system locations come last, in 3.)
find_package(Kokkos CONFIG QUIET NO_SYSTEM_ENVIRONMENT_PATH NO_CMAKE_SYSTEM_PATH
             NO_CMAKE_PACKAGE_REGISTRY NO_CMAKE_SYSTEM_PACKAGE_REGISTRY)
if(Kokkos_FOUND)
  set(_lo_kokkos_origin "user (${Kokkos_DIR})")
else()
  # 2. the prefix scripts/setup.sh builds
  find_package(Kokkos CONFIG QUIET PATHS "${LIFTOFF_KOKKOS_CACHE_PREFIX}" NO_DEFAULT_PATH)
  if(Kokkos_FOUND)
    set(_lo_kokkos_origin "setup.sh cache (${LIFTOFF_KOKKOS_CACHE_PREFIX})")
  endif()
endif()

if(NOT Kokkos_FOUND)
  # 3. system locations: a Kokkos installed under /usr/local, or Debian's binary package as the
  # last resort (Serial only; its Kokkos::kokkos target names an include directory that does
  # not exist, which we repair).
  find_package(Kokkos CONFIG QUIET)
  if(Kokkos_FOUND AND Kokkos_DIR MATCHES "^/usr/lib/")
    find_path(_lo_kokkos_inc Kokkos_Core.hpp PATHS /usr/include/trilinos /usr/include NO_DEFAULT_PATH)
    if(NOT _lo_kokkos_inc)
      message(FATAL_ERROR "Debian's Kokkos was found but Kokkos_Core.hpp was not: run scripts/setup.sh")
    endif()
    foreach(_t Kokkos::kokkos Kokkos::kokkoscore Kokkos::kokkoscontainers Kokkos::kokkosalgorithms)
      if(TARGET ${_t})
        get_target_property(_inc ${_t} INTERFACE_INCLUDE_DIRECTORIES)
        set(_fixed "${_lo_kokkos_inc}")
        foreach(_d IN LISTS _inc)
          if(EXISTS "${_d}")
            list(APPEND _fixed "${_d}")
          endif()
        endforeach()
        set_target_properties(${_t} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_fixed}")
      endif()
    endforeach()
    set(_lo_kokkos_origin "Debian libtrilinos-kokkos-dev (fallback; include path repaired to ${_lo_kokkos_inc})")
  elseif(Kokkos_FOUND)
    set(_lo_kokkos_origin "system (${Kokkos_DIR})")
  endif()
endif()

if(NOT Kokkos_FOUND)
  message(FATAL_ERROR "Kokkos not found. Run scripts/setup.sh (builds Kokkos 3.4.1 OpenMP+Serial "
                      "from Debian's trilinos source into ${LIFTOFF_KOKKOS_CACHE_PREFIX}), or pass "
                      "-DKokkos_ROOT=/path/to/your/kokkos.")
endif()

set(_lo_backends "${Kokkos_DEVICES}")
if(NOT _lo_backends)
  set(_lo_backends "unknown")
endif()
string(REPLACE ";" "+" _lo_backends "${_lo_backends}")
set(LIFTOFF_KOKKOS_SUMMARY "Kokkos ${Kokkos_VERSION} [${_lo_backends}] from ${_lo_kokkos_origin}")
