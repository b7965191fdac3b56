// ParaView check (label `full`): real ParaView 5.11 (pvbatch under xvfb-run) opens a .pvd
// series of .vti files written like rwmi's (appended raw, UInt64 headers, LZ4, explicit
// timesteps, node origin lo + dx/2), steps through time, contours `concentration` and saves a
// screenshot, which must not be empty. The contour radius at each time is checked against the
// analytic point-source solution (Eq. 31).
//
// Needs: apt-get install paraview xvfb; ParaView's Python modules unpacked privately
// (python3-paraview conflicts with libvtk9-dev):
//   apt-get download python3-paraview && dpkg -x python3-paraview_*.deb /opt/rwmi/paraview-python
// or set RWMI_PARAVIEW_PYTHONPATH to the dist-packages folder holding `paraview/`.
#include <gtest/gtest.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkXMLImageDataWriter.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "vis/offscreen.hpp"

namespace fs = std::filesystem;

namespace {

constexpr double kD = 1e-3, kLevel = 1000.0, kBox = 0.1;
constexpr int kN = 40;

std::string which(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin";
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const fs::path p = fs::path(dirs.substr(start, end - start)) / program;
    if (end > start && fs::exists(p)) return p.string();
    start = end + 1;
  }
  return "";
}

std::string paraview_pythonpath() {
  if (const char* p = std::getenv("RWMI_PARAVIEW_PYTHONPATH")) return p;
  return "/opt/rwmi/paraview-python/usr/lib/python3/dist-packages";
}

// Eq. 31 with M = 1 at the nodes of a 40^3 grid on [0, 0.1]^3, source at the centre.
void write_vti(const fs::path& file, double t) {
  const double dx = kBox / kN;
  vtkNew<vtkImageData> image;
  image->SetDimensions(kN, kN, kN);
  image->SetOrigin(0.5 * dx, 0.5 * dx, 0.5 * dx);
  image->SetSpacing(dx, dx, dx);
  vtkNew<vtkFloatArray> c;
  c->SetName("concentration");
  c->SetNumberOfValues(vtkIdType(kN) * kN * kN);
  for (int k = 0; k < kN; ++k)
    for (int j = 0; j < kN; ++j)
      for (int i = 0; i < kN; ++i) {
        const double x = (i + 0.5) * dx - 0.05, y = (j + 0.5) * dx - 0.05,
                     z = (k + 0.5) * dx - 0.05;
        c->SetValue(i + kN * (j + kN * k),
                    float(std::pow(4 * M_PI * kD * t, -1.5) *
                          std::exp(-(x * x + y * y + z * z) / (4 * kD * t))));
      }
  image->GetPointData()->SetScalars(c);
  vtkNew<vtkDoubleArray> time;
  time->SetName("TimeValue");
  time->InsertNextValue(t);
  image->GetFieldData()->AddArray(time);
  vtkNew<vtkXMLImageDataWriter> writer;
  writer->SetInputData(image);
  writer->SetFileName(file.c_str());
  writer->SetDataModeToAppended();
  writer->EncodeAppendedDataOff();
  writer->SetHeaderTypeToUInt64();
  writer->SetCompressorTypeToLZ4();
  ASSERT_EQ(writer->Write(), 1);
}

const char* kScript = R"PY(
import json, sys
from paraview.simple import *
pvd, png, level = sys.argv[1], sys.argv[2], float(sys.argv[3])
reader = PVDReader(FileName=pvd)
times = list(reader.TimestepValues)
contour = Contour(Input=reader, ContourBy=['POINTS', 'concentration'], Isosurfaces=[level])
view = CreateView('RenderView')
view.ViewSize = [480, 360]
try:
    view.UseColorPaletteForBackground = 0  # ParaView 5.11: else the palette wins
except AttributeError:
    pass
view.Background = [1, 1, 1]
view.OrientationAxesVisibility = 0
display = Show(contour, view)
ColorBy(display, None)
display.DiffuseColor = [0.1, 0.3, 0.8]
radii = []
for t in times:
    contour.UpdatePipeline(t)
    b = contour.GetDataInformation().GetBounds()
    radii.append(0.25 * ((b[1] - b[0]) + (b[3] - b[2])))
view.ViewTime = times[-1]
ResetCamera(view)
Render(view)
SaveScreenshot(png, view, ImageResolution=[480, 360])
print('RWMI_RESULT ' + json.dumps({'times': times, 'radii': radii}))
)PY";

}  // namespace

TEST(ParaView, OpensSeriesContoursAndSavesScreenshot) {
  const std::string pvbatch = which("pvbatch"), xvfb = which("xvfb-run");
  if (pvbatch.empty()) GTEST_SKIP() << "pvbatch not found: apt-get install paraview";
  if (xvfb.empty()) GTEST_SKIP() << "xvfb-run not found: apt-get install xvfb";
  const std::string pythonpath = paraview_pythonpath();
  if (!fs::exists(fs::path(pythonpath) / "paraview" / "simple.py"))
    GTEST_SKIP() << "ParaView Python modules not found in " << pythonpath
                 << " (apt-get download python3-paraview && dpkg -x python3-paraview_*.deb "
                    "/opt/rwmi/paraview-python, or set RWMI_PARAVIEW_PYTHONPATH)";

  const fs::path dir = fs::temp_directory_path() / "rwmi_vis_paraview";
  fs::remove_all(dir);
  fs::create_directories(dir / "fields");
  const double times[] = {0.05, 0.1, 0.2};
  std::ofstream pvd(dir / "fields.pvd");
  pvd << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\" "
         "byte_order=\"LittleEndian\" header_type=\"UInt64\">\n<Collection>\n";
  for (int s = 0; s < 3; ++s) {
    const std::string name = "fields/fields_" + std::to_string(s) + ".vti";
    write_vti(dir / name, times[s]);
    pvd << "<DataSet timestep=\"" << times[s] << "\" part=\"0\" file=\"" << name << "\"/>\n";
  }
  pvd << "</Collection>\n</VTKFile>\n";
  pvd.close();
  std::ofstream(dir / "check.py") << kScript;

  const fs::path png = dir / "contour.png";
  const std::string command = "cd '" + dir.string() + "' && PYTHONPATH='" + pythonpath + "' '" +
                              xvfb + "' -a '" + pvbatch + "' check.py fields.pvd '" + png.string() +
                              "' " + std::to_string(kLevel) + " 2>&1";
  std::string output;
  FILE* pipe = popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  char buf[512];
  while (std::fgets(buf, sizeof buf, pipe)) output += buf;
  const int status = pclose(pipe);
  ASSERT_EQ(status, 0) << output;
  const auto at = output.find("RWMI_RESULT ");
  ASSERT_NE(at, std::string::npos) << output;
  const auto result =
      nlohmann::json::parse(output.substr(at + 12, output.find('\n', at) - at - 12));

  // ParaView stepped through the three explicit timesteps.
  ASSERT_EQ(result["times"].size(), 3u);
  for (int s = 0; s < 3; ++s) {
    EXPECT_NEAR(result["times"][s].get<double>(), times[s], 1e-12);
    // Radius of C = level from Eq. 31: r^2 = 4 D t ln(C_peak / level). The contour of the
    // nodal field (linear interpolation) lies within a tenth of a cell of it; 0.8 mm margin.
    const double four_dt = 4 * kD * times[s];
    const double r = std::sqrt(four_dt * std::log(std::pow(M_PI * four_dt, -1.5) / kLevel));
    EXPECT_NEAR(result["radii"][s].get<double>(), r, 8e-4) << "t = " << times[s];
  }

  // The screenshot shows the contour: at least 2% of the pixels differ from the background
  // (the colour of the corner pixel).
  ASSERT_TRUE(fs::exists(png)) << output;
  auto image = rwmi::vis::read_image_rgb(png.string());
  int d[3];
  image->GetDimensions(d);
  EXPECT_EQ(d[0], 480);
  const auto* px = static_cast<unsigned char*>(image->GetScalarPointer());
  long drawn = 0;
  for (long i = 0; i < long(d[0]) * d[1]; ++i)
    drawn += std::abs(px[3 * i] - px[0]) + std::abs(px[3 * i + 1] - px[1]) +
                 std::abs(px[3 * i + 2] - px[2]) >
             30;
  EXPECT_GT(drawn, long(0.02 * d[0] * d[1])) << "screenshot nearly empty";
  if (!std::getenv("RWMI_KEEP_TEST_OUTPUT")) fs::remove_all(dir);
}
