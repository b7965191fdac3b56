#pragma once
// The output of a run: on each scheduled step one .vti of node fields (concentration, and the
// velocity of the prescribed flow), one .vtp of the solute particles (optionally a fixed
// subsample), and a .pvd collection per series rewritten after every file. All files are
// written under temporary names and renamed (solver/io).
#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <vector>

#include "solver/io/pvd_collection.hpp"
#include "solver/io/vtk_writers.hpp"
#include "solver/rwm/node_grid.hpp"
#include "solver/rwm/solute_particles.hpp"
#include "solver/rwm/velocity_samplers.hpp"
#include "solver/scene/distribution.hpp"
#include "solver/scene/scene.hpp"

namespace rwmi::scene {

// The lattice Boltzmann fields of one output step (SI, owned by the solver).
struct FluidFields {
  const std::vector<double>* density = nullptr;                  // kg/m^3
  const std::array<std::vector<double>, 3>* velocity = nullptr;  // m/s
  // The solid map: the body id covering each node, -1 for fluid (lbm with particles; null
  // until the fluid-particle coupling provides it, then "solid" writes nothing).
  const std::vector<std::int32_t>* solid = nullptr;
};

class SceneOutput {
 public:
  // Creates the output folder. `sampler` gives the velocity written on the nodes.
  // With a `distribution` (a distributed run) `grid` is this rank's block: each rank writes its
  // piece of every file (the block's interior nodes, its own solute particles) and rank 0 the
  // .pvti / .pvtp that lists them, and the .pvd collections of those.
  SceneOutput(const Scene& scene, std::filesystem::path dir, const NodeGrid& grid,
              const VelocitySampler& sampler, const Distribution* distribution = nullptr);

  // Writes the files of one output step. `concentration` is used when concentration is written;
  // `fluid` (lbm scenes) gives the density and the velocity written instead of the prescribed one.
  void write(long long step, double time_s, const SoluteParticles& particles,
             const std::vector<double>& concentration, const FluidFields& fluid = {});

  const std::filesystem::path& dir() const { return dir_; }
  long long files_written() const { return files_written_; }
  int step_digits() const { return width_; }  // zero-padded step numbers in file names
  // Checkpoints: the .pvd lists and the file count (restore rewrites the .pvd files).
  void save_state(StateWriter& out) const;
  void restore_state(StateReader& in);
  static std::string series_file(const std::string& series, long long step, int width,
                                 const std::string& extension);

 private:
  void write_fields(const std::string& name, const std::vector<io::NodeField>& fields,
                    double time_s);
  void write_particles(const std::string& name, const SoluteParticles& particles, double time_s);
  // A distributed run: this rank's piece (`indices` of its particles; null: all), and rank 0
  // the .pvtp listing every rank's.
  void write_particle_pieces(const std::string& name, const io::ParticleCloudView& view,
                             const std::vector<io::index_t>* indices, double time_s);
  // A field of the block (with halos) as a compact copy of this rank's piece: its interior nodes
  // and the layer it shares with the next block up (filled from there).
  std::vector<double> piece(const std::vector<double>& block) const;
  std::vector<std::int32_t> piece(const std::vector<std::int32_t>& block) const;
  std::string piece_name(const std::string& file, int rank) const;

  bool write_fields_, write_concentration_, write_velocity_, write_density_, write_solid_;
  bool write_particles_;
  bool lbm_;
  const Distribution* distribution_ = nullptr;
  std::unique_ptr<HaloExchange> halo_;  // the pieces' shared layer (distributed runs)
  long long subsample_;
  int width_;
  std::filesystem::path dir_;
  io::GridGeometry geometry_;
  std::vector<double> ux_, uy_, uz_;  // the prescribed flow on the nodes
  io::PvdCollection fields_pvd_, particles_pvd_;
  long long files_written_ = 0;
};

}  // namespace rwmi::scene
