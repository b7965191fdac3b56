#include "solver/scene/dispersion_observer.hpp"

#include <cmath>
#include <string>
#include <vector>

#include "solver/scene/dispersion_files.hpp"

namespace rwmi::scene {

namespace fs = std::filesystem;

namespace {

// Mean of u . d over the nodes the bodies do not cover (all nodes without a solid map).
double mean_fluid_velocity(const FluidFields& fluid, const Vec3& d) {
  if (!fluid.velocity) return 0.0;
  const auto& u = *fluid.velocity;
  const std::size_t n = u[0].size();
  double sum = 0.0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (fluid.solid && (*fluid.solid)[i] >= 0) continue;
    sum += u[0][i] * d.x() + u[1][i] * d.y() + u[2][i] * d.z();
    ++count;
  }
  return count ? sum / static_cast<double>(count) : 0.0;
}

}  // namespace

std::vector<double> solute_mass_per_layer(const StepView& view) {
  const NodeGrid& g = view.grid();
  const int layers = g.n[2];
  std::vector<double> count(static_cast<std::size_t>(layers), 0.0);
  const SoluteParticles& s = view.solutes();
  const double inv_dx = 1.0 / g.dx;
  for (std::size_t p = 0; p < s.size(); ++p) {
    const double k = std::floor((s.z[p] - g.lo.z()) * inv_dx);
    if (!(k >= 0 && k < layers)) continue;  // only finite positions inside the domain count
    count[static_cast<std::size_t>(k)] += 1.0;
  }
  const double m = view.scene().solute.mass_per_particle;
  for (double& c : count) c *= m;
  return count;
}

DispersionSample sample_dispersion(const StepView& view, const Vec3& direction) {
  DispersionSample s;
  s.u_fluid = mean_fluid_velocity(view.fluid(), direction);
  double volume = 0.0, momentum = 0.0;
  for (std::size_t b = 0; b < view.body_count(); ++b) {
    volume += view.body_volume(b);
    momentum += view.body_volume(b) * view.body_velocity(b).dot(direction);
  }
  if (volume > 0) s.u_particle = momentum / volume;
  const Vec3 box = view.scene().domain.max - view.scene().domain.min;
  s.solid_fraction = volume / (box.x() * box.y() * box.z());
  s.solute_mass =
      static_cast<double>(view.solutes().size()) * view.scene().solute.mass_per_particle;
  s.fluid_mass_change = view.fluid_mass_change();
  return s;
}

DispersionObserver::DispersionObserver(const Scene& scene, const fs::path& dir)
    : scene_(scene),
      dir_(dir),
      schedule_(scene.numerics.steps, scene.numerics.dt, scene.output.dispersion.every_steps,
                scene.output.dispersion.every_time) {}

void DispersionObserver::start(const StepView& view) {
  (void)view;
  profile_ = std::make_unique<io::CsvSeries>(dir_ / kProfileFile, kProfileHeader);
  velocities_ = std::make_unique<io::CsvSeries>(dir_ / kDispersionFile, kDispersionHeader);
}

void DispersionObserver::save_state(StateWriter& out) const {
  profile_->save_state(out);
  velocities_->save_state(out);
}

void DispersionObserver::resume(const StepView& view, StateReader& in) {
  (void)view;
  profile_ = std::make_unique<io::CsvSeries>(dir_ / kProfileFile, in);
  velocities_ = std::make_unique<io::CsvSeries>(dir_ / kDispersionFile, in);
}

void DispersionObserver::observe(const StepView& view) {
  const std::string head = std::to_string(view.step()) + "," + io::csv_number(view.time()) + ",";
  const std::vector<double> mass = solute_mass_per_layer(view);
  const NodeGrid& g = view.grid();
  std::vector<std::string> rows;
  rows.reserve(mass.size());
  for (std::size_t k = 0; k < mass.size(); ++k) {
    const double z = g.lo.z() + (static_cast<double>(k) + 0.5) * g.dx;
    rows.push_back(head + io::csv_number(z) + "," + io::csv_number(mass[k]));
  }
  profile_->append(rows);
  const DispersionSample s = sample_dispersion(view, scene_.output.dispersion.direction);
  velocities_->append({head + io::csv_number(s.u_fluid) + "," + io::csv_number(s.u_particle) + "," +
                       io::csv_number(s.solid_fraction) + "," + io::csv_number(s.solute_mass) +
                       "," + io::csv_number(s.fluid_mass_change)});
}

std::unique_ptr<Observer> make_dispersion_observer(const Scene& scene, const fs::path& dir) {
  if (!scene.output.dispersion.enabled) return nullptr;
  return std::make_unique<DispersionObserver>(scene, dir);
}

}  // namespace rwmi::scene
