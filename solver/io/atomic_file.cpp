#include "solver/io/atomic_file.hpp"

#include <unistd.h>

#include <cerrno>

#include <fstream>
#include <stdexcept>
#include <system_error>

#include "solver/common/error.hpp"
#include "solver/common/temporary_name.hpp"

namespace rwmi::io {

namespace fs = std::filesystem;

fs::path temporary_path_for(const fs::path& final_path) {
  return unique_temporary_path(final_path);
}

void write_atomically(const fs::path& final_path,
                      const std::function<void(const fs::path&)>& write) {
  const fs::path temporary = temporary_path_for(final_path);
  try {
    errno = 0;
    write(temporary);
    if (!fs::exists(temporary)) throw std::runtime_error("the writer produced no file");
    fs::rename(temporary, final_path);
  } catch (const std::exception& e) {
    const int error_number = errno;
    std::error_code ignored;
    fs::remove(temporary, ignored);
    throw OutputError(final_path.string(), e.what(),
                      diagnose_write_failure(final_path.parent_path(), error_number));
  }
}

void write_text_atomically(const fs::path& final_path, const std::string& text) {
  write_atomically(final_path, [&](const fs::path& temporary) {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) throw std::runtime_error("the text could not be written");
  });
}

}  // namespace rwmi::io
