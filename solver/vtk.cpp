#include "solver/vtk.hpp"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>

#include "solver/error.hpp"

namespace liftoff {

namespace {

bool little_endian() {
  const std::uint16_t one = 1;
  std::uint8_t b;
  std::memcpy(&b, &one, 1);
  return b == 1;
}

std::string xml_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '&')
      o += "&amp;";
    else if (c == '<')
      o += "&lt;";
    else if (c == '>')
      o += "&gt;";
    else if (c == '"')
      o += "&quot;";
    else
      o += c;
  }
  return o;
}

}  // namespace

void write_vtr(const std::string& path, const Grid& grid, const std::vector<VtkField>& fields) {
  const int nx = grid.nx(), ny = grid.ny();
  for (const VtkField& f : fields)
    if (static_cast<int>(f.values.extent(0)) != nx || static_cast<int>(f.values.extent(1)) != ny)
      throw Error("write_vtr: field '" + f.name + "' is not (nx, ny) = (" + std::to_string(nx) +
                  ", " + std::to_string(ny) + ")");
  // Appended blocks: each is a UInt64 byte count followed by the Float64 values.
  std::vector<std::vector<double>> blocks;
  for (const VtkField& f : fields) {
    std::vector<double> b(static_cast<size_t>(nx) * ny);
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        b[static_cast<size_t>(j) * nx + i] = f.values(i, j);  // x fastest
    blocks.push_back(std::move(b));
  }
  blocks.push_back(grid.x.node_m);
  blocks.push_back(grid.y.node_m);
  blocks.push_back({0.0});

  std::ostringstream xml;
  std::uint64_t offset = 0;
  std::vector<std::uint64_t> offsets;
  for (const auto& b : blocks) {
    offsets.push_back(offset);
    offset += sizeof(std::uint64_t) + b.size() * sizeof(double);
  }
  const std::string ext = "0 " + std::to_string(nx - 1) + " 0 " + std::to_string(ny - 1) + " 0 0";
  xml << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"RectilinearGrid\" version=\"1.0\" byte_order=\""
      << (little_endian() ? "LittleEndian" : "BigEndian") << "\" header_type=\"UInt64\">\n"
      << "  <RectilinearGrid WholeExtent=\"" << ext << "\">\n"
      << "    <Piece Extent=\"" << ext << "\">\n"
      << "      <PointData";
  if (!fields.empty()) xml << " Scalars=\"" << xml_escape(fields[0].name) << "\"";
  xml << ">\n";
  for (size_t k = 0; k < fields.size(); ++k)
    xml << "        <DataArray type=\"Float64\" Name=\"" << xml_escape(fields[k].name)
        << "\" NumberOfComponents=\"1\" format=\"appended\" offset=\"" << offsets[k] << "\"/>\n";
  xml << "      </PointData>\n      <CellData/>\n      <Coordinates>\n";
  const char* axes[] = {"x_m", "y_m", "z_m"};
  for (int a = 0; a < 3; ++a)
    xml << "        <DataArray type=\"Float64\" Name=\"" << axes[a]
        << "\" NumberOfComponents=\"1\" format=\"appended\" offset=\"" << offsets[fields.size() + a]
        << "\"/>\n";
  xml << "      </Coordinates>\n    </Piece>\n  </RectilinearGrid>\n"
      << "  <AppendedData encoding=\"raw\">\n   _";

  std::ofstream out(path, std::ios::binary);
  if (!out) throw Error("cannot open '" + path + "' for writing");
  const std::string head = xml.str();
  out.write(head.data(), static_cast<std::streamsize>(head.size()));
  for (const auto& b : blocks) {
    const std::uint64_t bytes = b.size() * sizeof(double);
    out.write(reinterpret_cast<const char*>(&bytes), sizeof bytes);
    out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(bytes));
  }
  out << "\n  </AppendedData>\n</VTKFile>\n";
  if (!out) throw Error("error writing '" + path + "'");
}

}  // namespace liftoff
