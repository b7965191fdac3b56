#pragma once
// What a snapshot shows: the scene's `output.render` section (docs/vis.md lists every key with its
// default and range). Plain data parsed with the scene; vis/ reads it, the solver renders nothing.
#include <nlohmann/json.hpp>

#include <array>
#include <string>
#include <vector>

namespace rwmi {

enum class Colormap { kViridis, kCoolWarm, kRainbow, kGrey };
Colormap parse_colormap(const std::string& name, const std::string& key);  // throws InputError
const char* colormap_name(Colormap map);

struct IsosurfaceSettings {
  bool enabled = true;
  std::vector<double> levels{0.1, 0.3, 0.6};  // concentration levels
  bool relative = true;  // true: levels are fractions of the frame's maximum concentration
  Colormap colormap = Colormap::kViridis;
  double opacity = 0.5;  // (0, 1]
};

enum class SliceField { kNone, kConcentration, kVelocityMagnitude };

struct SliceSettings {
  SliceField field = SliceField::kNone;
  int axis = 2;           // 0 = x, 1 = y, 2 = z: the slice is normal to this axis
  double position = 0.5;  // fraction of the domain length along `axis`, [0, 1]
  Colormap colormap = Colormap::kCoolWarm;
};

enum class CameraPreset { kFront, kSide, kTop, kIso, kExplicit };

struct CameraSettings {
  CameraPreset preset = CameraPreset::kIso;
  // Used when preset == kExplicit (metres, world frame).
  std::array<double, 3> position{0, 0, 0}, focal_point{0, 0, 0}, view_up{0, 0, 1};
  double zoom = 1.0;  // > 1 moves closer (applies to presets and explicit cameras)
};

enum class ParticleStyle { kSurface, kWireframe };

struct RenderSettings {
  bool enabled = true;
  long every = 100;               // render on steps that are multiples of this (>= 1)
  int width = 800, height = 600;  // pixels, [16, 8192]
  IsosurfaceSettings isosurface;
  bool bodies = true;  // metaball body surfaces (key "particles")
  ParticleStyle particle_style = ParticleStyle::kSurface;
  std::array<double, 3> particle_color{0.85, 0.85, 0.85};
  long solute_points = 20000;  // at most this many solute particles drawn (0: none)
  double point_size = 2.0;     // pixels
  std::array<double, 3> point_color{1.0, 0.55, 0.1};
  bool outline = true;  // domain box
  SliceSettings slice;
  bool scalar_bar = true;
  bool time_label = true;
  CameraSettings camera;
  std::array<double, 3> background{0.1, 0.1, 0.14};  // RGB in [0, 1]
  bool movie = true;  // encode the snapshots into a movie at the end of a run
  double fps = 10.0;  // movie frames per second, (0, 240]
};

// Parses an `output.render` object; `path` is its JSON path for error messages. Missing keys
// keep their defaults; unknown keys, wrong types and out-of-range values throw
// rwmi::InputError naming the key, the value and the valid range.
RenderSettings parse_render_settings(const nlohmann::json& object,
                                     const std::string& path = "output.render");

// The settings as JSON (same schema; parse_render_settings(to_json(s)) == s).
nlohmann::json to_json(const RenderSettings& settings);

}  // namespace rwmi
