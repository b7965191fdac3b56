// Image-regression tests: canonical scenes rendered off-screen and compared with the PNG
// baselines in tests/regression_image/baselines/.
//
// Refresh the baselines (after an intended change of the pictures; look at them!):
//   RWMI_REFRESH_BASELINES=1 ctest --test-dir build -L image
// The images rendered by the last run, and for failures the baseline next to them, are in
// <build>/tests/regression_image/output/.
//
// Threshold: vtkImageDifference with a per-channel tolerance of 16/255 (absorbs shading
// differences between Mesa versions and CPU SIMD paths), a 2-pixel shift search and 3x3
// averaging (absorb rasterisation differences along edges). Its ThresholdedError is a SUM over
// pixels of sum_c max(0, |a_c - b_c| - 16) / 765; we divide by the pixel count. A pixel that
// flips from black to white contributes 0.94, so the limit kMaxMeanError = 5e-4 allows about
// 0.05% of the pixels (~90 px at 480 x 360) to change completely, or ~0.2% to change by a
// quarter of full scale. Re-rendering a scene in a fresh process scores exactly 0 here; the
// altered scenes (isosurface levels moved by 50%, the particle rotated 15 deg more, one chart
// series dropped) score 3.6x, 9x and 8x the limit (printed by AlteredScenesFail).
#include <gtest/gtest.h>
#include <vtkImageData.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>

#include "tests/regression_image/scenes.hpp"
#include "vis/image_compare.hpp"
#include "vis/offscreen.hpp"

namespace {

constexpr double kMaxMeanError = 5e-4;
namespace fs = std::filesystem;

bool refreshing() {
  const char* v = std::getenv("RWMI_REFRESH_BASELINES");
  return v && std::string(v) == "1";
}

std::string baseline_path(const std::string& name) {
  return (fs::path(RWMI_BASELINE_DIR) / (name + ".png")).string();
}

std::string output_path(const std::string& name) {
  return (fs::path(RWMI_IMAGE_OUTPUT_DIR) / (name + ".png")).string();
}

using Scene = std::function<vtkSmartPointer<vtkImageData>(bool)>;

void check_against_baseline(const std::string& name, const Scene& scene) {
  auto image = scene(false);
  rwmi::vis::write_png(image, output_path(name));
  if (refreshing()) {
    rwmi::vis::write_png(image, baseline_path(name));
    std::printf("refreshed baseline %s\n", baseline_path(name).c_str());
    return;
  }
  ASSERT_TRUE(fs::exists(baseline_path(name)))
      << "no baseline " << baseline_path(name)
      << "; create it with RWMI_REFRESH_BASELINES=1 ctest -L image";
  auto baseline = rwmi::vis::read_image_rgb(baseline_path(name));
  const auto d = rwmi::vis::compare_images(image, baseline);
  ASSERT_TRUE(d.same_size) << name << ": image size differs from the baseline";
  std::printf("%s: mean thresholded error %.6f (raw %.6f), limit %.5f\n", name.c_str(),
              d.mean_error, d.raw_mean_error, kMaxMeanError);
  if (d.mean_error >= kMaxMeanError)
    rwmi::vis::write_png(baseline, output_path(name + ".baseline"));
  EXPECT_LT(d.mean_error, kMaxMeanError) << name << " differs from its baseline: compare "
                                         << output_path(name) << " with " << baseline_path(name);
}

void check_altered_fails(const std::string& name, const Scene& scene) {
  if (refreshing()) GTEST_SKIP() << "refreshing baselines";
  ASSERT_TRUE(fs::exists(baseline_path(name)));
  auto altered = scene(true);
  rwmi::vis::write_png(altered, output_path(name + ".altered"));
  const auto d = rwmi::vis::compare_images(altered, rwmi::vis::read_image_rgb(baseline_path(name)));
  std::printf("%s altered: mean thresholded error %.6f (%.1fx the limit)\n", name.c_str(),
              d.mean_error, d.mean_error / kMaxMeanError);
  EXPECT_GT(d.mean_error, kMaxMeanError) << "an altered " << name << " scene passed";
}

}  // namespace

TEST(ImageRegression, GaussianIsosurface) {
  check_against_baseline("gaussian_isosurface", rwmi::regression::gaussian_isosurface_scene);
}

TEST(ImageRegression, MetaballParticle) {
  check_against_baseline("metaball_particle", rwmi::regression::metaball_particle_scene);
}

TEST(ImageRegression, ProfileChart) {
  check_against_baseline("profile_chart", rwmi::regression::profile_chart_scene);
}

TEST(ImageRegression, AlteredScenesFail) {
  check_altered_fails("gaussian_isosurface", rwmi::regression::gaussian_isosurface_scene);
  check_altered_fails("metaball_particle", rwmi::regression::metaball_particle_scene);
  check_altered_fails("profile_chart", rwmi::regression::profile_chart_scene);
}

TEST(ImageRegression, IdenticalRenderingsMatchExactly) {
  // Rendering is deterministic: the same scene twice gives zero error even untresholded.
  auto a = rwmi::regression::metaball_particle_scene(false);
  auto b = rwmi::regression::metaball_particle_scene(false);
  const auto d = rwmi::vis::compare_images(a, b, 0);
  EXPECT_TRUE(d.same_size);
  EXPECT_EQ(d.raw_mean_error, 0.0);
}
