#include "pipelines/study/realization_files.hpp"

#include <algorithm>
#include <numeric>
#include <sstream>
#include <string>

#include "pipelines/study/csv_table.hpp"
#include "solver/common/error.hpp"
#include "solver/io/atomic_file.hpp"
#include "solver/io/csv_series.hpp"

namespace rwmi::study {
namespace fs = std::filesystem;

namespace {

std::vector<std::string> header_columns(const char* header) {
  return io::split_csv_line(header);
}

// Sorts one frame's layers by z and rejects a layer listed twice.
void sort_layers(ProfileFrame& f, const fs::path& file) {
  std::vector<std::size_t> order(f.z.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return f.z[a] < f.z[b]; });
  ProfileFrame sorted{f.step, f.time, {}, {}};
  for (std::size_t i : order) {
    if (!sorted.z.empty() && sorted.z.back() == f.z[i])
      throw InputError(file.string() + " (step " + std::to_string(f.step) + ")",
                       "z = " + format_number(f.z[i]) + " twice", "one row per layer and step");
    sorted.z.push_back(f.z[i]);
    sorted.mass.push_back(f.mass[i]);
  }
  f = std::move(sorted);
}

}  // namespace

std::vector<ProfileFrame> read_profile_z(const fs::path& folder) {
  const fs::path file = folder / kProfileFile;
  const CsvTable t = CsvTable::read(file, header_columns(kProfileHeader));
  const auto &step = t.column("step"), &time = t.column("time"), &z = t.column("z"),
             &mass = t.column("mass");
  std::vector<ProfileFrame> frames;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const long s = static_cast<long>(step[r]);
    if (frames.empty() || frames.back().step != s) {
      for (const auto& f : frames)
        if (f.step == s)
          throw InputError(file.string(), "step " + std::to_string(s),
                           "the rows of one step together (one block per output step)");
      frames.push_back({s, time[r], {}, {}});
    }
    frames.back().z.push_back(z[r]);
    frames.back().mass.push_back(mass[r]);
  }
  if (frames.empty()) throw InputError(file.string(), "no rows", "at least one output step");
  for (auto& f : frames) sort_layers(f, file);
  return frames;
}

DispersionSeries read_dispersion(const fs::path& folder) {
  const fs::path file = folder / kDispersionFile;
  const CsvTable t = CsvTable::read(file, header_columns(kDispersionHeader));
  if (t.rows() == 0) throw InputError(file.string(), "no rows", "at least one output step");
  DispersionSeries d;
  for (double s : t.column("step")) d.step.push_back(static_cast<long>(s));
  d.time = t.column("time");
  d.u_fluid = t.column("u_fluid");
  d.u_particle = t.column("u_particle");
  d.solid_fraction = t.column("solid_fraction");
  d.solute_mass = t.column("solute_mass");
  d.fluid_mass_change = t.column("fluid_mass_change");
  return d;
}

void write_profile_z(const fs::path& folder, const std::vector<ProfileFrame>& frames) {
  std::ostringstream out;
  out << kProfileHeader << '\n';
  for (const auto& f : frames)
    for (std::size_t k = 0; k < f.z.size(); ++k)
      out << f.step << ',' << io::csv_number(f.time) << ',' << io::csv_number(f.z[k]) << ','
          << io::csv_number(f.mass[k]) << '\n';
  fs::create_directories(folder);
  io::write_text_atomically(folder / kProfileFile, out.str());
}

void write_dispersion(const fs::path& folder, const DispersionSeries& d) {
  std::ostringstream out;
  out << kDispersionHeader << '\n';
  for (std::size_t i = 0; i < d.size(); ++i)
    out << d.step[i] << ',' << io::csv_number(d.time[i]) << ',' << io::csv_number(d.u_fluid[i])
        << ',' << io::csv_number(d.u_particle[i]) << ',' << io::csv_number(d.solid_fraction[i])
        << ',' << io::csv_number(d.solute_mass[i]) << ',' << io::csv_number(d.fluid_mass_change[i])
        << '\n';
  fs::create_directories(folder);
  io::write_text_atomically(folder / kDispersionFile, out.str());
}

}  // namespace rwmi::study
