#include "solver/shape/shape_file.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "solver/common/error.hpp"
#include "solver/common/json_text.hpp"
#include "solver/common/temporary_name.hpp"

namespace rwmi {
namespace {

double number_at(const nlohmann::json& j, const std::string& key) {
  if (!j.is_number()) throw InputError(key, json_excerpt(j), "a number");
  return j.get<double>();
}

std::string string_at(const nlohmann::json& j, const std::string& key) {
  if (!j.is_string()) throw InputError(key, json_excerpt(j), "a string");
  return j.get<std::string>();
}

// Weights and coordinates whose squares stay far inside the range of a double, so that the
// field (Eq. 3), its bounds and the mass properties are finite and non-zero.
constexpr double kMinWeight = 1e-100, kMaxWeight = 1e100, kMaxCoordinate = 1e100;
// Control points farther than this many sqrt(sum of weights) from their centroid make
// separate blobs far apart (not one particle); imaged shapes stay within about 2.
constexpr double kMaxSpread = 10.0;

void check_ranges(const std::vector<Vec3>& points, const std::vector<double>& weights,
                  const std::string& key) {
  double total = 0.0;
  Vec3 centroid = Vec3::Zero();
  for (std::size_t i = 0; i < weights.size(); ++i) {
    if (!(weights[i] >= kMinWeight && weights[i] <= kMaxWeight))
      throw InputError(key + ".weights[" + std::to_string(i) + "]", format_number(weights[i]),
                       "a number in [1e-100, 1e100] (length^2)");
    total += weights[i];
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!(points[i].cwiseAbs().maxCoeff() <= kMaxCoordinate))
      throw InputError(key + ".points[" + std::to_string(i) + "]",
                       "[" + format_number(points[i].x()) + ", " + format_number(points[i].y()) +
                           ", " + format_number(points[i].z()) + "]",
                       "coordinates in [-1e100, 1e100]");
    centroid += points[i] / static_cast<double>(points.size());
  }
  const double spread = kMaxSpread * std::sqrt(total);
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!((points[i] - centroid).norm() <= spread))
      throw InputError(key + ".points[" + std::to_string(i) + "]",
                       "[" + format_number(points[i].x()) + ", " + format_number(points[i].y()) +
                           ", " + format_number(points[i].z()) + "]",
                       "a point within 10 sqrt(sum of weights) = " + format_number(spread) +
                           " of the points' centroid (farther points are separate blobs, not "
                           "one particle)");
}

}  // namespace

ShapeFile parse_shape_json(const nlohmann::json& j, const std::string& key) {
  if (!j.is_object()) throw InputError(key, json_excerpt(j, 40), "a JSON object");
  static const std::set<std::string> known = {"format", "version",     "name",   "description",
                                              "source", "length_unit", "points", "weights"};
  for (auto it = j.begin(); it != j.end(); ++it)
    if (!known.count(it.key()))
      throw InputError(key + "." + it.key(), "(unknown key)",
                       "format, version, name, description, source, length_unit, points, weights");
  if (j.contains("format") && string_at(j["format"], key + ".format") != "rwmi-metaball")
    throw InputError(key + ".format", json_excerpt(j["format"]), "\"rwmi-metaball\"");
  if (j.contains("version") && number_at(j["version"], key + ".version") != 1.0)
    throw InputError(key + ".version", json_excerpt(j["version"]), "1");
  ShapeFile out;
  if (j.contains("name")) out.name = string_at(j["name"], key + ".name");
  if (j.contains("description"))
    out.description = string_at(j["description"], key + ".description");
  if (j.contains("source")) out.source = string_at(j["source"], key + ".source");
  if (j.contains("length_unit"))
    out.length_unit = string_at(j["length_unit"], key + ".length_unit");
  if (!j.contains("points") || !j["points"].is_array())
    throw InputError(key + ".points",
                     j.contains("points") ? json_excerpt(j["points"]) : "(missing)",
                     "an array of [x, y, z] control points");
  if (!j.contains("weights") || !j["weights"].is_array())
    throw InputError(key + ".weights",
                     j.contains("weights") ? json_excerpt(j["weights"]) : "(missing)",
                     "an array of positive weights, one per point");
  std::vector<Vec3> points;
  std::vector<double> weights;
  const auto& jp = j["points"];
  for (std::size_t i = 0; i < jp.size(); ++i) {
    const std::string k = key + ".points[" + std::to_string(i) + "]";
    if (!jp[i].is_array() || jp[i].size() != 3)
      throw InputError(k, json_excerpt(jp[i]), "[x, y, z]");
    points.emplace_back(number_at(jp[i][0], k + "[0]"), number_at(jp[i][1], k + "[1]"),
                        number_at(jp[i][2], k + "[2]"));
  }
  const auto& jw = j["weights"];
  for (std::size_t i = 0; i < jw.size(); ++i)
    weights.push_back(number_at(jw[i], key + ".weights[" + std::to_string(i) + "]"));
  if (points.size() == weights.size()) check_ranges(points, weights, key);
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
  const nlohmann::json j = parse_json_strict(read_input_file(path, "shape file"), path);
  return parse_shape_json(j, "shape");
}

void write_shape_file(const std::string& path, const ShapeFile& file) {
  const std::string tmp = unique_temporary_path(path).string();
  {
    std::ofstream out(tmp);
    if (!out) throw InputError("output", path, "a writable path");
    out << shape_to_json(file).dump(2) << "\n";
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw InputError("output", path, "a writable path");
  }
}

}  // namespace rwmi
