#include "solver/scene/scene_output.hpp"

#include <cstdio>

#include "solver/common/parallel.hpp"

namespace rwmi::scene {

namespace fs = std::filesystem;

namespace {

int digits(long long n) {
  int d = 1;
  while (n >= 10) {
    n /= 10;
    ++d;
  }
  return d;
}

}  // namespace

std::string SceneOutput::series_file(const std::string& series, long long step, int width,
                                     const std::string& extension) {
  char number[32];
  std::snprintf(number, sizeof number, "%0*lld", width, step);
  return series + "_" + number + "." + extension;
}

SceneOutput::SceneOutput(const Scene& scene, fs::path dir, const NodeGrid& grid,
                         const VelocitySampler& sampler)
    : write_concentration_(scene.output.write_concentration),
      write_velocity_(scene.output.write_velocity),
      write_density_(scene.output.write_density),
      write_solid_(scene.output.write_solid),
      write_particles_(scene.output.solute_cloud_enabled),
      subsample_(scene.output.solute_cloud_subsample),
      width_(std::max(6, digits(scene.numerics.steps))),
      dir_(std::move(dir)),
      fields_pvd_(dir_ / "fields.pvd"),
      particles_pvd_(dir_ / "solute.pvd") {
  lbm_ = scene.fluid.model == FlowModel::kLbm;
  write_fields_ = write_concentration_ || write_velocity_ || write_density_ || write_solid_;
  fs::create_directories(dir_);
  geometry_.lo = grid.lo;
  geometry_.dx = grid.dx;
  geometry_.cells = {grid.n[0], grid.n[1], grid.n[2]};
  if (write_velocity_ && !lbm_) {
    const auto nodes = static_cast<index_t>(grid.node_count());
    ux_.resize(nodes);
    uy_.resize(nodes);
    uz_.resize(nodes);
    for_each_cell(nodes, [&](index_t n) {
      const int i = static_cast<int>(n % grid.n[0]);
      const int j = static_cast<int>((n / grid.n[0]) % grid.n[1]);
      const int k = static_cast<int>(n / (static_cast<index_t>(grid.n[0]) * grid.n[1]));
      const Vec3 u = velocity_at(sampler, grid.node_position(i, j, k));
      ux_[n] = u.x();
      uy_[n] = u.y();
      uz_[n] = u.z();
    });
  }
}

void SceneOutput::save_state(StateWriter& out) const {
  fields_pvd_.save_state(out);
  particles_pvd_.save_state(out);
  out.put<std::int64_t>(files_written_);
}

void SceneOutput::restore_state(StateReader& in) {
  fields_pvd_.restore_state(in);
  particles_pvd_.restore_state(in);
  files_written_ = in.get<std::int64_t>();
}

void SceneOutput::write(long long step, double time_s, const SoluteParticles& particles,
                        const std::vector<double>& concentration, const FluidFields& fluid) {
  if (write_fields_) {
    std::vector<io::NodeField> fields;
    if (write_concentration_)
      fields.push_back(io::NodeField::scalar("concentration", "kg/m^3", concentration));
    if (write_density_ && fluid.density)
      fields.push_back(io::NodeField::scalar("density", "kg/m^3", *fluid.density));
    if (write_velocity_ && lbm_ && fluid.velocity)
      fields.push_back(io::NodeField::vector3("velocity", "m/s", (*fluid.velocity)[0],
                                              (*fluid.velocity)[1], (*fluid.velocity)[2]));
    else if (write_velocity_ && !lbm_)
      fields.push_back(io::NodeField::vector3("velocity", "m/s", ux_, uy_, uz_));
    if (write_solid_ && fluid.solid)
      fields.push_back(io::NodeField::scalar("solid", "1", *fluid.solid));
    const std::string name = series_file("fields", step, width_, "vti");
    io::write_vti(dir_ / name, geometry_, fields, time_s);
    fields_pvd_.add(time_s, name);
    files_written_ += 2;
  }
  if (write_particles_) {
    const io::ParticleCloudView view{static_cast<io::index_t>(particles.size()), particles.x.data(),
                                     particles.y.data(), particles.z.data(), particles.id.data()};
    const std::string name = series_file("solute", step, width_, "vtp");
    if (subsample_ > 0 && subsample_ < view.count) {
      const auto chosen = io::select_subsample(particles.id.data(), view.count, subsample_);
      io::write_particle_cloud_vtp(dir_ / name, view, &chosen, time_s);
    } else {
      io::write_particle_cloud_vtp(dir_ / name, view, nullptr, time_s);
    }
    particles_pvd_.add(time_s, name);
    files_written_ += 2;
  }
}

}  // namespace rwmi::scene
