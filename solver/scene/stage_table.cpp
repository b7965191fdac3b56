#include "solver/scene/stage_table.hpp"

#include <cstdio>

namespace rwmi::scene {

int StageTable::add(const std::string& name) {
  for (std::size_t i = 0; i < rows_.size(); ++i)
    if (rows_[i].name == name) return static_cast<int>(i);
  rows_.push_back({name, 0.0, 0});
  return static_cast<int>(rows_.size()) - 1;
}

void StageTable::record(int stage, double seconds) {
  Row& row = rows_.at(static_cast<std::size_t>(stage));
  row.seconds += seconds;
  ++row.calls;
}

void StageTable::add_seconds(int stage, double seconds) {
  rows_.at(static_cast<std::size_t>(stage)).seconds += seconds;
}

void StageTable::save_state(StateWriter& out) const {
  out.put<std::uint64_t>(rows_.size());
  for (const Row& row : rows_) {
    out.put(row.name);
    out.put(row.seconds);
    out.put<std::int64_t>(row.calls);
  }
}

void StageTable::restore_state(StateReader& in) {
  const std::size_t n = in.get_length(8);
  for (std::size_t i = 0; i < n; ++i) {
    const std::string name = in.get_string();
    Row& row = rows_[static_cast<std::size_t>(add(name))];
    row.seconds = in.get<double>();
    row.calls = in.get<std::int64_t>();
  }
}

double StageTable::seconds(const std::string& name) const {
  for (const Row& row : rows_)
    if (row.name == name) return row.seconds;
  return 0.0;
}

double StageTable::total_seconds() const {
  double total = 0.0;
  for (const Row& row : rows_) total += row.seconds;
  return total;
}

std::string StageTable::text(double run_wall_s) const {
  std::string out = "stage                 wall [s]   share   per call [ms]    calls\n";
  char line[160];
  for (const Row& row : rows_) {
    std::snprintf(line, sizeof line, "  %-18s %10.3f %6.1f%% %15.3f %8lld\n", row.name.c_str(),
                  row.seconds, run_wall_s > 0 ? 100.0 * row.seconds / run_wall_s : 0.0,
                  row.calls > 0 ? 1e3 * row.seconds / static_cast<double>(row.calls) : 0.0,
                  row.calls);
    out += line;
  }
  std::snprintf(line, sizeof line, "  %-18s %10.3f %6.1f%%\n", "setup and other",
                run_wall_s - total_seconds(),
                run_wall_s > 0 ? 100.0 * (run_wall_s - total_seconds()) / run_wall_s : 0.0);
  return out + line;
}

nlohmann::json StageTable::to_json(double run_wall_s) const {
  nlohmann::json out = nlohmann::json::array();
  for (const Row& row : rows_)
    out.push_back({{"stage", row.name},
                   {"wall_time_s", row.seconds},
                   {"calls", row.calls},
                   {"share", run_wall_s > 0 ? row.seconds / run_wall_s : 0.0}});
  return out;
}

StageClock::StageClock(StageTable& table, int stage) : table_(table), stage_(stage) {}

StageClock::~StageClock() {
  table_.record(stage_, clock_.seconds());
}

}  // namespace rwmi::scene
