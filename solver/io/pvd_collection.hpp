#pragma once
// A ParaView collection (.pvd) listing one output series with explicit `timestep` values. It
// is rewritten (atomically) every time an entry is added, so the collection on disk always
// lists exactly the files written so far -- also after a crash.
#include <filesystem>
#include <string>
#include <vector>

#include "solver/common/state_buffer.hpp"

namespace rwmi::io {

class PvdCollection {
 public:
  struct Entry {
    double time_s;
    std::string file;  // relative to the folder of the .pvd file
  };

  explicit PvdCollection(std::filesystem::path pvd_path);

  // Appends (time, file) and rewrites the .pvd file.
  void add(double time_s, const std::string& relative_file);
  const std::vector<Entry>& entries() const { return entries_; }
  const std::filesystem::path& path() const { return path_; }
  std::string xml() const;
  // Checkpoints: the entries; restore_state rewrites the file with exactly them (a restart
  // forgets the entries written after the checkpoint until it writes them again).
  void save_state(StateWriter& out) const;
  // `rewrite_file` false: the entries only (a rank of a distributed run other than rank 0,
  // which does not own the file).
  void restore_state(StateReader& in, bool rewrite_file = true);

 private:
  std::filesystem::path path_;
  std::vector<Entry> entries_;
};

}  // namespace rwmi::io
