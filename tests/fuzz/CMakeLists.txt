# libFuzzer targets for the case readers (docs/case-format.md, last section, has the commands).
# Configure a separate build folder with clang and -DLIFTOFF_FUZZ=ON: the whole library is then
# built by clang with coverage instrumentation and AddressSanitizer.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "LIFTOFF_FUZZ=ON needs clang (libFuzzer): configure a separate build folder "
                      "with CXX=clang++")
endif()
target_compile_options(liftoff PRIVATE -fsanitize=fuzzer-no-link,address -fno-omit-frame-pointer)
target_link_options(liftoff INTERFACE -fsanitize=address)
foreach(_fz fuzz_cml fuzz_toml)
  add_executable(${_fz} ${_fz}.cpp)
  target_link_libraries(${_fz} PRIVATE liftoff::liftoff)
  target_compile_options(${_fz} PRIVATE -fsanitize=fuzzer,address -fno-omit-frame-pointer)
  target_link_options(${_fz} PRIVATE -fsanitize=fuzzer,address)
endforeach()
