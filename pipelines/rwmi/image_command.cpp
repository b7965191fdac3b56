// rwmi image MESH --points N --out shape.json: Metaball-Imaging of a closed surface mesh
// (STL, PLY, OBJ, VTP). Prints the fit: mean and max surface distance relative to the
// volume-equivalent diameter, and the volume error.
#include <vtkPolyData.h>

#include <cstdio>
#include <memory>
#include <string>

#include "pipelines/rwmi/commands.hpp"
#include "solver/imaging/mesh_io.hpp"
#include "solver/imaging/metaball_imaging.hpp"
#include "solver/shape/mass_properties.hpp"
#include "solver/shape/shape_file.hpp"
#include "solver/shape/surface_mesh.hpp"

namespace rwmi {
namespace {

struct ImageArguments {
  std::string mesh, out, write_mesh, surface;
  int points = 40;
  int samples = 3000;
  long decimate = 0;
  double radius = 0.0;
  std::string name, description;
};

// The command line that reproduces the shape file (recorded as its `source`).
std::string image_source(const ImageArguments& a) {
  char radius[32];
  std::snprintf(radius, sizeof radius, "%.10g", a.radius);
  std::string s = "rwmi image " + a.mesh + " --points " + std::to_string(a.points);
  if (a.samples != 3000) s += " --samples " + std::to_string(a.samples);
  if (a.decimate > 0) s += " --decimate " + std::to_string(a.decimate);
  if (a.radius > 0.0) s += std::string(" --radius ") + radius;
  return s;
}

void write_imaged_shape(const ImageArguments& a, const ImagingResult& r) {
  ShapeFile f;
  f.name = a.name;
  f.description = a.description;
  f.source = image_source(a);
  f.length_unit = "mesh";
  f.shape = r.shape;
  if (a.radius > 0.0) {  // principal frame (as rigid bodies want it), then the volume
    f.shape = scaled_to_equivalent_radius(to_principal_frame(r.shape).shape, a.radius);
    f.length_unit = "lattice";
  }
  write_shape_file(a.out, f);
}

}  // namespace

void register_image_command(CLI::App& app, CommandStatus& status) {
  auto args = std::make_shared<ImageArguments>();
  CLI::App* cmd = app.add_subcommand("image", "Metaball-Imaging: fit a metaball to a closed mesh");
  cmd->add_option("mesh", args->mesh, "surface mesh (.stl, .ply, .obj, .vtp)")->required();
  cmd->add_option("--points", args->points, "number of control points (1-400)")
      ->check(CLI::Range(1, 400));
  cmd->add_option("--samples", args->samples, "surface samples used by the fit (1-1000000)")
      ->check(CLI::Range(1, kMaxSurfaceSamples));
  cmd->add_option("--out", args->out, "write the metaball shape file (JSON)");
  cmd->add_option("--name", args->name, "name stored in the shape file");
  cmd->add_option("--description", args->description, "description stored in the shape file");
  cmd->add_option("--radius", args->radius,
                  "write the shape in its principal frame, scaled to the volume of a sphere of "
                  "this radius (length unit \"lattice\"); default: the mesh frame and units")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--decimate", args->decimate, "decimate the repaired mesh to ~N triangles");
  cmd->add_option("--write-mesh", args->write_mesh,
                  "write the repaired input mesh (.ply/.stl/.vtp)");
  cmd->add_option("--surface", args->surface, "write the fitted metaball surface (.vtp)");
  cmd->callback([args, &status]() {
    run_reporting_errors(status, [&]() {
      const auto raw = read_surface_mesh(args->mesh);
      MeshRepair repair;
      const auto mesh = repair_surface_mesh(raw, &repair, 0.0, args->decimate);
      std::printf("mesh %s: %lld triangles; %ld open edges%s\n", args->mesh.c_str(),
                  static_cast<long long>(mesh->GetNumberOfPolys()), repair.boundary_edges_before,
                  repair.holes_filled ? " closed by vtkFillHolesFilter" : "");
      if (repair.boundary_edges_after > 0)
        std::printf("warning: %ld open edges remain; the volume is approximate\n",
                    repair.boundary_edges_after);
      if (!args->write_mesh.empty()) write_surface_mesh(args->write_mesh, mesh);
      ImagingOptions opt;
      opt.control_points = args->points;
      opt.surface_samples = args->samples;
      const ImagingResult r = metaball_imaging(mesh, opt);
      std::printf("control points          %zu\n", r.shape.size());
      std::printf("equivalent diameter     %.6g\n", r.equivalent_diameter);
      std::printf("mean surface distance   %.4f %% of D_eq\n", 100.0 * r.mean_distance);
      std::printf("max surface distance    %.4f %% of D_eq\n", 100.0 * r.max_distance);
      std::printf("volume error            %.4f %%  (mesh %.6g, metaball %.6g)\n",
                  100.0 * r.volume_error(), r.mesh_volume, r.shape_volume);
      if (!args->out.empty()) write_imaged_shape(*args, r);
      if (!args->surface.empty()) write_surface_mesh(args->surface, metaball_surface_mesh(r.shape));
      return 0;
    });
  });
}

}  // namespace rwmi
