#include "pipelines/stress/stress_output.hpp"

#include <cmath>
#include <cstdio>

#include "solver/io/atomic_file.hpp"

namespace rwmi::stress {

std::string number(double v, int digits) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

namespace {
std::string joined(const std::vector<std::string>& cells, const char* sep) {
  std::string line;
  for (std::size_t i = 0; i < cells.size(); ++i) line += (i ? sep : "") + cells[i];
  return line;
}
}  // namespace

std::string csv_text(const Table& t) {
  std::string text = joined(t.header, ",") + "\n";
  for (const auto& row : t.rows) text += joined(row, ",") + "\n";
  return text;
}

std::string markdown_text(const Table& t) {
  std::string text = "| " + joined(t.header, " | ") + " |\n|";
  for (std::size_t i = 0; i < t.header.size(); ++i) text += "---|";
  text += "\n";
  for (const auto& row : t.rows) text += "| " + joined(row, " | ") + " |\n";
  return text;
}

void write_file(const std::filesystem::path& path, const std::string& text,
                std::vector<std::filesystem::path>& written) {
  io::write_text_atomically(path, text);
  written.push_back(path);
}

void write_chart(const std::filesystem::path& path, const vis::ChartSpec& spec,
                 std::vector<std::filesystem::path>& written) {
  vis::render_line_chart(spec, path.string());
  written.push_back(path);
}

}  // namespace rwmi::stress
