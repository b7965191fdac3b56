#pragma once
// Figures of the dispersion study, rendered off-screen with VTK through vis/ (OSMesa):
// σ²/(2R)² against U_slip t/(2R) with the Eq. 38 line over its fit range (paper Figs. 14–19),
// and the Spearman heat map of shape features and D_α (Fig. 20).
#include <filesystem>
#include <string>
#include <vector>

#include "pipelines/study/dispersion_fit.hpp"

namespace rwmi::study {

// sigma_<shape>.png: the data (points) and the fitted line over the fit range. Without slip
// (U_slip = 0) the horizontal axis is t [s].
void write_sigma_chart(const std::filesystem::path& png, const std::string& shape,
                       const DispersionAnalysis& analysis, double radius);

// The colour range of a heat map and the printf formats of its cell values and bar ticks.
struct HeatmapRange {
  double low = -1.0, high = 1.0;
  const char* format = "%.2f";
  const char* tick_format = "%.1f";
};

// A labelled n x n heat map of values in [-1, 1] (cool-warm colours, each cell's value printed,
// NaN cells grey) with a colour bar.
void write_heatmap(const std::filesystem::path& png, const std::string& title,
                   const std::vector<std::string>& labels,
                   const std::vector<std::vector<double>>& matrix);
// The same for rows x columns values (matrix[row][column], row 0 on top) in `range`.
void write_heatmap(const std::filesystem::path& png, const std::string& title,
                   const std::vector<std::string>& row_labels,
                   const std::vector<std::string>& column_labels,
                   const std::vector<std::vector<double>>& matrix, const HeatmapRange& range);

}  // namespace rwmi::study
