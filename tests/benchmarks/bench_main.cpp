// rwmi-bench runner: runs every registered Google Benchmark of the project (tests/benchmarks/
// bench_<module>.cpp), prints one table and writes bench.csv with the columns
//   benchmark,variant,threads,metric,value,unit
// one row per user counter. Naming contract: a benchmark is named
// "<benchmark>/<variant>/threads:<N>" and its counters are keyed "<metric> [<unit>]".
//
// Usage: rwmi-bench [--csv PATH] [Google Benchmark flags, e.g. --benchmark_filter=rwm]
// (default PATH ./bench.csv). A run that produces no rows (--benchmark_list_tests, a filter
// that matches nothing) writes no file.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct Row {
  std::string benchmark, variant;
  int threads = 0;
  std::string metric;
  double value = 0.0;
  std::string unit;
};

// "<benchmark>/<variant...>/threads:<N>" -> parts; tokens Google Benchmark may append
// (iterations:, min_time:, repeats:, real_time, ...) are not part of the variant.
void split_name(const std::string& name, Row& row) {
  std::vector<std::string> parts;
  std::stringstream s(name);
  for (std::string part; std::getline(s, part, '/');) parts.push_back(part);
  row.benchmark = parts.empty() ? name : parts[0];
  row.variant.clear();
  row.threads = 1;
  for (std::size_t i = 1; i < parts.size(); ++i) {
    const std::string& p = parts[i];
    if (p.rfind("threads:", 0) == 0) {
      row.threads = std::atoi(p.c_str() + 8);
    } else if (p.rfind("iterations:", 0) == 0 || p.rfind("min_time:", 0) == 0 ||
               p.rfind("repeats:", 0) == 0 || p == "real_time" || p == "manual_time" ||
               p == "process_time") {
      continue;
    } else {
      row.variant += (row.variant.empty() ? "" : "/") + p;
    }
  }
}

// "<metric> [<unit>]" -> metric, unit (no brackets: unit empty).
void split_counter(const std::string& key, Row& row) {
  const auto open = key.rfind(" [");
  if (open != std::string::npos && key.back() == ']') {
    row.metric = key.substr(0, open);
    row.unit = key.substr(open + 2, key.size() - open - 3);
  } else {
    row.metric = key;
    row.unit.clear();
  }
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += (c == '"') ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string format_value(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// Collects counter rows and prints them as table lines as each benchmark finishes.
class TableReporter : public benchmark::BenchmarkReporter {
 public:
  bool ReportContext(const Context& context) override {
    ran_ = true;
    std::printf("rwmi-bench on %d CPU(s) at %.0f MHz\n", context.cpu_info.num_cpus,
                context.cpu_info.cycles_per_second / 1e6);
    std::printf("%-12s %-28s %7s %-22s %12s  %-20s %10s\n", "benchmark", "variant", "threads",
                "metric", "value", "unit", "wall[s]");
    std::printf("%s\n", std::string(117, '-').c_str());
    std::fflush(stdout);
    return true;
  }

  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      if (run.error_occurred) {
        std::printf("%-41s ERROR: %s\n", run.benchmark_name().c_str(), run.error_message.c_str());
        continue;
      }
      const bool repeated = run.repetitions > 1;
      if (repeated && !(run.run_type == Run::RT_Aggregate && run.aggregate_name == "median"))
        continue;
      if (!repeated && run.run_type != Run::RT_Iteration) continue;
      Row base;
      split_name(run.run_name.function_name, base);
      for (const auto& counter : run.counters) {
        Row row = base;
        split_counter(counter.first, row);
        row.value = counter.second.value;
        print(row, run.real_accumulated_time);
        rows_.push_back(row);
      }
    }
    std::fflush(stdout);
  }

  // Derived rows: achieved traffic as a fraction of the measured STREAM bandwidth at the same
  // thread count (for benchmarks that report "traffic [GB/s]").
  void Finalize() override {
    std::map<int, double> bandwidth;
    for (const Row& r : rows_)
      if (r.benchmark == "memory" && r.metric == "bandwidth") bandwidth[r.threads] = r.value;
    std::vector<Row> derived;
    for (const Row& r : rows_) {
      if (r.metric != "traffic" || !bandwidth.count(r.threads)) continue;
      Row d = r;
      d.metric = "bandwidth_fraction";
      d.unit = "1";
      d.value = r.value / bandwidth[r.threads];
      print(d, -1.0);
      derived.push_back(d);
    }
    rows_.insert(rows_.end(), derived.begin(), derived.end());
  }

  const std::vector<Row>& rows() const { return rows_; }
  bool ran() const { return ran_; }  // false when only listing

 private:
  static void print(const Row& r, double wall) {
    std::printf("%-12s %-28s %7d %-22s %12s  %-20s %10s\n", r.benchmark.c_str(), r.variant.c_str(),
                r.threads, r.metric.c_str(), format_value(r.value).c_str(), r.unit.c_str(),
                wall >= 0 ? format_value(wall).c_str() : "");
  }
  std::vector<Row> rows_;
  bool ran_ = false;
};

bool write_csv(const std::string& path, const std::vector<Row>& rows) {
  std::ofstream out(path + ".tmp");
  out << "benchmark,variant,threads,metric,value,unit\n";
  for (const Row& r : rows) {
    out << csv_field(r.benchmark) << ',' << csv_field(r.variant) << ',' << r.threads << ','
        << csv_field(r.metric) << ',' << format_value(r.value) << ',' << csv_field(r.unit) << '\n';
  }
  out.close();
  return out && std::rename((path + ".tmp").c_str(), path.c_str()) == 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string csv_path = "bench.csv";
  std::vector<char*> forwarded = {argv[0]};
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--csv") == 0 && i + 1 < argc) {
      csv_path = argv[++i];
    } else if (std::strncmp(argv[i], "--csv=", 6) == 0) {
      csv_path = argv[i] + 6;
    } else {
      forwarded.push_back(argv[i]);
    }
  }
  int forwarded_count = static_cast<int>(forwarded.size());
  forwarded.push_back(nullptr);
  benchmark::Initialize(&forwarded_count, forwarded.data());
  if (benchmark::ReportUnrecognizedArguments(forwarded_count, forwarded.data())) return 2;
  TableReporter table;
  benchmark::RunSpecifiedBenchmarks(&table);
  benchmark::Shutdown();
  if (table.rows().empty()) {
    if (table.ran()) std::printf("\nno rows: %s not written\n", csv_path.c_str());
    return 0;
  }
  if (!write_csv(csv_path, table.rows())) {
    std::fprintf(stderr, "rwmi-bench: cannot write %s\n", csv_path.c_str());
    return 1;
  }
  std::printf("\n%zu rows written to %s\n", table.rows().size(), csv_path.c_str());
  return 0;
}
