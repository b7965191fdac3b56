#pragma once
// Colour maps for isosurfaces, slices and scalar bars.
#include <vtkSmartPointer.h>

#include <array>

#include "solver/scene/render_settings.hpp"

class vtkLookupTable;

namespace rwmi::vis {

// A 256-entry lookup table of `map` over [lo, hi].
vtkSmartPointer<vtkLookupTable> make_lookup_table(Colormap map, double lo, double hi);

// The colour of `map` at t in [0, 1] (clamped).
std::array<double, 3> colormap_color(Colormap map, double t);

}  // namespace rwmi::vis
