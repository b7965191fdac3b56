// rwmi_compare_outputs SERIAL_DIR PARALLEL_DIR [TOLERANCE]: reads every step of the one-rank
// run's fields.pvd / solute.pvd (.vti, .vtp) and of the distributed run's (.pvti, .pvtp, read by
// VTK's parallel XML readers, as ParaView does), and compares them: the same whole extent, origin
// and spacing; every point array value for value; every solute particle's position, matched by
// particle_id. With TOLERANCE t, a value may differ by t times the largest magnitude of its
// array, a position by t times the largest coordinate magnitude (a coupled run, whose body
// forces are summed in another order; docs/distributed.md). Prints one line per file and exits 1
// on any difference (0 when all agree). A run without solute has no solute.pvd.
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLImageDataReader.h>
#include <vtkXMLPImageDataReader.h>
#include <vtkXMLPPolyDataReader.h>
#include <vtkXMLPolyDataReader.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>

namespace {

double tolerance = 0.0;  // relative; 0: bit for bit

// Whether a and b agree within `tolerance` times `scale`, tracking the largest relative gap.
double largest_gap = 0.0;
bool agree(double a, double b, double scale) {
  if (a == b) return true;
  const double gap = std::abs(a - b) / (scale > 0 ? scale : 1.0);
  largest_gap = std::max(largest_gap, gap);
  return gap <= tolerance;
}

std::vector<std::string> pvd_files(const std::string& pvd) {
  std::ifstream in(pvd);
  std::stringstream text;
  text << in.rdbuf();
  const std::string s = text.str();
  std::vector<std::string> files;
  const std::regex file("file=\"([^\"]+)\"");
  for (auto it = std::sregex_iterator(s.begin(), s.end(), file); it != std::sregex_iterator(); ++it)
    files.push_back((*it)[1]);
  return files;
}

// The data set in `path`, read by a reader of type Reader (kept alive with it).
template <class Reader>
vtkSmartPointer<Reader> read(const std::string& path) {
  auto reader = vtkSmartPointer<Reader>::New();
  reader->SetFileName(path.c_str());
  reader->Update();
  return reader;
}

int compare_images(const std::string& a_path, const std::string& b_path) {
  const auto a = read<vtkXMLImageDataReader>(a_path);
  const auto b = read<vtkXMLPImageDataReader>(b_path);
  vtkImageData* ia = a->GetOutput();
  vtkImageData* ib = b->GetOutput();
  int ea[6], eb[6];
  ia->GetExtent(ea);
  ib->GetExtent(eb);
  int bad = 0;
  for (int k = 0; k < 6; ++k) bad += ea[k] != eb[k];
  double oa[3], ob[3], sa[3], sb[3];
  ia->GetOrigin(oa);
  ib->GetOrigin(ob);
  ia->GetSpacing(sa);
  ib->GetSpacing(sb);
  for (int k = 0; k < 3; ++k) bad += (oa[k] != ob[k]) + (sa[k] != sb[k]);
  const int arrays = ia->GetPointData()->GetNumberOfArrays();
  long long values = 0, differ = 0;
  for (int n = 0; n < arrays; ++n) {
    vtkDataArray* x = ia->GetPointData()->GetArray(n);
    vtkDataArray* y = ib->GetPointData()->GetArray(x->GetName());
    if (!y || y->GetNumberOfTuples() != x->GetNumberOfTuples() ||
        y->GetNumberOfComponents() != x->GetNumberOfComponents()) {
      std::printf("  array %s missing or of another size\n", x->GetName());
      ++bad;
      continue;
    }
    double scale = 0.0;
    for (vtkIdType t = 0; t < x->GetNumberOfTuples(); ++t)
      for (int c = 0; c < x->GetNumberOfComponents(); ++c)
        scale = std::max(scale, std::abs(x->GetComponent(t, c)));
    for (vtkIdType t = 0; t < x->GetNumberOfTuples(); ++t)
      for (int c = 0; c < x->GetNumberOfComponents(); ++c) {
        ++values;
        if (agree(x->GetComponent(t, c), y->GetComponent(t, c), scale)) continue;
        if (differ++ < 4) {  // the first differences, as places to look
          int dims[3];
          ia->GetDimensions(dims);
          const long long ijk[3] = {t % dims[0], (t / dims[0]) % dims[1],
                                    t / (static_cast<long long>(dims[0]) * dims[1])};
          std::printf("  difference: %s[%d] at node (%lld, %lld, %lld): %.17g vs %.17g\n",
                      x->GetName(), c, ijk[0], ijk[1], ijk[2], x->GetComponent(t, c),
                      y->GetComponent(t, c));
        }
      }
  }
  std::printf("%s vs %s: %d arrays, %lld values, %lld differ%s\n", a_path.c_str(), b_path.c_str(),
              arrays, values, differ, bad ? ", geometry or arrays differ" : "");
  return (differ > 0 || bad > 0 || arrays == 0) ? 1 : 0;
}

int compare_clouds(const std::string& a_path, const std::string& b_path) {
  const auto a = read<vtkXMLPolyDataReader>(a_path);
  const auto b = read<vtkXMLPPolyDataReader>(b_path);
  vtkPolyData* pa = a->GetOutput();
  vtkPolyData* pb = b->GetOutput();
  vtkDataArray* ida = pa->GetPointData()->GetArray("particle_id");
  vtkDataArray* idb = pb->GetPointData()->GetArray("particle_id");
  if (!ida || !idb) {
    std::printf("%s vs %s: no particle_id\n", a_path.c_str(), b_path.c_str());
    return 1;
  }
  std::unordered_map<long long, vtkIdType> where;
  for (vtkIdType p = 0; p < pa->GetNumberOfPoints(); ++p)
    where[static_cast<long long>(ida->GetComponent(p, 0))] = p;
  long long differ = 0, missing = 0;
  for (vtkIdType p = 0; p < pb->GetNumberOfPoints(); ++p) {
    const auto it = where.find(static_cast<long long>(idb->GetComponent(p, 0)));
    if (it == where.end()) {
      ++missing;
      continue;
    }
    double xa[3], xb[3];
    pa->GetPoint(it->second, xa);
    pb->GetPoint(p, xb);
    const double scale = std::max({std::abs(xa[0]), std::abs(xa[1]), std::abs(xa[2])});
    if (!agree(xa[0], xb[0], scale) || !agree(xa[1], xb[1], scale) || !agree(xa[2], xb[2], scale))
      ++differ;
  }
  const bool count_differs = pa->GetNumberOfPoints() != pb->GetNumberOfPoints();
  std::printf("%s vs %s: %lld / %lld particles, %lld positions differ, %lld ids unknown\n",
              a_path.c_str(), b_path.c_str(), static_cast<long long>(pb->GetNumberOfPoints()),
              static_cast<long long>(pa->GetNumberOfPoints()), differ, missing);
  return (differ > 0 || missing > 0 || count_differs || pa->GetNumberOfPoints() == 0) ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3 && argc != 4) {
    std::fprintf(stderr, "usage: rwmi_compare_outputs SERIAL_DIR PARALLEL_DIR [TOLERANCE]\n");
    return 2;
  }
  if (argc == 4) tolerance = std::stod(argv[3]);
  const std::string serial = argv[1], parallel = argv[2];
  int failures = 0;
  const auto fa = pvd_files(serial + "/fields.pvd"), fb = pvd_files(parallel + "/fields.pvd");
  const auto sa = pvd_files(serial + "/solute.pvd"), sb = pvd_files(parallel + "/solute.pvd");
  if (fa.size() != fb.size() || sa.size() != sb.size() || fa.empty()) {
    std::printf("the .pvd collections differ in length (fields %zu / %zu, solute %zu / %zu)\n",
                fa.size(), fb.size(), sa.size(), sb.size());
    return 1;
  }
  for (std::size_t k = 0; k < fa.size(); ++k)
    failures += compare_images(serial + "/" + fa[k], parallel + "/" + fb[k]);
  for (std::size_t k = 0; k < sa.size(); ++k)
    failures += compare_clouds(serial + "/" + sa[k], parallel + "/" + sb[k]);
  std::printf("%d of %zu files differ (largest relative gap %.3g, tolerance %.3g)\n", failures,
              fa.size() + sa.size(), largest_gap, tolerance);
  return failures == 0 ? 0 : 1;
}
