#pragma once
// Line plots as PNG (no OSMesa needed): one or more panels stacked vertically, each with its own
// axes, "nice" tick labels, axis titles, a legend and optional vertical marker lines. Used for
// the take-off histories (liftoff takeoff: the paper's Figs 3-5), the TOV sweeps (liftoff sweep)
// and the Monte Carlo histograms. Host code only; drawn with render/colormap.hpp's primitives
// and built-in font, so the pictures are the same on every machine.
#include <string>
#include <vector>

#include "render/colormap.hpp"
#include "render/png.hpp"

namespace liftoff::render {

/// One curve. Points with a non-finite x or y break the line (a gap), they are not drawn.
struct Series {
  std::string label;               ///< legend text; empty: not in the legend
  std::vector<double> x, y;        ///< same length
  RGB colour{30, 80, 200};
  bool markers = false;            ///< small squares at the points, in addition to the line
  bool line = true;                ///< false: markers only
  bool bars = false;               ///< histogram bars from y = 0 (x = bar centres, equal widths)
};

/// A vertical marker line with a label at its top (e.g. "take-off").
struct Marker {
  double x = 0.0;
  std::string label;
  RGB colour{150, 150, 150};
};

struct PlotPanel {
  std::string title;     ///< above the panel
  std::string x_label, y_label;
  std::vector<Series> series;
  std::vector<Marker> markers;
  /// Axis ranges; when lo >= hi the range is taken from the data (finite points of every series,
  /// markers included for x), padded by 5 % in y and rounded out to the tick step.
  double x_lo = 0.0, x_hi = 0.0, y_lo = 0.0, y_hi = 0.0;
  bool log_y = false;    ///< base-10 logarithmic y axis (non-positive values are gaps)
};

struct PlotOptions {
  int width = 900;          ///< image width in pixels
  int panel_height = 280;   ///< height of each panel, labels included
  int font_scale = 1;
  std::string caption;      ///< optional line at the very top of the image
};

/// Tick positions for [lo, hi]: about `target` ticks at 1, 2 or 5 times a power of ten, every
/// tick inside [lo, hi] (a range with lo == hi is widened first).
/// Ranges narrower than about 4.5e-13 of |lo|, |hi| (no room for ticks between distinct
/// doubles) give just {lo, hi}; lo > hi is swapped; non-finite ends give no ticks.
std::vector<double> nice_ticks(double lo, double hi, int target = 6);
/// Tick label: the shortest of %g-style text that tells neighbouring ticks of this step apart.
std::string tick_label(double value, double step);

/// Draws the panels into one image, top to bottom.
ImageRGB8 plot_panels(const std::vector<PlotPanel>& panels, const PlotOptions& options = {});
/// plot_panels + write_png (through a temporary file and a rename, so a reader never sees half a
/// file). Throws liftoff::Error naming the path when it cannot write.
void write_plot_png(const std::string& path, const std::vector<PlotPanel>& panels,
                    const PlotOptions& options = {});

/// Pixel mapping of a drawn panel (tests and overlays): where data (x, y) lands in the image.
struct PanelFrame {
  int left = 0, top = 0, width = 0, height = 0;  ///< plot area in pixels
  double x_lo = 0.0, x_hi = 1.0, y_lo = 0.0, y_hi = 1.0;
  bool log_y = false;
  int px(double x) const;
  int py(double y) const;
};
/// The frames plot_panels uses for these panels (same layout rules, no drawing).
std::vector<PanelFrame> layout_panels(const std::vector<PlotPanel>& panels,
                                      const PlotOptions& options = {});

}  // namespace liftoff::render
