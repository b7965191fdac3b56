#include "pipelines/study/profile_fit.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "solver/common/error.hpp"

namespace rwmi::study {
namespace fs = std::filesystem;

namespace {

// Evenly spaced layer centres: the spacing, or InputError naming the realization.
double uniform_spacing(const std::vector<double>& z, const std::string& name) {
  if (z.size() < 2)
    throw InputError(name, std::to_string(z.size()) + " layer(s)", "2 or more z-layers");
  const double h = (z.back() - z.front()) / double(z.size() - 1);
  for (std::size_t k = 1; k < z.size(); ++k)
    if (std::abs(z[k] - z[k - 1] - h) > 1e-6 * h)
      throw InputError(
          name, "z spacing " + format_number(z[k] - z[k - 1]) + " at z = " + format_number(z[k]),
          "evenly spaced layer centres (spacing " + format_number(h) + ")");
  return h;
}

void check_same_frames(const std::vector<ProfileFrame>& first, const std::vector<ProfileFrame>& run,
                       const std::string& name, const std::string& first_name) {
  if (run.size() != first.size())
    throw InputError(
        name, std::to_string(run.size()) + " output steps",
        "the same output steps as " + first_name + " (" + std::to_string(first.size()) + ")");
  for (std::size_t i = 0; i < run.size(); ++i) {
    if (run[i].step != first[i].step)
      throw InputError(name, "step " + std::to_string(run[i].step),
                       "the steps of " + first_name + " (step " + std::to_string(first[i].step) +
                           " at output " + std::to_string(i) + ")");
    if (run[i].z != first[i].z)
      throw InputError(name, "the z-layers of step " + std::to_string(run[i].step),
                       "the same layers as " + first_name);
  }
}

}  // namespace

AveragedProfiles average_profiles(const std::vector<std::vector<ProfileFrame>>& runs,
                                  const std::vector<std::string>& names) {
  if (runs.empty()) throw InputError("realizations", "none", "one or more realization folders");
  const auto& first = runs.front();
  AveragedProfiles a;
  a.realizations = runs.size();
  a.z = first.front().z;
  a.layer_thickness = uniform_spacing(a.z, names.front());
  for (const auto& f : first) {
    if (f.z != a.z)
      throw InputError(names.front(), "the z-layers of step " + std::to_string(f.step),
                       "the same layers at every output step");
    a.steps.push_back(f.step);
    a.times.push_back(f.time);
    a.mass.emplace_back(a.z.size(), 0.0);
  }
  for (std::size_t r = 0; r < runs.size(); ++r) {
    check_same_frames(first, runs[r], names[r], names.front());
    for (std::size_t i = 0; i < first.size(); ++i)
      for (std::size_t k = 0; k < a.z.size(); ++k) a.mass[i][k] += runs[r][i].mass[k];
  }
  for (auto& m : a.mass)
    for (double& v : m) v /= double(runs.size());
  return a;
}

AveragedProfiles average_profile_folders(const std::vector<fs::path>& folders) {
  std::vector<std::vector<ProfileFrame>> runs;
  std::vector<std::string> names;
  for (const auto& f : folders) {
    runs.push_back(read_profile_z(f));
    names.push_back((f / kProfileFile).string());
  }
  return average_profiles(runs, names);
}

namespace {

constexpr double kSqrt2 = 1.4142135623730951;
constexpr double kInvSqrtPi = 0.5641895835477563;

// Least-squares terms of the layer-integrated Gaussian at p = (M, μ, ln σ): the cost Σ r_k²
// (r_k = model_k − m_k), JᵀJ and Jᵀr (J columns: ∂/∂M, ∂/∂μ, ∂/∂ln σ).
struct Normal {
  double cost = 0.0;
  Eigen::Matrix3d jtj = Eigen::Matrix3d::Zero();
  Eigen::Vector3d jtr = Eigen::Vector3d::Zero();
};

Normal binned_normal(const std::vector<double>& z, const std::vector<double>& m, double h,
                     const Eigen::Vector3d& p) {
  const double M = p[0], mu = p[1], sigma = std::exp(p[2]);
  Normal n;
  for (std::size_t k = 0; k < z.size(); ++k) {
    const double a = (z[k] - 0.5 * h - mu) / (kSqrt2 * sigma);
    const double b = (z[k] + 0.5 * h - mu) / (kSqrt2 * sigma);
    const double ea = std::exp(-a * a), eb = std::exp(-b * b);
    const double w = 0.5 * (std::erf(b) - std::erf(a));
    const Eigen::Vector3d j(w, M * kInvSqrtPi * (ea - eb) / (kSqrt2 * sigma),
                            M * kInvSqrtPi * (a * ea - b * eb));  // last: σ ∂/∂σ
    const double r = M * w - m[k];
    n.cost += r * r;
    n.jtj += j * j.transpose();
    n.jtr += r * j;
  }
  return n;
}

struct Moments {
  double mass = 0.0, mean = 0.0, variance = 0.0;
  int occupied = 0;
};

Moments moments(const std::vector<double>& z, const std::vector<double>& m) {
  Moments r;
  for (std::size_t k = 0; k < z.size(); ++k) {
    r.mass += m[k];
    r.mean += m[k] * z[k];
    r.occupied += m[k] > 0.0;
  }
  if (r.mass <= 0.0) return r;
  r.mean /= r.mass;
  for (std::size_t k = 0; k < z.size(); ++k) r.variance += m[k] * (z[k] - r.mean) * (z[k] - r.mean);
  r.variance /= r.mass;
  return r;
}

}  // namespace

GaussianFit fit_binned_gaussian(const std::vector<double>& z, const std::vector<double>& mass,
                                double h) {
  const Moments mo = moments(z, mass);
  GaussianFit fit;
  fit.mass = mo.mass;
  fit.mean = mo.mean;
  fit.sigma = std::sqrt(mo.variance);
  const double peak = mass.empty() ? 0.0 : *std::max_element(mass.begin(), mass.end());
  if (mo.occupied < 3 || peak <= 0.0) return fit;  // σ not resolved by the layers
  Eigen::Vector3d p(mo.mass, mo.mean,
                    0.5 * std::log(std::max(mo.variance - h * h / 12.0, h * h / 16.0)));
  Normal n = binned_normal(z, mass, h, p);
  double lambda = 1e-3;
  for (fit.iterations = 0; fit.iterations < 200; ++fit.iterations) {
    Eigen::Matrix3d a = n.jtj;
    a.diagonal() += lambda * n.jtj.diagonal().cwiseMax(1e-300);
    const Eigen::Vector3d step = a.ldlt().solve(-n.jtr);
    const Normal trial = binned_normal(z, mass, h, p + step);
    if (std::isfinite(trial.cost) && trial.cost <= n.cost) {
      const bool converged =
          n.cost - trial.cost <= 1e-14 * n.cost || step.norm() < 1e-12 * (1 + p.norm());
      p += step;
      n = trial;
      lambda = std::max(lambda / 3.0, 1e-12);
      if (converged) break;
    } else if ((lambda *= 4.0) > 1e12) {
      break;
    }
  }
  fit.mass = p[0];
  fit.mean = p[1];
  fit.sigma = std::exp(p[2]);
  fit.relative_residual = std::sqrt(n.cost / double(mass.size())) / peak;
  fit.resolved = true;
  return fit;
}

std::vector<SigmaPoint> sigma_series(const AveragedProfiles& a) {
  std::vector<SigmaPoint> out;
  for (std::size_t i = 0; i < a.steps.size(); ++i)
    out.push_back({a.steps[i], a.times[i], fit_binned_gaussian(a.z, a.mass[i], a.layer_thickness)});
  return out;
}

}  // namespace rwmi::study
