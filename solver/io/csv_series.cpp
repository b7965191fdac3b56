#include "solver/io/csv_series.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "solver/common/error.hpp"
#include "solver/common/temporary_name.hpp"

namespace rwmi::io {

CsvSeries::CsvSeries(std::filesystem::path path, const std::string& header)
    : path_(std::move(path)) {
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw OutputError(path_.string(), "the file could not be created",
                      diagnose_write_failure(path_.parent_path(), errno));
  write_all(header + "\n");
}

CsvSeries::CsvSeries(std::filesystem::path path, StateReader& state) : path_(std::move(path)) {
  bytes_ = state.get<std::int64_t>();
  rows_ = state.get<std::int64_t>();
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CLOEXEC);
  struct stat info {};
  if (fd_ < 0 || ::fstat(fd_, &info) != 0)
    state.fail(path_.string() + " cannot be opened to continue it");
  if (info.st_size < bytes_)
    state.fail(path_.string() + " is shorter (" + std::to_string(info.st_size) +
               " bytes) than when the checkpoint was written (" + std::to_string(bytes_) + ")");
  if (::ftruncate(fd_, bytes_) != 0 || ::lseek(fd_, bytes_, SEEK_SET) != bytes_)
    throw OutputError(path_.string(), "the file could not be cut back to the checkpoint",
                      diagnose_write_failure(path_.parent_path(), errno));
}

CsvSeries::~CsvSeries() {
  if (fd_ >= 0) ::close(fd_);
}

void CsvSeries::append(const std::vector<std::string>& rows) {
  std::string block;
  for (const std::string& row : rows) {
    block += row;
    block += '\n';
  }
  write_all(block);
  rows_ += static_cast<long long>(rows.size());
}

void CsvSeries::write_all(const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd_, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0)
      throw OutputError(path_.string(), "the rows could not be appended",
                        diagnose_write_failure(path_.parent_path(), n < 0 ? errno : ENOSPC));
    done += static_cast<std::size_t>(n);
  }
  bytes_ += static_cast<long long>(text.size());
}

void CsvSeries::save_state(StateWriter& out) const {
  out.put<std::int64_t>(bytes_);
  out.put<std::int64_t>(rows_);
}

std::string csv_number(double value) {
  char text[32];
  for (int digits = 15; digits <= 17; ++digits) {
    std::snprintf(text, sizeof text, "%.*g", digits, value);
    if (std::strtod(text, nullptr) == value) break;
  }
  return text;
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  std::string field;
  while (std::getline(in, field, ',')) {
    field.erase(0, field.find_first_not_of(" \t\r"));
    field.erase(field.find_last_not_of(" \t\r") + 1);
    out.push_back(field);
  }
  return out;
}

}  // namespace rwmi::io
