#pragma once
// Files of the stress parts: CSV tables and markdown tables from the same rows, written to a
// temporary name and renamed (solver/io/atomic_file.hpp), and the log-x line charts (vis/).
#include <filesystem>
#include <string>
#include <vector>

#include "vis/chart.hpp"

namespace rwmi::stress {

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

std::string number(double v, int digits = 4);  // %.<digits>g; "inf"/"nan" spelled out
std::string csv_text(const Table& t);
std::string markdown_text(const Table& t);
void write_file(const std::filesystem::path& path, const std::string& text,
                std::vector<std::filesystem::path>& written);
void write_chart(const std::filesystem::path& path, const vis::ChartSpec& spec,
                 std::vector<std::filesystem::path>& written);

}  // namespace rwmi::stress
