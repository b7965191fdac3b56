// Read rwmi's VTK outputs back with VTK's own readers: values, names, TimeValue, units,
// the file format options, and that no temporary file remains.
#include <gtest/gtest.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>
#include <vtkXMLImageDataReader.h>
#include <vtkXMLPolyDataReader.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "solver/common/error.hpp"
#include "solver/io/atomic_file.hpp"
#include "solver/io/csv_series.hpp"
#include "solver/io/pvd_collection.hpp"
#include "solver/io/vtk_writers.hpp"
#include "tests/support/unique_temp_dir.hpp"

namespace fs = std::filesystem;
using namespace rwmi::io;

namespace {

fs::path fresh_dir(const std::string& name) {
  return rwmi_testing::unique_temp_dir("rwmi_test_io_" + name);
}

std::string read_all(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

bool has_temporary(const fs::path& dir) {
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.path().filename().string().find(".tmp-") != std::string::npos) return true;
  return false;
}

std::string field_string(vtkFieldData* data, const char* name) {
  auto* array = vtkStringArray::SafeDownCast(data->GetAbstractArray(name));
  return array ? array->GetValue(0) : std::string("<missing>");
}

}  // namespace

TEST(VtiWriter, RoundTripsValuesGeometryTimeAndUnits) {
  const fs::path dir = fresh_dir("vti");
  GridGeometry grid;
  grid.lo = rwmi::Vec3(-1.0, 0.0, 2.0);
  grid.dx = 0.5;
  grid.cells = {3, 4, 5};
  const index_t n = grid.node_count();
  std::vector<double> c(n), ux(n), uy(n), uz(n);
  for (index_t i = 0; i < n; ++i) {
    c[i] = 0.25 * i;  // exactly representable in float32
    ux[i] = i;
    uy[i] = -i;
    uz[i] = 2 * i;
  }
  const fs::path path = dir / "field.vti";
  write_vti(path, grid,
            {NodeField::scalar("concentration", "kg/m^3", c),
             NodeField::vector3("velocity", "m/s", ux, uy, uz)},
            0.125);
  EXPECT_FALSE(has_temporary(dir));

  const std::string text = read_all(path);
  EXPECT_NE(text.find("header_type=\"UInt64\""), std::string::npos);
  EXPECT_NE(text.find("vtkLZ4DataCompressor"), std::string::npos);
  EXPECT_NE(text.find("encoding=\"raw\""), std::string::npos);

  vtkNew<vtkXMLImageDataReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkImageData* image = reader->GetOutput();
  int dims[3];
  image->GetDimensions(dims);
  EXPECT_EQ(dims[0], 3);
  EXPECT_EQ(dims[1], 4);
  EXPECT_EQ(dims[2], 5);
  double origin[3], spacing[3];
  image->GetOrigin(origin);
  image->GetSpacing(spacing);
  // Nodes sit at cell centres: origin = lo + dx/2.
  EXPECT_DOUBLE_EQ(origin[0], -0.75);
  EXPECT_DOUBLE_EQ(origin[1], 0.25);
  EXPECT_DOUBLE_EQ(origin[2], 2.25);
  EXPECT_DOUBLE_EQ(spacing[1], 0.5);

  vtkDataArray* conc = image->GetPointData()->GetArray("concentration");
  ASSERT_NE(conc, nullptr);
  EXPECT_EQ(conc->GetDataType(), VTK_FLOAT);
  EXPECT_EQ(conc->GetNumberOfTuples(), n);
  for (index_t i = 0; i < n; ++i) EXPECT_EQ(conc->GetComponent(i, 0), c[i]);
  vtkDataArray* vel = image->GetPointData()->GetVectors();
  ASSERT_NE(vel, nullptr);
  EXPECT_STREQ(vel->GetName(), "velocity");
  EXPECT_EQ(vel->GetNumberOfComponents(), 3);
  EXPECT_EQ(vel->GetComponent(7, 0), 7.0);
  EXPECT_EQ(vel->GetComponent(7, 1), -7.0);
  EXPECT_EQ(vel->GetComponent(7, 2), 14.0);

  vtkFieldData* fd = image->GetFieldData();
  ASSERT_NE(fd->GetArray("TimeValue"), nullptr);
  EXPECT_DOUBLE_EQ(fd->GetArray("TimeValue")->GetComponent(0, 0), 0.125);
  EXPECT_EQ(field_string(fd, "concentration_unit"), "kg/m^3");
  EXPECT_EQ(field_string(fd, "velocity_unit"), "m/s");
  EXPECT_EQ(field_string(fd, "TimeValue_unit"), "s");
}

TEST(VtiWriter, FloatColumnsAndBadComponentCount) {
  const fs::path dir = fresh_dir("vti_float");
  GridGeometry grid;
  grid.cells = {2, 2, 2};
  std::vector<float> rho(8, 1.5f);
  write_vti(dir / "rho.vti", grid, {NodeField::scalar("density", "kg/m^3", rho)}, 0.0);
  vtkNew<vtkXMLImageDataReader> reader;
  reader->SetFileName((dir / "rho.vti").c_str());
  reader->Update();
  EXPECT_EQ(reader->GetOutput()->GetPointData()->GetArray("density")->GetComponent(5, 0), 1.5);

  NodeField two{"bad", "1", {}, {rho.data(), rho.data()}, {}};  // 2 components: invalid
  EXPECT_THROW(write_vti(dir / "bad.vti", grid, {two}, 0.0), std::invalid_argument);
  EXPECT_FALSE(fs::exists(dir / "bad.vti"));
  EXPECT_FALSE(has_temporary(dir));
}

TEST(VtpWriter, WritesVerticesIdsAndSubsample) {
  const fs::path dir = fresh_dir("vtp");
  const index_t n = 1000;
  std::vector<double> x(n), y(n), z(n);
  std::vector<std::uint64_t> id(n);
  for (index_t i = 0; i < n; ++i) {
    x[i] = 0.001 * i;
    y[i] = 1.0;
    z[i] = -0.5;
    id[i] = 5000 + i;
  }
  ParticleCloudView view{n, x.data(), y.data(), z.data(), id.data()};
  const auto chosen = select_subsample(id.data(), n, 100);
  ASSERT_EQ(chosen.size(), 100u);
  write_particle_cloud_vtp(dir / "cloud.vtp", view, &chosen, 2.5);
  EXPECT_FALSE(has_temporary(dir));

  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName((dir / "cloud.vtp").c_str());
  reader->Update();
  vtkPolyData* poly = reader->GetOutput();
  EXPECT_EQ(poly->GetNumberOfPoints(), 100);
  EXPECT_EQ(poly->GetNumberOfVerts(), 100);
  EXPECT_EQ(poly->GetNumberOfCells(), 100);
  vtkDataArray* ids = poly->GetPointData()->GetArray("particle_id");
  ASSERT_NE(ids, nullptr);
  for (index_t k = 0; k < 100; ++k) {
    const index_t source = chosen[k];
    EXPECT_EQ(static_cast<std::uint64_t>(ids->GetComponent(k, 0)), id[source]);
    double p[3];
    poly->GetPoint(k, p);
    EXPECT_FLOAT_EQ(static_cast<float>(p[0]), static_cast<float>(x[source]));
    EXPECT_FLOAT_EQ(static_cast<float>(p[1]), 1.0f);
  }
  EXPECT_DOUBLE_EQ(poly->GetFieldData()->GetArray("TimeValue")->GetComponent(0, 0), 2.5);
  EXPECT_EQ(field_string(poly->GetFieldData(), "coordinates_unit"), "m");
}

TEST(Subsample, SameParticlesWhateverTheirOrder) {
  // The subsample depends only on the ids: reversing the storage order (as a re-sort by cell
  // would) keeps exactly the same set of ids.
  const index_t n = 5000, k = 250;
  std::vector<std::uint64_t> ids(n), reversed(n);
  for (index_t i = 0; i < n; ++i) ids[i] = reversed[n - 1 - i] = static_cast<std::uint64_t>(i);
  std::set<std::uint64_t> a, b;
  for (index_t i : select_subsample(ids.data(), n, k)) a.insert(ids[i]);
  for (index_t i : select_subsample(reversed.data(), n, k)) b.insert(reversed[i]);
  EXPECT_EQ(a.size(), static_cast<size_t>(k));
  EXPECT_EQ(a, b);
  // Spread over the id range, not the first k ids: a quarter of them lie in each quarter of
  // the range within +-50% (binomial std for 250 draws, p=1/4 is ~6.8, i.e. 11%).
  int first_quarter = 0;
  for (auto id : a) first_quarter += id < static_cast<std::uint64_t>(n / 4);
  EXPECT_GT(first_quarter, 31);
  EXPECT_LT(first_quarter, 94);
  EXPECT_EQ(select_subsample(ids.data(), n, n + 5).size(), static_cast<size_t>(n));
}

TEST(PvdCollection, ListsEveryEntryWithTimestep) {
  const fs::path dir = fresh_dir("pvd");
  PvdCollection pvd(dir / "concentration.pvd");
  pvd.add(0.0, "concentration_000000.vti");
  pvd.add(0.02, "concentration_000100.vti");
  EXPECT_FALSE(has_temporary(dir));
  const std::string text = read_all(dir / "concentration.pvd");
  EXPECT_NE(text.find("type=\"Collection\""), std::string::npos);
  EXPECT_NE(text.find("timestep=\"0\" group=\"\" part=\"0\" file=\"concentration_000000.vti\""),
            std::string::npos);
  EXPECT_NE(text.find("timestep=\"0.02\""), std::string::npos);
  EXPECT_NE(text.find("file=\"concentration_000100.vti\""), std::string::npos);
}

TEST(AtomicFile, FailedWriteLeavesNothing) {
  const fs::path dir = fresh_dir("atomic");
  const fs::path target = dir / "out.txt";
  write_text_atomically(target, "old");
  EXPECT_THROW(write_atomically(target,
                                [](const fs::path& tmp) {
                                  std::ofstream(tmp) << "half";
                                  throw std::runtime_error("disk full");
                                }),
               std::runtime_error);
  EXPECT_EQ(read_all(target), "old");  // the previous complete file survives
  EXPECT_FALSE(has_temporary(dir));
  write_text_atomically(target, "new");
  EXPECT_EQ(read_all(target), "new");
}

// An int32 node field (the solid map: body id or -1) is written as Int32, value for value.
TEST(VtiWriter, WritesIntegerFieldsAsInt32) {
  const fs::path dir = fresh_dir("vti_int");
  GridGeometry grid;
  grid.cells = {3, 2, 2};
  std::vector<std::int32_t> solid(12, -1);
  solid[4] = 0;
  solid[7] = 5;
  write_vti(dir / "solid.vti", grid, {NodeField::scalar("solid", "1", solid)}, 0.0);
  vtkNew<vtkXMLImageDataReader> reader;
  reader->SetFileName((dir / "solid.vti").c_str());
  reader->Update();
  vtkDataArray* a = reader->GetOutput()->GetPointData()->GetArray("solid");
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->GetDataType(), VTK_INT);
  EXPECT_EQ(a->GetDataTypeSize(), 4);
  ASSERT_EQ(a->GetNumberOfTuples(), 12);
  for (vtkIdType n = 0; n < 12; ++n) EXPECT_EQ(a->GetTuple1(n), solid[n]) << n;
  EXPECT_EQ(field_string(reader->GetOutput()->GetFieldData(), "solid_unit"), "1");
}

// bodies.csv-style series: the header once, each block readable on disk as soon as append()
// returns (flushed), numbers that read back to the same double.
TEST(CsvSeries, HeaderOnceAndEveryBlockFlushed) {
  const fs::path dir = fresh_dir("csv");
  {
    CsvSeries csv(dir / "s.csv", "a,b");
    EXPECT_EQ(read_all(dir / "s.csv"), "a,b\n");
    csv.append({"1,2", "3,4"});
    EXPECT_EQ(read_all(dir / "s.csv"), "a,b\n1,2\n3,4\n");  // still open: flushed
    csv.append({"5,6"});
    EXPECT_EQ(csv.rows_written(), 3);
  }
  CsvSeries again(dir / "s.csv", "a,b");  // a new run starts the file over
  EXPECT_EQ(read_all(dir / "s.csv"), "a,b\n");
  EXPECT_THROW(CsvSeries(dir / "missing" / "s.csv", "a"), std::runtime_error);
}

// A restart continues a series from a checkpoint: the rows written after it (and a partial
// row a crash left) are cut off, new rows follow; a file shorter than recorded is refused.
TEST(CsvSeries, ResumesAtTheCheckpointedLength) {
  const fs::path dir = fresh_dir("csv_resume");
  rwmi::StateWriter state;
  {
    CsvSeries csv(dir / "s.csv", "a,b");
    csv.append({"1,2"});
    csv.save_state(state);
    csv.append({"3,4"});
  }
  std::ofstream(dir / "s.csv", std::ios::app) << "5,";  // a row cut by a crash
  {
    rwmi::StateReader in(state.bytes().data(), state.bytes().size(), "csv");
    CsvSeries csv(dir / "s.csv", in);
    EXPECT_EQ(csv.rows_written(), 1);
    EXPECT_EQ(read_all(dir / "s.csv"), "a,b\n1,2\n");
    csv.append({"7,8"});
    EXPECT_EQ(read_all(dir / "s.csv"), "a,b\n1,2\n7,8\n");
  }
  std::ofstream(dir / "s.csv", std::ios::trunc) << "a,b\n";
  rwmi::StateReader in(state.bytes().data(), state.bytes().size(), "csv");
  EXPECT_THROW(CsvSeries(dir / "s.csv", in), rwmi::StateError);
}

TEST(CsvSeries, NumbersRoundTrip) {
  for (double x : {0.0, 0.1, 1.0 / 3.0, -2.5e-17, 6.02214076e23, 0.1 + 0.2})
    EXPECT_EQ(std::strtod(csv_number(x).c_str(), nullptr), x) << csv_number(x);
  EXPECT_EQ(csv_number(0.1), "0.1");
  EXPECT_EQ(csv_number(5.0), "5");
}

// A write that fails for lack of space (a real ENOSPC from /dev/full) or because the folder
// cannot be written is one OutputError naming the file and the cause, with the exit code of
// its cause (2: folder not writable, 1: disk full); the previous file stays and no temporary
// is left behind.
TEST(AtomicFile, FullDiskAndUnwritableFolderAreClearErrors) {
  const fs::path dir = fresh_dir("full_disk");
  const fs::path target = dir / "concentration.pvd";
  write_text_atomically(target, "complete");
  try {
    write_atomically(target, [](const fs::path& tmp) {
      std::ofstream(tmp) << "half";
      std::FILE* full = std::fopen("/dev/full", "w");
      ASSERT_NE(full, nullptr);
      std::fputs("data", full);
      const bool failed = std::fflush(full) != 0;  // ENOSPC, as on a full disk
      std::fclose(full);
      if (failed) throw std::runtime_error("short write");
    });
    ADD_FAILURE() << "the failed write was not reported";
  } catch (const rwmi::OutputError& e) {
    EXPECT_EQ(e.exit_code(), rwmi::kExitInternal);
    const std::string m = e.what();
    EXPECT_NE(m.find(target.string()), std::string::npos) << m;
    EXPECT_NE(m.find("No space left on device"), std::string::npos) << m;
  }
  EXPECT_EQ(read_all(target), "complete");
  EXPECT_FALSE(has_temporary(dir));
  // A folder that disappeared during the run, and one nobody may write.
  fs::remove_all(dir);
  for (const fs::path& bad : {dir / "series.pvd", fs::path("/proc/rwmi_test.pvd")}) {
    try {
      write_text_atomically(bad, "x");
      ADD_FAILURE() << bad;
    } catch (const rwmi::OutputError& e) {
      EXPECT_EQ(e.exit_code(), rwmi::kExitInput) << e.what();
      EXPECT_NE(std::string(e.what()).find(bad.string()), std::string::npos) << e.what();
    }
  }
}
