#include "solver/io/atomic_file.hpp"

#include <unistd.h>

#include <fstream>
#include <stdexcept>
#include <system_error>

namespace rwmi::io {

namespace fs = std::filesystem;

fs::path temporary_path_for(const fs::path& final_path) {
  const std::string name =
      "." + final_path.filename().string() + ".tmp-" + std::to_string(static_cast<long>(getpid()));
  return final_path.parent_path() / name;
}

void write_atomically(const fs::path& final_path,
                      const std::function<void(const fs::path&)>& write) {
  const fs::path temporary = temporary_path_for(final_path);
  try {
    write(temporary);
    if (!fs::exists(temporary))
      throw std::runtime_error("writer produced no file for " + final_path.string());
    fs::rename(temporary, final_path);
  } catch (...) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    throw;
  }
}

void write_text_atomically(const fs::path& final_path, const std::string& text) {
  write_atomically(final_path, [&](const fs::path& temporary) {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) throw std::runtime_error("cannot write " + temporary.string());
  });
}

}  // namespace rwmi::io
