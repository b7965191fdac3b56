#pragma once
// Vocabulary shared by the scene-section readers (scene_parser, fluid_parser, solute_parser).
#include <string>
#include <vector>

#include "solver/scene/json_reader.hpp"
#include "solver/scene/scene.hpp"

namespace rwmi::scene {

inline const std::vector<std::string> kAxes = {"x", "y", "z"};
constexpr long long kMaxParticles = 4000000000LL;  // ids fit, permutations are 32-bit
constexpr long long kMaxSteps = 1000000000000LL;

// Every key of the numerics section (read in scene_parser, its lbm keys in fluid_parser).
inline const std::vector<std::string> kNumericsKeys = {"dt",           "end_time",
                                                       "steps",        "threads",
                                                       "collision",    "trt_magic",
                                                       "smagorinsky",  "precision",
                                                       "streaming",    "mach_limit",
                                                       "dem_dt",       "dem_safety",
                                                       "bounce_back",  "dem_max_failed_solves",
                                                       "solute_every", "hydro_force_average",
                                                       "blocks",       "overlap_halo"};

// "x" -> 0, "y" -> 1, "z" -> 2 (the name has been validated against kAxes).
inline int axis_index(const std::string& name) {
  return name == "x" ? 0 : name == "y" ? 1 : 2;
}

// "the domain is [..] to [..] m", for messages.
inline std::string domain_text(const DomainConfig& d) {
  return "the domain is " + show_vec(d.min) + " to " + show_vec(d.max) + " m";
}

}  // namespace rwmi::scene
