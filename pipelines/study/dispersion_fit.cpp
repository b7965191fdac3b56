#include "pipelines/study/dispersion_fit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "solver/common/error.hpp"

namespace rwmi::study {
namespace fs = std::filesystem;

LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y, std::size_t first,
                 std::size_t last) {
  LineFit f;
  f.first = first;
  f.last = last;
  const double n = double(last - first + 1);
  double mx = 0.0, my = 0.0;
  for (std::size_t i = first; i <= last; ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= n;
  my /= n;
  double sxx = 0.0, sxy = 0.0;
  for (std::size_t i = first; i <= last; ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
  }
  f.slope = sxx > 0.0 ? sxy / sxx : 0.0;
  f.offset = my - f.slope * mx;
  double ss = 0.0;
  for (std::size_t i = first; i <= last; ++i) {
    const double r = y[i] - (f.offset + f.slope * x[i]);
    ss += r * r;
  }
  f.rms = std::sqrt(ss / n);
  const double rise = std::abs(f.slope * (x[last] - x[first]));
  f.relative_rms = rise > 0.0 ? f.rms / rise : std::numeric_limits<double>::infinity();
  return f;
}

LinearRange find_linear_range(const std::vector<double>& x, const std::vector<double>& y,
                              std::size_t first_usable, const LinearRangeOptions& o) {
  const std::size_t n = x.size();
  const std::size_t usable = n > first_usable ? n - first_usable : 0;
  LinearRange r;
  r.min_window = std::max<std::size_t>(std::max<std::size_t>(o.min_points, 3),
                                       std::size_t(std::ceil(o.min_fraction * double(usable))));
  if (usable < r.min_window)
    throw InputError("sigma(t)", std::to_string(usable) + " resolved output times",
                     "at least " + std::to_string(r.min_window) +
                         " times at which the band spans 3 or more layers");
  const LineFit tail = fit_line(x, y, n - r.min_window, n - 1);
  r.noise = std::max(tail.rms, 1e-9 * std::abs(y[n - 1] - y[first_usable]));
  for (std::size_t s = first_usable; s + r.min_window <= n; ++s) {
    r.fit = fit_line(x, y, s, n - 1);
    if (r.fit.rms <= o.noise_factor * r.noise) break;  // met at the latest by the tail itself
  }
  const std::size_t middle = (r.fit.first + r.fit.last) / 2;
  const double early = fit_line(x, y, r.fit.first, middle).slope,
               late = fit_line(x, y, middle, r.fit.last).slope;
  r.slope_change = early != 0.0 ? late / early - 1.0 : std::numeric_limits<double>::quiet_NaN();
  return r;
}

bool curving(const LinearRange& range) {
  return !(std::abs(range.slope_change) <= kCurvingSlopeChange);
}

SlipVelocity slip_velocity(const DispersionSeries& d) {
  SlipVelocity s;
  double sum2 = 0.0, phi = 0.0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    s.fluid_amplitude = std::max(s.fluid_amplitude, std::abs(d.u_fluid[i]));
    s.particle_amplitude = std::max(s.particle_amplitude, std::abs(d.u_particle[i]));
    const double du = d.u_fluid[i] - d.u_particle[i];
    sum2 += du * du;
    phi += d.solid_fraction[i];
  }
  const double n = double(std::max<std::size_t>(d.size(), 1));
  s.eq39 = std::abs(s.fluid_amplitude - s.particle_amplitude);
  s.time_averaged = std::sqrt(sum2 / n);
  s.phi = phi / n;
  return s;
}

SlipVelocity mean_slip_velocity(const std::vector<DispersionSeries>& runs) {
  SlipVelocity m;
  for (const auto& d : runs) {
    const SlipVelocity s = slip_velocity(d);
    m.eq39 += s.eq39;
    m.time_averaged += s.time_averaged;
    m.fluid_amplitude += s.fluid_amplitude;
    m.particle_amplitude += s.particle_amplitude;
    m.phi += s.phi;
  }
  const double n = double(std::max<std::size_t>(runs.size(), 1));
  m.eq39 /= n;
  m.time_averaged /= n;
  m.fluid_amplitude /= n;
  m.particle_amplitude /= n;
  m.phi /= n;
  return m;
}

namespace {

// K = S / (2R U) (Eq. 38 in SI units); NaN when U is zero (no slip: Eq. 38 undefined).
double scaled_coefficient(double slope, double radius, double slip) {
  return slip > 0.0 ? slope / (2.0 * radius * slip) : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

DispersionAnalysis analyse_dispersion(const std::vector<std::vector<ProfileFrame>>& profiles,
                                      const std::vector<DispersionSeries>& series,
                                      const std::vector<std::string>& names, double radius,
                                      const LinearRangeOptions& options) {
  if (!(radius > 0.0 && std::isfinite(radius)))
    throw InputError("radius", format_number(radius), "a positive radius R [m]");
  DispersionAnalysis a;
  a.realizations = profiles.size();
  a.sigma = sigma_series(average_profiles(profiles, names));
  a.slip = mean_slip_velocity(series);
  std::vector<double> t, s2;
  std::size_t first_usable = a.sigma.size();
  for (std::size_t i = 0; i < a.sigma.size(); ++i) {
    const double sigma = a.sigma[i].fit.sigma;
    t.push_back(a.sigma[i].time);
    s2.push_back(sigma * sigma);
    a.sigma2_over_4r2.push_back(sigma * sigma / (4.0 * radius * radius));
    a.dimensionless_time.push_back(a.slip.eq39 * a.sigma[i].time / (2.0 * radius));
    // Fits start after the last unresolved time (a band within 1-2 layers).
    if (!a.sigma[i].fit.resolved)
      first_usable = a.sigma.size();
    else if (first_usable == a.sigma.size())
      first_usable = i;
  }
  a.range = find_linear_range(t, s2, first_usable, options);
  a.sigma2_slope = a.range.fit.slope;
  a.offset = a.range.fit.offset / (4.0 * radius * radius);
  a.K = scaled_coefficient(a.sigma2_slope, radius, a.slip.eq39);
  a.K_time_averaged = scaled_coefficient(a.sigma2_slope, radius, a.slip.time_averaged);
  a.D_alpha = a.K / (1.0 - a.slip.phi);  // Eq. 40
  a.D_alpha_time_averaged = a.K_time_averaged / (1.0 - a.slip.phi);
  return a;
}

DispersionAnalysis analyse_dispersion(const std::vector<fs::path>& folders, double radius,
                                      const LinearRangeOptions& options) {
  std::vector<std::vector<ProfileFrame>> profiles;
  std::vector<DispersionSeries> series;
  std::vector<std::string> names;
  for (const auto& f : folders) {
    profiles.push_back(read_profile_z(f));
    series.push_back(read_dispersion(f));
    names.push_back((f / kProfileFile).string());
  }
  return analyse_dispersion(profiles, series, names, radius, options);
}

}  // namespace rwmi::study
