#pragma once
// The concentration profile along z averaged over realizations, and a Gaussian fitted to it at
// each output time (paper §4 after Derksen: the standard deviation σ(t) of the dispersing band).
#include <filesystem>
#include <string>
#include <vector>

#include "pipelines/study/realization_files.hpp"

namespace rwmi::study {

// Mean solute mass per layer over N realizations, per output step.
struct AveragedProfiles {
  std::vector<long> steps;
  std::vector<double> times;              // [s]
  std::vector<double> z;                  // layer centres [m], uniform spacing
  double layer_thickness = 0.0;           // [m]
  std::vector<std::vector<double>> mass;  // [step][layer], mean over realizations [kg]
  std::size_t realizations = 0;
};

// Averages the frames of several realizations (`names` label them in errors, e.g. the folders).
// InputError naming the realization whose steps or layers differ from the first one's, or when
// the layers are not evenly spaced.
AveragedProfiles average_profiles(const std::vector<std::vector<ProfileFrame>>& runs,
                                  const std::vector<std::string>& names);
// The same, reading folder/profile_z.csv of each folder.
AveragedProfiles average_profile_folders(const std::vector<std::filesystem::path>& folders);

// A Gaussian band integrated over each layer [z_k − h/2, z_k + h/2]:
//   m_k = M/2 [erf((z_k + h/2 − μ)/(√2 σ)) − erf((z_k − h/2 − μ)/(√2 σ))],
// fitted by least squares on m_k (Levenberg–Marquardt over M, μ, ln σ, started from the
// moments with Sheppard's correction σ₀² = var − h²/12). Integrating over the layer (instead of
// sampling the Gaussian at z_k) removes the binning bias h²/12 from σ².
struct GaussianFit {
  double mass = 0.0;   // M, amplitude: total mass under the Gaussian [kg]
  double mean = 0.0;   // μ [m]
  double sigma = 0.0;  // σ [m]
  // rms of (m_k − model_k) over the layers divided by the largest m_k (0: exact).
  double relative_residual = 0.0;
  // false when fewer than 3 layers hold mass: σ is not resolved by the layers and the
  // moments' estimate (without the correction) is reported; such times are left out of fits.
  bool resolved = false;
  int iterations = 0;
};

GaussianFit fit_binned_gaussian(const std::vector<double>& z, const std::vector<double>& mass,
                                double layer_thickness);

struct SigmaPoint {
  long step = 0;
  double time = 0.0;
  GaussianFit fit;
};

// The Gaussian fit at every output step of the averaged profiles.
std::vector<SigmaPoint> sigma_series(const AveragedProfiles& profiles);

}  // namespace rwmi::study
