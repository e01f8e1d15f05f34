#pragma once
// A synthetic run directory for the renderer's tests and demos (no solver needed). NOT physics: a Gaussian pressure bump travels
// from the leading to the trailing edge over the real slider geometry while a made-up attitude
// lifts the slider off the disk; spacing and contact pressure follow from that attitude and the
// geometry. Real runs come from `liftoff takeoff`. Host code only; always built.
#include <string>

#include "solver/case.hpp"
#include "solver/snapshot.hpp"

namespace liftoff::render {

struct SyntheticRunOptions {
  int frames = 48;
  int nx = 129, ny = 105;   ///< uniform grid over the slider
  double duration_s = 1.0;
  SnapshotPrecision precision = SnapshotPrecision::Float32;
};

/// Writes RUN_DIR/case.toml (the case, as write_case_toml gives it), RUN_DIR/snapshots.json and
/// the frame files. Returns the index written.
SnapshotIndex write_synthetic_run(const Case& c, const std::string& run_dir,
                                  const SyntheticRunOptions& opt = {});

/// The synthetic fields and frame data at time t (what write_synthetic_run stores, before any
/// float32 rounding), for tests that want a known field.
void synthetic_frame(const Case& c, int nx, int ny, double t_s, double duration_s,
                     SnapshotFrame& frame, SnapshotFields& fields);

}  // namespace liftoff::render
