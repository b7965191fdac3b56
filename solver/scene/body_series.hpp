#pragma once
// bodies.csv: the per-body time series of a scene with particles (issue 11), one row per body
// and written step, SI, world frame:
//   step,time,id,x,y,z,vx,vy,vz,wx,wy,wz,fx_hydro,...,tz_hydro,fx_contact,fy_contact,fz_contact
// x = centre of mass, w = world angular velocity, hydro = the hydrodynamic force and torque
// (about the centre of mass) the fluid-particle coupling holds in RigidBodies::external_force /
// external_torque, contact = RigidBodies::contact_force (pairs and walls, last force evaluation).
// Rows are appended and flushed per written step (io::CsvSeries).
#include <filesystem>
#include <string>

#include "solver/dem/rigid_body.hpp"
#include "solver/io/csv_series.hpp"

namespace rwmi::scene {

// The header line of bodies.csv (no newline).
const std::string& body_series_header();

class BodySeries {
 public:
  // Creates `dir`/bodies.csv with its header.
  explicit BodySeries(const std::filesystem::path& dir);
  // Continues `dir`/bodies.csv from a checkpoint (io::CsvSeries).
  BodySeries(const std::filesystem::path& dir, StateReader& state);
  void save_state(StateWriter& out) const { csv_.save_state(out); }
  // Appends one row per body for this step.
  void write(long long step, double time_s, const dem::RigidBodies& bodies);
  long long rows_written() const { return csv_.rows_written(); }

 private:
  io::CsvSeries csv_;
};

}  // namespace rwmi::scene
