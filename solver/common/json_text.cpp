#include "solver/common/json_text.hpp"

#include <fstream>
#include <sstream>
#include <system_error>
#include <vector>

#include "solver/common/error.hpp"

namespace rwmi {

using nlohmann::json;

namespace {

// Tracks the JSON path of the parser's position and the keys seen in each open object.
class StrictCallback {
 public:
  explicit StrictCallback(std::string origin) : origin_(std::move(origin)) {}

  bool operator()(int depth, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
      case json::parse_event_t::array_start:
        if (depth >= kMaxJsonDepth)
          throw InputError(
              origin_,
              "nesting deeper than " + std::to_string(kMaxJsonDepth) + " levels at " + path(),
              "a JSON document nested at most " + std::to_string(kMaxJsonDepth) + " levels deep");
        open_.push_back({event == json::parse_event_t::object_start, {}, {}, 0});
        break;
      case json::parse_event_t::key:
        on_key(parsed.get<std::string>());
        break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        if (!open_.empty()) open_.pop_back();
        next_element();
        break;
      case json::parse_event_t::value:
        next_element();
        break;
    }
    return true;
  }

 private:
  struct Level {
    bool object;
    std::vector<std::string> keys;  // keys of this object so far
    std::string key;                // the current key
    std::size_t index;              // the current element of an array
  };

  void on_key(const std::string& key) {
    Level& level = open_.back();
    for (const auto& k : level.keys)
      if (k == key) {
        level.key = key;
        throw InputError(path(), "given twice in the same object",
                         "each key at most once (a JSON object with a repeated key is ambiguous)");
      }
    level.keys.push_back(key);
    level.key = key;
  }
  void next_element() {
    if (!open_.empty() && !open_.back().object) ++open_.back().index;
  }
  std::string path() const {
    std::string p;
    for (const Level& level : open_) {
      if (level.object && !level.key.empty())
        p += (p.empty() ? "" : ".") + excerpt(level.key, 40);
      else if (!level.object)
        p += "[" + std::to_string(level.index) + "]";
    }
    return p.empty() ? "(top level)" : excerpt(p, 200);
  }

  std::string origin_;
  std::vector<Level> open_;
};

json parse_or_throw_syntax(const std::string& text, const std::string& origin) {
  StrictCallback callback(origin);
  return json::parse(
      text,
      [&](int depth, json::parse_event_t event, json& parsed) {
        return callback(depth, event, parsed);
      },
      /*allow_exceptions=*/true, /*ignore_comments=*/true);
}

}  // namespace

json parse_json_strict(const std::string& text, const std::string& origin) {
  try {
    return parse_or_throw_syntax(text, origin);
  } catch (const json::exception& e) {
    std::string what = e.what();
    const auto colon = what.find("parse error");
    throw InputError(origin,
                     "not valid JSON (" +
                         excerpt(what.substr(colon == std::string::npos ? 0 : colon), 200) + ")",
                     "a JSON document (comments allowed)");
  }
}

bool try_parse_json_strict(const std::string& text, const std::string& origin, json& out) {
  try {
    out = parse_or_throw_syntax(text, origin);
    return true;
  } catch (const json::exception&) {
    return false;
  }
}

std::string read_input_file(const std::filesystem::path& path, const std::string& key,
                            std::size_t max_bytes) {
  const std::string shown = "\"" + excerpt(path.string(), 200) + "\"";
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error))
    throw InputError(key, shown, "an existing regular file (not a folder or a device)");
  const auto size = std::filesystem::file_size(path, error);
  if (error) throw InputError(key, shown, "a readable file (" + error.message() + ")");
  if (size > max_bytes)
    throw InputError(key, shown + " (" + std::to_string(size) + " bytes)",
                     "a file of at most " + std::to_string(max_bytes) + " bytes");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(key, shown, "a readable file");
  std::string text(static_cast<std::size_t>(size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  text.resize(static_cast<std::size_t>(in.gcount()));
  return text;
}

std::string excerpt(const std::string& text, std::size_t max_chars) {
  if (text.size() <= max_chars) return text;
  const std::size_t keep = max_chars > 3 ? max_chars - 3 : 0;
  return text.substr(0, keep) + "... (" + std::to_string(text.size()) + " characters)";
}

namespace {

// A cut string may end inside a UTF-8 sequence: replaced, not thrown.
std::string dump_safe(const json& value) {
  return value.dump(-1, ' ', false, json::error_handler_t::replace);
}

// Appends `value` to `out` until `out` exceeds `budget` characters; at most kDepth levels.
void append_excerpt(const json& value, std::string& out, std::size_t budget, int depth) {
  constexpr int kDepth = 4;
  if (out.size() > budget) return;
  if (value.is_array() || value.is_object()) {
    const bool object = value.is_object();
    out += object ? "{" : "[";
    if (depth >= kDepth && !value.empty()) out += "...";
    bool first = true;
    for (auto it = value.begin(); depth < kDepth && it != value.end(); ++it) {
      if (out.size() > budget) break;
      if (!first) out += ",";
      first = false;
      if (object) out += dump_safe(json(it.key())) + ":";
      append_excerpt(it.value(), out, budget, depth + 1);
    }
    out += object ? "}" : "]";
  } else if (value.is_string()) {
    const std::string& s = value.get_ref<const std::string&>();
    out += dump_safe(json(s.size() > budget ? s.substr(0, budget) : s));
  } else {
    out += dump_safe(value);
  }
}

}  // namespace

std::string json_excerpt(const json& value, std::size_t max_chars) {
  std::string text;
  append_excerpt(value, text, max_chars, 0);
  if (text.size() > max_chars) text = text.substr(0, max_chars > 3 ? max_chars - 3 : 0) + "...";
  return text;
}

}  // namespace rwmi
