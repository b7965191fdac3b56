#include "solver/imaging/mesh_readers.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include "solver/common/error.hpp"
#include "solver/common/json_text.hpp"

namespace rwmi {
namespace {

// Largest polygon accepted (vertices); imaged meshes have triangles.
constexpr std::int64_t kMaxPolygon = 1024;

[[noreturn]] void fail(const std::string& key, const std::string& what, const std::string& valid) {
  throw InputError(key, what, valid);
}

// --- tokens (ascii formats) -----------------------------------------------------------------

class Tokens {
 public:
  explicit Tokens(const std::string& text, std::size_t begin = 0) : text_(text), pos_(begin) {}
  // The next whitespace-separated token; empty at the end of the text.
  std::string next() {
    skip_space();
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
    return text_.substr(start, pos_ - start);
  }
  // The rest of the current line (for OBJ / STL keywords that take the line).
  std::string line() {
    const std::size_t start = pos_;
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    std::string l = text_.substr(start, pos_ - start);
    if (pos_ < text_.size()) ++pos_;
    return l;
  }
  bool at_end() {
    skip_space();
    return pos_ >= text_.size();
  }

 private:
  static bool is_space(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
  }
  void skip_space() {
    while (pos_ < text_.size() && is_space(text_[pos_])) ++pos_;
  }
  const std::string& text_;
  std::size_t pos_;
};

bool parse_double(const std::string& token, double& out) {
  if (token.empty() || token.size() > 64) return false;
  char* end = nullptr;
  out = std::strtod(token.c_str(), &end);
  return end == token.c_str() + token.size() && std::isfinite(out);
}

bool parse_integer(const std::string& token, std::int64_t& out) {
  if (token.empty() || token.size() > 20) return false;
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(token.c_str(), &end, 10);
  if (errno != 0 || end != token.c_str() + token.size()) return false;
  out = v;
  return true;
}

double coordinate(const std::string& token, const std::string& key, const std::string& where) {
  double v = 0.0;
  if (!parse_double(token, v))
    fail(key, "\"" + excerpt(token, 40) + "\" at " + where, "a finite number (a coordinate)");
  return v;
}

void check_face(const std::vector<std::int64_t>& face, std::size_t points, const std::string& key,
                const std::string& where) {
  if (face.size() < 3 || static_cast<std::int64_t>(face.size()) > kMaxPolygon)
    fail(key, std::to_string(face.size()) + " vertices in " + where,
         "a polygon of 3 to " + std::to_string(kMaxPolygon) + " vertices");
  for (std::int64_t v : face)
    if (v < 0 || v >= static_cast<std::int64_t>(points))
      fail(key, "vertex index " + std::to_string(v) + " in " + where,
           "an index in [0, " + std::to_string(points) + ") (the vertex count)");
}

// --- STL ------------------------------------------------------------------------------------

template <class T>
T load_le(const std::string& bytes, std::size_t at) {
  T v;
  std::memcpy(&v, bytes.data() + at, sizeof v);  // x86-64 and every supported target: little
  return v;
}

MeshArrays parse_stl_binary(const std::string& bytes, const std::string& key) {
  const std::uint32_t n = load_le<std::uint32_t>(bytes, 80);
  MeshArrays m;
  m.points.reserve(3 * std::size_t{n});
  for (std::uint32_t t = 0; t < n; ++t) {
    const std::size_t at = 84 + 50 * std::size_t{t} + 12;
    std::vector<std::int64_t> face;
    for (int v = 0; v < 3; ++v) {
      std::array<double, 3> p{};
      for (int a = 0; a < 3; ++a) {
        p[a] = load_le<float>(bytes, at + 12 * v + 4 * a);
        if (!std::isfinite(p[a]))
          fail(key, "a non-finite coordinate in triangle " + std::to_string(t),
               "finite coordinates");
      }
      face.push_back(static_cast<std::int64_t>(m.points.size()));
      m.points.push_back(p);
    }
    m.faces.push_back(std::move(face));
  }
  return m;
}

MeshArrays parse_stl_ascii(const std::string& bytes, const std::string& key) {
  MeshArrays m;
  Tokens tokens(bytes);
  std::vector<std::int64_t> loop;
  bool in_loop = false;
  for (std::string t = tokens.next(); !t.empty(); t = tokens.next()) {
    if (t == "loop") {
      in_loop = true;
      loop.clear();
    } else if (t == "vertex") {
      if (!in_loop) fail(key, "\"vertex\" outside an \"outer loop\"", "an ASCII STL file");
      std::array<double, 3> p{};
      const std::string where = "facet " + std::to_string(m.faces.size());
      for (int a = 0; a < 3; ++a) p[a] = coordinate(tokens.next(), key, where);
      loop.push_back(static_cast<std::int64_t>(m.points.size()));
      m.points.push_back(p);
    } else if (t == "endloop") {
      check_face(loop, m.points.size(), key, "facet " + std::to_string(m.faces.size()));
      m.faces.push_back(loop);
      in_loop = false;
    }
  }
  if (in_loop) fail(key, "an \"outer loop\" without \"endloop\"", "a complete ASCII STL file");
  return m;
}

MeshArrays parse_stl(const std::string& bytes, const std::string& key) {
  if (bytes.size() >= 84) {
    const std::uint64_t n = load_le<std::uint32_t>(bytes, 80);
    if (84 + 50 * n == bytes.size()) return parse_stl_binary(bytes, key);
  }
  std::size_t first = bytes.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && bytes.compare(first, 5, "solid") == 0)
    return parse_stl_ascii(bytes, key);
  if (bytes.size() >= 84) {
    const std::uint64_t n = load_le<std::uint32_t>(bytes, 80);
    fail(key,
         "a binary STL header of " + std::to_string(n) + " triangles in " +
             std::to_string(bytes.size()) + " bytes",
         "an ASCII STL (starting with \"solid\") or a binary STL of 84 + 50 x (triangle count) = " +
             std::to_string(84 + 50 * n) + " bytes");
  }
  fail(key, std::to_string(bytes.size()) + " bytes",
       "an ASCII STL (starting with \"solid\") or a binary STL (at least 84 bytes)");
}

// --- PLY ------------------------------------------------------------------------------------

enum class PlyType { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

struct PlyProperty {
  std::string name;
  bool list = false;
  PlyType count_type = PlyType::kUint8, type = PlyType::kFloat32;
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

struct PlyHeader {
  enum Format { kAscii, kLittle, kBig } format = kAscii;
  std::vector<PlyElement> elements;
  std::size_t body = 0;  // offset of the first byte after end_header
};

bool ply_type(const std::string& name, PlyType& t) {
  static const std::pair<const char*, PlyType> kTypes[] = {
      {"char", PlyType::kInt8},      {"int8", PlyType::kInt8},       {"uchar", PlyType::kUint8},
      {"uint8", PlyType::kUint8},    {"short", PlyType::kInt16},     {"int16", PlyType::kInt16},
      {"ushort", PlyType::kUint16},  {"uint16", PlyType::kUint16},   {"int", PlyType::kInt32},
      {"int32", PlyType::kInt32},    {"uint", PlyType::kUint32},     {"uint32", PlyType::kUint32},
      {"float", PlyType::kFloat32},  {"float32", PlyType::kFloat32}, {"double", PlyType::kFloat64},
      {"float64", PlyType::kFloat64}};
  for (const auto& [n, type] : kTypes)
    if (name == n) {
      t = type;
      return true;
    }
  return false;
}

std::size_t ply_size(PlyType t) {
  switch (t) {
    case PlyType::kInt8:
    case PlyType::kUint8:
      return 1;
    case PlyType::kInt16:
    case PlyType::kUint16:
      return 2;
    case PlyType::kInt32:
    case PlyType::kUint32:
    case PlyType::kFloat32:
      return 4;
    case PlyType::kFloat64:
      return 8;
  }
  return 1;
}

void read_ply_format(std::istringstream& words, PlyHeader& h, const std::string& key) {
  std::string format, version;
  words >> format >> version;
  if (format == "ascii")
    h.format = PlyHeader::kAscii;
  else if (format == "binary_little_endian")
    h.format = PlyHeader::kLittle;
  else if (format == "binary_big_endian")
    h.format = PlyHeader::kBig;
  else
    fail(key, "format \"" + excerpt(format, 40) + "\"",
         "ascii, binary_little_endian or binary_big_endian");
  if (version != "1.0") fail(key, "PLY version \"" + excerpt(version, 20) + "\"", "1.0");
}

void read_ply_property(std::istringstream& words, PlyHeader& h, const std::string& key) {
  if (h.elements.empty()) fail(key, "a property before any element", "a PLY header");
  PlyProperty p;
  std::string type;
  words >> type;
  if (type == "list") {
    p.list = true;
    std::string count_type, item_type;
    words >> count_type >> item_type;
    if (!ply_type(count_type, p.count_type) || !ply_type(item_type, p.type) ||
        p.count_type == PlyType::kFloat32 || p.count_type == PlyType::kFloat64)
      fail(key, "list types \"" + excerpt(count_type, 20) + " " + excerpt(item_type, 20) + "\"",
           "an integer count type and a PLY item type");
  } else if (!ply_type(type, p.type)) {
    fail(key, "property type \"" + excerpt(type, 20) + "\"",
         "char, uchar, short, ushort, int, uint, float, double (or int8 ... float64)");
  }
  words >> p.name;
  if (p.name.empty()) fail(key, "a property without a name", "property <type> <name>");
  h.elements.back().properties.push_back(p);
}

PlyHeader read_ply_header(const std::string& bytes, const std::string& key) {
  if (bytes.compare(0, 4, "ply\n") != 0 && bytes.compare(0, 5, "ply\r\n") != 0)
    fail(key, "a file not starting with \"ply\"", "a PLY file");
  const std::size_t end = bytes.find("end_header", 0);
  if (end == std::string::npos || end > (std::size_t{1} << 20))
    fail(key, "no \"end_header\" line in the first MiB", "a PLY header ending in end_header");
  PlyHeader h;
  std::size_t body = bytes.find('\n', end);
  h.body = body == std::string::npos ? bytes.size() : body + 1;
  std::istringstream lines(bytes.substr(0, end));
  std::string line;
  bool has_format = false;
  std::getline(lines, line);  // "ply"
  while (std::getline(lines, line)) {
    std::istringstream words(line);
    std::string word;
    words >> word;
    if (word == "format") {
      read_ply_format(words, h, key);
      has_format = true;
    } else if (word == "element") {
      PlyElement e;
      std::string count;
      words >> e.name >> count;
      std::int64_t n = -1;
      if (!parse_integer(count, n) || n < 0)
        fail(key, "element " + excerpt(e.name, 40) + " count \"" + excerpt(count, 20) + "\"",
             "a count >= 0");
      e.count = static_cast<std::uint64_t>(n);
      h.elements.push_back(e);
    } else if (word == "property") {
      read_ply_property(words, h, key);
    } else if (!word.empty() && word != "comment" && word != "obj_info") {
      fail(key, "header line \"" + excerpt(line, 60) + "\"",
           "format, element, property, comment or obj_info lines");
    }
  }
  if (!has_format) fail(key, "no format line", "a PLY header with a format line");
  return h;
}

// Reads one value of type t from a binary body (bounds already checked by the caller).
double load_binary(const std::string& bytes, std::size_t at, PlyType t, bool big) {
  unsigned char raw[8];
  const std::size_t n = ply_size(t);
  std::memcpy(raw, bytes.data() + at, n);
  if (big)
    for (std::size_t i = 0; i < n / 2; ++i) std::swap(raw[i], raw[n - 1 - i]);
  switch (t) {
    case PlyType::kInt8:
      return static_cast<std::int8_t>(raw[0]);
    case PlyType::kUint8:
      return raw[0];
    case PlyType::kInt16: {
      std::int16_t v;
      std::memcpy(&v, raw, 2);
      return v;
    }
    case PlyType::kUint16: {
      std::uint16_t v;
      std::memcpy(&v, raw, 2);
      return v;
    }
    case PlyType::kInt32: {
      std::int32_t v;
      std::memcpy(&v, raw, 4);
      return v;
    }
    case PlyType::kUint32: {
      std::uint32_t v;
      std::memcpy(&v, raw, 4);
      return v;
    }
    case PlyType::kFloat32: {
      float v;
      std::memcpy(&v, raw, 4);
      return v;
    }
    case PlyType::kFloat64: {
      double v;
      std::memcpy(&v, raw, 8);
      return v;
    }
  }
  return 0.0;
}

// Values of one PLY element row, from an ascii or a binary body.
class PlyBody {
 public:
  PlyBody(const std::string& bytes, const PlyHeader& h, const std::string& key)
      : bytes_(bytes), header_(h), tokens_(bytes, h.body), pos_(h.body), key_(key) {}

  double scalar(PlyType t, const std::string& where) {
    if (header_.format == PlyHeader::kAscii) {
      const std::string token = tokens_.next();
      double v = 0.0;
      if (!parse_double(token, v))
        fail(key_, "\"" + excerpt(token, 40) + "\" at " + where,
             token.empty() ? "more values (the file ends early)" : "a finite number");
      return v;
    }
    const std::size_t n = ply_size(t);
    if (pos_ > bytes_.size() || bytes_.size() - pos_ < n)
      fail(key_, "the file ends at " + where,
           "a binary body with every element the header announces");
    const double v = load_binary(bytes_, pos_, t, header_.format == PlyHeader::kBig);
    pos_ += n;
    if (!std::isfinite(v)) fail(key_, "a non-finite value at " + where, "finite numbers");
    return v;
  }
  // Bytes or characters left: bounds every count before it is allocated.
  std::size_t left() const { return bytes_.size() - std::min(pos_, bytes_.size()); }

 private:
  const std::string& bytes_;
  const PlyHeader& header_;
  Tokens tokens_;
  std::size_t pos_;
  std::string key_;
};

std::int64_t list_count(PlyBody& body, const PlyProperty& p, const std::string& where,
                        const std::string& key) {
  const double c = body.scalar(p.count_type, where);
  if (!(c >= 0 && c <= static_cast<double>(kMaxPolygon)) || std::floor(c) != c)
    fail(key, "a list of " + format_number(c) + " items at " + where,
         "a list of 0 to " + std::to_string(kMaxPolygon) + " items");
  return static_cast<std::int64_t>(c);
}

// The fewest bytes one row of `e` takes: a count the file cannot hold is refused before
// anything is reserved.
std::size_t min_row_bytes(const PlyElement& e, bool ascii) {
  std::size_t n = 0;
  for (const PlyProperty& p : e.properties)
    n += ascii ? 2 : ply_size(p.list ? p.count_type : p.type);
  return n;
}

void read_ply_element(PlyBody& body, const PlyElement& e, MeshArrays& m, const std::string& key,
                      bool ascii) {
  const bool vertex = e.name == "vertex", face = e.name == "face";
  const std::size_t row = min_row_bytes(e, ascii);
  if ((e.count > 0 && row == 0) || (row > 0 && e.count > body.left() / row))
    fail(key, "element " + excerpt(e.name, 40) + " with " + std::to_string(e.count) + " rows",
         "a count the file's " + std::to_string(body.left()) + " remaining bytes can hold");
  if (vertex) m.points.reserve(e.count);
  for (std::uint64_t r = 0; r < e.count; ++r) {
    const std::string where = e.name + " " + std::to_string(r);
    std::array<double, 3> p{};
    std::vector<std::int64_t> polygon;
    for (const PlyProperty& prop : e.properties) {
      if (prop.list) {
        const std::int64_t n = list_count(body, prop, where, key);
        const bool indices = face && (prop.name == "vertex_indices" || prop.name == "vertex_index");
        for (std::int64_t i = 0; i < n; ++i) {
          const double v = body.scalar(prop.type, where);
          if (indices) {
            if (!(std::abs(v) < 9e18) || std::floor(v) != v)
              fail(key, "vertex index " + format_number(v) + " in " + where, "an integer index");
            polygon.push_back(static_cast<std::int64_t>(v));
          }
        }
        continue;
      }
      const double v = body.scalar(prop.type, where);
      if (vertex && prop.name.size() == 1 && prop.name[0] >= 'x' && prop.name[0] <= 'z')
        p[prop.name[0] - 'x'] = v;
    }
    if (vertex) m.points.push_back(p);
    if (face) m.faces.push_back(std::move(polygon));
  }
}

MeshArrays parse_ply(const std::string& bytes, const std::string& key) {
  const PlyHeader h = read_ply_header(bytes, key);
  const PlyElement* vertex = nullptr;
  for (const PlyElement& e : h.elements)
    if (e.name == "vertex") vertex = &e;
  if (!vertex) fail(key, "no vertex element", "a PLY file with \"element vertex N\"");
  for (const char* axis : {"x", "y", "z"}) {
    bool found = false;
    for (const PlyProperty& p : vertex->properties) found = found || (!p.list && p.name == axis);
    if (!found)
      fail(key, std::string("vertex properties without ") + axis,
           "vertex properties x, y and z (scalars)");
  }
  MeshArrays m;
  PlyBody body(bytes, h, key);
  for (const PlyElement& e : h.elements)
    read_ply_element(body, e, m, key, h.format == PlyHeader::kAscii);
  for (std::size_t f = 0; f < m.faces.size(); ++f)
    check_face(m.faces[f], m.points.size(), key, "face " + std::to_string(f));
  return m;
}

// --- OBJ ------------------------------------------------------------------------------------

MeshArrays parse_obj(const std::string& bytes, const std::string& key) {
  MeshArrays m;
  std::istringstream lines(bytes);
  std::string line;
  for (long number = 1; std::getline(lines, line); ++number) {
    std::istringstream words(line);
    std::string word;
    words >> word;
    const std::string where = "line " + std::to_string(number);
    if (word == "v") {
      std::array<double, 3> p{};
      std::string token;
      for (int a = 0; a < 3; ++a) {
        token.clear();
        words >> token;
        p[a] = coordinate(token, key, where);
      }
      m.points.push_back(p);
    } else if (word == "f") {
      std::vector<std::int64_t> face;
      std::string token;
      while (words >> token && static_cast<std::int64_t>(face.size()) <= kMaxPolygon) {
        std::int64_t index = 0;
        if (!parse_integer(token.substr(0, token.find('/')), index) || index == 0)
          fail(key, "face vertex \"" + excerpt(token, 40) + "\" at " + where,
               "a vertex number 1..N or -1..-N (relative)");
        const auto n = static_cast<std::int64_t>(m.points.size());
        face.push_back(index > 0 ? index - 1 : n + index);
      }
      check_face(face, m.points.size(), key, where);
      m.faces.push_back(std::move(face));
    }
  }
  return m;
}

}  // namespace

MeshArrays parse_mesh_bytes(const std::string& bytes, const std::string& format,
                            const std::string& key) {
  if (format == "stl") return parse_stl(bytes, key);
  if (format == "ply") return parse_ply(bytes, key);
  if (format == "obj") return parse_obj(bytes, key);
  fail(key, "format \"" + excerpt(format, 20) + "\"", "stl, ply or obj");
}

void check_vtp_header(const std::string& bytes, const std::string& key) {
  const std::string head = bytes.substr(0, 4096);
  const std::size_t file = head.find("<VTKFile");
  if (file == std::string::npos || head.find_first_not_of(" \t\r\n") != head.find('<'))
    fail(key, "no <VTKFile element in the first 4 KiB", "a VTK XML PolyData file (.vtp)");
  const std::size_t close = head.find('>', file);
  const std::string tag = head.substr(file, close == std::string::npos ? 200 : close - file);
  if (tag.find("type=\"PolyData\"") == std::string::npos)
    fail(key, "a VTKFile that is not of type PolyData", "a VTK XML PolyData file (.vtp)");
  if (head.find("<PolyData") == std::string::npos)
    fail(key, "no <PolyData> element", "a VTK XML PolyData file (.vtp)");
}

}  // namespace rwmi
