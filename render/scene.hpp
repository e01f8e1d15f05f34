#pragma once
// Frames of a run (docs/rendering.md): the pressure field p/p_a as a height-coloured map with
// a labelled colour bar and the rail outlines; the slider's attitude as a lit 3-D scene (slider
// body from its rail geometry above the disk plane, stated vertical exaggerations, contact
// highlighted, disk motion arrow); both side by side; each with a text overlay (time, disk
// speed, fly heights, pitch, roll, contact force). Drawn offscreen with OSMesa, then annotated
// with the built-in bitmap font. Only built with LIFTOFF_HAVE_RENDER. Host code only.
#include <memory>
#include <string>
#include <vector>

#include "render/colormap.hpp"
#include "render/png.hpp"
#include "solver/case.hpp"
#include "solver/snapshot.hpp"

namespace liftoff::render {

enum class View { Pressure, Attitude, Both };
/// "pressure", "attitude" or "both"; InputError(field "--view") otherwise.
View parse_view(const std::string& name);
const char* view_name(View v);

/// Colour and height scales fixed across a movie (from the whole run, so frames compare).
struct RunScales {
  double pressure_lo = 1.0, pressure_hi = 1.0;  ///< p/p_a range
  double contact_hi_Pa = 0.0;                   ///< largest contact pressure (0: no contact)
  double plane_spacing_hi_m = 0.0;              ///< largest reference-plane spacing at a corner
  int frames = 0;                               ///< frames included so far
  /// Widens the scales to include a frame. Refuses (InputError naming `label`) an empty field,
  /// or one with NaN/inf values, or sizes that disagree.
  void include(const SnapshotFrame& frame, const SnapshotFields& fields, const Slider& slider,
               const std::string& label = "");
};

/// Where the pressure map and its colour bar landed in the last image (pixels, top-left origin).
struct PressureLayout {
  int map_x = 0, map_y = 0, map_w = 0, map_h = 0;
  int bar_x = 0, bar_y = 0, bar_w = 0, bar_h = 0;
  ColorMap map;
};

class FrameRenderer {
 public:
  /// An offscreen context of width x height pixels for the slider's frames.
  FrameRenderer(const Slider& slider, int width, int height);
  ~FrameRenderer();
  FrameRenderer(const FrameRenderer&) = delete;
  FrameRenderer& operator=(const FrameRenderer&) = delete;

  /// One frame. Throws InputError for an empty or non-finite field (as RunScales::include).
  ImageRGB8 render(View view, const SnapshotFrame& frame, const SnapshotFields& fields,
                   const RunScales& scales);

  /// The pressure panel's layout in the last rendered image (valid after a Pressure/Both frame).
  const PressureLayout& pressure_layout() const { return pressure_layout_; }
  /// Vertical exaggerations of the attitude view for these scales (rounded to 1-2-5 steps):
  /// spacing so that the largest plane spacing of the run is 12 % of the slider length, the ABS
  /// relief so that the deepest recess is 4 % of it.
  static void exaggerations(const Slider& slider, const RunScales& scales, double& spacing_x,
                            double& relief_x);
  int width() const;
  int height() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  PressureLayout pressure_layout_;
};

/// Checks a field for rendering: InputError(label, 0, field name, what is wrong) for an empty
/// field, mismatched sizes or a NaN/inf value (the message gives the node).
void check_renderable(const SnapshotFields& fields, const std::string& label);

}  // namespace liftoff::render
