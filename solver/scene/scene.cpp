#include "solver/scene/scene.hpp"

#include <algorithm>
#include <cmath>

namespace rwmi::scene {

SoluteDomain DomainConfig::solute_domain() const {
  SoluteDomain d;
  d.lo = min;
  d.hi = max;
  d.faces = faces;
  return d;
}

double FluidConfig::max_speed(const DomainConfig& domain) const {
  switch (model) {
    case FlowModel::kZero:
      return 0.0;
    case FlowModel::kConstant:
      return velocity.norm();
    case FlowModel::kPoiseuille:
      return std::abs(max_velocity);
    case FlowModel::kShear:  // u = rate (s - centre): largest at the walls
      return std::abs(shear_rate) * 0.5 * (domain.max[wall_axis] - domain.min[wall_axis]);
    case FlowModel::kLbm:  // the largest velocity expected (given or estimated by the solver)
      return lbm.expected_lattice_velocity() * lbm.units.dx / lbm.units.dt;
  }
  return 0.0;
}

long long SoluteConfig::particle_count() const {
  long long total = 0;
  for (const auto& s : sources) total += s.count;
  return total;
}

const char* axis_name(int axis) {
  return axis == 0 ? "x" : axis == 1 ? "y" : "z";
}

const char* flow_model_name(FlowModel model) {
  switch (model) {
    case FlowModel::kZero:
      return "zero";
    case FlowModel::kConstant:
      return "constant";
    case FlowModel::kPoiseuille:
      return "poiseuille";
    case FlowModel::kShear:
      return "shear";
    case FlowModel::kLbm:
      return "lbm";
  }
  return "?";
}

const char* source_kind_name(SourceKind kind) {
  switch (kind) {
    case SourceKind::kPoint:
      return "point";
    case SourceKind::kBox:
      return "box";
    case SourceKind::kBand:
      return "band";
    case SourceKind::kSphere:
      return "sphere";
    case SourceKind::kFile:
      return "file";
  }
  return "?";
}

const char* binning_name(Binning binning) {
  return binning == Binning::kNearestNode ? "nearest" : "cic";
}

const char* concentration_volume_name(ConcentrationVolume volume) {
  return volume == ConcentrationVolume::kCell ? "cell" : "fluid";
}

}  // namespace rwmi::scene
