#include "solver/io/parallel_vtk.hpp"

#include <cstdio>

#include "solver/io/atomic_file.hpp"

namespace rwmi::io {

namespace {

std::string number(double v) {
  char text[64];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

std::string extent(const std::array<index_t, 3>& first, const std::array<index_t, 3>& cells) {
  std::string e;
  for (int a = 0; a < 3; ++a) {
    if (a) e += ' ';
    e += std::to_string(first[a]) + ' ' + std::to_string(first[a] + cells[a] - 1);
  }
  return e;
}

std::string data_array(const ArrayDescriptor& a) {
  return "      <PDataArray type=\"" + a.type + "\" Name=\"" + a.name + "\" NumberOfComponents=\"" +
         std::to_string(a.components) + "\"/>\n";
}

// The PPointData element with the same active arrays as write_vti picks.
std::string point_data(const std::vector<ArrayDescriptor>& arrays) {
  std::string active;
  for (const ArrayDescriptor& a : arrays)
    if (a.components == 3) {
      active += " Vectors=\"" + a.name + "\"";
      break;
    }
  for (const ArrayDescriptor& a : arrays)
    if (a.components == 1) {
      active += " Scalars=\"" + a.name + "\"";
      break;
    }
  std::string text = "    <PPointData" + active + ">\n";
  for (const ArrayDescriptor& a : arrays) text += data_array(a);
  return text + "    </PPointData>\n";
}

}  // namespace

std::vector<ArrayDescriptor> describe_node_fields(const std::vector<NodeField>& fields) {
  std::vector<ArrayDescriptor> arrays;
  for (const NodeField& f : fields)
    arrays.push_back({f.name, f.component_count(), f.is_integer() ? "Int32" : "Float32"});
  return arrays;
}

void write_pvti(const std::filesystem::path& path, const GridGeometry& whole,
                const std::vector<ImagePiece>& pieces, const std::vector<ArrayDescriptor>& arrays) {
  const double h = whole.dx;
  std::string text =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"PImageData\" version=\"1.0\" byte_order=\"LittleEndian\" "
      "header_type=\"UInt64\">\n"
      "  <PImageData WholeExtent=\"" +
      extent({0, 0, 0}, whole.cells) + "\" GhostLevel=\"0\" Origin=\"" +
      number(whole.lo.x() + 0.5 * h) + ' ' + number(whole.lo.y() + 0.5 * h) + ' ' +
      number(whole.lo.z() + 0.5 * h) + "\" Spacing=\"" + number(h) + ' ' + number(h) + ' ' +
      number(h) + "\">\n" + point_data(arrays);
  for (const ImagePiece& p : pieces)
    text += "    <Piece Extent=\"" + extent(p.first, p.cells) + "\" Source=\"" + p.file + "\"/>\n";
  text += "  </PImageData>\n</VTKFile>\n";
  write_text_atomically(path, text);
}

void write_particle_pvtp(const std::filesystem::path& path,
                         const std::vector<std::string>& pieces) {
  std::string text =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"PPolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
      "header_type=\"UInt64\">\n"
      "  <PPolyData GhostLevel=\"0\">\n"
      "    <PPointData Scalars=\"particle_id\">\n" +
      data_array({"particle_id", 1, "UInt64"}) +
      "    </PPointData>\n"
      "    <PPoints>\n"
      "      <PDataArray type=\"Float32\" NumberOfComponents=\"3\"/>\n"
      "    </PPoints>\n";
  for (const std::string& p : pieces) text += "    <Piece Source=\"" + p + "\"/>\n";
  text += "  </PPolyData>\n</VTKFile>\n";
  write_text_atomically(path, text);
}

}  // namespace rwmi::io
