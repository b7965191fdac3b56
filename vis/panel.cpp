#include "vis/panel.hpp"

#include <vtkActor2D.h>
#include <vtkImageAppend.h>
#include <vtkImageConstantPad.h>
#include <vtkImageData.h>
#include <vtkImageMapper.h>
#include <vtkImageResize.h>
#include <vtkNew.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "solver/io/csv_series.hpp"
#include "vis/offscreen.hpp"

namespace rwmi::vis {
namespace fs = std::filesystem;
namespace {

bool parse_double(const std::string& s, double& out) {
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return end && end != s.c_str() && *end == '\0' && std::isfinite(out);
}

vtkSmartPointer<vtkImageData> resized_to_height(vtkImageData* image, int height) {
  int dims[3];
  image->GetDimensions(dims);
  const int width = std::max(1, int(std::lround(double(dims[0]) * height / dims[1])));
  vtkNew<vtkImageResize> resize;
  resize->SetInputData(image);
  resize->SetResizeMethodToOutputDimensions();
  resize->SetOutputDimensions(width, height, 1);
  resize->Update();
  auto out = vtkSmartPointer<vtkImageData>::New();
  out->DeepCopy(resize->GetOutput());
  out->SetOrigin(0, 0, 0);
  return out;
}

std::string time_text(const std::string& label, double t) {
  char text[128];
  std::snprintf(text, sizeof text, "%s   t = %.3g s", label.c_str(), t);
  return text;
}

// One pair: both images at `height`, side by side, a label above each, on white.
vtkSmartPointer<vtkImageData> render_pair(vtkImageData* left, const std::string& left_label,
                                          vtkImageData* right, const std::string& right_label,
                                          int height) {
  const int gap = 12, top = std::max(28, height / 10);
  auto a = resized_to_height(left, height), b = resized_to_height(right, height);
  int da[3], db[3];
  a->GetDimensions(da);
  b->GetDimensions(db);
  const int width = da[0] + db[0] + 3 * gap, total = height + top + gap;
  OffscreenWindow window(width, total);
  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(1, 1, 1);
  window.window()->AddRenderer(renderer);
  std::vector<vtkSmartPointer<vtkProp>> keep;
  int x = gap;
  for (auto [image, label] : {std::pair<vtkImageData*, const std::string*>{a, &left_label},
                              std::pair<vtkImageData*, const std::string*>{b, &right_label}}) {
    auto mapper = vtkSmartPointer<vtkImageMapper>::New();
    mapper->SetInputData(image);
    mapper->SetColorWindow(255);
    mapper->SetColorLevel(127.5);
    auto actor = vtkSmartPointer<vtkActor2D>::New();
    actor->SetMapper(mapper);
    actor->SetPosition(x, gap);
    renderer->AddActor2D(actor);
    auto text = vtkSmartPointer<vtkTextActor>::New();
    text->SetInput(label->c_str());
    text->GetTextProperty()->SetColor(0, 0, 0);
    text->GetTextProperty()->SetFontSize(std::max(12, top / 2));
    text->SetDisplayPosition(x, gap + height + top / 4);
    renderer->AddActor2D(text);
    keep.push_back(actor);
    keep.push_back(text);
    int dims[3];
    image->GetDimensions(dims);
    x += dims[0] + gap;
  }
  return window.render_rgb();
}

vtkSmartPointer<vtkImageData> padded(vtkImageData* image, int width, int height) {
  vtkNew<vtkImageConstantPad> pad;
  pad->SetInputData(image);
  pad->SetConstant(255);
  pad->SetOutputWholeExtent(0, width - 1, 0, height - 1, 0, 0);
  pad->Update();
  auto out = vtkSmartPointer<vtkImageData>::New();
  out->DeepCopy(pad->GetOutput());
  return out;
}

// Tiles rows of `columns` images (first row on top), padding each tile to the largest size.
vtkSmartPointer<vtkImageData> montage(const std::vector<vtkSmartPointer<vtkImageData>>& tiles,
                                      int columns) {
  int w = 0, h = 0;
  for (const auto& t : tiles) {
    int d[3];
    t->GetDimensions(d);
    w = std::max(w, d[0]);
    h = std::max(h, d[1]);
  }
  auto blank = vtkSmartPointer<vtkImageData>::New();
  blank->SetDimensions(w, h, 1);
  blank->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  std::fill_n(static_cast<unsigned char*>(blank->GetScalarPointer()), std::size_t(w) * h * 3, 255);
  vtkNew<vtkImageAppend> rows;
  rows->SetAppendAxis(1);
  const int row_count = int((tiles.size() + columns - 1) / columns);
  std::vector<vtkSmartPointer<vtkImageAppend>> keep;
  for (int r = row_count - 1; r >= 0; --r) {  // VTK images grow upwards: last row first
    auto row = vtkSmartPointer<vtkImageAppend>::New();
    row->SetAppendAxis(0);
    for (int c = 0; c < columns; ++c) {
      const std::size_t i = std::size_t(r) * columns + c;
      row->AddInputData(i < tiles.size() ? padded(tiles[i], w, h) : blank);
    }
    rows->AddInputConnection(row->GetOutputPort());
    keep.push_back(row);
  }
  rows->Update();
  auto out = vtkSmartPointer<vtkImageData>::New();
  out->DeepCopy(rows->GetOutput());
  return out;
}

}  // namespace

std::vector<TimedImage> read_snapshot_index(const std::string& run_dir) {
  const fs::path dir = fs::path(run_dir) / "snapshots";
  std::ifstream in(dir / "frames.csv");
  if (!in) throw std::runtime_error("no snapshot index " + (dir / "frames.csv").string());
  std::vector<TimedImage> frames;
  std::string line;
  while (std::getline(in, line)) {
    const auto f = io::split_csv_line(line);
    double t;
    if (f.size() == 3 && parse_double(f[1], t)) frames.push_back({(dir / f[2]).string(), t});
  }
  if (frames.empty()) throw std::runtime_error("empty snapshot index in " + dir.string());
  return frames;
}

std::vector<TimedImage> image_sequence_by_rate(const std::string& dir, double fps, double t0) {
  if (!(fps > 0)) throw std::invalid_argument("image sequence: fps must be positive");
  std::vector<std::string> files;
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir)) {
      std::string ext = e.path().extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
      if (e.is_regular_file() && (ext == ".png" || ext == ".jpg" || ext == ".jpeg"))
        files.push_back(e.path().string());
    }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw std::runtime_error("no PNG/JPEG images in " + dir);
  std::vector<TimedImage> seq;
  for (std::size_t i = 0; i < files.size(); ++i) seq.push_back({files[i], t0 + double(i) / fps});
  return seq;
}

std::vector<TimedImage> image_sequence_from_csv(const std::string& csv) {
  std::ifstream in(csv);
  if (!in) throw std::runtime_error("cannot read " + csv);
  const fs::path base = fs::path(csv).parent_path();
  std::vector<TimedImage> seq;
  std::string line;
  while (std::getline(in, line)) {
    const auto f = io::split_csv_line(line);
    double t;
    if (f.size() >= 2 && parse_double(f[1], t)) {
      const fs::path p(f[0]);
      seq.push_back({(p.is_absolute() ? p : base / p).string(), t});
    }
  }
  if (seq.empty()) throw std::runtime_error("no file,time rows in " + csv);
  return seq;
}

std::size_t nearest_in_time(const std::vector<TimedImage>& candidates, double t) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < candidates.size(); ++i)
    if (std::abs(candidates[i].time - t) < std::abs(candidates[best].time - t)) best = i;
  return best;
}

PanelResult make_panels(const std::vector<TimedImage>& simulation,
                        const std::vector<TimedImage>& reference, const std::string& out_dir,
                        const PanelOptions& options) {
  if (simulation.empty() || reference.empty())
    throw std::invalid_argument("make_panels: need simulation and reference images");
  PanelResult result;
  std::vector<vtkSmartPointer<vtkImageData>> tiles;
  char name[32];
  for (std::size_t k = 0; k < reference.size(); ++k) {
    const TimedImage& ref = reference[k];
    const TimedImage& sim = simulation[nearest_in_time(simulation, ref.time)];
    result.max_time_gap = std::max(result.max_time_gap, std::abs(sim.time - ref.time));
    auto pair = render_pair(read_image_rgb(sim.path), time_text(options.simulation_label, sim.time),
                            read_image_rgb(ref.path), time_text(options.reference_label, ref.time),
                            options.height);
    std::snprintf(name, sizeof name, "panel_%04zu.png", k);
    const std::string path = (fs::path(out_dir) / name).string();
    write_png(pair, path);
    result.panels.push_back(path);
    tiles.push_back(pair);
  }
  result.montage = (fs::path(out_dir) / "panels.png").string();
  write_png(montage(tiles, std::max(1, options.columns)), result.montage);
  return result;
}

}  // namespace rwmi::vis
