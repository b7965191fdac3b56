#include "solver/scene/scene_output.hpp"

#include <cstdio>

#include "solver/common/parallel.hpp"
#include "solver/io/parallel_vtk.hpp"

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

// The layers a piece shares with the next block up (not across a periodic seam: the whole
// extent ends at the last node).
std::array<int, 3> piece_overlap(const BlockLayout& l) {
  std::array<int, 3> o{};
  for (int a = 0; a < 3; ++a) o[a] = l.coords[a] + 1 < l.blocks[a] ? 1 : 0;
  return o;
}

// The piece of a block field: its halo's first layer filled from the neighbours, then the
// interior and the shared layer copied out.
template <class T>
std::vector<T> piece_of(std::vector<T> block, const BlockLayout& l, HaloExchange& halo) {
  halo.exchange(SoaField{block.data(), static_cast<std::int64_t>(block.size()), 1,
                         static_cast<int>(sizeof(T))},
                1);
  return interior_box(block, l, piece_overlap(l));
}

}  // namespace

std::string SceneOutput::series_file(const std::string& series, long long step, int width,
                                     const std::string& extension) {
  char number[32];
  std::snprintf(number, sizeof number, "%0*lld", width, step);
  return series + "_" + number + "." + extension;
}

SceneOutput::SceneOutput(const Scene& scene, fs::path dir, const NodeGrid& grid,
                         const VelocitySampler& sampler, const Distribution* distribution)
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
  distribution_ = distribution;
  if (distribution_)
    halo_ = std::make_unique<HaloExchange>(*distribution_->comm, distribution_->layout);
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
  // On a distributed run rank 0 owns the .pvd files (the others' lists are empty).
  const bool owner = !distribution_ || distribution_->layout.rank == 0;
  fields_pvd_.restore_state(in, owner);
  particles_pvd_.restore_state(in, owner);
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
    write_fields(series_file("fields", step, width_, distribution_ ? "pvti" : "vti"), fields,
                 time_s);
  }
  if (write_particles_)
    write_particles(series_file("solute", step, width_, distribution_ ? "pvtp" : "vtp"), particles,
                    time_s);
}

std::string SceneOutput::piece_name(const std::string& file, int rank) const {
  const std::string stem = file.substr(0, file.rfind('.'));
  const std::string extension = file.substr(file.rfind('.') + 2);  // pvti -> vti
  char number[16];
  std::snprintf(number, sizeof number, "%04d", rank);
  return stem + "_p" + number + "." + extension;
}

void SceneOutput::write_fields(const std::string& name, const std::vector<io::NodeField>& fields,
                               double time_s) {
  if (!distribution_) {
    io::write_vti(dir_ / name, geometry_, fields, time_s);
    fields_pvd_.add(time_s, name);
    files_written_ += 2;
    return;
  }
  // This rank's piece: the interior of its block and, towards a higher block, the first layer
  // of that block (VTK's pieces share their boundary points; without it the cells between two
  // pieces are missing), at its place in the whole grid.
  const BlockLayout& l = distribution_->layout;
  std::vector<std::vector<double>> columns;
  std::vector<std::vector<std::int32_t>> int_columns;
  std::vector<io::NodeField> fields_of_piece;
  for (const io::NodeField& f : fields) {
    io::NodeField p{f.name, f.unit, {}, {}, {}};
    const auto nodes = static_cast<std::size_t>(geometry_.node_count());
    for (const double* c : f.columns)
      p.columns.push_back(columns.emplace_back(piece(std::vector<double>(c, c + nodes))).data());
    for (const float* c : f.float_columns)
      p.columns.push_back(columns.emplace_back(piece(std::vector<double>(c, c + nodes))).data());
    for (const std::int32_t* c : f.int_columns)
      p.int_columns.push_back(
          int_columns.emplace_back(piece(std::vector<std::int32_t>(c, c + nodes))).data());
    fields_of_piece.push_back(std::move(p));
  }
  io::GridGeometry g = geometry_;
  const std::array<int, 3> shared = piece_overlap(l);
  for (int a = 0; a < 3; ++a) {
    g.cells[a] = l.count[a] + shared[a];
    g.first[a] = l.first[a];
  }
  io::write_vti(dir_ / piece_name(name, l.rank), g, fields_of_piece, time_s);
  distribution_->comm->barrier();  // every piece is on disk before the list names it
  ++files_written_;
  if (l.rank != 0) return;
  std::vector<io::ImagePiece> pieces;
  for (int r = 0; r < l.rank_count(); ++r) {
    const BlockLayout b = make_block_layout(l.cells, distribution_->whole.periodic, l.blocks, r);
    const std::array<int, 3> o = piece_overlap(b);
    pieces.push_back({{b.first[0], b.first[1], b.first[2]},
                      {b.count[0] + o[0], b.count[1] + o[1], b.count[2] + o[2]},
                      piece_name(name, r)});
  }
  io::GridGeometry whole = geometry_;
  whole.cells = {l.cells[0], l.cells[1], l.cells[2]};
  io::write_pvti(dir_ / name, whole, pieces, io::describe_node_fields(fields_of_piece));
  fields_pvd_.add(time_s, name);
  files_written_ += 2;
}

void SceneOutput::write_particles(const std::string& name, const SoluteParticles& particles,
                                  double time_s) {
  const io::ParticleCloudView view{static_cast<io::index_t>(particles.size()), particles.x.data(),
                                   particles.y.data(), particles.z.data(), particles.id.data()};
  if (distribution_) {  // a subsample is chosen among all ranks' particles
    const auto chosen =
        subsample_ > 0 ? select_subsample_over_ranks(particles, subsample_, *distribution_->comm)
                       : std::vector<io::index_t>{};
    write_particle_pieces(name, view, subsample_ > 0 ? &chosen : nullptr, time_s);
    return;
  }
  const bool subsampled = subsample_ > 0 && subsample_ < view.count;
  const auto chosen = subsampled ? io::select_subsample(particles.id.data(), view.count, subsample_)
                                 : std::vector<io::index_t>{};
  io::write_particle_cloud_vtp(dir_ / name, view, subsampled ? &chosen : nullptr, time_s);
  particles_pvd_.add(time_s, name);
  files_written_ += 2;
}

void SceneOutput::write_particle_pieces(const std::string& name, const io::ParticleCloudView& view,
                                        const std::vector<io::index_t>* indices, double time_s) {
  const int rank = distribution_->layout.rank, ranks = distribution_->comm->size();
  io::write_particle_cloud_vtp(dir_ / piece_name(name, rank), view, indices, time_s);
  distribution_->comm->barrier();
  ++files_written_;
  if (rank != 0) return;
  std::vector<std::string> pieces;
  for (int r = 0; r < ranks; ++r) pieces.push_back(piece_name(name, r));
  io::write_particle_pvtp(dir_ / name, pieces);
  particles_pvd_.add(time_s, name);
  files_written_ += 2;
}

std::vector<double> SceneOutput::piece(const std::vector<double>& block) const {
  return piece_of(block, distribution_->layout, *halo_);
}

std::vector<std::int32_t> SceneOutput::piece(const std::vector<std::int32_t>& block) const {
  return piece_of(block, distribution_->layout, *halo_);
}

}  // namespace rwmi::scene
