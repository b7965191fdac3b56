#pragma once
// Metaball shape files (JSON, format documented in docs/shapes.md):
//   { "format": "rwmi-metaball", "version": 1, "name": "A", "description": "...",
//     "source": "...", "length_unit": "lattice",
//     "points": [[x, y, z], ...], "weights": [k, ...] }
// Only "points" and "weights" are required; unknown keys are errors (InputError names the
// JSON path). Weights have units length² (f = Σ k/|x − x_i|² is dimensionless).
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "solver/shape/metaball.hpp"

namespace rwmi {

struct ShapeFile {
  std::string name;
  std::string description;
  std::string source;
  std::string length_unit = "lattice";
  Metaball shape;
};

// `key` prefixes error messages (e.g. "particles[0].shape" when embedded in a scene).
ShapeFile parse_shape_json(const nlohmann::json& j, const std::string& key = "shape");
nlohmann::json shape_to_json(const ShapeFile& file);
ShapeFile read_shape_file(const std::string& path);
void write_shape_file(const std::string& path, const ShapeFile& file);

}  // namespace rwmi
