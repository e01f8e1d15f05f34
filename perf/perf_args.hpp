#pragma once
// Command-line reading shared by the benchmarks: `ArgReader args(argc, argv, "perf_x");
// while (args.next()) { if (args.is("--full")) ...; else if (args.is("--threads")) n = args.int_value(); }`
// Kokkos' own --kokkos-* options are passed over (Kokkos::initialize reads them).
#include <Kokkos_Core.hpp>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

namespace liftoff::perf {

class ArgReader {
 public:
  ArgReader(int argc, char** argv, const char* program) : argc_(argc), argv_(argv), program_(program) {}
  /// Advances to the next option not meant for Kokkos; false at the end.
  bool next() {
    while (++k_ < argc_) {
      cur_ = argv_[k_];
      if (cur_.rfind("--kokkos", 0) != 0) return true;
    }
    return false;
  }
  bool is(const char* name) const { return cur_ == name; }
  std::string value() {
    if (k_ + 1 >= argc_) die(cur_ + " needs a value");
    return argv_[++k_];
  }
  int int_value() { return std::stoi(value()); }
  double double_value() { return std::stod(value()); }
  /// A comma-separated list of integers ("129,257").
  std::vector<int> int_list() {
    std::vector<int> v;
    std::stringstream in(value());
    std::string item;
    while (std::getline(in, item, ',')) {
      try {
        v.push_back(std::stoi(item));
      } catch (const std::exception&) {
        die(cur_ + ": '" + item + "' is not an integer (a comma-separated list like 257,513)");
      }
    }
    return v;
  }
  [[noreturn]] void unknown() const { die("unknown option " + cur_); }

 private:
  [[noreturn]] void die(const std::string& msg) const {
    std::fprintf(stderr, "%s: %s\n", program_, msg.c_str());
    std::exit(2);
  }
  int argc_;
  char** argv_;
  const char* program_;
  int k_ = 0;
  std::string cur_;
};

/// Kokkos::initialize with a thread count (0: Kokkos' default), for benchmarks that compare
/// 1 and 2 threads in separate runs.
inline void initialize_kokkos(const char* argv0, int threads) {
  std::vector<std::string> kargs{argv0};
  if (threads > 0) kargs.push_back("--kokkos-threads=" + std::to_string(threads));
  std::vector<char*> kargv;
  for (std::string& s : kargs) kargv.push_back(s.data());
  int kargc = static_cast<int>(kargv.size());
  Kokkos::initialize(kargc, kargv.data());
}

}  // namespace liftoff::perf
