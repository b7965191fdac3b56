#include "solver/rwm/solute_sources.hpp"

#include <cerrno>
#include <cstdlib>
#include <fstream>

#include "solver/common/error.hpp"
#include "solver/common/rng.hpp"

namespace rwmi {
namespace {

// Source draws use counters with bit 63 set, disjoint from the walk's step counters.
constexpr std::uint64_t kSourceCounter = 1ull << 63;

void reserve_more(SoluteParticles& p, std::uint64_t count) {
  p.reserve(p.size() + static_cast<std::size_t>(count));
}

}  // namespace

std::uint64_t add_point_source(SoluteParticles& particles, const Vec3& position,
                               std::uint64_t count, std::uint64_t first_id) {
  reserve_more(particles, count);
  for (std::uint64_t k = 0; k < count; ++k) particles.push_back(position, first_id + k);
  return count;
}

std::uint64_t add_uniform_box(SoluteParticles& particles, const Vec3& lo, const Vec3& hi,
                              std::uint64_t count, std::uint64_t first_id, std::uint64_t seed) {
  reserve_more(particles, count);
  const Vec3 size = hi - lo;
  for (std::uint64_t k = 0; k < count; ++k) {
    const std::uint64_t id = first_id + k;
    const auto w = philox_words(seed, id, kSourceCounter);
    const Vec3 p(lo.x() + size.x() * unit_closed_open(w[0]),
                 lo.y() + size.y() * unit_closed_open(w[1]),
                 lo.z() + size.z() * unit_closed_open(w[2]));
    particles.push_back(p, id);
  }
  return count;
}

// Rejection from the enclosing cube (acceptance pi/6); attempt a uses counter kSourceCounter + a.
std::uint64_t add_uniform_sphere(SoluteParticles& particles, const Vec3& centre, double radius,
                                 std::uint64_t count, std::uint64_t first_id, std::uint64_t seed) {
  reserve_more(particles, count);
  for (std::uint64_t k = 0; k < count; ++k) {
    const std::uint64_t id = first_id + k;
    for (std::uint64_t attempt = 0;; ++attempt) {
      const auto w = philox_words(seed, id, kSourceCounter + attempt);
      const Vec3 q(2.0 * unit_closed_open(w[0]) - 1.0, 2.0 * unit_closed_open(w[1]) - 1.0,
                   2.0 * unit_closed_open(w[2]) - 1.0);
      if (q.squaredNorm() < 1.0) {
        particles.push_back(centre + radius * q, id);
        break;
      }
    }
  }
  return count;
}

namespace {

// Parses up to three numbers separated by spaces, tabs or commas; true when exactly three.
bool parse_xyz(const std::string& line, Vec3& p) {
  const char* s = line.c_str();
  int found = 0;
  for (;;) {
    while (*s == ' ' || *s == '\t' || *s == ',' || *s == '\r') ++s;
    if (*s == '\0') break;
    if (found == 3) return false;
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(s, &end);
    if (end == s || errno == ERANGE) return false;
    p[found++] = v;
    s = end;
    if (*s != '\0' && *s != ' ' && *s != '\t' && *s != ',' && *s != '\r') return false;
  }
  return found == 3;
}

}  // namespace

std::uint64_t add_points_from_file(SoluteParticles& particles, const std::string& path,
                                   std::uint64_t first_id, const std::string& key) {
  std::ifstream in(path);
  if (!in) throw InputError(key, path, "a readable file of 'x y z' lines (metres)");
  std::string line;
  std::uint64_t count = 0;
  long line_number = 0;
  bool first_content = true;
  while (std::getline(in, line)) {
    ++line_number;
    const auto start = line.find_first_not_of(" \t\r,");
    if (start == std::string::npos || line[start] == '#') continue;
    Vec3 p;
    const bool ok = parse_xyz(line, p);
    const bool header = first_content && !ok;
    first_content = false;
    if (header) continue;
    if (!ok || !p.allFinite()) {
      throw InputError(key, path + ":" + std::to_string(line_number) + ": '" + line + "'",
                       "three finite numbers x y z (metres) per line");
    }
    particles.push_back(p, first_id + count);
    ++count;
  }
  return count;
}

}  // namespace rwmi
