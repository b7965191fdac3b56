#pragma once
// The study's tables (CSV with a header row and SI units; Markdown for the docs):
//   sigma_<shape>.csv  time,sigma,sigma2_over_4R2,dimensionless_time, then step,
//                      gaussian_mass,gaussian_mean,fit_relative_residual,resolved,in_fit_range
//   table1.csv         shape,sphericity,circularity,dns,csf,max_projected_area,D_alpha,
//                      K,U_slip,U_slip_time_averaged,phi,fit_first_time,fit_last_time, then
//                      the fit's details and the paper's Table 1 values (paper_*)
//   table1.md          our Table 1 next to the paper's
//   spearman.csv       ",sphericity,...,D_alpha", then one row per variable, its name first
// All are written to a temporary name and renamed.
#include <filesystem>
#include <string>
#include <vector>

#include "pipelines/study/oscillator_analysis.hpp"

namespace rwmi::study {

inline constexpr const char* kSigmaHeader =
    "time,sigma,sigma2_over_4R2,dimensionless_time,step,gaussian_mass,gaussian_mean,"
    "fit_relative_residual,resolved,in_fit_range";
inline constexpr const char* kTable1Header =
    "shape,sphericity,circularity,dns,csf,max_projected_area,D_alpha,K,U_slip,"
    "U_slip_time_averaged,phi,fit_first_time,fit_last_time,fit_points,fit_relative_rms,"
    "fit_noise,fit_slope_change,offset,sigma2_slope,K_time_averaged,D_alpha_time_averaged,"
    "fluid_amplitude,particle_amplitude,realizations,paper_sphericity,paper_circularity,"
    "paper_dns,paper_csf,paper_max_projected_area,paper_D_alpha";
inline constexpr const char* kSpearmanHeader =
    ",sphericity,circularity,dns,csf,max_projected_area,D_alpha";

void write_sigma_csv(const std::filesystem::path& path, const DispersionAnalysis& analysis);
void write_table1_csv(const std::filesystem::path& path, const std::vector<Table1Row>& table);
void write_table1_md(const std::filesystem::path& path, const std::vector<Table1Row>& table,
                     const OscillatorAnalysisInput& input);
void write_spearman_csv(const std::filesystem::path& path, const std::vector<std::string>& names,
                        const std::vector<std::vector<double>>& matrix);

}  // namespace rwmi::study
