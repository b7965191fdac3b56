#pragma once
// The files of `rwmi study pareto` (issue 15), each written to a temporary name and renamed:
//   pareto.csv          one row per setting: case,setting,wall_time_s,error,reference, then
//                       error_measure,peak_rss_mib,status,on_front,detail
//   pareto_<case>.png   log-log chart per case: every measured setting as a point, the Pareto
//                       front as a line, the 1 % and 5 % error levels
//   accuracy.md         per case its reference, error measure, the fastest setting within 1 %
//                       and within 5 % (time, error, memory) and the front as a table
#include <filesystem>
#include <string>
#include <vector>

#include "pipelines/pareto/pareto_case.hpp"
#include "pipelines/pareto/pareto_front.hpp"

namespace rwmi::pareto {

// The header row of pareto.csv (without the newline).
std::string pareto_csv_header();

// pareto.csv as text: the samples in order, each with its case's reference and error measure.
std::string pareto_csv(const std::vector<Case>& cases, const std::vector<Sample>& samples);

// How the study was run, for accuracy.md's opening lines.
struct StudyDescription {
  std::string command;  // the command line that produced it
  std::string sweep;    // tiny | quick | full
  int threads = 2;
  double total_wall_time_s = 0.0;  // the whole study, parent's clock
};

std::string accuracy_markdown(const std::vector<Case>& cases, const std::vector<Sample>& samples,
                              const StudyDescription& how);

// The samples of case `name`, in order.
std::vector<Sample> samples_of(const std::vector<Sample>& samples, const std::string& name);

// Writes the chart of one case to `path` (nothing when none of its settings was measured;
// returns whether it wrote one).
bool write_pareto_chart(const std::filesystem::path& path, const Case& c,
                        const std::vector<Sample>& case_samples);

// Writes pareto.csv, pareto_<case>.png (when `charts`) and accuracy.md into `out` (created).
void write_study_files(const std::filesystem::path& out, const std::vector<Case>& cases,
                       const std::vector<Sample>& samples, const StudyDescription& how,
                       bool charts = true);

}  // namespace rwmi::pareto
