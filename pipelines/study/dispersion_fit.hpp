#pragma once
// Dispersion coefficient of the oscillating bed (paper Eqs. 38–40, after Derksen):
//   σ²/(2R)² = K U_slip t/(2R) + offset   on the linear part of σ²(t)      (Eq. 38)
//   U_slip = ⟨u⟩ − ⟨u_p⟩                                                      (Eq. 39)
//   D_α = K / (1 − φ)                                                          (Eq. 40)
// The straight line is fitted to σ²(t) in SI units (σ² = S t + c); K = S / (2R U_slip) and
// offset = c / (2R)² are the same line in Eq. 38's variables, so the range chosen does not
// depend on U_slip (which may be 0 for a case without bodies).
#include <filesystem>
#include <vector>

#include "pipelines/study/profile_fit.hpp"
#include "pipelines/study/realization_files.hpp"

namespace rwmi::study {

// Least-squares line over the points first..last (inclusive).
struct LineFit {
  double slope = 0.0, offset = 0.0;
  double rms = 0.0;           // rms residual
  double relative_rms = 0.0;  // rms / |slope (x_last − x_first)| (the fitted line's rise)
  std::size_t first = 0, last = 0;
};
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y, std::size_t first,
                 std::size_t last);

// The linear-range rule. Candidate windows are [s, n − 1] (the fit always runs to the last
// output) for starts s >= first_usable leaving at least
// m = max(min_points, ceil(min_fraction (n − first_usable))) points. The noise level is the rms
// residual of the line through the last m points alone (what a straight line cannot fit in the
// tail: fluctuations of σ² between outputs), floored at 1e-9 of the rise of y over the usable
// points (noise-free data). The range is the earliest start whose line fits the whole window
// with rms <= noise_factor × that noise level: the longest tail that is as straight as the end
// of the curve. Whatever precedes it is the initial nonlinear range.
struct LinearRangeOptions {
  double noise_factor = 1.5;
  std::size_t min_points = 5;
  double min_fraction = 0.2;
};
struct LinearRange {
  LineFit fit;
  double noise = 0.0;  // the tail's rms residual (after the floor) [units of y]
  std::size_t min_window = 0;
  // Whether the chosen range is straight: the slope of the line through its second half over
  // that through its first half, minus 1 (0 for a straight σ², 0.4 for σ² ∝ t² on [T, 2T] --
  // still ballistic, not yet dispersive; NaN when the first half is flat). The rule above
  // measures the noise on the tail itself, so a tail that is still curving passes it; this
  // number shows it (kCurvingSlopeChange).
  double slope_change = 0.0;
};
// |slope_change| above which the range is reported as curving: Eq. 38 then gives no dispersion
// coefficient, only the mean slope of a σ² still bending. A reporting threshold: the ~10 % by
// which the quick study's K moved with the fit range; a straight σ² with 0.4 % noise changes
// by < 5 % (test), a σ² ∝ t² by ~15 % over the range the rule picks.
inline constexpr double kCurvingSlopeChange = 0.1;
bool curving(const LinearRange& range);  // |slope_change| > kCurvingSlopeChange, or NaN
LinearRange find_linear_range(const std::vector<double>& x, const std::vector<double>& y,
                              std::size_t first_usable, const LinearRangeOptions& options = {});

// Slip velocity and solid fraction of one realization (or their means over several):
//   eq39: the paper's simplified Eq. 39, | max_t |⟨u⟩| − max_t |⟨u_p⟩| |: the difference of
//         the two oscillation amplitudes. The paper takes "max over time" of each mean; for an
//         oscillation the maximum of the signed value depends on the phase and, with a driven
//         bed, the bodies move faster than the fluid they drag (⟨u_p⟩ > ⟨u⟩), so we take the
//         largest magnitude of each and the magnitude of their difference.
//   time_averaged: Derksen's time-averaged form, the rms over time of ⟨u⟩ − ⟨u_p⟩ (keeps the
//         phase lag between fluid and bodies, which the amplitude difference ignores).
//   phi: the time mean of the solid fraction.
struct SlipVelocity {
  double eq39 = 0.0, time_averaged = 0.0;                  // [m/s]
  double fluid_amplitude = 0.0, particle_amplitude = 0.0;  // max_t |⟨u⟩|, max_t |⟨u_p⟩| [m/s]
  double phi = 0.0;
};
SlipVelocity slip_velocity(const DispersionSeries& series);
SlipVelocity mean_slip_velocity(const std::vector<DispersionSeries>& realizations);

// Everything for one shape: σ(t), the linear range, Eq. 38 with both slip velocities, Eq. 40.
struct DispersionAnalysis {
  std::vector<SigmaPoint> sigma;
  std::vector<double> sigma2_over_4r2, dimensionless_time;  // per output step (Eq. 38's axes)
  LinearRange range;                                        // fitted on σ²(t) [m², s]
  double sigma2_slope = 0.0;  // S = dσ²/dt on the range [m²/s]; S/2 is the dispersion D_z
  double offset = 0.0;        // Eq. 38's offset, c / (2R)²
  SlipVelocity slip;
  double K = 0.0, D_alpha = 0.0;                              // with slip.eq39 (NaN if 0)
  double K_time_averaged = 0.0, D_alpha_time_averaged = 0.0;  // with slip.time_averaged
  std::size_t realizations = 0;
};
DispersionAnalysis analyse_dispersion(const std::vector<std::filesystem::path>& folders,
                                      double radius, const LinearRangeOptions& options = {});
// The same from data in memory (`names` label the realizations in errors).
DispersionAnalysis analyse_dispersion(const std::vector<std::vector<ProfileFrame>>& profiles,
                                      const std::vector<DispersionSeries>& series,
                                      const std::vector<std::string>& names, double radius,
                                      const LinearRangeOptions& options = {});

}  // namespace rwmi::study
