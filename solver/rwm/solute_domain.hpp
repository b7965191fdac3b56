#pragma once
// Solute domain box and per-face boundary kinds: periodic (wrap), reflecting (exact image
// reflection, zero flux) or open (the particle leaves and the ledger counts it).
#include <array>
#include <string>

#include "solver/common/domain_faces.hpp"
#include "solver/common/vec.hpp"
#include "solver/rwm/node_grid.hpp"

namespace rwmi {

// What the solute does at a domain face (solver/common/domain_faces.hpp numbers the faces).
enum class FaceBoundary { kPeriodic, kReflecting, kOpen };

struct SoluteDomain {
  Vec3 lo = Vec3::Zero();
  Vec3 hi = Vec3::Ones();
  std::array<FaceBoundary, kFaceCount> faces = {FaceBoundary::kPeriodic, FaceBoundary::kPeriodic,
                                                FaceBoundary::kPeriodic, FaceBoundary::kPeriodic,
                                                FaceBoundary::kPeriodic, FaceBoundary::kPeriodic};

  bool periodic(int axis) const { return faces[2 * axis] == FaceBoundary::kPeriodic; }
  // Inside test used for sources: [lo, hi] on every axis ([lo, hi) on periodic axes).
  bool contains(const Vec3& p) const;
};

// Throws rwmi::InputError (key `key`) unless lo < hi on every axis and periodic faces are paired.
void validate_domain(const SoluteDomain& domain, const std::string& key = "domain");

// All six faces of the same kind.
SoluteDomain make_box_domain(const Vec3& lo, const Vec3& hi, FaceBoundary all_faces);

// Node grid of the domain per the grid convention: N_a = round((hi_a - lo_a)/dx), periodic
// flags from the faces.
NodeGrid node_grid_for(const SoluteDomain& domain, double dx);

const char* face_name(int face);            // kFaceSymbols: "x-", "x+", ...
const char* boundary_name(FaceBoundary b);  // "periodic", "reflecting", "open"

}  // namespace rwmi
