#pragma once
// CSV files written by the program, read back by tests: the rows as maps column name -> cell
// text (a header row first; cells split at commas).
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace rwmi_testing {

using CsvRow = std::map<std::string, std::string>;

inline std::vector<CsvRow> read_csv_rows(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  std::stringstream h(line);
  for (std::string cell; std::getline(h, cell, ',');) header.push_back(cell);
  std::vector<CsvRow> rows;
  while (std::getline(in, line)) {
    std::stringstream r(line);
    CsvRow row;
    std::string cell;
    for (std::size_t k = 0; k < header.size() && std::getline(r, cell, ','); ++k)
      row[header[k]] = cell;
    rows.push_back(row);
  }
  return rows;
}

// Column `name` of every row ("" where a row has no such cell).
inline std::vector<std::string> csv_column(const std::filesystem::path& file,
                                           const std::string& name) {
  std::vector<std::string> values;
  for (const CsvRow& row : read_csv_rows(file)) {
    const auto it = row.find(name);
    values.push_back(it == row.end() ? "" : it->second);
  }
  return values;
}

}  // namespace rwmi_testing
