#include "vis/image_compare.hpp"

#include <vtkImageData.h>
#include <vtkImageDifference.h>
#include <vtkNew.h>

namespace rwmi::vis {

ImageDifference compare_images(vtkImageData* actual, vtkImageData* expected, int threshold) {
  ImageDifference result;
  int a[3], b[3];
  actual->GetDimensions(a);
  expected->GetDimensions(b);
  if (a[0] != b[0] || a[1] != b[1] || a[2] != b[2]) return result;
  result.same_size = true;
  vtkNew<vtkImageDifference> difference;
  difference->SetInputData(actual);
  difference->SetImageData(expected);
  difference->SetThreshold(threshold);
  difference->AllowShiftOn();  // tolerate a rasterisation shift of up to 2 px
  difference->AveragingOn();
  difference->Update();
  const double pixels = double(a[0]) * a[1] * a[2];
  result.mean_error = difference->GetThresholdedError() / pixels;
  result.raw_mean_error = difference->GetError() / pixels;
  return result;
}

}  // namespace rwmi::vis
