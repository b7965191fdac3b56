#pragma once
// Strict reading of one JSON object of a scene file. The constructor rejects every key outside
// the object's list of valid keys (so a misspelt key is reported as such, not as a missing
// one), and every accessor names the full JSON path in its rwmi::InputError (key, offending
// value, what is valid).
#include <nlohmann/json.hpp>

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "solver/common/vec.hpp"

namespace rwmi::scene {

using nlohmann::json;

// The value as it appears in the file, for messages ("-1", "\"abc\"", "[0,1]").
std::string show(const json& value);
// A 3-vector for messages: "[0.1, 0, 2]".
std::string show_vec(const Vec3& v);

// A numeric constraint with its description, e.g. Range::positive("m") -> "> 0 [m]".
struct Range {
  double min = -1e308, max = 1e308;
  bool min_inclusive = true, max_inclusive = true;
  std::string unit;

  static Range positive(std::string unit);
  static Range non_negative(std::string unit);
  static Range any(std::string unit);
  static Range between(double lo, double hi, std::string unit);
  bool contains(double v) const;
  std::string describe() const;  // "a number > 0 [m]"
};

class JsonObject {
 public:
  // Throws InputError(path, value, "an object ...") unless `value` is an object, and
  // InputError(path.key, value, "valid keys ...") for the first key not in `valid_keys`.
  JsonObject(const json& value, std::string path, const std::vector<std::string>& valid_keys);

  const std::string& path() const { return path_; }
  std::string key_path(const std::string& key) const;
  bool has(const std::string& key) const;
  const json& raw(const std::string& key);  // required, any type

  // Numbers (integers are accepted where a real is expected).
  double number(const std::string& key, const Range& range);
  double number_or(const std::string& key, double fallback, const Range& range);
  std::optional<double> optional_number(const std::string& key, const Range& range);
  // Integers: a JSON integer (or a real with an integral value, e.g. 1e6).
  long long integer(const std::string& key, long long min, long long max);
  long long integer_or(const std::string& key, long long fallback, long long min, long long max);
  std::optional<long long> optional_integer(const std::string& key, long long min, long long max);
  bool boolean_or(const std::string& key, bool fallback);
  std::string string(const std::string& key);
  std::string string_or(const std::string& key, const std::string& fallback);
  // One of `choices`.
  std::string choice(const std::string& key, const std::vector<std::string>& choices);
  std::string choice_or(const std::string& key, const std::string& fallback,
                        const std::vector<std::string>& choices);
  // A 3-vector [x, y, z] of numbers, each within `range`.
  Vec3 vec3(const std::string& key, const Range& range);
  Vec3 vec3_or(const std::string& key, const Vec3& fallback, const Range& range);

 private:
  const json& value_;
  std::string path_;
};

// Number reading outside an object (array elements).
double number_at(const json& value, const std::string& path, const Range& range);

// "one of: a, b, c"
std::string one_of(const std::vector<std::string>& choices);

}  // namespace rwmi::scene
