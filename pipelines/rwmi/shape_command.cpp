// rwmi shape SHAPE.json [--json] [--radius R]: shape features of a metaball particle
// (paper Table 1): sphericity, circularity, D_n/D_s, Corey shape factor, max projected area.
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "pipelines/rwmi/commands.hpp"
#include "solver/imaging/shape_features.hpp"
#include "solver/shape/mass_properties.hpp"
#include "solver/shape/shape_file.hpp"

namespace rwmi {

void register_shape_command(CLI::App& app, CommandStatus& status) {
  struct Args {
    std::string path;
    bool json = false;
    double radius = 0.0;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("shape", "Shape features of a metaball shape file (Table 1)");
  cmd->add_option("shape", args->path, "metaball shape file (JSON)")->required();
  cmd->add_flag("--json", args->json, "machine-readable output");
  cmd->add_option("--radius", args->radius,
                  "first scale the shape to the volume of a sphere of this radius");
  cmd->callback([args, &status]() {
    run_reporting_errors(status, [&]() {
      const ShapeFile file = read_shape_file(args->path);
      Metaball shape = file.shape;
      if (args->radius != 0.0) shape = scaled_to_equivalent_radius(shape, args->radius);
      const ShapeFeatures f = compute_shape_features(shape);
      if (args->json) {
        nlohmann::json j = {
            {"sphericity", f.sphericity},
            {"circularity", f.circularity},
            {"dns", f.dns},
            {"csf", f.csf},
            {"max_projected_area", f.max_projected_area},
            {"volume", f.volume},
            {"surface_area", f.surface_area},
            {"projected_perimeter", f.projected_perimeter},
            {"nominal_diameter", f.nominal_diameter},
            {"surface_equivalent_diameter", f.surface_equivalent_diameter},
            {"axis_lengths", {f.axis_lengths[0], f.axis_lengths[1], f.axis_lengths[2]}}};
        std::printf("%s\n", j.dump(2).c_str());
      } else {
        std::printf("shape %s (%zu control points, length unit %s)\n", args->path.c_str(),
                    shape.size(), file.length_unit.c_str());
        std::printf("  volume V                 %.6g\n", f.volume);
        std::printf("  surface area A           %.6g\n", f.surface_area);
        std::printf("  sphericity phi           %.4f\n", f.sphericity);
        std::printf("  circularity C_c          %.4f\n", f.circularity);
        std::printf("  D_ns = D_n/D_s           %.4f   (D_n %.5g, D_s %.5g)\n", f.dns,
                    f.nominal_diameter, f.surface_equivalent_diameter);
        std::printf("  Corey shape factor CSF   %.4f   (L_s %.5g, L_i %.5g, L_l %.5g)\n", f.csf,
                    f.axis_lengths[0], f.axis_lengths[1], f.axis_lengths[2]);
        std::printf("  max projected area A_m   %.5g   (perimeter %.5g)\n", f.max_projected_area,
                    f.projected_perimeter);
      }
      return 0;
    });
  });
}

}  // namespace rwmi
