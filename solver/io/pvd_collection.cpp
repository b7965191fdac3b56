#include "solver/io/pvd_collection.hpp"

#include <cstdio>

#include "solver/io/atomic_file.hpp"

namespace rwmi::io {

PvdCollection::PvdCollection(std::filesystem::path pvd_path) : path_(std::move(pvd_path)) {}

void PvdCollection::add(double time_s, const std::string& relative_file) {
  entries_.push_back({time_s, relative_file});
  write_text_atomically(path_, xml());
}

void PvdCollection::save_state(StateWriter& out) const {
  out.put<std::uint64_t>(entries_.size());
  for (const Entry& entry : entries_) {
    out.put(entry.time_s);
    out.put(entry.file);
  }
}

void PvdCollection::restore_state(StateReader& in, bool rewrite_file) {
  entries_.resize(in.get_length(16));
  for (Entry& entry : entries_) {
    entry.time_s = in.get<double>();
    entry.file = in.get_string();
  }
  if (!rewrite_file) return;
  if (!entries_.empty()) {
    write_text_atomically(path_, xml());
  } else {
    std::error_code ignored;
    std::filesystem::remove(path_, ignored);
  }
}

std::string PvdCollection::xml() const {
  std::string text =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\" "
      "header_type=\"UInt64\">\n"
      "  <Collection>\n";
  for (const Entry& entry : entries_) {
    char time[40];
    std::snprintf(time, sizeof time, "%.17g", entry.time_s);
    text += "    <DataSet timestep=\"" + std::string(time) + "\" group=\"\" part=\"0\" file=\"" +
            entry.file + "\"/>\n";
  }
  text += "  </Collection>\n</VTKFile>\n";
  return text;
}

}  // namespace rwmi::io
