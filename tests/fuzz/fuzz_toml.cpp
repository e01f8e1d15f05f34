// libFuzzer target: native TOML cases. A Case that parses must also write and read back to the
// same text (the round trip is part of what is fuzzed). Any outcome but a Case or an InputError
// is a bug (libFuzzer reports an escaping exception as a crash).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "solver/case_io.hpp"
#include "solver/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string in(reinterpret_cast<const char*>(data), size);
  liftoff::Case c;
  try {
    // The label's folder does not exist, so rails_from_cml cannot reach real files.
    c = liftoff::parse_case_toml(in, "/nonexistent-liftoff-fuzz/case.toml");
  } catch (const liftoff::InputError&) {
    return 0;
  }
  const std::string t = liftoff::write_case_toml(c);
  const liftoff::Case back = liftoff::parse_case_toml(t, "/nonexistent-liftoff-fuzz/case.toml");
  if (liftoff::write_case_toml(back) != t) std::abort();  // the writer's text is not a fixed point
  return 0;
}
