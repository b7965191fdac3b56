#include "solver/scene/observer.hpp"

#include "solver/scene/simulation.hpp"

namespace rwmi::scene {

StepView::StepView(Simulation& simulation, const std::vector<ShapeMesh>& shape_meshes)
    : simulation_(&simulation), scene_(&simulation.scene()), meshes_(shape_meshes) {}

StepView::StepView(const Scene& scene, const GatheredStep& gathered,
                   const std::vector<ShapeMesh>& shape_meshes)
    : scene_(&scene), gathered_(&gathered), meshes_(shape_meshes) {}

long long StepView::step() const {
  return gathered_ ? gathered_->step : simulation_->step();
}

double StepView::time() const {
  return gathered_ ? gathered_->time : simulation_->time();
}

const Scene& StepView::scene() const {
  return *scene_;
}

const NodeGrid& StepView::grid() const {
  return gathered_ ? gathered_->grid : simulation_->grid();
}

const SoluteParticles& StepView::solutes() const {
  return gathered_ ? gathered_->solutes : simulation_->solutes();
}

const std::vector<double>& StepView::concentration() const {
  return gathered_ ? gathered_->concentration : simulation_->concentration();
}

FluidFields StepView::fluid() const {
  if (!gathered_) return simulation_->fluid_fields();
  if (gathered_->density.empty()) return {};
  return {&gathered_->density, &gathered_->velocity,
          gathered_->solid.empty() ? nullptr : &gathered_->solid};
}

const dem::DemSystem* StepView::dem() const {
  const Simulation* sim = gathered_ ? gathered_->bodies : simulation_;
  return sim ? sim->dem() : nullptr;
}

std::size_t StepView::body_count() const {
  return dem() ? dem()->bodies().size() : 0;
}

int StepView::body_shape(std::size_t body) const {
  return dem()->bodies().shape[body];
}

Pose StepView::body_shape_pose(std::size_t body) const {
  return dem()->shape_frame_pose(body);
}

Vec3 StepView::body_velocity(std::size_t body) const {
  return dem()->bodies().velocity[body];
}

double StepView::body_volume(std::size_t body) const {
  return dem()->bodies().volume[body];
}

double StepView::fluid_mass_change() const {
  return gathered_ ? gathered_->fluid_mass_change : fluid_mass_change_kg(*simulation_);
}

double fluid_mass_change_kg(const Simulation& sim) {
  if (!sim.fluid_bodies()) return 0.0;
  const FluidBodyTotals t = sim.fluid_body_totals();
  const double dx = sim.scene().domain.dx;
  // The lattice mass is in units of the reference density times a node's volume.
  return (t.fluid_mass_end - t.fluid_mass_start) * sim.scene().fluid.density * dx * dx * dx;
}

}  // namespace rwmi::scene
