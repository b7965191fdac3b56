#pragma once
// A numeric CSV file with a header row, read whole (the study's inputs: profile_z.csv,
// dispersion.csv). Columns are found by name; a missing file, a missing column or a cell that
// is not a finite number is an InputError naming the file (and row).
#include <filesystem>
#include <string>
#include <vector>

namespace rwmi::study {

class CsvTable {
 public:
  // Reads `path`; every name in `required` must be a column of the header row.
  static CsvTable read(const std::filesystem::path& path, const std::vector<std::string>& required);

  const std::vector<double>& column(const std::string& name) const;
  std::size_t rows() const { return rows_; }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  std::vector<std::string> names_;
  std::vector<std::vector<double>> columns_;
  std::size_t rows_ = 0;
};

}  // namespace rwmi::study
