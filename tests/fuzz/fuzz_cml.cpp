// libFuzzer target: CML Air rail.dat and run.dat. Input = run.dat text, a NUL byte, rail.dat
// text; without a NUL byte the input is tried as a rail.dat alone and as a run.dat beside a
// fixed valid rail.dat. Any outcome but a Case or an InputError is a bug (libFuzzer reports an
// escaping exception as a crash).
#include <cstddef>
#include <cstdint>
#include <string>

#include "solver/case_io.hpp"
#include "solver/error.hpp"

namespace {
const char* kRail =
    "fuzz rail\nheader\n1.25E-3 1.0E-3 3.0E-4\n 2 1\n"
    " 4 0\n0.98E-3 0.38E-3 0\n1.23E-3 0.38E-3 0\n1.23E-3 0.62E-3 0\n0.98E-3 0.62E-3 0\n"
    "2.0E-7 1.0E-7 1.0E-7\n"
    " 4 1\n0.0 0.05E-3 1\n1.0E-3 0.05E-3 0\n1.0E-3 0.25E-3 1\n0.0 0.25E-3 0\n0.0\n"
    " 3\n 0.0 5.0E-6 2.0E-5\n 0.0 0.8E-6 3.0E-6\n"
    "1.5E-4 8.0E-3 3.0E-6\n2.0E-8 5.0E-9 1.0E-9\n 1.22E-3 1.2E-3 0.95E-3 0.95E-3\n 0.5E-3 0.5E-3 "
    "0.15E-3 0.85E-3\n";
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string in(reinterpret_cast<const char*>(data), size);
  const size_t nul = in.find('\0');
  if (nul == std::string::npos) {
    try {
      liftoff::Slider s;
      liftoff::parse_cml_rail(in, "rail.dat", s);
    } catch (const liftoff::InputError&) {
    }
    try {
      liftoff::parse_cml(in, "run.dat", kRail, "rail.dat");
    } catch (const liftoff::InputError&) {
    }
  } else {
    try {
      liftoff::parse_cml(in.substr(0, nul), "run.dat", in.substr(nul + 1), "rail.dat");
    } catch (const liftoff::InputError&) {
    }
  }
  return 0;
}
