#pragma once
// Spearman rank correlation (paper Eq. 45, ref. 49): r = 1 − 6 Σ d_i² / (n (n² − 1)) with d_i
// the rank differences. Ties get the average of the ranks they span, and r is computed as
// Pearson's correlation of the ranks, which equals Eq. 45 exactly when there are no ties and is
// the standard tie-corrected form otherwise.
#include <vector>

namespace rwmi::study {

// Ranks 1..n of the values (ascending); tied values share the mean of their ranks.
std::vector<double> average_ranks(const std::vector<double>& values);

// Pearson correlation; NaN when either variable is constant or fewer than 2 values.
double pearson(const std::vector<double>& a, const std::vector<double>& b);

// NaN when a value is not finite or a variable is constant.
double spearman(const std::vector<double>& a, const std::vector<double>& b);

// Eq. 45 as printed (valid without ties).
double spearman_eq45(const std::vector<double>& a, const std::vector<double>& b);

// The matrix of spearman(variables[i], variables[j]) (each variable: one value per observation).
std::vector<std::vector<double>> spearman_matrix(const std::vector<std::vector<double>>& variables);

}  // namespace rwmi::study
