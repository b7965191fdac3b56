// Side-by-side panels: time matching, layout, labels.
#include <gtest/gtest.h>
#include <vtkImageData.h>
#include <vtkNew.h>

#include <filesystem>
#include <fstream>

#include "vis/offscreen.hpp"
#include "vis/panel.hpp"

namespace fs = std::filesystem;
using namespace rwmi::vis;

namespace {

void solid_png(const fs::path& path, int w, int h, unsigned char r, unsigned char g,
               unsigned char b) {
  vtkNew<vtkImageData> image;
  image->SetDimensions(w, h, 1);
  image->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  auto* px = static_cast<unsigned char*>(image->GetScalarPointer());
  for (int i = 0; i < w * h; ++i) px[3 * i] = r, px[3 * i + 1] = g, px[3 * i + 2] = b;
  write_png(image, path.string());
}

}  // namespace

TEST(Panel, NearestInTime) {
  const std::vector<TimedImage> frames = {{"a", 0.0}, {"b", 0.1}, {"c", 0.2}, {"d", 0.3}};
  EXPECT_EQ(nearest_in_time(frames, -1.0), 0u);
  EXPECT_EQ(nearest_in_time(frames, 0.14), 1u);
  EXPECT_EQ(nearest_in_time(frames, 0.16), 2u);
  EXPECT_EQ(nearest_in_time(frames, 9.0), 3u);
}

TEST(Panel, PairsSnapshotsWithReferenceImagesByTime) {
  const fs::path dir = fs::temp_directory_path() / "rwmi_vis_panel";
  fs::remove_all(dir);
  // Simulation: 4 snapshots at t = 0, 0.1, 0.2, 0.3 s in colours red, green, blue, yellow.
  const unsigned char colours[4][3] = {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {255, 255, 0}};
  std::ofstream index((fs::create_directories(dir / "run" / "snapshots"),
                       dir / "run" / "snapshots" / "frames.csv"));
  index << "step,time,file\n";
  for (int k = 0; k < 4; ++k) {
    const std::string name = "frame_0000000" + std::to_string(k) + ".png";
    solid_png(dir / "run" / "snapshots" / name, 160, 120, colours[k][0], colours[k][1],
              colours[k][2]);
    index << k << ',' << 0.1 * k << ',' << name << '\n';
  }
  index.close();
  // Reference photos (portrait, grey) at t = 0.19 s and 0.02 s, listed in a CSV.
  fs::create_directories(dir / "photos");
  solid_png(dir / "photos" / "p1.png", 60, 120, 90, 90, 90);
  solid_png(dir / "photos" / "p2.jpg.png", 60, 120, 200, 200, 200);
  std::ofstream(dir / "photos" / "times.csv") << "file,time\np1.png,0.19\np2.jpg.png,0.02\n";

  const auto sim = read_snapshot_index((dir / "run").string());
  ASSERT_EQ(sim.size(), 4u);
  const auto ref = image_sequence_from_csv((dir / "photos" / "times.csv").string());
  ASSERT_EQ(ref.size(), 2u);
  PanelOptions options;
  options.height = 100;
  options.columns = 2;
  const PanelResult result = make_panels(sim, ref, (dir / "panels").string(), options);
  ASSERT_EQ(result.panels.size(), 2u);
  EXPECT_NEAR(result.max_time_gap, 0.02, 1e-12);

  // Panel 0 (t = 0.19) pairs with the blue snapshot (t = 0.2), panel 1 with red (t = 0).
  auto p0 = read_image_rgb(result.panels[0]);
  int d[3];
  p0->GetDimensions(d);
  // Layout: gap 12 | 133 px (160x120 scaled to height 100) | 12 | 50 px | 12.
  EXPECT_EQ(d[0], 12 + 133 + 12 + 50 + 12);
  const auto* left = static_cast<unsigned char*>(p0->GetScalarPointer(12 + 60, 12 + 50, 0));
  EXPECT_EQ(left[2], 255);
  EXPECT_EQ(left[0], 0);
  const auto* right = static_cast<unsigned char*>(p0->GetScalarPointer(12 + 133 + 12 + 25, 62, 0));
  EXPECT_NEAR(right[0], 90, 2);
  auto p1 = read_image_rgb(result.panels[1]);
  EXPECT_EQ(static_cast<unsigned char*>(p1->GetScalarPointer(72, 62, 0))[0], 255);
  // Label row above the images holds dark text pixels.
  int dark = 0;
  for (int x = 0; x < d[0]; ++x)
    for (int y = 12 + 100; y < d[1]; ++y)
      dark += static_cast<unsigned char*>(p0->GetScalarPointer(x, y, 0))[0] < 100;
  EXPECT_GT(dark, 50);
  // Montage: two panels side by side.
  auto m = read_image_rgb(result.montage);
  int dm[3];
  m->GetDimensions(dm);
  EXPECT_EQ(dm[0], 2 * d[0]);
  EXPECT_EQ(dm[1], d[1]);
  fs::remove_all(dir);
}

TEST(Panel, SequenceByRate) {
  const fs::path dir = fs::temp_directory_path() / "rwmi_vis_panel_rate";
  fs::remove_all(dir);
  for (const char* n : {"b.png", "a.png", "c.jpeg.png"}) solid_png(dir / n, 8, 8, 0, 0, 0);
  std::ofstream(dir / "notes.txt") << "ignored";
  const auto seq = image_sequence_by_rate(dir.string(), 4.0, 1.0);
  ASSERT_EQ(seq.size(), 3u);
  EXPECT_EQ(fs::path(seq[0].path).filename(), "a.png");
  EXPECT_DOUBLE_EQ(seq[2].time, 1.5);
  fs::remove_all(dir);
}
