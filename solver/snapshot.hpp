#pragma once
// Field snapshots of a run directory (docs/snapshot-format.md): a JSON index `snapshots.json`
// listing the frames (time, disk speed, fly heights, pitch, roll, contact force, file name) and
// one compact little-endian binary file per frame (magic, version, nx, ny, grid node
// coordinates, then p/p_a, spacing (m) and contact pressure (Pa) as float32 or float64, and a
// checksum). Host code only. Every reader error is an InputError naming the file.
#include <cstdint>
#include <string>
#include <vector>

namespace liftoff {

/// Bytes per stored field value.
enum class SnapshotPrecision : std::uint32_t { Float32 = 4, Float64 = 8 };

/// The fields of one frame on a tensor-product grid. Value (i, j) (i along x, j along y) is
/// element i + nx * j of each field.
struct SnapshotFields {
  int nx = 0, ny = 0;
  std::vector<double> x_m, y_m;           ///< node coordinates, nx and ny values
  std::vector<double> pressure_ratio;     ///< p / p_ambient (1 = ambient)
  std::vector<double> spacing_m;          ///< local spacing h(x, y)
  std::vector<double> contact_pressure_Pa;
  std::size_t index(int i, int j) const { return static_cast<std::size_t>(i) + static_cast<std::size_t>(nx) * j; }
  /// Allocates nx x ny fields (zero) and coordinate arrays (zero).
  void resize(int nx_, int ny_);
};

/// One entry of the index.
struct SnapshotFrame {
  double time_s = 0.0;
  double disk_rpm = 0.0;
  double disk_speed_m_per_s = 0.0;   ///< disk surface speed under the slider centre
  double fly_height_te_m = 0.0;      ///< nominal fly height (reference plane at the TE centre)
  double fly_height_rw_m = 0.0;      ///< spacing at the read/write element (first point of interest)
  double pitch_rad = 0.0;
  double roll_rad = 0.0;
  double contact_force_N = 0.0;
  double air_force_N = 0.0;          ///< net air-bearing force (p - p_a) over the ABS
  std::string file;                  ///< frame file, relative to the run directory
};

/// The index of a run directory.
struct SnapshotIndex {
  static constexpr int kVersion = 1;
  int version = kVersion;
  std::string case_name;
  std::string case_file;               ///< the run's case (TOML), relative to the run directory
  double ambient_pressure_Pa = 101325.0;
  double length_m = 0.0, width_m = 0.0;  ///< slider size (for a check against the frames)
  std::vector<SnapshotFrame> frames;
};

inline constexpr const char* kSnapshotIndexName = "snapshots.json";

/// Writes one frame file. Throws Error naming the path when it cannot; LIFTOFF_REQUIRE on
/// inconsistent sizes or non-increasing coordinates.
void write_snapshot_fields(const std::string& path, const SnapshotFields& fields,
                           SnapshotPrecision precision = SnapshotPrecision::Float32);
/// Reads one frame file: InputError(path, 0, what, message) on a missing, truncated or corrupted
/// file (bad magic, unknown version or precision, sizes that disagree with the file length,
/// checksum mismatch, non-increasing coordinates).
SnapshotFields read_snapshot_fields(const std::string& path);

/// Writes RUN_DIR/snapshots.json (through a temporary file and a rename, so a reader never sees
/// half an index).
void write_snapshot_index(const std::string& run_dir, const SnapshotIndex& index);
/// Reads RUN_DIR/snapshots.json: InputError naming the file, the JSON field and the problem.
SnapshotIndex read_snapshot_index(const std::string& run_dir);

/// Writes frames into a run directory one at a time and keeps the index current, so that an
/// interrupted run still leaves a readable directory. Frame k goes to frames/frame_NNNNNN.lfs.
class SnapshotWriter {
 public:
  /// Creates run_dir (and run_dir/frames). index.frames are the frames already there (empty for
  /// a new run; a resumed run passes the frames it keeps, and new frames follow them).
  SnapshotWriter(std::string run_dir, SnapshotIndex index,
                 SnapshotPrecision precision = SnapshotPrecision::Float32);
  /// Writes the frame file, fills frame.file and rewrites the index.
  void append(SnapshotFrame frame, const SnapshotFields& fields);
  const SnapshotIndex& index() const { return index_; }
  const std::string& run_dir() const { return run_dir_; }

 private:
  std::string run_dir_;
  SnapshotIndex index_;
  SnapshotPrecision precision_;
};

}  // namespace liftoff
