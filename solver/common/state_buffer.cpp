#include "solver/common/state_buffer.hpp"

namespace rwmi {

void StateWriter::append(const void* data, std::size_t bytes) {
  const auto* p = static_cast<const std::uint8_t*>(data);
  bytes_.insert(bytes_.end(), p, p + bytes);
}

void StateWriter::put(const std::string& text) {
  put<std::uint64_t>(text.size());
  append(text.data(), text.size());
}

void StateWriter::put_vector(const std::vector<Vec3>& values) {
  put<std::uint64_t>(values.size());
  for (const Vec3& v : values) put(v);
}

void StateWriter::put_vector(const std::vector<Eigen::Quaterniond>& values) {
  put<std::uint64_t>(values.size());
  for (const Eigen::Quaterniond& q : values) put(q);
}

void StateWriter::put_bytes(const void* data, std::size_t bytes) {
  put<std::uint64_t>(bytes);
  append(data, bytes);
}

void StateWriter::put_bytes_by_reference(const void* data, std::size_t bytes) {
  put<std::uint64_t>(bytes);
  references_.push_back({bytes_.size(), static_cast<const std::uint8_t*>(data), bytes});
}

StateReader::StateReader(const std::uint8_t* data, std::size_t bytes, std::string what)
    : at_(data), end_(data + bytes), what_(std::move(what)) {}

void StateReader::fail(const std::string& why) const {
  throw StateError(what_ + ": " + why);
}

void StateReader::copy(void* out, std::size_t bytes) {
  if (bytes > remaining())
    fail("ends early (" + std::to_string(bytes) + " bytes wanted, " + std::to_string(remaining()) +
         " left)");
  if (bytes > 0) std::memcpy(out, at_, bytes);
  at_ += bytes;
}

Vec3 StateReader::get_vec3() {
  Vec3 v;
  copy(v.data(), 3 * sizeof(double));
  return v;
}

Eigen::Quaterniond StateReader::get_quat() {
  Eigen::Quaterniond q;
  copy(q.coeffs().data(), 4 * sizeof(double));
  return q;
}

std::string StateReader::get_string() {
  std::string text(get_length(1), '\0');
  copy(text.data(), text.size());
  return text;
}

std::size_t StateReader::get_length(std::size_t element) {
  const auto n = get<std::uint64_t>();
  if (element > 0 && n > remaining() / element)
    fail("a length of " + std::to_string(n) + " does not fit in the " +
         std::to_string(remaining()) + " bytes left");
  return static_cast<std::size_t>(n);
}

std::vector<Vec3> StateReader::get_vec3_vector() {
  std::vector<Vec3> values(get_length(3 * sizeof(double)));
  for (Vec3& v : values) v = get_vec3();
  return values;
}

std::vector<Eigen::Quaterniond> StateReader::get_quat_vector() {
  std::vector<Eigen::Quaterniond> values(get_length(4 * sizeof(double)));
  for (Eigen::Quaterniond& q : values) q = get_quat();
  return values;
}

void StateReader::get_bytes_into(void* out, std::size_t bytes) {
  const std::size_t n = get_length(1);
  if (n != bytes)
    fail("holds " + std::to_string(n) + " bytes where " + std::to_string(bytes) +
         " are expected (another lattice size or precision)");
  copy(out, bytes);
}

void StateReader::expect(std::uint64_t stored, std::uint64_t expected,
                         const std::string& what) const {
  if (stored != expected)
    fail(what + " is " + std::to_string(stored) + " in the checkpoint but " +
         std::to_string(expected) + " in the scene");
}

void StateReader::expect_end() const {
  if (at_ != end_) fail(std::to_string(remaining()) + " bytes left unread");
}

}  // namespace rwmi
