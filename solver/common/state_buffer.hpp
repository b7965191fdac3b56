#pragma once
// Binary state buffers for checkpoints (solver/io/checkpoint.hpp writes them to disk): each
// module appends its state to a StateWriter and reads it back, in the same order, from a
// StateReader. Values are stored as their native bytes (little-endian x86-64; the checkpoint
// file header records the byte order), so a double comes back bit for bit. Reading past the
// end or a length that does not fit throws StateError (a truncated or foreign checkpoint).
#include <Eigen/Geometry>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "solver/common/pose.hpp"
#include "solver/common/vec.hpp"

namespace rwmi {

class StateError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class StateWriter {
 public:
  template <class T>
  void put(const T& value) {
    static_assert(std::is_arithmetic_v<T> || std::is_enum_v<T>, "plain values only");
    append(&value, sizeof value);
  }
  void put(const Vec3& v) { append(v.data(), 3 * sizeof(double)); }
  void put(const Eigen::Quaterniond& q) { append(q.coeffs().data(), 4 * sizeof(double)); }
  void put(const Pose& p) {
    put(p.position);
    put(p.orientation);
  }
  void put(const std::string& text);
  // A vector of plain values: its length, then its elements.
  template <class T>
  void put_vector(const std::vector<T>& values) {
    static_assert(std::is_arithmetic_v<T> || std::is_enum_v<T>, "plain values only");
    put<std::uint64_t>(values.size());
    append(values.data(), values.size() * sizeof(T));
  }
  void put_vector(const std::vector<Vec3>& values);
  void put_vector(const std::vector<Eigen::Quaterniond>& values);
  // Raw bytes with their length.
  void put_bytes(const void* data, std::size_t bytes);
  // The same for a large array without copying it (the populations of a lattice): its length
  // is stored, the array only referenced, so it must not change until the contents have been
  // written out (a checkpoint is written right after the state is saved). Read back with
  // get_bytes_into like put_bytes.
  void put_bytes_by_reference(const void* data, std::size_t bytes);

  // A referenced array and where it goes: before owned byte `at`.
  struct Reference {
    std::size_t at;
    const std::uint8_t* data;
    std::size_t size;
  };
  // The owned bytes; the contents are these with references() inserted.
  const std::vector<std::uint8_t>& bytes() const { return bytes_; }
  const std::vector<Reference>& references() const { return references_; }
  std::vector<std::uint8_t> take() { return std::move(bytes_); }
  std::vector<Reference> take_references() { return std::move(references_); }

 private:
  void append(const void* data, std::size_t bytes);
  std::vector<std::uint8_t> bytes_;
  std::vector<Reference> references_;
};

class StateReader {
 public:
  // Reads [data, data + bytes); `what` names the state in error messages (e.g. "section dem").
  StateReader(const std::uint8_t* data, std::size_t bytes, std::string what);

  template <class T>
  T get() {
    static_assert(std::is_arithmetic_v<T> || std::is_enum_v<T>, "plain values only");
    T value;
    copy(&value, sizeof value);
    return value;
  }
  Vec3 get_vec3();
  Eigen::Quaterniond get_quat();
  Pose get_pose() {
    Pose p;
    p.position = get_vec3();
    p.orientation = get_quat();
    return p;
  }
  std::string get_string();
  // A length written by put_vector, checked against what is left (elements of `element` bytes).
  std::size_t get_length(std::size_t element);
  template <class T>
  std::vector<T> get_vector() {
    static_assert(std::is_arithmetic_v<T> || std::is_enum_v<T>, "plain values only");
    std::vector<T> values(get_length(sizeof(T)));
    copy(values.data(), values.size() * sizeof(T));
    return values;
  }
  std::vector<Vec3> get_vec3_vector();
  std::vector<Eigen::Quaterniond> get_quat_vector();
  // Bytes written by put_bytes into `out`, which must have exactly that size.
  void get_bytes_into(void* out, std::size_t bytes);

  // A count read back must equal the one the restored object has (e.g. the body count).
  void expect(std::uint64_t stored, std::uint64_t expected, const std::string& what) const;
  std::size_t remaining() const { return static_cast<std::size_t>(end_ - at_); }
  // Throws unless every byte was read (a section longer than its reader: another version).
  void expect_end() const;
  [[noreturn]] void fail(const std::string& why) const;

 private:
  void copy(void* out, std::size_t bytes);
  const std::uint8_t* at_;
  const std::uint8_t* end_;
  std::string what_;
};

}  // namespace rwmi
