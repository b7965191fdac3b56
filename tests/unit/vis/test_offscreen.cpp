// OSMesa glue (vis/offscreen.cpp): a known scene renders with no X server and the pixels
// are where projective geometry puts them.
#include <gtest/gtest.h>
#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "vis/offscreen.hpp"

namespace {

struct Disc {
  long lit = 0;               // pixels whose red channel is above half
  unsigned char centre[3]{};  // pixel at the image centre
  unsigned char corner[3]{};  // pixel (0, 0)
};

// Renders a flat-shaded (ambient only) red sphere of radius r at the origin under a parallel
// projection of half-height `scale`, on black.
Disc render_disc(rwmi::vis::OffscreenWindow& window, double r, double scale) {
  vtkNew<vtkSphereSource> sphere;
  sphere->SetRadius(r);
  sphere->SetThetaResolution(128);
  sphere->SetPhiResolution(128);
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputConnection(sphere->GetOutputPort());
  vtkNew<vtkActor> actor;
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(1, 0, 0);
  actor->GetProperty()->SetAmbient(1.0);
  actor->GetProperty()->SetDiffuse(0.0);
  actor->GetProperty()->SetSpecular(0.0);
  vtkNew<vtkRenderer> renderer;
  renderer->AddActor(actor);
  renderer->SetBackground(0, 0, 0);
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->ParallelProjectionOn();
  camera->SetParallelScale(scale);
  camera->SetPosition(0, 0, 10);
  camera->SetFocalPoint(0, 0, 0);
  camera->SetViewUp(0, 1, 0);
  renderer->ResetCameraClippingRange();
  window.window()->AddRenderer(renderer);
  auto image = window.render_rgb();
  window.window()->RemoveRenderer(renderer);

  Disc disc;
  int dims[3];
  image->GetDimensions(dims);
  auto* px = static_cast<unsigned char*>(image->GetScalarPointer());
  for (long i = 0; i < long(dims[0]) * dims[1]; ++i) disc.lit += px[3 * i] > 127;
  const long c = 3 * (long(dims[1] / 2) * dims[0] + dims[0] / 2);
  for (int k = 0; k < 3; ++k) {
    disc.centre[k] = px[c + k];
    disc.corner[k] = px[k];
  }
  return disc;
}

}  // namespace

TEST(Offscreen, RendersWithoutAnXServer) {
  unsetenv("DISPLAY");  // must not matter: nothing here talks to X
  rwmi::vis::OffscreenWindow window(320, 240);
  const Disc disc = render_disc(window, 1.0, 2.0);
  EXPECT_EQ(disc.centre[0], 255);
  EXPECT_EQ(disc.centre[1], 0);
  EXPECT_EQ(disc.corner[0], 0);
  const std::string gl = window.gl_description();
  EXPECT_NE(gl.find("Mesa"), std::string::npos) << gl;
}

TEST(Offscreen, DiscAreaMatchesParallelProjection) {
  // Half-height 2 over 240 px: 60 px per unit, so a unit sphere covers pi*60^2 px. The
  // rasterised polygonal outline (128 segments, pixel-centre sampling) differs from the
  // exact disc by well under 1% at this size; 2% tolerance.
  rwmi::vis::OffscreenWindow window(320, 240);
  const double expected = M_PI * 60.0 * 60.0;
  EXPECT_NEAR(render_disc(window, 1.0, 2.0).lit, expected, 0.02 * expected);
  // Resizing re-creates the buffer: 480 px high doubles the radius in pixels.
  window.resize(640, 480);
  EXPECT_NEAR(render_disc(window, 1.0, 2.0).lit, 4 * expected, 0.02 * 4 * expected);
}

TEST(Offscreen, TwoWindowsKeepSeparateContexts) {
  rwmi::vis::OffscreenWindow a(200, 200), b(100, 100);
  const long lit_a = render_disc(a, 1.0, 2.0).lit;  // 50 px per unit
  const long lit_b = render_disc(b, 1.0, 2.0).lit;  // 25 px per unit
  EXPECT_NEAR(double(lit_a) / double(lit_b), 4.0, 0.15);
}

TEST(Offscreen, PngRoundTrip) {
  rwmi::vis::OffscreenWindow window(64, 48);
  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(0.0, 0.5, 1.0);
  window.window()->AddRenderer(renderer);
  auto image = window.render_rgb();
  const std::string path =
      (std::filesystem::temp_directory_path() / "rwmi_vis_png_roundtrip" / "x.png").string();
  rwmi::vis::write_png(image, path);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  auto back = rwmi::vis::read_image_rgb(path);
  int dims[3];
  back->GetDimensions(dims);
  EXPECT_EQ(dims[0], 64);
  EXPECT_EQ(dims[1], 48);
  auto* px = static_cast<unsigned char*>(back->GetScalarPointer(10, 10, 0));
  EXPECT_EQ(px[0], 0);
  EXPECT_NEAR(px[1], 128, 1);
  EXPECT_EQ(px[2], 255);
  std::filesystem::remove_all(std::filesystem::path(path).parent_path());
}
