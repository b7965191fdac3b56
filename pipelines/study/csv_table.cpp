#include "pipelines/study/csv_table.hpp"

#include "solver/io/csv_series.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "solver/common/error.hpp"

namespace rwmi::study {

namespace {

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ",") + n;
  return s;
}

double parse_cell(const std::string& cell, const std::string& where, const std::string& line) {
  char* end = nullptr;
  const double v = std::strtod(cell.c_str(), &end);
  if (cell.empty() || end != cell.c_str() + cell.size() || !std::isfinite(v))
    throw InputError(where, line, "a row of finite numbers, one per header column");
  return v;
}

}  // namespace

CsvTable CsvTable::read(const std::filesystem::path& path,
                        const std::vector<std::string>& required) {
  std::ifstream in(path);
  std::string line;
  if (!in || !std::getline(in, line))
    throw InputError(path.string(), "missing or empty",
                     "a CSV file with the header row " + joined(required));
  CsvTable t;
  t.path_ = path;
  t.names_ = io::split_csv_line(line);
  for (const auto& name : required) {
    bool found = false;
    for (const auto& n : t.names_) found = found || n == name;
    if (!found)
      throw InputError(path.string() + " (header row)", line,
                       "columns " + joined(required) + " (missing: " + name + ")");
  }
  t.columns_.assign(t.names_.size(), {});
  long row = 1;
  while (std::getline(in, line)) {
    ++row;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const auto cells = io::split_csv_line(line);
    const std::string where = path.string() + ":" + std::to_string(row);
    if (cells.size() != t.names_.size())
      throw InputError(
          where, line,
          std::to_string(t.names_.size()) + " comma-separated cells (" + joined(t.names_) + ")");
    for (std::size_t c = 0; c < cells.size(); ++c)
      t.columns_[c].push_back(parse_cell(cells[c], where, line));
    ++t.rows_;
  }
  return t;
}

const std::vector<double>& CsvTable::column(const std::string& name) const {
  for (std::size_t c = 0; c < names_.size(); ++c)
    if (names_[c] == name) return columns_[c];
  throw InputError(path_.string(), name, "a column of the header row: " + joined(names_));
}

}  // namespace rwmi::study
