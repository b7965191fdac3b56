#pragma once
// A CSV time series appended during a run (e.g. bodies.csv): the file is created (truncated)
// with its header line, then each block of rows is appended with one write call, so that after
// a crash the file holds every block written so far (and, at worst, part of the last one when
// the process died inside that call). A restart from a checkpoint reopens the file at the
// length the checkpoint recorded, dropping the rows written after it.
#include <filesystem>
#include <string>
#include <vector>

#include "solver/common/state_buffer.hpp"

namespace rwmi::io {

class CsvSeries {
 public:
  // Creates `path` with `header` (comma-separated column names, no newline). Throws
  // rwmi::OutputError when the file cannot be written.
  CsvSeries(std::filesystem::path path, const std::string& header);
  // Continues `path` from a checkpointed state (save_state): the file is cut back to the
  // recorded length. StateError when the file is shorter than that or cannot be opened.
  CsvSeries(std::filesystem::path path, StateReader& state);
  ~CsvSeries();
  CsvSeries(const CsvSeries&) = delete;
  CsvSeries& operator=(const CsvSeries&) = delete;

  // Appends `rows` (each a full line without the newline) in one write.
  void append(const std::vector<std::string>& rows);

  const std::filesystem::path& path() const { return path_; }
  long long rows_written() const { return rows_; }
  // The bytes and rows written so far.
  void save_state(StateWriter& out) const;

 private:
  void write_all(const std::string& text);

  std::filesystem::path path_;
  int fd_ = -1;
  long long rows_ = 0;
  long long bytes_ = 0;
};

// Numbers for a CSV cell: the shortest "%.17g" form that reads back as the same double.
std::string csv_number(double value);

// Splits one CSV line at commas, trimming blanks and a trailing carriage return from each field.
std::vector<std::string> split_csv_line(const std::string& line);

}  // namespace rwmi::io
