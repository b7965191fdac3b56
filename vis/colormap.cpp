#include "vis/colormap.hpp"

#include <vtkLookupTable.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace rwmi::vis {
namespace {

using Rgb = std::array<double, 3>;

// Control points, evenly spaced in t; linear interpolation between them.
const std::vector<Rgb>& control_points(Colormap map) {
  // viridis (matplotlib), sampled at t = 0, 1/8, ..., 1.
  static const std::vector<Rgb> viridis = {
      {0.267, 0.005, 0.329}, {0.283, 0.141, 0.458}, {0.254, 0.265, 0.530}, {0.207, 0.372, 0.553},
      {0.164, 0.471, 0.558}, {0.128, 0.567, 0.551}, {0.135, 0.659, 0.518}, {0.267, 0.749, 0.441},
      {0.478, 0.821, 0.318}, {0.741, 0.873, 0.150}, {0.993, 0.906, 0.144}};
  // Moreland's diverging cool-warm.
  static const std::vector<Rgb> coolwarm = {{0.230, 0.299, 0.754},
                                            {0.554, 0.690, 0.996},
                                            {0.865, 0.865, 0.865},
                                            {0.958, 0.604, 0.483},
                                            {0.706, 0.016, 0.150}};
  static const std::vector<Rgb> rainbow = {
      {0.0, 0.0, 1.0}, {0.0, 1.0, 1.0}, {0.0, 1.0, 0.0}, {1.0, 1.0, 0.0}, {1.0, 0.0, 0.0}};
  static const std::vector<Rgb> grey = {{0.0, 0.0, 0.0}, {1.0, 1.0, 1.0}};
  switch (map) {
    case Colormap::kViridis:
      return viridis;
    case Colormap::kCoolWarm:
      return coolwarm;
    case Colormap::kRainbow:
      return rainbow;
    case Colormap::kGrey:
      return grey;
  }
  return viridis;
}

}  // namespace

std::array<double, 3> colormap_color(Colormap map, double t) {
  const auto& points = control_points(map);
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0);
  const double x = t * double(points.size() - 1);
  const std::size_t i = std::min(points.size() - 2, std::size_t(x));
  const double w = x - double(i);
  Rgb c;
  for (int k = 0; k < 3; ++k) c[k] = (1 - w) * points[i][k] + w * points[i + 1][k];
  return c;
}

vtkSmartPointer<vtkLookupTable> make_lookup_table(Colormap map, double lo, double hi) {
  auto table = vtkSmartPointer<vtkLookupTable>::New();
  const int n = 256;
  if (!(hi > lo)) hi = lo + 1.0;
  table->SetTableRange(lo, hi);  // before the values: a later range change would rebuild them
  table->SetNumberOfTableValues(n);
  for (int i = 0; i < n; ++i) {
    const Rgb c = colormap_color(map, double(i) / (n - 1));
    table->SetTableValue(i, c[0], c[1], c[2], 1.0);
  }
  return table;
}

}  // namespace rwmi::vis
