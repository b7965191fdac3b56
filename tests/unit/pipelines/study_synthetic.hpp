#pragma once
// Synthetic realization folders for the dispersion-analysis tests, written as plain text in the
// formats the oscillator runs' observer writes (pipelines/study/realization_files.hpp):
//   profile_z.csv   step,time,z,mass
//   dispersion.csv  step,time,u_fluid,u_particle,solid_fraction,solute_mass,fluid_mass_change
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <string>
#include <vector>

#include "solver/common/rng.hpp"

namespace study_testing {

namespace fs = std::filesystem;

// mass[i][k]: solute mass in layer k at output i.
inline void write_profile_text(const fs::path& folder, const std::vector<double>& times,
                               const std::vector<double>& z,
                               const std::vector<std::vector<double>>& mass,
                               long step_stride = 10) {
  fs::create_directories(folder);
  std::ofstream out(folder / "profile_z.csv");
  out << std::setprecision(17) << "step,time,z,mass\n";
  for (std::size_t i = 0; i < times.size(); ++i)
    for (std::size_t k = 0; k < z.size(); ++k)
      out << long(i) * step_stride << ',' << times[i] << ',' << z[k] << ',' << mass[i][k] << '\n';
}

// Velocities and solid fraction as functions of time.
struct BedMotion {
  std::function<double(double)> u_fluid = [](double) { return 0.0; };
  std::function<double(double)> u_particle = [](double) { return 0.0; };
  std::function<double(double)> solid_fraction = [](double) { return 0.0; };
};

inline void write_dispersion_text(const fs::path& folder, const std::vector<double>& times,
                                  const BedMotion& bed, double solute_mass, long step_stride = 10) {
  fs::create_directories(folder);
  std::ofstream out(folder / "dispersion.csv");
  out << std::setprecision(17)
      << "step,time,u_fluid,u_particle,solid_fraction,solute_mass,fluid_mass_change\n";
  for (std::size_t i = 0; i < times.size(); ++i) {
    const double t = times[i];
    out << long(i) * step_stride << ',' << t << ',' << bed.u_fluid(t) << ',' << bed.u_particle(t)
        << ',' << bed.solid_fraction(t) << ',' << solute_mass << ",0\n";
  }
}

// Layer centres (k + 1/2) h, k = 0..layers-1.
inline std::vector<double> layer_centres(int layers, double h) {
  std::vector<double> z;
  for (int k = 0; k < layers; ++k) z.push_back((k + 0.5) * h);
  return z;
}

// Mass in each layer of a Gaussian band (exact integral over the layer).
inline std::vector<double> gaussian_layers(const std::vector<double>& z, double h, double mass,
                                           double mean, double sigma) {
  std::vector<double> m;
  for (double zc : z)
    m.push_back(0.5 * mass *
                (std::erf((zc + 0.5 * h - mean) / (std::sqrt(2.0) * sigma)) -
                 std::erf((zc - 0.5 * h - mean) / (std::sqrt(2.0) * sigma))));
  return m;
}

// A 1-D random walk along z with diffusion coefficient D and no bodies: `particles` solute
// particles start uniformly in the middle layer [z_c − h/2, z_c + h/2] (a band one layer thick,
// as the paper's) and take one exact Brownian increment sqrt(2 D dt) N(0, 1) per output
// interval; the normals come from the counter RNG keyed by (seed, particle, output).
struct RandomWalkCase {
  double diffusion = 1e-6;  // [m^2/s]
  double layer = 1e-3;      // [m]
  int layers = 160;
  int particles = 5000;
  int outputs = 40;        // output intervals (outputs + 1 rows per layer)
  double interval = 1.25;  // [s]
  double particle_mass = 1e-9;
  std::vector<double> times() const {
    std::vector<double> t;
    for (int i = 0; i <= outputs; ++i) t.push_back(i * interval);
    return t;
  }
};

inline void write_random_walk(const fs::path& folder, const RandomWalkCase& c, std::uint64_t seed) {
  const std::vector<double> z = layer_centres(c.layers, c.layer);
  std::vector<std::vector<double>> mass(c.outputs + 1, std::vector<double>(c.layers, 0.0));
  const double centre = z[c.layers / 2], step = std::sqrt(2.0 * c.diffusion * c.interval);
  for (int p = 0; p < c.particles; ++p) {
    double x = centre + c.layer * (rwmi::unit_closed_open(rwmi::philox_words(seed, p, 0)[0]) - 0.5);
    for (int i = 0; i <= c.outputs; ++i) {
      if (i > 0) x += step * rwmi::counter_normals3(seed, p, i)[0];
      const int k = int(std::floor(x / c.layer));
      if (k >= 0 && k < c.layers) mass[i][k] += c.particle_mass;
    }
  }
  write_profile_text(folder, c.times(), z, mass);
  write_dispersion_text(folder, c.times(), BedMotion{}, c.particles * c.particle_mass);
}

}  // namespace study_testing
