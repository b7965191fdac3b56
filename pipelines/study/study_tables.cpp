#include "pipelines/study/study_tables.hpp"

#include <cstdio>
#include <sstream>

#include "solver/io/atomic_file.hpp"
#include "solver/io/csv_series.hpp"

namespace rwmi::study {
namespace fs = std::filesystem;

namespace {

std::string num(double v) {
  return io::csv_number(v);
}

std::string fixed(double v, const char* format) {
  char s[64];
  std::snprintf(s, sizeof s, format, v);
  return s;
}

std::string optional_cells(const Table1Row& r) {
  if (!r.paper_features) return ",,,,,";
  const ShapeFeatureRow& p = *r.paper_features;
  return num(p.sphericity) + "," + num(p.circularity) + "," + num(p.dns) + "," + num(p.csf) + "," +
         num(p.max_projected_area) + "," + num(*r.paper_D_alpha);
}

}  // namespace

void write_sigma_csv(const fs::path& path, const DispersionAnalysis& a) {
  std::ostringstream out;
  out << kSigmaHeader << '\n';
  for (std::size_t i = 0; i < a.sigma.size(); ++i) {
    const SigmaPoint& p = a.sigma[i];
    const bool in_range = i >= a.range.fit.first && i <= a.range.fit.last;
    out << num(p.time) << ',' << num(p.fit.sigma) << ',' << num(a.sigma2_over_4r2[i]) << ','
        << num(a.dimensionless_time[i]) << ',' << p.step << ',' << num(p.fit.mass) << ','
        << num(p.fit.mean) << ',' << num(p.fit.relative_residual) << ',' << int(p.fit.resolved)
        << ',' << int(in_range) << '\n';
  }
  io::write_text_atomically(path, out.str());
}

void write_table1_csv(const fs::path& path, const std::vector<Table1Row>& table) {
  std::ostringstream out;
  out << kTable1Header << '\n';
  for (const Table1Row& r : table) {
    const ShapeFeatureRow& f = r.features;
    const DispersionAnalysis& d = r.dispersion;
    const LineFit& fit = d.range.fit;
    out << r.shape << ',' << num(f.sphericity) << ',' << num(f.circularity) << ',' << num(f.dns)
        << ',' << num(f.csf) << ',' << num(f.max_projected_area) << ',' << num(d.D_alpha) << ','
        << num(d.K) << ',' << num(d.slip.eq39) << ',' << num(d.slip.time_averaged) << ','
        << num(d.slip.phi) << ',' << num(d.sigma[fit.first].time) << ','
        << num(d.sigma[fit.last].time) << ',' << (fit.last - fit.first + 1) << ','
        << num(fit.relative_rms) << ',' << num(d.range.noise) << ',' << num(d.range.slope_change)
        << ',' << num(d.offset) << ',' << num(d.sigma2_slope) << ',' << num(d.K_time_averaged)
        << ',' << num(d.D_alpha_time_averaged) << ',' << num(d.slip.fluid_amplitude) << ','
        << num(d.slip.particle_amplitude) << ',' << d.realizations << ',' << optional_cells(r)
        << '\n';
  }
  io::write_text_atomically(path, out.str());
}

void write_table1_md(const fs::path& path, const std::vector<Table1Row>& table,
                     const OscillatorAnalysisInput& in) {
  std::ostringstream out;
  out << "# Table 1: shape features and dispersion coefficients\n\n"
      << "Ours (features at R = " << fixed(in.feature_radius, "%g")
      << " lattice units; D_alpha = K/(1 - phi), Eq. 40, with U_slip of the simplified Eq. 39) "
         "and, in parentheses, the paper's Table 1. The slope change is that of sigma^2 from the "
         "first half of the fit range to the second; above 10 % (curving) sigma^2 still bends and "
         "K is not yet a dispersion coefficient.\n\n"
      << "| shape | phi | C_c | D_ns | CSF | A_m | D_alpha | K | U_slip [m/s] | solid fraction | "
         "fit range [s] | slope change over the range | D_alpha (time-averaged U_slip) |\n"
      << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Table1Row& r : table) {
    const ShapeFeatureRow& f = r.features;
    const DispersionAnalysis& d = r.dispersion;
    auto cell = [&](double ours, double ShapeFeatureRow::*paper, const char* format) {
      std::string s = fixed(ours, format);
      if (r.paper_features) s += " (" + fixed((*r.paper_features).*paper, format) + ")";
      return s;
    };
    out << "| " << r.shape << " | " << cell(f.sphericity, &ShapeFeatureRow::sphericity, "%.2f")
        << " | " << cell(f.circularity, &ShapeFeatureRow::circularity, "%.2f") << " | "
        << cell(f.dns, &ShapeFeatureRow::dns, "%.2f") << " | "
        << cell(f.csf, &ShapeFeatureRow::csf, "%.2f") << " | "
        << cell(f.max_projected_area, &ShapeFeatureRow::max_projected_area, "%.2f") << " | "
        << fixed(d.D_alpha, "%.4g")
        << (r.paper_D_alpha ? " (" + fixed(*r.paper_D_alpha, "%.2f") + ")" : std::string()) << " | "
        << fixed(d.K, "%.4g") << " | " << fixed(d.slip.eq39, "%.3g") << " | "
        << fixed(d.slip.phi, "%.4f") << " | " << fixed(d.sigma[d.range.fit.first].time, "%.4g")
        << "–" << fixed(d.sigma[d.range.fit.last].time, "%.4g") << " | "
        << fixed(100.0 * d.range.slope_change, "%+.0f") << " %"
        << (curving(d.range) ? " (curving)" : "") << " | " << fixed(d.D_alpha_time_averaged, "%.4g")
        << " |\n";
  }
  io::write_text_atomically(path, out.str());
}

void write_spearman_csv(const fs::path& path, const std::vector<std::string>& names,
                        const std::vector<std::vector<double>>& m) {
  std::ostringstream out;
  out << kSpearmanHeader << '\n';
  for (std::size_t i = 0; i < names.size(); ++i) {
    out << names[i];
    for (double v : m[i]) out << ',' << num(v);
    out << '\n';
  }
  io::write_text_atomically(path, out.str());
}

}  // namespace rwmi::study
