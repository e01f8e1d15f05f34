#pragma once
// Helpers shared by the tests.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace liftoff::test {

/// Path of a file under the read-only shared material, or "" (the caller then GTEST_SKIPs).
inline std::string shared_path(const std::string& rel) {
  std::filesystem::path p = std::filesystem::path(LIFTOFF_SHARED_DIR) / rel;
  return std::filesystem::exists(p) ? p.string() : std::string();
}
/// Path inside the source tree (examples/ and the like).
inline std::string source_path(const std::string& rel) {
  return (std::filesystem::path(LIFTOFF_SOURCE_DIR) / rel).string();
}

}  // namespace liftoff::test

/// Skip the test with a reason when a shared file is absent.
#define LIFTOFF_REQUIRE_SHARED(var, rel)                                                   \
  const std::string var = ::liftoff::test::shared_path(rel);                               \
  if (var.empty())                                                                         \
  GTEST_SKIP() << "shared material '" << rel << "' not found under " << LIFTOFF_SHARED_DIR \
               << " (set -DLIFTOFF_SHARED_DIR=...)"
