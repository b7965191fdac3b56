#pragma once
// Strict reading of JSON input (scene files, shape files, --set values): bounded file reads,
// a nesting limit, duplicate keys refused (nlohmann would keep the last one silently) and
// messages that quote at most a short excerpt of the input. Every problem is an
// rwmi::InputError.
#include <nlohmann/json.hpp>

#include <cstddef>
#include <filesystem>
#include <string>

namespace rwmi {

// Deepest nesting of arrays and objects accepted in an input document (a scene needs 6).
constexpr int kMaxJsonDepth = 64;
// Largest input file read whole (scene and shape files, position lists).
constexpr std::size_t kMaxInputFileBytes = std::size_t{256} << 20;

// Parses `text` (comments allowed). Throws InputError(origin, ...) for a syntax error (with a
// short excerpt of the parser's message), nesting deeper than kMaxJsonDepth, or a key that
// appears twice in one object (naming its JSON path).
nlohmann::json parse_json_strict(const std::string& text, const std::string& origin);

// As parse_json_strict, but a syntax error is returned as false instead of thrown (for --set
// values, where text that is not JSON is a plain string). Nesting and duplicate keys still
// throw.
bool try_parse_json_strict(const std::string& text, const std::string& origin, nlohmann::json& out);

// The whole content of a regular file of at most `max_bytes`; InputError(key, path, ...) for a
// missing, unreadable, non-regular (device, folder) or too large file.
std::string read_input_file(const std::filesystem::path& path, const std::string& key,
                            std::size_t max_bytes = kMaxInputFileBytes);

// At most `max_chars` characters of `text`, with "..." and the full length when cut.
std::string excerpt(const std::string& text, std::size_t max_chars = 80);

// A JSON value as it appears in the file, cut to an excerpt. Walks at most a few levels and
// elements, so its cost and stack depth do not grow with the value.
std::string json_excerpt(const nlohmann::json& value, std::size_t max_chars = 80);

}  // namespace rwmi
