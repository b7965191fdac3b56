#include "solver/scene/json_reader.hpp"

#include <cmath>

#include "solver/common/error.hpp"
#include "solver/common/json_text.hpp"

namespace rwmi::scene {

std::string show_vec(const Vec3& v) {
  return "[" + format_number(v.x()) + ", " + format_number(v.y()) + ", " + format_number(v.z()) +
         "]";
}

std::string show(const json& value) {
  return json_excerpt(value, 80);
}

std::string one_of(const std::vector<std::string>& choices) {
  std::string text = "one of: ";
  for (size_t i = 0; i < choices.size(); ++i) text += (i ? ", " : "") + choices[i];
  return text;
}

Range Range::positive(std::string unit) {
  return {0.0, 1e308, false, true, std::move(unit)};
}
Range Range::non_negative(std::string unit) {
  return {0.0, 1e308, true, true, std::move(unit)};
}
Range Range::any(std::string unit) {
  return {-1e308, 1e308, true, true, std::move(unit)};
}
Range Range::between(double lo, double hi, std::string unit) {
  return {lo, hi, true, true, std::move(unit)};
}

bool Range::contains(double v) const {
  if (!std::isfinite(v)) return false;
  const bool above = min_inclusive ? v >= min : v > min;
  const bool below = max_inclusive ? v <= max : v < max;
  return above && below;
}

std::string Range::describe() const {
  std::string text = "a finite number";
  const bool has_min = min > -1e308, has_max = max < 1e308;
  if (has_min && has_max)
    text += " in " + std::string(min_inclusive ? "[" : "(") + format_number(min) + ", " +
            format_number(max) + (max_inclusive ? "]" : ")");
  else if (has_min)
    text += std::string(min_inclusive ? " >= " : " > ") + format_number(min);
  else if (has_max)
    text += std::string(max_inclusive ? " <= " : " < ") + format_number(max);
  if (!unit.empty()) text += " [" + unit + "]";
  return text;
}

double number_at(const json& value, const std::string& path, const Range& range) {
  if (!value.is_number()) throw InputError(path, show(value), range.describe());
  const double v = value.get<double>();
  if (!range.contains(v)) throw InputError(path, show(value), range.describe());
  return v;
}

JsonObject::JsonObject(const json& value, std::string path,
                       const std::vector<std::string>& valid_keys)
    : value_(value), path_(std::move(path)) {
  const std::string keys = one_of(valid_keys).substr(8);
  if (!value_.is_object())
    throw InputError(path_.empty() ? "(scene)" : path_, show(value), "an object with keys " + keys);
  for (auto it = value_.begin(); it != value_.end(); ++it) {
    bool known = false;
    for (const auto& k : valid_keys) known = known || k == it.key();
    if (!known)
      throw InputError(
          key_path(it.key()), show(it.value()),
          "no such key; the keys of " + (path_.empty() ? "a scene" : path_) + " are " + keys);
  }
}

std::string JsonObject::key_path(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

bool JsonObject::has(const std::string& key) const {
  return value_.contains(key);
}

const json& JsonObject::raw(const std::string& key) {
  if (!value_.contains(key)) throw InputError(key_path(key), "missing", "a required key");
  return value_.at(key);
}

double JsonObject::number(const std::string& key, const Range& range) {
  if (!has(key)) throw InputError(key_path(key), "missing", "required: " + range.describe());
  return number_at(value_.at(key), key_path(key), range);
}

double JsonObject::number_or(const std::string& key, double fallback, const Range& range) {
  return has(key) ? number(key, range) : fallback;
}

std::optional<double> JsonObject::optional_number(const std::string& key, const Range& range) {
  if (!has(key)) return std::nullopt;
  return number(key, range);
}

long long JsonObject::integer(const std::string& key, long long min, long long max) {
  const std::string valid =
      "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  if (!has(key)) throw InputError(key_path(key), "missing", "required: " + valid);
  const json& v = value_.at(key);
  if (!v.is_number()) throw InputError(key_path(key), show(v), valid);
  const double d = v.get<double>();
  if (!std::isfinite(d) || std::floor(d) != d || d < static_cast<double>(min) ||
      d > static_cast<double>(max))
    throw InputError(key_path(key), show(v), valid);
  return v.is_number_integer() ? v.get<long long>() : static_cast<long long>(d);
}

long long JsonObject::integer_or(const std::string& key, long long fallback, long long min,
                                 long long max) {
  return has(key) ? integer(key, min, max) : fallback;
}

std::optional<long long> JsonObject::optional_integer(const std::string& key, long long min,
                                                      long long max) {
  if (!has(key)) return std::nullopt;
  return integer(key, min, max);
}

bool JsonObject::boolean_or(const std::string& key, bool fallback) {
  if (!has(key)) return fallback;
  const json& v = value_.at(key);
  if (!v.is_boolean()) throw InputError(key_path(key), show(v), "true or false");
  return v.get<bool>();
}

std::string JsonObject::string(const std::string& key) {
  if (!has(key)) throw InputError(key_path(key), "missing", "required: a string");
  const json& v = value_.at(key);
  if (!v.is_string()) throw InputError(key_path(key), show(v), "a string");
  return v.get<std::string>();
}

std::string JsonObject::string_or(const std::string& key, const std::string& fallback) {
  return has(key) ? string(key) : fallback;
}

std::string JsonObject::choice(const std::string& key, const std::vector<std::string>& choices) {
  if (!has(key)) throw InputError(key_path(key), "missing", "required: " + one_of(choices));
  const json& v = value_.at(key);
  if (v.is_string())
    for (const auto& c : choices)
      if (v.get<std::string>() == c) return c;
  throw InputError(key_path(key), show(v), one_of(choices));
}

std::string JsonObject::choice_or(const std::string& key, const std::string& fallback,
                                  const std::vector<std::string>& choices) {
  return has(key) ? choice(key, choices) : fallback;
}

Vec3 JsonObject::vec3(const std::string& key, const Range& range) {
  const std::string valid = "an array of 3 numbers, each " + range.describe();
  if (!has(key)) throw InputError(key_path(key), "missing", "required: " + valid);
  const json& v = value_.at(key);
  if (!v.is_array() || v.size() != 3) throw InputError(key_path(key), show(v), valid);
  Vec3 out;
  for (int a = 0; a < 3; ++a) {
    if (!v[a].is_number() || !range.contains(v[a].get<double>()))
      throw InputError(key_path(key) + "[" + std::to_string(a) + "]", show(v[a]), range.describe());
    out[a] = v[a].get<double>();
  }
  return out;
}

Vec3 JsonObject::vec3_or(const std::string& key, const Vec3& fallback, const Range& range) {
  return has(key) ? vec3(key, range) : fallback;
}

}  // namespace rwmi::scene
