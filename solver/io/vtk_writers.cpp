#include "solver/io/vtk_writers.hpp"

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkIdTypeArray.h>
#include <vtkImageData.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkObject.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkTypeUInt64Array.h>
#include <vtkXMLImageDataWriter.h>
#include <vtkXMLPolyDataWriter.h>

#include <algorithm>
#include <stdexcept>

#include "solver/io/atomic_file.hpp"

namespace rwmi::io {

namespace fs = std::filesystem;

int NodeField::component_count() const {
  if (is_integer()) return static_cast<int>(int_columns.size());
  return static_cast<int>(columns.empty() ? float_columns.size() : columns.size());
}

float NodeField::value(int component, index_t node) const {
  return columns.empty() ? float_columns[component][node]
                         : static_cast<float>(columns[component][node]);
}

NodeField NodeField::scalar(std::string name, std::string unit, const std::vector<double>& v) {
  return NodeField{std::move(name), std::move(unit), {v.data()}, {}, {}};
}
NodeField NodeField::scalar(std::string name, std::string unit, const std::vector<float>& v) {
  return NodeField{std::move(name), std::move(unit), {}, {v.data()}, {}};
}
NodeField NodeField::scalar(std::string name, std::string unit,
                            const std::vector<std::int32_t>& v) {
  return NodeField{std::move(name), std::move(unit), {}, {}, {v.data()}};
}
NodeField NodeField::vector3(std::string name, std::string unit, const std::vector<double>& x,
                             const std::vector<double>& y, const std::vector<double>& z) {
  return NodeField{std::move(name), std::move(unit), {x.data(), y.data(), z.data()}, {}, {}};
}
NodeField NodeField::vector3(std::string name, std::string unit, const std::vector<float>& x,
                             const std::vector<float>& y, const std::vector<float>& z) {
  return NodeField{std::move(name), std::move(unit), {}, {x.data(), y.data(), z.data()}, {}};
}

namespace {

void add_string(vtkFieldData* field_data, const std::string& name, const std::string& value) {
  vtkNew<vtkStringArray> array;
  array->SetName(name.c_str());
  array->InsertNextValue(value);
  field_data->AddArray(array);
}

// TimeValue [s] plus the units of the time and of the coordinates.
void add_time_and_units(vtkFieldData* field_data, double time_s) {
  vtkNew<vtkDoubleArray> time;
  time->SetName("TimeValue");
  time->InsertNextValue(time_s);
  field_data->AddArray(time);
  add_string(field_data, "TimeValue_unit", "s");
  add_string(field_data, "coordinates_unit", "m");
}

// Appended raw binary, 64-bit block headers, LZ4 (DESIGN.md).
template <class Writer>
void configure_writer(Writer* writer) {
  writer->SetDataModeToAppended();
  writer->EncodeAppendedDataOff();
  writer->SetHeaderTypeToUInt64();
  writer->SetCompressorTypeToLZ4();
}

template <class Writer>
void write_with(Writer* writer, const fs::path& path) {
  write_atomically(path, [&](const fs::path& temporary) {
    writer->SetFileName(temporary.c_str());
    // VTK's own error log is silenced: a failure (disk full, folder gone) becomes one
    // rwmi::OutputError from write_atomically, naming the file and the cause.
    const int warnings = vtkObject::GetGlobalWarningDisplay();
    vtkObject::GlobalWarningDisplayOff();
    const int written = writer->Write();
    vtkObject::SetGlobalWarningDisplay(warnings);
    if (written != 1 || writer->GetErrorCode() != 0)
      throw std::runtime_error("the VTK writer failed");
  });
}

vtkSmartPointer<vtkDataArray> make_int_node_array(const NodeField& field, index_t nodes) {
  if (field.component_count() != 1)
    throw std::invalid_argument("integer node field '" + field.name + "' has " +
                                std::to_string(field.component_count()) +
                                " components (1 supported)");
  auto array = vtkSmartPointer<vtkIntArray>::New();
  array->SetName(field.name.c_str());
  array->SetNumberOfComponents(1);
  array->SetNumberOfTuples(nodes);
  std::copy(field.int_columns[0], field.int_columns[0] + nodes, array->GetPointer(0));
  return array;
}

vtkSmartPointer<vtkDataArray> make_node_array(const NodeField& field, index_t nodes) {
  if (field.is_integer()) return make_int_node_array(field, nodes);
  const int components = field.component_count();
  if (components != 1 && components != 3)
    throw std::invalid_argument("node field '" + field.name + "' has " +
                                std::to_string(components) + " components (1 or 3 supported)");
  auto array = vtkSmartPointer<vtkFloatArray>::New();
  array->SetName(field.name.c_str());
  array->SetNumberOfComponents(components);
  array->SetNumberOfTuples(nodes);
  float* out = array->GetPointer(0);
  for (index_t n = 0; n < nodes; ++n)
    for (int c = 0; c < components; ++c) out[n * components + c] = field.value(c, n);
  return array;
}

}  // namespace

void write_vti(const fs::path& path, const GridGeometry& grid, const std::vector<NodeField>& fields,
               double time_s) {
  vtkNew<vtkImageData> image;
  int extent[6];
  for (int a = 0; a < 3; ++a) {
    extent[2 * a] = static_cast<int>(grid.first[a]);
    extent[2 * a + 1] = static_cast<int>(grid.first[a] + grid.cells[a] - 1);
  }
  image->SetExtent(extent);
  image->SetSpacing(grid.dx, grid.dx, grid.dx);
  image->SetOrigin(grid.lo.x() + 0.5 * grid.dx, grid.lo.y() + 0.5 * grid.dx,
                   grid.lo.z() + 0.5 * grid.dx);
  const index_t nodes = grid.node_count();
  bool have_vectors = false, have_scalars = false;
  for (const NodeField& field : fields) {
    auto array = make_node_array(field, nodes);
    image->GetPointData()->AddArray(array);
    if (field.component_count() == 3 && !have_vectors) {
      image->GetPointData()->SetActiveVectors(field.name.c_str());
      have_vectors = true;
    } else if (field.component_count() == 1 && !have_scalars) {
      image->GetPointData()->SetActiveScalars(field.name.c_str());
      have_scalars = true;
    }
    add_string(image->GetFieldData(), field.name + "_unit", field.unit);
  }
  add_time_and_units(image->GetFieldData(), time_s);
  vtkNew<vtkXMLImageDataWriter> writer;
  configure_writer(writer.Get());
  writer->SetInputData(image);
  write_with(writer.Get(), path);
}

void write_particle_cloud_vtp(const fs::path& path, const ParticleCloudView& cloud,
                              const std::vector<index_t>* indices, double time_s) {
  const index_t count = indices ? static_cast<index_t>(indices->size()) : cloud.count;
  auto source = [&](index_t k) { return indices ? (*indices)[k] : k; };
  vtkNew<vtkPoints> points;
  points->SetDataTypeToFloat();
  points->SetNumberOfPoints(count);
  vtkNew<vtkTypeUInt64Array> ids;
  ids->SetName("particle_id");
  ids->SetNumberOfTuples(count);
  auto* xyz = static_cast<float*>(points->GetVoidPointer(0));
  for (index_t k = 0; k < count; ++k) {
    const index_t p = source(k);
    xyz[3 * k] = static_cast<float>(cloud.x[p]);
    xyz[3 * k + 1] = static_cast<float>(cloud.y[p]);
    xyz[3 * k + 2] = static_cast<float>(cloud.z[p]);
    ids->SetValue(k, cloud.id ? cloud.id[p] : static_cast<std::uint64_t>(p));
  }
  // One vertex cell per point: connectivity 0..count-1, offsets 1..count.
  vtkNew<vtkCellArray> vertices;
  {
    vtkNew<vtkIdTypeArray> offsets, connectivity;
    offsets->SetNumberOfTuples(count + 1);
    connectivity->SetNumberOfTuples(count);
    for (index_t k = 0; k <= count; ++k) offsets->SetValue(k, k);
    for (index_t k = 0; k < count; ++k) connectivity->SetValue(k, k);
    vertices->SetData(offsets, connectivity);
  }
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(points);
  poly->SetVerts(vertices);
  poly->GetPointData()->AddArray(ids);
  add_string(poly->GetFieldData(), "particle_id_unit", "1");
  add_time_and_units(poly->GetFieldData(), time_s);
  vtkNew<vtkXMLPolyDataWriter> writer;
  configure_writer(writer.Get());
  writer->SetInputData(poly);
  write_with(writer.Get(), path);
}

namespace {

vtkSmartPointer<vtkDataArray> make_point_array(const PointArray& a, index_t points) {
  const bool integer = !a.integers.empty() || a.values.empty();
  const std::size_t size = integer ? a.integers.size() : a.values.size();
  if (a.components < 1 || size != static_cast<std::size_t>(points) * a.components)
    throw std::invalid_argument("point array '" + a.name + "' has " + std::to_string(size) +
                                " values for " + std::to_string(points) + " points");
  vtkSmartPointer<vtkDataArray> array;
  if (integer) {
    auto ints = vtkSmartPointer<vtkIntArray>::New();
    ints->SetNumberOfComponents(a.components);
    ints->SetNumberOfTuples(points);
    std::copy(a.integers.begin(), a.integers.end(), ints->GetPointer(0));
    array = ints;
  } else {
    auto floats = vtkSmartPointer<vtkFloatArray>::New();
    floats->SetNumberOfComponents(a.components);
    floats->SetNumberOfTuples(points);
    std::copy(a.values.begin(), a.values.end(), floats->GetPointer(0));
    array = floats;
  }
  array->SetName(a.name.c_str());
  return array;
}

// Cells from a flat index list: `per_cell` point indices each (1 = vertices, 3 = triangles).
vtkSmartPointer<vtkCellArray> make_cells(const std::vector<std::int64_t>& indices, int per_cell,
                                         index_t points) {
  const index_t cells = static_cast<index_t>(indices.size()) / per_cell;
  vtkNew<vtkIdTypeArray> offsets, connectivity;
  offsets->SetNumberOfTuples(cells + 1);
  connectivity->SetNumberOfTuples(static_cast<index_t>(indices.size()));
  for (index_t c = 0; c <= cells; ++c) offsets->SetValue(c, c * per_cell);
  for (std::size_t k = 0; k < indices.size(); ++k) {
    if (indices[k] < 0 || indices[k] >= points)
      throw std::invalid_argument("cell point index " + std::to_string(indices[k]) +
                                  " outside [0, " + std::to_string(points) + ")");
    connectivity->SetValue(static_cast<vtkIdType>(k), indices[k]);
  }
  auto array = vtkSmartPointer<vtkCellArray>::New();
  array->SetData(offsets, connectivity);
  return array;
}

}  // namespace

void write_polydata_vtp(const fs::path& path, const PolyDataArrays& data, double time_s) {
  const index_t count = data.point_count();
  if (data.points.size() % 3 != 0 || data.triangles.size() % 3 != 0)
    throw std::invalid_argument("points and triangles need three values each");
  vtkNew<vtkPoints> points;
  points->SetDataTypeToFloat();
  points->SetNumberOfPoints(count);
  std::copy(data.points.begin(), data.points.end(), static_cast<float*>(points->GetVoidPointer(0)));
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(points);
  if (data.triangles.empty()) {
    std::vector<std::int64_t> each(static_cast<std::size_t>(count));
    for (index_t k = 0; k < count; ++k) each[k] = k;
    poly->SetVerts(make_cells(each, 1, count));
  } else {
    poly->SetPolys(make_cells(data.triangles, 3, count));
  }
  bool have_vectors = false;
  for (const PointArray& a : data.arrays) {
    auto array = make_point_array(a, count);
    poly->GetPointData()->AddArray(array);
    if (a.components == 3 && !a.values.empty() && !have_vectors) {
      poly->GetPointData()->SetActiveVectors(a.name.c_str());
      have_vectors = true;
    }
    add_string(poly->GetFieldData(), a.name + "_unit", a.unit);
  }
  add_time_and_units(poly->GetFieldData(), time_s);
  vtkNew<vtkXMLPolyDataWriter> writer;
  configure_writer(writer.Get());
  writer->SetInputData(poly);
  write_with(writer.Get(), path);
}

std::uint64_t subsample_hash(std::uint64_t id) {
  std::uint64_t z = id + 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

std::vector<index_t> select_subsample(const std::uint64_t* ids, index_t count, index_t k) {
  std::vector<index_t> chosen;
  if (k >= count) {
    chosen.resize(count);
    for (index_t i = 0; i < count; ++i) chosen[i] = i;
    return chosen;
  }
  if (k <= 0) return chosen;
  std::vector<std::uint64_t> hashes(count);
  for (index_t i = 0; i < count; ++i) hashes[i] = subsample_hash(ids[i]);
  std::vector<std::uint64_t> ranked = hashes;
  std::nth_element(ranked.begin(), ranked.begin() + (k - 1), ranked.end());
  const std::uint64_t threshold = ranked[k - 1];  // the hash is bijective: ids distinct -> no ties
  chosen.reserve(k);
  for (index_t i = 0; i < count && static_cast<index_t>(chosen.size()) < k; ++i)
    if (hashes[i] <= threshold) chosen.push_back(i);
  return chosen;
}

}  // namespace rwmi::io
