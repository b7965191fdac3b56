// Search tool for particle C (paper Table 1: φ 0.98, C_c 0.99, D_ns 0.91, CSF 0.68,
// A_m 95.89 at R = 5). Not a test: built only on request (target imaging_tool_search_c).
//
// Family: 4 control points on a rectangle with half sides a, b (in units of √k of the first
// point); the diagonal pair (−a, b), (a, −b) has weight w_d, the side x > 0 is multiplied by
// w_s, and the two diagonal pairs are lifted to ±h out of plane. Each candidate is scaled to
// the volume of a sphere of radius 5. Nelder–Mead minimises the largest tolerance-normalised
// deviation from Table 1 (0.02 on the ratios, 3% on A_m) with cheap feature settings; the
// best point is then re-evaluated with the default settings and written as a shape file.
//
// Usage: imaging_tool_search_c [OUT.json] [a b w_d w_s h]
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "solver/imaging/shape_features.hpp"
#include "solver/shape/mass_properties.hpp"
#include "solver/shape/shape_file.hpp"

namespace {

using rwmi::Metaball;
using rwmi::ShapeFeatureOptions;
using rwmi::ShapeFeatures;
using rwmi::Vec3;

constexpr int kParams = 5;
using Params = std::array<double, kParams>;

Metaball family_member(const Params& p) {
  const double a = p[0], b = p[1], wd = p[2], ws = p[3], h = p[4];
  const std::vector<Vec3> x = {Vec3(a, b, h), Vec3(-a, -b, h), Vec3(-a, b, -h), Vec3(a, -b, -h)};
  std::vector<double> k = {1.0, 1.0, wd, wd};
  for (int i = 0; i < 4; ++i)
    if (x[i].x() > 0) k[i] *= ws;
  return rwmi::scaled_to_equivalent_radius(Metaball(x, k), 5.0);
}

double misfit(const ShapeFeatures& f) {
  const double d[5] = {(f.sphericity - 0.98) / 0.02, (f.circularity - 0.99) / 0.02,
                       (f.dns - 0.91) / 0.02, (f.csf - 0.68) / 0.02,
                       (f.max_projected_area - 95.89) / (0.03 * 95.89)};
  double worst = 0.0, sum = 0.0;
  for (double v : d) {
    worst = std::max(worst, std::abs(v));
    sum += v * v;
  }
  return worst + 0.05 * sum;  // minimax, tie-broken towards the centre of the box
}

bool admissible(const Params& p) {
  return p[0] > 0.05 && p[1] > 0.05 && p[2] > 0.2 && p[2] < 5 && p[3] > 0.2 && p[3] < 5 &&
         std::abs(p[4]) < 1.5;
}

ShapeFeatures features(const Params& p, const ShapeFeatureOptions& o) {
  return rwmi::compute_shape_features(family_member(p), o);
}

void print(const char* tag, const Params& p, const ShapeFeatures& f) {
  std::printf(
      "%s a %.4f b %.4f wd %.4f ws %.4f h %.4f | phi %.4f Cc %.4f Dns %.4f CSF %.4f "
      "Am %.3f | misfit %.3f\n",
      tag, p[0], p[1], p[2], p[3], p[4], f.sphericity, f.circularity, f.dns, f.csf,
      f.max_projected_area, misfit(f));
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string out = argc > 1 ? argv[1] : "C_search.json";
  Params start = {0.99, 0.80, 1.0, 1.0, 0.0};
  if (argc > 6)
    for (int i = 0; i < kParams; ++i) start[i] = std::atof(argv[2 + i]);

  ShapeFeatureOptions cheap;
  cheap.mesh_cells = 48;
  cheap.coarse_directions = 40;
  cheap.coarse_grid = 24;
  cheap.fine_grid = 56;
  cheap.starts = 1;
  auto cost = [&](const Params& p) {
    if (!admissible(p)) return 1e9;
    const ShapeFeatures f = features(p, cheap);
    print("  eval", p, f);
    return misfit(f);
  };

  // Nelder–Mead (standard coefficients) on the 5 parameters.
  const Params step = {0.08, 0.08, 0.3, 0.2, 0.15};
  std::vector<Params> simplex(kParams + 1, start);
  for (int i = 0; i < kParams; ++i) simplex[i + 1][i] += step[i];
  std::vector<double> value(kParams + 1);
  for (int i = 0; i <= kParams; ++i) value[i] = cost(simplex[i]);
  auto combine = [](const Params& c, const Params& x, double t) {
    Params r;
    for (int i = 0; i < kParams; ++i) r[i] = c[i] + t * (x[i] - c[i]);
    return r;
  };
  for (int iteration = 0; iteration < 60; ++iteration) {
    std::vector<int> order(kParams + 1);
    for (int i = 0; i <= kParams; ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](int l, int r) { return value[l] < value[r]; });
    std::vector<Params> s2;
    std::vector<double> v2;
    for (int i : order) s2.push_back(simplex[i]), v2.push_back(value[i]);
    simplex = s2;
    value = v2;
    std::printf("iteration %d best %.4f worst %.4f\n", iteration, value[0], value[kParams]);
    if (value[kParams] - value[0] < 1e-3) break;
    Params centroid{};
    for (int i = 0; i < kParams; ++i)
      for (int j = 0; j < kParams; ++j) centroid[j] += simplex[i][j] / kParams;
    const Params reflected = combine(centroid, simplex[kParams], -1.0);
    const double fr = cost(reflected);
    if (fr < value[0]) {
      const Params expanded = combine(centroid, simplex[kParams], -2.0);
      const double fe = cost(expanded);
      simplex[kParams] = fe < fr ? expanded : reflected;
      value[kParams] = std::min(fe, fr);
    } else if (fr < value[kParams - 1]) {
      simplex[kParams] = reflected;
      value[kParams] = fr;
    } else {
      const Params contracted = combine(centroid, simplex[kParams], 0.5);
      const double fc = cost(contracted);
      if (fc < value[kParams]) {
        simplex[kParams] = contracted;
        value[kParams] = fc;
      } else {
        for (int i = 1; i <= kParams; ++i) {
          simplex[i] = combine(simplex[0], simplex[i], 0.5);
          value[i] = cost(simplex[i]);
        }
      }
    }
  }
  const Params best = simplex[0];
  const ShapeFeatures f = features(best, ShapeFeatureOptions{});
  print("best (default settings)", best, f);

  rwmi::ShapeFile file;
  file.name = "C";
  char text[400];
  std::snprintf(text, sizeof text,
                "Particle C: 4 control points on a rectangle (half sides %.4f and %.4f sqrt(k1); "
                "diagonal-pair weight ratio %.4f, x>0 side factor %.4f, out-of-plane offset "
                "+-%.4f sqrt(k1) before scaling); scaled to the volume of a sphere of radius 5.",
                best[0], best[1], best[2], best[3], best[4]);
  file.description = text;
  file.source = "Nelder-Mead fit to paper Table 1 (tests/unit/imaging/tools/search_particle_c.cpp)";
  file.shape = family_member(best);
  rwmi::write_shape_file(out, file);
  std::printf("wrote %s\n", out.c_str());
  return 0;
}
