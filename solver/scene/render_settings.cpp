#include "solver/scene/render_settings.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <string>

#include "solver/common/error.hpp"

namespace rwmi {
namespace {

using nlohmann::json;

std::string key_of(const std::string& path, const std::string& key) {
  return path + "." + key;
}

void reject_unknown_keys(const json& object, const std::string& path,
                         std::initializer_list<const char*> known) {
  if (!object.is_object()) throw InputError(path, object.dump(), "a JSON object");
  std::string valid = "one of:";
  for (const char* k : known) valid += std::string(" ") + k;
  for (const auto& item : object.items()) {
    const bool found =
        std::any_of(known.begin(), known.end(), [&](const char* k) { return item.key() == k; });
    if (!found) throw InputError(key_of(path, item.key()), item.value().dump(), valid);
  }
}

void read_bool(const json& object, const std::string& path, const char* key, bool& out) {
  if (!object.contains(key)) return;
  const json& v = object.at(key);
  if (!v.is_boolean()) throw InputError(key_of(path, key), v.dump(), "true or false");
  out = v.get<bool>();
}

// Reads a number in [lo, hi] (lo_open: lo excluded).
void read_number(const json& object, const std::string& path, const char* key, double lo, double hi,
                 bool lo_open, double& out) {
  if (!object.contains(key)) return;
  const json& v = object.at(key);
  const std::string range = std::string("a number in ") + (lo_open ? "(" : "[") +
                            format_number(lo) + ", " + format_number(hi) + "]";
  if (!v.is_number()) throw InputError(key_of(path, key), v.dump(), range);
  const double x = v.get<double>();
  if (!std::isfinite(x) || x > hi || x < lo || (lo_open && x == lo))
    throw InputError(key_of(path, key), v.dump(), range);
  out = x;
}

void read_integer(const json& object, const std::string& path, const char* key, long lo, long hi,
                  long& out) {
  if (!object.contains(key)) return;
  const json& v = object.at(key);
  const std::string range =
      "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (!v.is_number_integer()) throw InputError(key_of(path, key), v.dump(), range);
  const long x = v.get<long>();
  if (x < lo || x > hi) throw InputError(key_of(path, key), v.dump(), range);
  out = x;
}

void read_vec3(const json& object, const std::string& path, const char* key, double lo, double hi,
               std::array<double, 3>& out) {
  if (!object.contains(key)) return;
  const json& v = object.at(key);
  const std::string range =
      "an array of 3 numbers in [" + format_number(lo) + ", " + format_number(hi) + "]";
  if (!v.is_array() || v.size() != 3) throw InputError(key_of(path, key), v.dump(), range);
  for (int i = 0; i < 3; ++i) {
    if (!v[i].is_number() || !std::isfinite(v[i].get<double>()) || v[i].get<double>() < lo ||
        v[i].get<double>() > hi)
      throw InputError(key_of(path, key), v.dump(), range);
    out[i] = v[i].get<double>();
  }
}

template <class Enum>
void read_choice(const json& object, const std::string& path, const char* key,
                 std::initializer_list<std::pair<const char*, Enum>> choices, Enum& out) {
  if (!object.contains(key)) return;
  const json& v = object.at(key);
  std::string valid = "one of:";
  for (const auto& c : choices) valid += std::string(" \"") + c.first + "\"";
  if (v.is_string())
    for (const auto& c : choices)
      if (v.get<std::string>() == c.first) {
        out = c.second;
        return;
      }
  throw InputError(key_of(path, key), v.dump(), valid);
}

void parse_isosurface(const json& object, const std::string& path, IsosurfaceSettings& iso) {
  reject_unknown_keys(object, path, {"enabled", "levels", "relative", "colormap", "opacity"});
  read_bool(object, path, "enabled", iso.enabled);
  read_bool(object, path, "relative", iso.relative);
  read_number(object, path, "opacity", 0.0, 1.0, true, iso.opacity);
  if (object.contains("colormap")) {
    const json& v = object.at("colormap");
    iso.colormap =
        parse_colormap(v.is_string() ? v.get<std::string>() : v.dump(), key_of(path, "colormap"));
  }
  if (object.contains("levels")) {
    const json& v = object.at("levels");
    const std::string range = "a non-empty array of at most 16 positive numbers";
    if (!v.is_array() || v.empty() || v.size() > 16)
      throw InputError(key_of(path, "levels"), v.dump(), range);
    iso.levels.clear();
    for (const json& level : v) {
      if (!level.is_number() || !(level.get<double>() > 0.0) || !std::isfinite(level.get<double>()))
        throw InputError(key_of(path, "levels"), v.dump(), range);
      iso.levels.push_back(level.get<double>());
    }
  }
  if (iso.relative)
    for (double level : iso.levels)
      if (level > 1.0)
        throw InputError(key_of(path, "levels"), object.value("levels", json()).dump(),
                         "fractions of the maximum in (0, 1] when \"relative\" is true");
}

void parse_slice(const json& object, const std::string& path, SliceSettings& slice) {
  reject_unknown_keys(object, path, {"field", "axis", "position", "colormap"});
  slice.field = SliceField::kConcentration;
  read_choice<SliceField>(object, path, "field",
                          {{"concentration", SliceField::kConcentration},
                           {"velocity_magnitude", SliceField::kVelocityMagnitude},
                           {"none", SliceField::kNone}},
                          slice.field);
  read_choice<int>(object, path, "axis", {{"x", 0}, {"y", 1}, {"z", 2}}, slice.axis);
  read_number(object, path, "position", 0.0, 1.0, false, slice.position);
  if (object.contains("colormap")) {
    const json& v = object.at("colormap");
    slice.colormap =
        parse_colormap(v.is_string() ? v.get<std::string>() : v.dump(), key_of(path, "colormap"));
  }
}

void parse_camera(const json& value, const std::string& path, CameraSettings& camera) {
  const std::initializer_list<std::pair<const char*, CameraPreset>> presets = {
      {"front", CameraPreset::kFront},
      {"side", CameraPreset::kSide},
      {"top", CameraPreset::kTop},
      {"iso", CameraPreset::kIso}};
  if (value.is_string()) {
    const json wrapper = {{"camera", value}};
    read_choice(wrapper, path.substr(0, path.rfind('.')), "camera", presets, camera.preset);
    return;
  }
  reject_unknown_keys(value, path, {"preset", "position", "focal_point", "view_up", "zoom"});
  read_choice(value, path, "preset", presets, camera.preset);
  read_number(value, path, "zoom", 0.0, 100.0, true, camera.zoom);
  const bool any = value.contains("position") || value.contains("focal_point");
  if (!any) return;
  if (value.contains("preset"))
    throw InputError(key_of(path, "preset"), value.at("preset").dump(),
                     "absent when \"position\"/\"focal_point\" give an explicit camera");
  if (!value.contains("position") || !value.contains("focal_point"))
    throw InputError(path, value.dump(), "both \"position\" and \"focal_point\" (metres)");
  const double big = 1e9;
  read_vec3(value, path, "position", -big, big, camera.position);
  read_vec3(value, path, "focal_point", -big, big, camera.focal_point);
  read_vec3(value, path, "view_up", -big, big, camera.view_up);
  const auto& p = camera.position;
  const auto& f = camera.focal_point;
  const auto& u = camera.view_up;
  if (p == f)
    throw InputError(key_of(path, "position"), value.at("position").dump(),
                     "a point different from \"focal_point\"");
  if (u[0] * u[0] + u[1] * u[1] + u[2] * u[2] == 0.0)
    throw InputError(key_of(path, "view_up"), value.at("view_up").dump(), "a non-zero vector");
  camera.preset = CameraPreset::kExplicit;
}

}  // namespace

Colormap parse_colormap(const std::string& name, const std::string& key) {
  for (Colormap map :
       {Colormap::kViridis, Colormap::kCoolWarm, Colormap::kRainbow, Colormap::kGrey})
    if (name == colormap_name(map)) return map;
  throw InputError(key, name, "one of: viridis coolwarm rainbow grey");
}

const char* colormap_name(Colormap map) {
  switch (map) {
    case Colormap::kViridis:
      return "viridis";
    case Colormap::kCoolWarm:
      return "coolwarm";
    case Colormap::kRainbow:
      return "rainbow";
    case Colormap::kGrey:
      return "grey";
  }
  return "viridis";
}

RenderSettings parse_render_settings(const json& object, const std::string& path) {
  RenderSettings s;
  reject_unknown_keys(
      object, path,
      {"enabled", "every", "size", "isosurface", "particles", "particle_style", "particle_color",
       "solute_points", "point_size", "point_color", "outline", "slice", "scalar_bar", "time_label",
       "camera", "background", "movie", "fps"});
  read_bool(object, path, "enabled", s.enabled);
  read_integer(object, path, "every", 1, 1000000000L, s.every);
  if (object.contains("size")) {
    const json& v = object.at("size");
    const std::string range = "[width, height] in pixels, integers in [16, 8192]";
    if (!v.is_array() || v.size() != 2 || !v[0].is_number_integer() || !v[1].is_number_integer())
      throw InputError(key_of(path, "size"), v.dump(), range);
    const long w = v[0].get<long>(), h = v[1].get<long>();
    if (w < 16 || w > 8192 || h < 16 || h > 8192)
      throw InputError(key_of(path, "size"), v.dump(), range);
    s.width = int(w);
    s.height = int(h);
  }
  if (object.contains("isosurface")) {
    const json& v = object.at("isosurface");
    if (v.is_boolean())
      s.isosurface.enabled = v.get<bool>();
    else
      parse_isosurface(v, key_of(path, "isosurface"), s.isosurface);
  }
  read_bool(object, path, "particles", s.bodies);
  read_choice<ParticleStyle>(
      object, path, "particle_style",
      {{"surface", ParticleStyle::kSurface}, {"wireframe", ParticleStyle::kWireframe}},
      s.particle_style);
  read_vec3(object, path, "particle_color", 0.0, 1.0, s.particle_color);
  read_integer(object, path, "solute_points", 0, 100000000L, s.solute_points);
  read_number(object, path, "point_size", 0.0, 64.0, true, s.point_size);
  read_vec3(object, path, "point_color", 0.0, 1.0, s.point_color);
  read_bool(object, path, "outline", s.outline);
  if (object.contains("slice")) {
    const json& v = object.at("slice");
    if (v.is_boolean())
      s.slice.field = v.get<bool>() ? SliceField::kConcentration : SliceField::kNone;
    else
      parse_slice(v, key_of(path, "slice"), s.slice);
  }
  read_bool(object, path, "scalar_bar", s.scalar_bar);
  read_bool(object, path, "time_label", s.time_label);
  if (object.contains("camera"))
    parse_camera(object.at("camera"), key_of(path, "camera"), s.camera);
  read_vec3(object, path, "background", 0.0, 1.0, s.background);
  read_bool(object, path, "movie", s.movie);
  read_number(object, path, "fps", 0.0, 240.0, true, s.fps);
  return s;
}

json to_json(const RenderSettings& s) {
  const char* axes[] = {"x", "y", "z"};
  const char* fields[] = {"none", "concentration", "velocity_magnitude"};
  const char* presets[] = {"front", "side", "top", "iso"};
  json camera = {{"zoom", s.camera.zoom}};
  if (s.camera.preset == CameraPreset::kExplicit) {
    camera["position"] = s.camera.position;
    camera["focal_point"] = s.camera.focal_point;
    camera["view_up"] = s.camera.view_up;
  } else {
    camera["preset"] = presets[int(s.camera.preset)];
  }
  return {{"enabled", s.enabled},
          {"every", s.every},
          {"size", {s.width, s.height}},
          {"isosurface",
           {{"enabled", s.isosurface.enabled},
            {"levels", s.isosurface.levels},
            {"relative", s.isosurface.relative},
            {"colormap", colormap_name(s.isosurface.colormap)},
            {"opacity", s.isosurface.opacity}}},
          {"particles", s.bodies},
          {"particle_style", s.particle_style == ParticleStyle::kSurface ? "surface" : "wireframe"},
          {"particle_color", s.particle_color},
          {"solute_points", s.solute_points},
          {"point_size", s.point_size},
          {"point_color", s.point_color},
          {"outline", s.outline},
          {"slice",
           {{"field", fields[int(s.slice.field)]},
            {"axis", axes[s.slice.axis]},
            {"position", s.slice.position},
            {"colormap", colormap_name(s.slice.colormap)}}},
          {"scalar_bar", s.scalar_bar},
          {"time_label", s.time_label},
          {"camera", camera},
          {"background", s.background},
          {"movie", s.movie},
          {"fps", s.fps}};
}

}  // namespace rwmi
