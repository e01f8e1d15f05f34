// Snapshot files and index (solver/snapshot.hpp, docs/snapshot-format.md): exact round trips,
// the documented byte layout, and InputErrors naming the file for damaged files.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "solver/error.hpp"
#include "solver/snapshot.hpp"

namespace liftoff {
namespace {

namespace fs = std::filesystem;

std::string temp_dir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() /
                     ("liftoff_test_snapshot_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

// A field with irrational-looking values of very different magnitudes (float32 cannot hold
// them exactly), on a graded grid.
SnapshotFields sample_fields(int nx, int ny) {
  SnapshotFields f;
  f.resize(nx, ny);
  for (int i = 0; i < nx; ++i) f.x_m[i] = 2e-3 * std::pow(i / double(nx - 1), 1.3);
  for (int j = 0; j < ny; ++j) f.y_m[j] = 1.6e-3 * j / double(ny - 1);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const std::size_t k = f.index(i, j);
      f.pressure_ratio[k] = 1.0 + 2.0 * std::sin(0.37 * i + 0.11 * j) * std::exp(-0.01 * j);
      f.spacing_m[k] = 1e-9 * (3.0 + std::cos(0.2 * i) + 1e-3 * j) + 3e-6 * ((i + j) % 7 == 0);
      f.contact_pressure_Pa[k] = i > nx - 3 ? 1.234567891e7 * (j + 1) / 3.0 : 0.0;
    }
  return f;
}

std::vector<unsigned char> read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<unsigned char>(std::istreambuf_iterator<char>(in), {});
}
void write_all(const std::string& path, const std::vector<unsigned char>& b) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

void round_trip_float64_exact() {
  const std::string dir = temp_dir("f64");
  const SnapshotFields f = sample_fields(13, 7);
  const std::string path = dir + "/a.lfs";
  write_snapshot_fields(path, f, SnapshotPrecision::Float64);
  // Documented size: 32-byte header, float64 coordinates, 3 fields, 8-byte checksum.
  EXPECT_EQ(fs::file_size(path), 32u + 8u * (13 + 7) + 3u * 13 * 7 * 8 + 8u);
  const SnapshotFields g = read_snapshot_fields(path);
  ASSERT_EQ(g.nx, 13);
  ASSERT_EQ(g.ny, 7);
  EXPECT_EQ(g.x_m, f.x_m);
  EXPECT_EQ(g.y_m, f.y_m);
  EXPECT_EQ(g.pressure_ratio, f.pressure_ratio);
  EXPECT_EQ(g.spacing_m, f.spacing_m);
  EXPECT_EQ(g.contact_pressure_Pa, f.contact_pressure_Pa);
  fs::remove_all(dir);
}

void round_trip_float32() {
  const std::string dir = temp_dir("f32");
  const SnapshotFields f = sample_fields(9, 11);
  const std::string path = dir + "/a.lfs";
  write_snapshot_fields(path, f, SnapshotPrecision::Float32);
  EXPECT_EQ(fs::file_size(path), 32u + 8u * (9 + 11) + 3u * 9 * 11 * 4 + 8u);
  const SnapshotFields g = read_snapshot_fields(path);
  // Coordinates stay float64 (exact); fields are the nearest float: exactly static_cast<float>.
  EXPECT_EQ(g.x_m, f.x_m);
  EXPECT_EQ(g.y_m, f.y_m);
  int inexact = 0;
  for (std::size_t k = 0; k < f.pressure_ratio.size(); ++k) {
    EXPECT_EQ(g.pressure_ratio[k], double(float(f.pressure_ratio[k])));
    EXPECT_EQ(g.spacing_m[k], double(float(f.spacing_m[k])));
    EXPECT_EQ(g.contact_pressure_Pa[k], double(float(f.contact_pressure_Pa[k])));
    EXPECT_LE(std::fabs(g.spacing_m[k] - f.spacing_m[k]), 6e-8 * std::fabs(f.spacing_m[k]));
    inexact += g.pressure_ratio[k] != f.pressure_ratio[k];
  }
  EXPECT_GT(inexact, 0);  // the sample really exercises rounding
  fs::remove_all(dir);
}

void header_layout() {
  const std::string dir = temp_dir("layout");
  SnapshotFields f = sample_fields(3, 2);
  f.pressure_ratio[f.index(1, 0)] = 1.5;  // exactly representable: 0x3fc00000 as float
  const std::string path = dir + "/a.lfs";
  write_snapshot_fields(path, f, SnapshotPrecision::Float32);
  const std::vector<unsigned char> b = read_all(path);
  ASSERT_GE(b.size(), 32u);
  EXPECT_EQ(std::string(b.begin(), b.begin() + 8), "LIFTSNAP");
  auto u32 = [&](std::size_t o) { return b[o] | b[o + 1] << 8 | b[o + 2] << 16 | std::uint32_t(b[o + 3]) << 24; };
  EXPECT_EQ(u32(8), 1u);   // version
  EXPECT_EQ(u32(12), 4u);  // bytes per value
  EXPECT_EQ(u32(16), 3u);  // nx
  EXPECT_EQ(u32(20), 2u);  // ny
  EXPECT_EQ(u32(24), 3u);  // fields
  // p/p_a at (i, j) = (1, 0) is value 1 of the first field, i fastest.
  const std::size_t off = 32 + 8 * (3 + 2) + 4 * 1;
  EXPECT_EQ(u32(off), 0x3fc00000u);
  fs::remove_all(dir);
}

// Expects read_snapshot_fields(path) to throw an InputError whose file is `path` and whose
// message contains `what`.
void expect_input_error(const std::string& path, const std::string& what) {
  try {
    read_snapshot_fields(path);
    ADD_FAILURE() << "no error for " << path << " (expected '" << what << "')";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

void damaged_files_are_input_errors() {
  const std::string dir = temp_dir("damaged");
  const std::string path = dir + "/good.lfs";
  write_snapshot_fields(path, sample_fields(8, 6), SnapshotPrecision::Float32);
  const std::vector<unsigned char> good = read_all(path);

  const std::string p = dir + "/damaged.lfs";
  // Truncated in the data and inside the header.
  write_all(p, std::vector<unsigned char>(good.begin(), good.end() - 5));
  expect_input_error(p, "truncated");
  write_all(p, std::vector<unsigned char>(good.begin(), good.begin() + 20));
  expect_input_error(p, "truncated");
  // Trailing garbage.
  {
    auto b = good;
    b.push_back(0);
    write_all(p, b);
    expect_input_error(p, "wrong size");
  }
  // Bad magic.
  {
    auto b = good;
    b[0] = 'X';
    write_all(p, b);
    expect_input_error(p, "bad magic");
  }
  // Unknown version, unknown precision, sizes that disagree with the length.
  {
    auto b = good;
    b[8] = 7;
    write_all(p, b);
    expect_input_error(p, "version 7");
  }
  {
    auto b = good;
    b[12] = 2;
    write_all(p, b);
    expect_input_error(p, "4 or 8");
  }
  {
    auto b = good;
    b[16] = 9;  // nx 8 -> 9
    write_all(p, b);
    expect_input_error(p, "9 x 6");
  }
  {
    auto b = good;
    b[18] = 0xff;  // nx huge
    write_all(p, b);
    expect_input_error(p, "out of range");
  }
  // One flipped bit in a field value: the checksum catches it.
  {
    auto b = good;
    b[b.size() / 2] ^= 0x10;
    write_all(p, b);
    expect_input_error(p, "checksum");
  }
  // Missing file.
  expect_input_error(dir + "/none.lfs", "not found");
  fs::remove_all(dir);
}

void index_round_trip_and_errors() {
  const std::string dir = temp_dir("index");
  SnapshotIndex idx;
  idx.case_name = "nc-50";
  idx.case_file = "case.toml";
  idx.ambient_pressure_Pa = 101325.0;
  idx.length_m = 2e-3, idx.width_m = 1.6e-3;
  {
    SnapshotWriter w(dir, idx, SnapshotPrecision::Float64);
    for (int k = 0; k < 3; ++k) {
      SnapshotFrame fr;
      fr.time_s = 0.1 * k + 1.0 / 3.0;
      fr.disk_rpm = 2000.0 * fr.time_s;
      fr.disk_speed_m_per_s = fr.disk_rpm * 2 * M_PI / 60 * 0.025;
      fr.fly_height_te_m = 1e-9 * (2 + k) / 7.0;
      fr.fly_height_rw_m = 1.1e-9 * (2 + k);
      fr.pitch_rad = 1.5e-4 + k * 1e-6 / 3.0;
      fr.roll_rad = -1e-7 * k;
      fr.contact_force_N = 1e-3 / (k + 1);
      fr.air_force_N = 0.03 + 1e-5 * k;
      w.append(fr, sample_fields(5 + k, 4));
    }
  }
  const SnapshotIndex back = read_snapshot_index(dir);
  EXPECT_EQ(back.case_name, "nc-50");
  EXPECT_EQ(back.case_file, "case.toml");
  EXPECT_EQ(back.length_m, 2e-3);
  ASSERT_EQ(back.frames.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    const SnapshotFrame& f = back.frames[k];
    // JSON numbers are written with round-trip precision: exact doubles come back.
    EXPECT_EQ(f.time_s, 0.1 * k + 1.0 / 3.0);
    EXPECT_EQ(f.fly_height_te_m, 1e-9 * (2 + k) / 7.0);
    EXPECT_EQ(f.pitch_rad, 1.5e-4 + k * 1e-6 / 3.0);
    EXPECT_EQ(f.contact_force_N, 1e-3 / (k + 1));
    EXPECT_EQ(f.air_force_N, 0.03 + 1e-5 * k);
    const SnapshotFields g = read_snapshot_fields((fs::path(dir) / f.file).string());
    EXPECT_EQ(g.nx, 5 + k);
    EXPECT_EQ(g.spacing_m, sample_fields(5 + k, 4).spacing_m);
  }
  // Damaged index: a missing key and a wrong type name the frame and the field.
  const std::string ipath = (fs::path(dir) / kSnapshotIndexName).string();
  std::ifstream in(ipath);
  std::string text((std::istreambuf_iterator<char>(in)), {});
  in.close();
  auto expect_index_error = [&](const std::string& t, const std::string& field) {
    std::ofstream(ipath, std::ios::trunc) << t;
    try {
      read_snapshot_index(dir);
      ADD_FAILURE() << "no error for field " << field;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), ipath);
      EXPECT_EQ(e.field(), field) << e.what();
    }
  };
  std::string t = text;
  const auto pos = t.rfind("\"pitch_rad\"");
  ASSERT_NE(pos, std::string::npos);
  t.replace(pos, 11, "\"pitch_xx\"");
  expect_index_error(t, "frames[2].pitch_rad");
  t = text;
  t.replace(t.find("\"case.toml\""), 11, "42");
  expect_index_error(t, "case_file");
  expect_index_error(text.substr(0, text.size() / 2), "json");
  fs::remove_all(dir);
  try {
    read_snapshot_index(dir);
    ADD_FAILURE() << "no error for a missing directory";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("snapshots.json"), std::string::npos);
  }
}

}  // namespace

TEST(Snapshot, RoundTripFloat64Exact) { round_trip_float64_exact(); }
TEST(Snapshot, RoundTripFloat32) { round_trip_float32(); }
TEST(Snapshot, HeaderLayout) { header_layout(); }
TEST(Snapshot, DamagedFilesAreInputErrors) { damaged_files_are_input_errors(); }
TEST(Snapshot, IndexRoundTripAndErrors) { index_round_trip_and_errors(); }

}  // namespace liftoff
