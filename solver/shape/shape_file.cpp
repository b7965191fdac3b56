#include "solver/shape/shape_file.hpp"

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "solver/common/error.hpp"

namespace rwmi {
namespace {

double number_at(const nlohmann::json& j, const std::string& key) {
  if (!j.is_number()) throw InputError(key, j.dump(), "a number");
  return j.get<double>();
}

std::string string_at(const nlohmann::json& j, const std::string& key) {
  if (!j.is_string()) throw InputError(key, j.dump(), "a string");
  return j.get<std::string>();
}

}  // namespace

ShapeFile parse_shape_json(const nlohmann::json& j, const std::string& key) {
  if (!j.is_object()) throw InputError(key, j.dump().substr(0, 40), "a JSON object");
  static const std::set<std::string> known = {"format", "version",     "name",   "description",
                                              "source", "length_unit", "points", "weights"};
  for (auto it = j.begin(); it != j.end(); ++it)
    if (!known.count(it.key()))
      throw InputError(key + "." + it.key(), "(unknown key)",
                       "format, version, name, description, source, length_unit, points, weights");
  if (j.contains("format") && string_at(j["format"], key + ".format") != "rwmi-metaball")
    throw InputError(key + ".format", j["format"].dump(), "\"rwmi-metaball\"");
  if (j.contains("version") && number_at(j["version"], key + ".version") != 1.0)
    throw InputError(key + ".version", j["version"].dump(), "1");
  ShapeFile out;
  if (j.contains("name")) out.name = string_at(j["name"], key + ".name");
  if (j.contains("description"))
    out.description = string_at(j["description"], key + ".description");
  if (j.contains("source")) out.source = string_at(j["source"], key + ".source");
  if (j.contains("length_unit"))
    out.length_unit = string_at(j["length_unit"], key + ".length_unit");
  if (!j.contains("points") || !j["points"].is_array())
    throw InputError(key + ".points", j.contains("points") ? j["points"].dump() : "(missing)",
                     "an array of [x, y, z] control points");
  if (!j.contains("weights") || !j["weights"].is_array())
    throw InputError(key + ".weights", j.contains("weights") ? j["weights"].dump() : "(missing)",
                     "an array of positive weights, one per point");
  std::vector<Vec3> points;
  std::vector<double> weights;
  const auto& jp = j["points"];
  for (std::size_t i = 0; i < jp.size(); ++i) {
    const std::string k = key + ".points[" + std::to_string(i) + "]";
    if (!jp[i].is_array() || jp[i].size() != 3) throw InputError(k, jp[i].dump(), "[x, y, z]");
    points.emplace_back(number_at(jp[i][0], k + "[0]"), number_at(jp[i][1], k + "[1]"),
                        number_at(jp[i][2], k + "[2]"));
  }
  const auto& jw = j["weights"];
  for (std::size_t i = 0; i < jw.size(); ++i)
    weights.push_back(number_at(jw[i], key + ".weights[" + std::to_string(i) + "]"));
  out.shape = Metaball(points, weights, key.c_str());
  return out;
}

nlohmann::json shape_to_json(const ShapeFile& file) {
  nlohmann::json j;
  j["format"] = "rwmi-metaball";
  j["version"] = 1;
  if (!file.name.empty()) j["name"] = file.name;
  if (!file.description.empty()) j["description"] = file.description;
  if (!file.source.empty()) j["source"] = file.source;
  j["length_unit"] = file.length_unit;
  nlohmann::json points = nlohmann::json::array(), weights = nlohmann::json::array();
  for (std::size_t i = 0; i < file.shape.size(); ++i) {
    const Vec3 c = file.shape.centre(i);
    points.push_back({c.x(), c.y(), c.z()});
    weights.push_back(file.shape.weight(i));
  }
  j["points"] = points;
  j["weights"] = weights;
  return j;
}

ShapeFile read_shape_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("shape file", path, "a readable JSON shape file");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError("shape file", path, std::string("valid JSON (") + e.what() + ")");
  }
  return parse_shape_json(j, "shape");
}

void write_shape_file(const std::string& path, const ShapeFile& file) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw InputError("output", path, "a writable path");
    out << shape_to_json(file).dump(2) << "\n";
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw InputError("output", path, "a writable path");
}

}  // namespace rwmi
