// Structured grids: uniform and graded (CML run.dat sections) node sets and their control
// volumes. check_grid_memory lives with the case checks (solver/case_validate.cpp).
#include "solver/grid.hpp"

#include <cmath>
#include <sstream>

#include "solver/error.hpp"

namespace liftoff {

namespace {

std::string num(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

// Cell sizes d, d r, d r^2, ... (m cells) filling `length`: returns the m+1 node offsets.
std::vector<double> geometric_offsets(int m, double length, double r) {
  std::vector<double> off(m + 1, 0.0);
  // Sum of r^k for k < m; for r close to 1 the closed form loses digits, so sum directly.
  double sum = 0.0, p = 1.0;
  for (int k = 0; k < m; ++k) {
    sum += p;
    p *= r;
  }
  const double d = length / sum;
  double cell = d, x = 0.0;
  for (int k = 1; k <= m; ++k) {
    x += cell;
    off[k] = x;
    cell *= r;
  }
  off[m] = length;  // exact end despite round-off
  return off;
}

}  // namespace

Grid1D make_grid_1d(std::vector<double> nodes_m) {
  const int n = static_cast<int>(nodes_m.size());
  if (n < 3) throw InputError("", 0, "grid", "needs at least 3 nodes, got " + std::to_string(n));
  if (nodes_m.front() != 0.0)
    throw InputError("", 0, "grid", "first node must be at 0, got " + num(nodes_m.front()));
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(nodes_m[i]))
      throw InputError("", 0, "grid", "node " + std::to_string(i) + " is not finite");
    if (i > 0 && !(nodes_m[i] > nodes_m[i - 1]))
      throw InputError("", 0, "grid",
                       "nodes must increase strictly: node " + std::to_string(i) + " = " +
                           num(nodes_m[i]) + " after " + num(nodes_m[i - 1]));
  }
  Grid1D g;
  g.node_m = std::move(nodes_m);
  g.face_m.resize(n + 1);
  g.face_m[0] = 0.0;
  for (int i = 1; i < n; ++i) g.face_m[i] = 0.5 * (g.node_m[i - 1] + g.node_m[i]);
  g.face_m[n] = g.node_m[n - 1];
  return g;
}

Grid1D uniform_grid_1d(int n, double extent_m) {
  if (n < 3) throw InputError("", 0, "grid.n", "needs at least 3 nodes, got " + std::to_string(n));
  if (!(extent_m > 0.0) || !std::isfinite(extent_m))
    throw InputError("", 0, "grid.extent", "must be positive and finite, got " + num(extent_m));
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i) x[i] = extent_m * static_cast<double>(i) / (n - 1);
  x[n - 1] = extent_m;
  return make_grid_1d(std::move(x));
}

Grid1D graded_grid_1d(int n, double extent_m, const std::vector<GridSection>& sections) {
  if (sections.empty()) return uniform_grid_1d(n, extent_m);
  if (n < 3) throw InputError("", 0, "grid.n", "needs at least 3 nodes, got " + std::to_string(n));
  if (!(extent_m > 0.0) || !std::isfinite(extent_m))
    throw InputError("", 0, "grid.extent", "must be positive and finite, got " + num(extent_m));
  const double tol = 1e-9 * extent_m;
  std::vector<double> x(n, 0.0);
  double start = 0.0;
  int start_index = 0;
  for (size_t s = 0; s < sections.size(); ++s) {
    const GridSection& sec = sections[s];
    const std::string field = "section[" + std::to_string(s + 1) + "]";
    const bool last = s + 1 == sections.size();
    double end = sec.end_m;
    if (last) {
      if (std::fabs(end - extent_m) > tol)
        throw InputError("", 0, field + ".end_mm",
                         "the last section must end at the slider edge " + num(extent_m) +
                             " m, got " + num(end));
      if (sec.end_index != n - 1)
        throw InputError("", 0, field + ".end_index",
                         "the last section must end at node " + std::to_string(n - 1) + ", got " +
                             std::to_string(sec.end_index));
      end = extent_m;
    }
    if (!std::isfinite(end) || !(end > start + tol) || end > extent_m + tol)
      throw InputError("", 0, field + ".end_mm",
                       "section ends must increase inside (0, " + num(extent_m) + "]: got " +
                           num(end) + " after " + num(start));
    if (sec.end_index <= start_index || sec.end_index > n - 1)
      throw InputError("", 0, field + ".end_index",
                       "end indices must increase inside (0, " + std::to_string(n - 1) + "]: got " +
                           std::to_string(sec.end_index) + " after " + std::to_string(start_index));
    if (!(sec.ratio > 0.0) || !std::isfinite(sec.ratio))
      throw InputError("", 0, field + ".ratio",
                       "expansion ratio must be positive and finite, got " + num(sec.ratio));
    const int m = sec.end_index - start_index;
    const std::vector<double> off = geometric_offsets(m, end - start, sec.ratio);
    for (int k = 1; k <= m; ++k) x[start_index + k] = start + off[k];
    x[sec.end_index] = end;
    start = end;
    start_index = sec.end_index;
  }
  return make_grid_1d(std::move(x));
}

namespace {

// Mirror image about the centre: node j and node n-1-j at equal distance from the edges.
Grid1D symmetric_grid(int n, double extent_m, const std::vector<GridSection>& sections) {
  if (n % 2 == 0)
    throw InputError("", 0, "grid.ny",
                     "a symmetric y grid needs an odd node count, got " + std::to_string(n));
  const int half = (n - 1) / 2;
  const double centre = 0.5 * extent_m;
  std::vector<double> y(n);
  if (!sections.empty() && std::fabs(sections.back().end_m - centre) <= 1e-9 * extent_m &&
      sections.back().end_index == half) {
    // Sections describe the lower half: build it and reflect it.
    std::vector<GridSection> lower = sections;
    lower.back().end_m = centre;
    Grid1D g = graded_grid_1d(half + 1, centre, lower);
    for (int j = 0; j <= half; ++j) {
      y[j] = g.node_m[j];
      y[n - 1 - j] = extent_m - g.node_m[j];
    }
  } else {
    // Full-width sections (or none): average the grid with its reflection.
    Grid1D g = graded_grid_1d(n, extent_m, sections);
    for (int j = 0; j < n; ++j) y[j] = 0.5 * (g.node_m[j] + extent_m - g.node_m[n - 1 - j]);
  }
  y[0] = 0.0;
  y[half] = centre;
  y[n - 1] = extent_m;
  return make_grid_1d(std::move(y));
}

}  // namespace

Grid make_grid(const Slider& slider, const GridSpec& spec) {
  Grid g;
  g.length_m = slider.length_m;
  g.width_m = slider.width_m;
  // Name the axis as the case file does: numerics.grid.x_section[2].end_index.
  auto axis = [](const InputError& e, const char* a) {
    std::string f = e.field();
    if (f.rfind("section[", 0) == 0)
      f = std::string("numerics.grid.") + a + "_" + f;
    else
      f = std::string("numerics.grid (") + a + "): " + f;
    return InputError(e.file(), e.line(), f, e.message());
  };
  try {
    g.x = graded_grid_1d(spec.nx, slider.length_m, spec.x_sections);
  } catch (const InputError& e) {
    throw axis(e, "x");
  }
  try {
    g.y = spec.symmetric_y ? symmetric_grid(spec.ny, slider.width_m, spec.y_sections)
                           : graded_grid_1d(spec.ny, slider.width_m, spec.y_sections);
  } catch (const InputError& e) {
    throw axis(e, "y");
  }
  return g;
}

}  // namespace liftoff
