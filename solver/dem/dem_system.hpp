#pragma once
// The DEM: rigid sphero-metaball bodies, walls, contacts and time stepping (paper §2.2).
//
// One step (velocity Verlet): kick dt/2, drift dt (positions, exact free rotation splitting),
// wrap periodic axes, forces at the new state (broad phase -> narrow phase per pair and per
// wall -> contact law -> body forces), kick dt/2. Contact pairs, their tangential springs and
// the warm-start points live in a history sorted by (i, j); pair forces are computed in
// parallel and summed serially in pair order, so results are bit-identical for any thread
// count.
#include <string>
#include <vector>

#include "solver/common/pose.hpp"
#include "solver/common/state_buffer.hpp"
#include "solver/dem/broad_phase.hpp"
#include "solver/dem/contact_geometry.hpp"
#include "solver/dem/contact_law.hpp"
#include "solver/dem/contact_shape.hpp"
#include "solver/dem/forces.hpp"
#include "solver/dem/rigid_body.hpp"
#include "solver/dem/time_step.hpp"
#include "solver/dem/wall.hpp"

namespace rwmi::dem {

inline ContactSolverOptions dynamics_solver_options() {
  ContactSolverOptions o;
  o.tolerance = 1e-3;
  return o;
}

struct DemConfig {
  double dt = 1e-5;                   // numerics.dem_dt [s]
  double safety = kDefaultDemSafety;  // numerics.dem_safety: dt <= safety * critical step
  Domain domain;                      // bounds (cell list) and periodic axes
  BodyForces body_forces;
  std::vector<Material> materials{Material{}};
  std::vector<PlaneWall> walls;
  // Contact solver settings for time stepping (dynamics_solver_options): residual tolerance
  // 1e-3 of the core scale instead of the geometric default 1e-10. The warm start from the
  // previous step is off by the relative motion e ~ 1e-2 scale; one Newton step brings the
  // residual to ~e^2 ~ 1e-4, which now ends the solve (one 8x8 solve per pair and step
  // instead of two or three: 10.9 -> 18.4 steps/s at 10^4 bodies, 1 thread). The gap is
  // stationary at the closest pair, so its error is second order in the point residual
  // (~1e-7 scale); the normal is off by ~1e-4 rad. Far below the 1% R_s contacts need.
  ContactSolverOptions solver = dynamics_solver_options();

  // Throws rwmi::InputError (numerics.dem_dt, numerics.dem_safety,
  // particles.materials[i].*, domain.walls[i].normal, domain.periodic) when invalid. With
  // bodies, also checks dt against safety * critical_time_step().
  void validate(const RigidBodies& bodies, const std::vector<ContactShape>& shapes) const;
};

struct ContactStats {
  std::size_t candidate_pairs = 0;  // from the broad phase
  std::size_t contacts = 0;         // touching pairs + wall contacts
  std::size_t wall_contacts = 0;
  std::size_t fallbacks = 0;    // solved after the warm start failed
  std::size_t approximate = 0;  // polish failed, Eq. 8 estimate used
  std::size_t failed = 0;       // no estimate at all (treated as no contact)
  // The first failed solve of the step: bodies failed_i and failed_j, or body failed_i and
  // wall failed_wall (failed_j = -1); -1 when none failed.
  long failed_i = -1, failed_j = -1, failed_wall = -1;
  std::size_t solved = 0;          // pairs whose narrow phase ran this step (others: clear)
  std::size_t iterations = 0;      // Newton iterations, all pairs
  double max_overlap_ratio = 0.0;  // max delta / R_s over contacts
  double contact_energy = 0.0;     // elastic energy in normal and tangential springs [J]
};

class DemSystem {
 public:
  DemSystem(DemConfig config, std::vector<ContactShape> shapes);

  // Adds a body of shape `shape` and material `material` (mass and inertia from the
  // material density); returns its index.
  std::size_t add_body(int shape, int material, const Vec3& position,
                       const Quat& orientation = Quat::Identity(),
                       const Vec3& velocity = Vec3::Zero(),
                       const Vec3& angular_velocity_world = Vec3::Zero());

  void step();              // one DEM step of config().dt
  void advance(int steps);  // several steps
  void compute_forces();    // forces and torques at the current state

  double time() const { return time_; }
  long step_count() const { return steps_; }
  RigidBodies& bodies() { return bodies_; }
  const RigidBodies& bodies() const { return bodies_; }
  const DemConfig& config() const { return config_; }
  DemConfig& config() { return config_; }
  const std::vector<ContactShape>& shapes() const { return shapes_; }
  const ContactStats& stats() const { return stats_; }
  double critical_time_step() const;
  // Pose of body i's shape-file frame (the frame of its Metaball and surface mesh).
  Pose shape_frame_pose(std::size_t i) const;
  // Kinetic + gravitational potential (relative to the origin) + contact elastic energy.
  double total_energy() const;
  // Checkpoints (dem_checkpoint.cpp): the bodies (every array, the force accumulators of the
  // last evaluation included), time, step count, the last step's stats and the contact history
  // (tangential springs, warm-start points, clearances) of pairs and walls. restore_state needs
  // a system built from the same scene (same body count and walls; else StateError).
  void save_state(StateWriter& out) const;
  void restore_state(StateReader& in);

 private:
  struct PairHistory {
    std::int32_t i = -1, j = -1;
    Vec3 spring = Vec3::Zero();
    Vec3 a_body = Vec3::Zero(), b_body = Vec3::Zero();  // closest core points, body frames
    double lambda = 0.0, mu = 0.0;
    // Separation of the dilated surfaces at the last solve minus the most the pair can have
    // closed since (dt times |v_i - v_j| + |w_i| R_i + |w_j| R_j per step, R = bounding
    // radius): while positive the pair cannot touch and is not solved.
    double clearance = 0.0;
    bool has_guess = false;
  };
  struct WallHistory {
    Vec3 spring = Vec3::Zero();
    Vec3 core_point_body = Vec3::Zero();
    bool has_guess = false;
  };
  // What one narrow-phase solve (a pair or a body against a wall) reports to ContactStats.
  struct SolveRecord {
    ContactStatus status = ContactStatus::kFailed;
    int iterations = 0;
    bool solved = false;    // the narrow phase ran (not skipped by the clearance budget)
    bool touching = false;  // overlap > 0: a force acts
    double overlap_ratio = 0.0, energy = 0.0;
  };
  // Pair (i, j): the contact force on j (on i it is -force_on_j) and the torques on each.
  struct PairOutput {
    SolveRecord record;
    Vec3 force_on_j = Vec3::Zero();
    Vec3 torque_on_i = Vec3::Zero(), torque_on_j = Vec3::Zero();
  };
  // Body i against one wall: the force and torque on the body.
  struct WallOutput {
    SolveRecord record;
    Vec3 force = Vec3::Zero();
    Vec3 torque = Vec3::Zero();
  };
  // The two cores of a pair posed for the narrow phase (body j at its periodic image).
  struct PosedPair {
    CoreView c0, c1;
    Vec3 xi = Vec3::Zero(), xj = Vec3::Zero();
  };

  void pose_cores();
  void pair_forces();
  void wall_forces();
  // Pairs persisting from the last step keep their history (springs, warm starts).
  void carry_pair_history();
  PairOutput solve_pair(const CandidatePair& p, PairHistory& h) const;
  PosedPair pose_pair(const CandidatePair& p) const;
  bool cannot_touch_yet(const CandidatePair& p, PairHistory& h) const;
  PairGuess warm_guess(const CandidatePair& p, const PairHistory& h, const PosedPair& q) const;
  void pair_contact_force(const CandidatePair& p, const PosedPair& q, const PairContact& c,
                          PairHistory& h, PairOutput& out) const;
  WallOutput solve_wall(std::size_t i, std::size_t w, const CoreView& c, WallHistory& h) const;
  void add_stats(const SolveRecord& r);
  void sum_pair_outputs();
  void sum_wall_outputs();

  DemConfig config_;
  std::vector<ContactShape> shapes_;
  std::vector<double> shape_scale_;
  RigidBodies bodies_;
  double time_ = 0.0;
  long steps_ = 0;
  bool forces_ready_ = false;
  ContactStats stats_;
  // Per-step work arrays.
  std::vector<Mat3> rotation_;
  std::vector<std::size_t> core_offset_;
  std::vector<Vec3> core_points_;
  std::vector<double> reach_;
  BroadPhase broad_phase_;
  std::vector<CandidatePair> pairs_;
  std::vector<PairHistory> history_, new_history_;
  std::vector<PairOutput> outputs_;
  std::vector<WallHistory> wall_history_;  // body-major, config_.walls.size() per body
  std::vector<WallOutput> wall_outputs_;
};

}  // namespace rwmi::dem
