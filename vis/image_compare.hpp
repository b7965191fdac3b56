#pragma once
// Image comparison for regression tests, through vtkImageDifference.
#include <string>

class vtkImageData;

namespace rwmi::vis {

struct ImageDifference {
  bool same_size = false;
  // vtkImageDifference's ThresholdedError is a SUM over pixels of
  // sum_c max(0, |a_c - b_c| - threshold) / (3 * 255) (after its 2-pixel shift search and
  // 3x3 averaging); this is that sum divided by the pixel count: the mean thresholded error
  // per pixel, in [0, 1].
  double mean_error = 1.0;
  double raw_mean_error = 1.0;  // the same without the threshold (Error / pixels)
};

// Compares two RGB images; `threshold` is the per-channel difference (0..255) ignored.
ImageDifference compare_images(vtkImageData* actual, vtkImageData* expected, int threshold = 16);

}  // namespace rwmi::vis
