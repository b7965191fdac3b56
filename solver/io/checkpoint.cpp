#include "solver/io/checkpoint.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <iterator>
#include <system_error>

#include "solver/common/error.hpp"
#include "solver/common/temporary_name.hpp"

namespace rwmi::io {

namespace fs = std::filesystem;

namespace {

constexpr char kMagic[8] = {'R', 'W', 'M', 'I', 'C', 'K', 'P', 'T'};
constexpr char kEndMagic[8] = {'R', 'W', 'M', 'I', 'E', 'N', 'D', '!'};
constexpr std::uint32_t kByteOrder = 0x01020304;
constexpr const char* kStateFile = "state.bin";
constexpr const char* kSceneFile = "scene.json";

template <class T>
void append(std::vector<std::uint8_t>& out, const T& value) {
  const auto* p = reinterpret_cast<const std::uint8_t*>(&value);
  out.insert(out.end(), p, p + sizeof value);
}

[[noreturn]] void refuse(const fs::path& file, const std::string& why) {
  throw InputError("--restart", "\"" + file.string() + "\"",
                   "a complete rwmi checkpoint of format version " +
                       std::to_string(kCheckpointVersion) + "; this file " + why);
}

// Reads the bytes of a state.bin in order; any read past the end is a truncated file.
class Cursor {
 public:
  Cursor(const std::vector<std::uint8_t>& bytes, const fs::path& file)
      : bytes_(bytes), file_(file) {}
  template <class T>
  T get(const char* what) {
    T value;
    take(&value, sizeof value, what);
    return value;
  }
  void take(void* out, std::size_t n, const char* what) {
    if (n > bytes_.size() - at_)
      refuse(file_, std::string("is truncated (it ends inside ") + what + ", at byte " +
                        std::to_string(bytes_.size()) + ")");
    std::memcpy(out, bytes_.data() + at_, n);
    at_ += n;
  }
  std::size_t at() const { return at_; }
  std::size_t left() const { return bytes_.size() - at_; }

 private:
  const std::vector<std::uint8_t>& bytes_;
  const fs::path& file_;
  std::size_t at_ = 0;
};

[[noreturn]] void throw_write_error(const fs::path& path, const std::string& what, int error) {
  throw OutputError(path.string(), what, diagnose_write_failure(path.parent_path(), error));
}

using Chunk = std::function<void(const std::uint8_t*, std::size_t)>;

// Creates `path`, lets `emit` write its bytes in chunks, fsyncs it and closes it.
void write_synced(const fs::path& path, const std::function<void(const Chunk&)>& emit) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw_write_error(path, "the checkpoint file could not be created", errno);
  auto fail = [&](const char* what, int error) {
    ::close(fd);
    throw_write_error(path, what, error);
  };
  emit([&](const std::uint8_t* p, std::size_t bytes) {
    std::size_t done = 0;
    while (done < bytes) {
      const ssize_t n = ::write(fd, p + done, bytes - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) fail("the checkpoint file could not be written", n < 0 ? errno : ENOSPC);
      done += static_cast<std::size_t>(n);
    }
  });
  if (::fsync(fd) != 0) fail("the checkpoint file could not be synced to disk", errno);
  if (::close(fd) != 0) throw_write_error(path, "the checkpoint file could not be closed", errno);
}

void sync_folder(const fs::path& folder) {
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) throw_write_error(folder, "the checkpoint folder could not be opened", errno);
  const int rc = ::fsync(fd);
  const int error = errno;
  ::close(fd);
  if (rc != 0) throw_write_error(folder, "the checkpoint folder could not be synced", error);
}

// The step of a final checkpoint folder name "step_<digits>", or -1.
long long step_of(const std::string& name) {
  if (name.size() < 6 || name.compare(0, 5, "step_") != 0) return -1;
  long long step = 0;
  for (std::size_t i = 5; i < name.size(); ++i) {
    if (name[i] < '0' || name[i] > '9' || step > 100000000000000LL) return -1;
    step = step * 10 + (name[i] - '0');
  }
  return step;
}

std::vector<std::pair<long long, fs::path>> final_folders(const fs::path& folder) {
  std::vector<std::pair<long long, fs::path>> found;
  std::error_code error;
  for (fs::directory_iterator it(folder, error), end; !error && it != end; it.increment(error)) {
    const long long step = step_of(it->path().filename().string());
    if (step >= 0 && it->is_directory()) found.emplace_back(step, it->path());
  }
  std::sort(found.begin(), found.end());
  return found;
}

std::vector<std::uint8_t> read_bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) refuse(file, "cannot be read (" + std::string(std::strerror(errno)) + ")");
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), {});
}

}  // namespace

std::uint64_t fnv1a64(const void* data, std::size_t bytes, std::uint64_t hash) {
  const auto* p = static_cast<const std::uint8_t*>(data);
  for (std::size_t i = 0; i < bytes; ++i) {
    hash ^= p[i];
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

const CheckpointSection& Checkpoint::section(const std::string& name) const {
  for (const CheckpointSection& s : sections)
    if (s.name == name) return s;
  refuse(state_file(), "has no section \"" + name + "\" (written by another scene or version)");
}

CheckpointSection checkpoint_section(std::string name, StateWriter&& state) {
  CheckpointSection s;
  s.name = std::move(name);
  s.bytes = state.take();
  s.references = state.take_references();
  return s;
}

namespace {

// Calls piece(data, bytes) for the payload of `s` in order: owned bytes and referenced arrays.
template <class Piece>
void for_payload(const CheckpointSection& s, Piece&& piece) {
  std::size_t at = 0;
  for (const StateWriter::Reference& r : s.references) {
    piece(s.bytes.data() + at, r.at - at);
    piece(r.data, r.size);
    at = r.at;
  }
  piece(s.bytes.data() + at, s.bytes.size() - at);
}

// Emits the bytes of state.bin in order as chunks: sink(data, bytes, is_payload). The trailer's
// checksum covers every byte that is not a section payload (each payload has its own).
template <class Sink>
void emit_checkpoint(const std::vector<CheckpointSection>& sections, Sink&& sink) {
  std::uint64_t table = 0xcbf29ce484222325ULL;
  std::vector<std::uint8_t> part;
  auto flush_part = [&] {
    table = fnv1a64(part.data(), part.size(), table);
    sink(part.data(), part.size());
    part.clear();
  };
  part.insert(part.end(), std::begin(kMagic), std::end(kMagic));
  append(part, kCheckpointVersion);
  append(part, kByteOrder);
  append(part, static_cast<std::uint32_t>(sections.size()));
  append(part, std::uint32_t{0});
  for (const CheckpointSection& s : sections) {
    append(part, static_cast<std::uint32_t>(s.name.size()));
    part.insert(part.end(), s.name.begin(), s.name.end());
    std::uint64_t length = 0, checksum = 0xcbf29ce484222325ULL;
    for_payload(s, [&](const std::uint8_t* data, std::size_t bytes) {
      length += bytes;
      checksum = fnv1a64(data, bytes, checksum);
    });
    append(part, length);
    append(part, checksum);
    flush_part();
    for_payload(s, [&](const std::uint8_t* data, std::size_t bytes) { sink(data, bytes); });
  }
  flush_part();
  append(part, table);
  part.insert(part.end(), std::begin(kEndMagic), std::end(kEndMagic));
  sink(part.data(), part.size());
}

}  // namespace

std::vector<std::uint8_t> encode_checkpoint(const std::vector<CheckpointSection>& sections) {
  std::vector<std::uint8_t> out;
  emit_checkpoint(sections, [&](const std::uint8_t* data, std::size_t bytes) {
    out.insert(out.end(), data, data + bytes);
  });
  return out;
}

std::vector<CheckpointSection> decode_checkpoint(const std::vector<std::uint8_t>& bytes,
                                                 const fs::path& file) {
  Cursor in(bytes, file);
  char magic[8];
  in.take(magic, sizeof magic, "the header");
  if (std::memcmp(magic, kMagic, sizeof magic) != 0)
    refuse(file, "is not an rwmi checkpoint (wrong magic)");
  const auto version = in.get<std::uint32_t>("the header");
  if (version != kCheckpointVersion) refuse(file, "has format version " + std::to_string(version));
  if (in.get<std::uint32_t>("the header") != kByteOrder)
    refuse(file, "was written with another byte order");
  const auto count = in.get<std::uint32_t>("the header");
  in.get<std::uint32_t>("the header");
  if (bytes.size() < 16 || std::memcmp(bytes.data() + bytes.size() - 8, kEndMagic, 8) != 0)
    refuse(file, "is truncated (no end marker)");
  std::uint64_t stored_table;
  std::memcpy(&stored_table, bytes.data() + bytes.size() - 16, 8);
  std::uint64_t table = fnv1a64(bytes.data(), in.at());  // the header
  if (count > in.left() / 20)  // a section takes at least 20 bytes (lengths, checksum)
    refuse(file, "is corrupt (its section count " + std::to_string(count) + " cannot fit)");
  std::vector<CheckpointSection> sections(count);
  for (CheckpointSection& s : sections) {
    const std::size_t entry = in.at();
    const auto name_length = in.get<std::uint32_t>("a section name");
    if (name_length > 256 || name_length > in.left()) refuse(file, "has a bad section name");
    s.name.resize(name_length);
    in.take(s.name.data(), name_length, "a section name");
    const auto length = in.get<std::uint64_t>("a section length");
    const auto checksum = in.get<std::uint64_t>("a section checksum");
    table = fnv1a64(bytes.data() + entry, in.at() - entry, table);
    if (length > in.left()) refuse(file, "is truncated (in section \"" + s.name + "\")");
    s.bytes.resize(static_cast<std::size_t>(length));
    in.take(s.bytes.data(), s.bytes.size(), "a section");
    if (fnv1a64(s.bytes.data(), s.bytes.size()) != checksum)
      refuse(file, "is corrupt (the checksum of section \"" + s.name + "\" does not match)");
  }
  if (in.left() != 16) refuse(file, "has bytes after its last section");
  if (table != stored_table)
    refuse(file, "is corrupt (the checksum of its header and section table does not match)");
  return sections;
}

CheckpointStore::CheckpointStore(const fs::path& output_dir, int keep)
    : folder_(output_dir / "checkpoints"), keep_(std::max(1, keep)) {}

std::string CheckpointStore::folder_name(long long step) {
  char name[40];
  std::snprintf(name, sizeof name, "step_%08lld", step);
  return name;
}

void CheckpointStore::write(long long step, const std::string& scene_json,
                            const std::vector<CheckpointSection>& sections,
                            const std::function<void()>& before_removing) {
  std::error_code error;
  fs::create_directories(folder_, error);
  if (!fs::is_directory(folder_))  // e.g. a file where the folder should be: not writable
    throw OutputError(folder_.string(), "the checkpoint folder could not be created",
                      fs::exists(folder_) ? ENOTDIR : (error ? error.value() : ENOENT));
  const fs::path target = folder_ / folder_name(step);
  const fs::path temporary = unique_temporary_path(target);
  try {
    if (!fs::create_directory(temporary, error) || error)
      throw_write_error(temporary, "the checkpoint folder could not be created",
                        error ? error.value() : EEXIST);
    write_synced(temporary / kStateFile,
                 [&](const Chunk& write) { emit_checkpoint(sections, write); });
    write_synced(temporary / kSceneFile, [&](const Chunk& write) {
      write(reinterpret_cast<const std::uint8_t*>(scene_json.data()), scene_json.size());
    });
    sync_folder(temporary);
    if (fs::exists(target)) {  // a checkpoint of the same step (a repeated restart): replace it
      const fs::path old = unique_temporary_path(target);
      fs::rename(target, old);
      fs::rename(temporary, target);
      fs::remove_all(old, error);
    } else {
      fs::rename(temporary, target);
    }
    sync_folder(folder_);
  } catch (const fs::filesystem_error& e) {
    fs::remove_all(temporary, error);
    throw OutputError(target.string(), e.what(), diagnose_write_failure(folder_, e.code().value()));
  } catch (...) {
    fs::remove_all(temporary, error);
    throw;
  }
  if (before_removing) before_removing();
  remove_older();
}

// Keeps the newest keep_ complete checkpoints; also removes temporary folders that killed runs
// left (hidden ".step_*.tmp-*" names: unfinished or being removed, never read).
void CheckpointStore::remove_older() {
  std::error_code error;
  const auto found = final_folders(folder_);
  for (std::size_t i = 0; i + static_cast<std::size_t>(keep_) < found.size(); ++i) {
    // Renamed away first: a crash while its files are removed must not leave a folder under a
    // final name that lacks some of them.
    const fs::path doomed = unique_temporary_path(found[i].second);
    fs::rename(found[i].second, doomed, error);
    if (!error) fs::remove_all(doomed, error);
  }
  const std::string own = ".tmp-" + std::to_string(static_cast<long>(getpid())) + "-";
  for (fs::directory_iterator it(folder_, error), end; !error && it != end; it.increment(error)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(".step_", 0) == 0 && name.find(".tmp-") != std::string::npos &&
        name.find(own) == std::string::npos) {
      std::error_code ignored;
      fs::remove_all(it->path(), ignored);
    }
  }
}

void remove_checkpoints(const fs::path& output_dir) {
  std::error_code error;
  for (const auto& found : final_folders(output_dir / "checkpoints")) {
    const fs::path doomed = unique_temporary_path(found.second);
    fs::rename(found.second, doomed, error);
    if (!error) fs::remove_all(doomed, error);
  }
}

namespace {

fs::path checkpoints_folder(const fs::path& dir) {
  return dir.filename() == "checkpoints" || !fs::is_directory(dir / "checkpoints")
             ? dir
             : dir / "checkpoints";
}

// The checkpoint in `found` (a final folder) read and checked.
Checkpoint read_checkpoint_folder(long long step, const fs::path& folder) {
  Checkpoint c;
  c.step = step;
  c.folder = folder;
  c.sections = decode_checkpoint(read_bytes(c.state_file()), c.state_file());
  const fs::path scene = c.folder / kSceneFile;
  std::ifstream in(scene, std::ios::binary);
  if (!in) refuse(scene, "cannot be read");
  c.scene_json.assign(std::istreambuf_iterator<char>(in), {});
  return c;
}

}  // namespace

std::vector<long long> complete_checkpoint_steps(const fs::path& dir) {
  std::vector<long long> steps;
  for (const auto& f : final_folders(checkpoints_folder(dir))) steps.push_back(f.first);
  return steps;
}

Checkpoint read_newest_checkpoint(const fs::path& dir) {
  const fs::path folder = checkpoints_folder(dir);
  const auto found = final_folders(folder);
  if (found.empty())
    throw InputError("--restart", "\"" + dir.string() + "\"",
                     "an output folder holding a complete checkpoint (checkpoints/step_<N>/, "
                     "written with output.checkpoint); none found in \"" +
                         folder.string() + "\"");
  return read_checkpoint_folder(found.back().first, found.back().second);
}

Checkpoint read_checkpoint_of_step(const fs::path& dir, long long step) {
  const fs::path folder = checkpoints_folder(dir);
  for (const auto& f : final_folders(folder))
    if (f.first == step) return read_checkpoint_folder(step, f.second);
  throw InputError("--restart", "\"" + dir.string() + "\"",
                   "an output folder holding the complete checkpoint of step " +
                       std::to_string(step) + " (the newest step every rank completed); not in \"" +
                       folder.string() + "\"");
}

}  // namespace rwmi::io
