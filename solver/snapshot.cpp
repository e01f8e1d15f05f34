#include "solver/snapshot.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "solver/error.hpp"
#include "solver/file_io.hpp"

namespace liftoff {

namespace {

namespace fs = std::filesystem;

constexpr char kMagic[8] = {'L', 'I', 'F', 'T', 'S', 'N', 'A', 'P'};
constexpr std::uint32_t kFileVersion = 1;
constexpr std::uint32_t kFieldCount = 3;
constexpr std::size_t kHeaderBytes = 32;
constexpr int kMaxSide = 1 << 16;
constexpr std::uint64_t kMaxValues = std::uint64_t(1) << 28;

// Explicit little-endian encoding, whatever the host's byte order.
void put_u32(std::vector<unsigned char>& b, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) b.push_back(static_cast<unsigned char>(v >> (8 * k)));
}
void put_u64(std::vector<unsigned char>& b, std::uint64_t v) {
  for (int k = 0; k < 8; ++k) b.push_back(static_cast<unsigned char>(v >> (8 * k)));
}
void put_f64(std::vector<unsigned char>& b, double d) {
  std::uint64_t v;
  std::memcpy(&v, &d, 8);
  put_u64(b, v);
}
void put_f32(std::vector<unsigned char>& b, double d) {
  const float f = static_cast<float>(d);
  std::uint32_t v;
  std::memcpy(&v, &f, 4);
  put_u32(b, v);
}
std::uint32_t get_u32(const unsigned char* p) {
  std::uint32_t v = 0;
  for (int k = 0; k < 4; ++k) v |= std::uint32_t(p[k]) << (8 * k);
  return v;
}
std::uint64_t get_u64(const unsigned char* p) {
  std::uint64_t v = 0;
  for (int k = 0; k < 8; ++k) v |= std::uint64_t(p[k]) << (8 * k);
  return v;
}
double get_f64(const unsigned char* p) {
  const std::uint64_t v = get_u64(p);
  double d;
  std::memcpy(&d, &v, 8);
  return d;
}
double get_f32(const unsigned char* p) {
  const std::uint32_t v = get_u32(p);
  float f;
  std::memcpy(&f, &v, 4);
  return f;
}

std::uint64_t expected_size(std::uint64_t nx, std::uint64_t ny, std::uint64_t bpv) {
  return kHeaderBytes + 8 * (nx + ny) + kFieldCount * nx * ny * bpv + 8;
}

[[noreturn]] void bad(const std::string& path, const std::string& what, const std::string& msg) {
  throw InputError(path, 0, what, msg);
}

bool increasing(const std::vector<double>& v) {
  for (std::size_t k = 0; k < v.size(); ++k) {
    if (!std::isfinite(v[k])) return false;
    if (k > 0 && !(v[k] > v[k - 1])) return false;
  }
  return true;
}

void write_bytes(const std::string& path, const std::vector<unsigned char>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw Error("cannot open '" + path + "' for writing");
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) throw Error("cannot write '" + path + "' (disk full?)");
}

}  // namespace

void SnapshotFields::resize(int nx_, int ny_) {
  nx = nx_, ny = ny_;
  const std::size_t n = static_cast<std::size_t>(nx) * ny;
  x_m.assign(nx, 0.0);
  y_m.assign(ny, 0.0);
  pressure_ratio.assign(n, 0.0);
  spacing_m.assign(n, 0.0);
  contact_pressure_Pa.assign(n, 0.0);
}

void write_snapshot_fields(const std::string& path, const SnapshotFields& f,
                           SnapshotPrecision precision) {
  LIFTOFF_REQUIRE(f.nx >= 2 && f.ny >= 2 && f.nx <= kMaxSide && f.ny <= kMaxSide,
                  "snapshot grid must have 2 .. 65536 nodes per direction");
  const std::size_t n = static_cast<std::size_t>(f.nx) * f.ny;
  LIFTOFF_REQUIRE(f.x_m.size() == static_cast<std::size_t>(f.nx) &&
                      f.y_m.size() == static_cast<std::size_t>(f.ny),
                  "snapshot coordinate arrays must have nx and ny values");
  LIFTOFF_REQUIRE(f.pressure_ratio.size() == n && f.spacing_m.size() == n &&
                      f.contact_pressure_Pa.size() == n,
                  "snapshot fields must have nx * ny values");
  LIFTOFF_REQUIRE(increasing(f.x_m) && increasing(f.y_m),
                  "snapshot node coordinates must be finite and strictly increasing");
  const std::uint32_t bpv = static_cast<std::uint32_t>(precision);
  std::vector<unsigned char> b;
  b.reserve(expected_size(f.nx, f.ny, bpv));
  b.insert(b.end(), kMagic, kMagic + 8);
  put_u32(b, kFileVersion);
  put_u32(b, bpv);
  put_u32(b, static_cast<std::uint32_t>(f.nx));
  put_u32(b, static_cast<std::uint32_t>(f.ny));
  put_u32(b, kFieldCount);
  put_u32(b, 0);  // reserved
  for (double x : f.x_m) put_f64(b, x);
  for (double y : f.y_m) put_f64(b, y);
  for (const std::vector<double>* field : {&f.pressure_ratio, &f.spacing_m, &f.contact_pressure_Pa})
    for (double v : *field) bpv == 8 ? put_f64(b, v) : put_f32(b, v);
  put_u64(b, fnv1a(b.data(), b.size()));
  write_bytes(path, b);
}

SnapshotFields read_snapshot_fields(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) bad(path, "file", "snapshot file not found (or not a regular file)");
  const std::uint64_t size = fs::file_size(path, ec);
  if (ec) bad(path, "file", "cannot read the size: " + ec.message());
  if (size < kHeaderBytes)
    bad(path, "header", "truncated: " + std::to_string(size) + " bytes, shorter than the " +
                            std::to_string(kHeaderBytes) + "-byte header");
  std::ifstream in(path, std::ios::binary);
  if (!in) bad(path, "file", "cannot open for reading");
  unsigned char head[kHeaderBytes];
  in.read(reinterpret_cast<char*>(head), kHeaderBytes);
  if (!in) bad(path, "header", "cannot read the header");
  if (std::memcmp(head, kMagic, 8) != 0)
    bad(path, "magic", "bad magic: not a liftoff snapshot (expected 'LIFTSNAP')");
  const std::uint32_t version = get_u32(head + 8), bpv = get_u32(head + 12);
  const std::uint32_t nx = get_u32(head + 16), ny = get_u32(head + 20), nf = get_u32(head + 24);
  if (version != kFileVersion)
    bad(path, "version", "unsupported snapshot version " + std::to_string(version) +
                             " (this liftoff reads version " + std::to_string(kFileVersion) + ")");
  if (bpv != 4 && bpv != 8)
    bad(path, "precision", "bytes per value must be 4 or 8, not " + std::to_string(bpv));
  if (nx < 2 || ny < 2 || nx > kMaxSide || ny > kMaxSide ||
      std::uint64_t(nx) * ny > kMaxValues)
    bad(path, "nx, ny", "grid size " + std::to_string(nx) + " x " + std::to_string(ny) +
                            " out of range (2 .. 65536 per direction, at most 2^28 nodes)");
  if (nf != kFieldCount)
    bad(path, "field count", "expected " + std::to_string(kFieldCount) + " fields, not " +
                                 std::to_string(nf));
  const std::uint64_t want = expected_size(nx, ny, bpv);
  if (size != want)
    bad(path, "size",
        std::string(size < want ? "truncated" : "wrong size") + ": " + std::to_string(size) +
            " bytes, but a " + std::to_string(nx) + " x " + std::to_string(ny) + " float" +
            std::to_string(8 * bpv) + " snapshot has " + std::to_string(want));
  std::vector<unsigned char> b(want);
  std::memcpy(b.data(), head, kHeaderBytes);
  in.read(reinterpret_cast<char*>(b.data() + kHeaderBytes),
          static_cast<std::streamsize>(want - kHeaderBytes));
  if (!in) bad(path, "data", "truncated while reading (the file changed?)");
  const std::uint64_t stored = get_u64(b.data() + want - 8);
  if (stored != fnv1a(b.data(), want - 8))
    bad(path, "checksum", "checksum mismatch: the file is corrupted");
  SnapshotFields f;
  f.resize(static_cast<int>(nx), static_cast<int>(ny));
  const unsigned char* p = b.data() + kHeaderBytes;
  for (auto& x : f.x_m) x = get_f64(p), p += 8;
  for (auto& y : f.y_m) y = get_f64(p), p += 8;
  for (std::vector<double>* field : {&f.pressure_ratio, &f.spacing_m, &f.contact_pressure_Pa})
    for (double& v : *field) v = bpv == 8 ? get_f64(p) : get_f32(p), p += bpv;
  if (!increasing(f.x_m)) bad(path, "x nodes", "node x coordinates are not finite and increasing");
  if (!increasing(f.y_m)) bad(path, "y nodes", "node y coordinates are not finite and increasing");
  return f;
}

// ------------------------------------------------------------------------------------ index

void write_snapshot_index(const std::string& run_dir, const SnapshotIndex& idx) {
  nlohmann::ordered_json j;
  j["format"] = "liftoff-snapshots";
  j["version"] = idx.version;
  j["case_name"] = idx.case_name;
  j["case_file"] = idx.case_file;
  j["ambient_pressure_Pa"] = idx.ambient_pressure_Pa;
  j["length_m"] = idx.length_m;
  j["width_m"] = idx.width_m;
  nlohmann::ordered_json frames = nlohmann::ordered_json::array();
  for (const SnapshotFrame& f : idx.frames) {
    nlohmann::ordered_json e;
    e["time_s"] = f.time_s;
    e["disk_rpm"] = f.disk_rpm;
    e["disk_speed_m_per_s"] = f.disk_speed_m_per_s;
    e["fly_height_te_m"] = f.fly_height_te_m;
    e["fly_height_rw_m"] = f.fly_height_rw_m;
    e["pitch_rad"] = f.pitch_rad;
    e["roll_rad"] = f.roll_rad;
    e["contact_force_N"] = f.contact_force_N;
    e["air_force_N"] = f.air_force_N;
    e["file"] = f.file;
    frames.push_back(std::move(e));
  }
  j["frames"] = std::move(frames);
  write_file_atomic((fs::path(run_dir) / kSnapshotIndexName).string(), j.dump(1) + "\n");
}

SnapshotIndex read_snapshot_index(const std::string& run_dir) {
  const std::string path = (fs::path(run_dir) / kSnapshotIndexName).string();
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    throw InputError(path, 0, "file",
                     "no snapshot index here: is '" + run_dir +
                         "' a run directory (written by 'liftoff takeoff')?");
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // Byte offset to a line number for the message.
    int line = 1;
    for (std::size_t k = 0; k < std::min<std::size_t>(e.byte, text.size()); ++k) line += text[k] == '\n';
    throw InputError(path, line, "json", std::string("not valid JSON: ") + e.what());
  }
  auto need = [&](const nlohmann::json& o, const char* key, const std::string& where) -> const nlohmann::json& {
    if (!o.is_object() || !o.contains(key)) throw InputError(path, 0, where + key, "missing");
    return o.at(key);
  };
  auto number = [&](const nlohmann::json& o, const char* key, const std::string& where) {
    const nlohmann::json& v = need(o, key, where);
    if (!v.is_number()) throw InputError(path, 0, where + key, "not a number: " + v.dump());
    const double d = v.get<double>();
    if (!std::isfinite(d)) throw InputError(path, 0, where + key, "not finite");
    return d;
  };
  auto string = [&](const nlohmann::json& o, const char* key, const std::string& where) {
    const nlohmann::json& v = need(o, key, where);
    if (!v.is_string()) throw InputError(path, 0, where + key, "not a string: " + v.dump());
    return v.get<std::string>();
  };
  if (!j.is_object()) throw InputError(path, 1, "json", "the index must be a JSON object");
  if (string(j, "format", "") != "liftoff-snapshots")
    throw InputError(path, 0, "format", "expected \"liftoff-snapshots\", got " + j["format"].dump());
  SnapshotIndex idx;
  const nlohmann::json& ver = need(j, "version", "");
  if (!ver.is_number_integer() || ver.get<int>() != SnapshotIndex::kVersion)
    throw InputError(path, 0, "version", "unsupported index version " + ver.dump() +
                                             " (this liftoff reads version 1)");
  idx.case_name = string(j, "case_name", "");
  idx.case_file = string(j, "case_file", "");
  idx.ambient_pressure_Pa = number(j, "ambient_pressure_Pa", "");
  idx.length_m = number(j, "length_m", "");
  idx.width_m = number(j, "width_m", "");
  const nlohmann::json& frames = need(j, "frames", "");
  if (!frames.is_array()) throw InputError(path, 0, "frames", "not an array");
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const std::string w = "frames[" + std::to_string(k) + "].";
    const nlohmann::json& e = frames[k];
    SnapshotFrame f;
    f.time_s = number(e, "time_s", w);
    f.disk_rpm = number(e, "disk_rpm", w);
    f.disk_speed_m_per_s = number(e, "disk_speed_m_per_s", w);
    f.fly_height_te_m = number(e, "fly_height_te_m", w);
    f.fly_height_rw_m = number(e, "fly_height_rw_m", w);
    f.pitch_rad = number(e, "pitch_rad", w);
    f.roll_rad = number(e, "roll_rad", w);
    f.contact_force_N = number(e, "contact_force_N", w);
    f.air_force_N = e.contains("air_force_N") ? number(e, "air_force_N", w) : 0.0;
    f.file = string(e, "file", w);
    if (f.file.empty()) throw InputError(path, 0, w + "file", "empty file name");
    if (k > 0 && !(f.time_s > idx.frames.back().time_s))
      throw InputError(path, 0, w + "time_s", "frame times must increase");
    idx.frames.push_back(std::move(f));
  }
  return idx;
}

// ----------------------------------------------------------------------------------- writer

SnapshotWriter::SnapshotWriter(std::string run_dir, SnapshotIndex index, SnapshotPrecision precision)
    : run_dir_(std::move(run_dir)), index_(std::move(index)), precision_(precision) {
  std::error_code ec;
  fs::create_directories(fs::path(run_dir_) / "frames", ec);
  if (ec) throw Error("cannot create run directory '" + run_dir_ + "': " + ec.message());
  write_snapshot_index(run_dir_, index_);
}

void SnapshotWriter::append(SnapshotFrame frame, const SnapshotFields& fields) {
  LIFTOFF_REQUIRE(index_.frames.empty() || frame.time_s > index_.frames.back().time_s,
                  "snapshot times must increase");
  char name[64];
  std::snprintf(name, sizeof name, "frames/frame_%06zu.lfs", index_.frames.size());
  frame.file = name;
  write_snapshot_fields((fs::path(run_dir_) / name).string(), fields, precision_);
  index_.frames.push_back(std::move(frame));
  write_snapshot_index(run_dir_, index_);
}

}  // namespace liftoff
