#pragma once
// The canonical scenes of the image-regression tests, shared by the tests and the baseline
// refresh. Each returns an RGB image; `altered` changes the scene slightly (a test must see
// the difference).
#include <vtkSmartPointer.h>

class vtkImageData;

namespace rwmi::regression {

// Isosurfaces (0.1, 0.3, 0.6 of the maximum) of the analytic point-source solution, Eq. 31,
// with a concentration slice, outline, scalar bar and time label. altered: levels shifted.
vtkSmartPointer<vtkImageData> gaussian_isosurface_scene(bool altered = false);
// A three-ball metaball particle in a known pose (position + 30 deg rotation) in a box, with
// solute points on a helix. altered: rotated by 45 deg instead.
vtkSmartPointer<vtkImageData> metaball_particle_scene(bool altered = false);
// A chart of sampled vs analytic concentration profiles. altered: a series dropped.
vtkSmartPointer<vtkImageData> profile_chart_scene(bool altered = false);

}  // namespace rwmi::regression
