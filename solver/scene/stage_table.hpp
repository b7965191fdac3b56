#pragma once
// Wall time of each named stage of the time step (DESIGN.md, "One time step"), in the order the
// stages were added: the run summary prints it as one table and summary.json carries it.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "solver/common/state_buffer.hpp"
#include "solver/common/timer.hpp"

namespace rwmi::scene {

class StageTable {
 public:
  struct Row {
    std::string name;
    double seconds = 0.0;
    long long calls = 0;
  };

  // The row of `name`, added at the end if new; returns its index.
  int add(const std::string& name);
  void record(int stage, double seconds);       // one call of the stage
  void add_seconds(int stage, double seconds);  // time outside its calls (e.g. a final movie)
  const std::vector<Row>& rows() const { return rows_; }
  double seconds(const std::string& name) const;  // 0 for a stage that is not in the table
  double total_seconds() const;

  // "stage  wall s  share  ms/call" lines; share of `run_wall_s`.
  std::string text(double run_wall_s) const;
  nlohmann::json to_json(double run_wall_s) const;  // [{"stage", "wall_time_s", "calls", "share"}]
  // Checkpoints: the rows (name, seconds, calls); a restored row is added when new, so a
  // restart's table continues the one of the checkpointed run.
  void save_state(StateWriter& out) const;
  void restore_state(StateReader& in);

 private:
  std::vector<Row> rows_;
};

// Times the enclosing scope into one row of a table.
class StageClock {
 public:
  StageClock(StageTable& table, int stage);
  ~StageClock();
  StageClock(const StageClock&) = delete;
  StageClock& operator=(const StageClock&) = delete;

 private:
  StageTable& table_;
  int stage_;
  Stopwatch clock_;
};

}  // namespace rwmi::scene
