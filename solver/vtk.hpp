#pragma once
// VTK output: XML RectilinearGrid (.vtr) with raw appended Float64 data, so graded grids keep
// their node positions. ParaView and VisIt read it directly. Fields are node values (nx, ny).
#include <string>
#include <vector>

#include "kernels/types.hpp"
#include "solver/grid.hpp"

namespace liftoff {

/// One scalar node field, indexed (i, j) like every grid field; name as ParaView shows it
/// (carry the unit, e.g. "recess_m").
struct VtkField {
  std::string name;
  HostView2D values;
};

/// Writes path (".vtr") with the grid's node coordinates (m; z = 0) and the point fields.
/// Throws liftoff::Error naming the path if it cannot be written or a field has the wrong shape.
void write_vtr(const std::string& path, const Grid& grid, const std::vector<VtkField>& fields);

}  // namespace liftoff
