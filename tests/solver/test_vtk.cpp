// VTK RectilinearGrid writer: parse the file back (XML header, raw appended blocks) and compare
// coordinates and point data with what was written.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "solver/error.hpp"
#include "solver/vtk.hpp"

namespace liftoff {
namespace {

// Values of the appended block at the DataArray named `name`.
std::vector<double> read_block(const std::string& file, const std::string& name) {
  const std::string key = "Name=\"" + name + "\"";
  const size_t at = file.find(key);
  if (at == std::string::npos) return {};
  const size_t off_at = file.find("offset=\"", at) + 8;
  const std::uint64_t offset = std::stoull(file.substr(off_at, file.find('"', off_at) - off_at));
  const size_t data = file.find('_', file.find("<AppendedData")) + 1;
  std::uint64_t bytes;
  std::memcpy(&bytes, file.data() + data + offset, sizeof bytes);
  std::vector<double> v(bytes / sizeof(double));
  std::memcpy(v.data(), file.data() + data + offset + sizeof bytes, bytes);
  return v;
}

void vtr_round_trip() {
  Grid g;
  g.length_m = 1e-3;
  g.width_m = 0.5e-3;
  g.x = graded_grid_1d(7, g.length_m, {{0.3e-3, 3, 0.7}, {1e-3, 6, 1.3}});
  g.y = uniform_grid_1d(5, g.width_m);
  HostView2D a("a", 7, 5), b("b", 7, 5);
  for (int i = 0; i < 7; ++i)
    for (int j = 0; j < 5; ++j) {
      a(i, j) = 1e-9 * (i + 10 * j);
      b(i, j) = -0.5 * i * j + 3;
    }
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("liftoff_test_vtk_" + std::to_string(::getpid()) + ".vtr"))
                               .string();
  write_vtr(path, g, {{"recess_m", a}, {"spacing_m", b}});
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string file = ss.str();
  EXPECT_NE(file.find("type=\"RectilinearGrid\""), std::string::npos);
  EXPECT_NE(file.find("WholeExtent=\"0 6 0 4 0 0\""), std::string::npos);
  EXPECT_NE(file.rfind("</VTKFile>"), std::string::npos);
  const auto x = read_block(file, "x_m"), y = read_block(file, "y_m"), z = read_block(file, "z_m");
  ASSERT_EQ(x.size(), 7u);
  ASSERT_EQ(y.size(), 5u);
  ASSERT_EQ(z.size(), 1u);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(x[i], g.x.node_m[i]);
  for (int j = 0; j < 5; ++j) EXPECT_EQ(y[j], g.y.node_m[j]);
  const auto ra = read_block(file, "recess_m"), rb = read_block(file, "spacing_m");
  ASSERT_EQ(ra.size(), 35u);
  ASSERT_EQ(rb.size(), 35u);
  for (int j = 0; j < 5; ++j)
    for (int i = 0; i < 7; ++i) {  // VTK order: x fastest
      EXPECT_EQ(ra[j * 7 + i], a(i, j));
      EXPECT_EQ(rb[j * 7 + i], b(i, j));
    }
  std::filesystem::remove(path);
  HostView2D wrong("wrong", 6, 5);
  EXPECT_THROW(write_vtr(path, g, {{"w", wrong}}), Error);
  EXPECT_THROW(write_vtr("/nonexistent-dir/x.vtr", g, {{"a", a}}), Error);
}

}  // namespace

TEST(Vtk, RectilinearGridRoundTrip) { vtr_round_trip(); }

}  // namespace liftoff
