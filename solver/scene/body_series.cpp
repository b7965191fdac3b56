#include "solver/scene/body_series.hpp"

#include <vector>

namespace rwmi::scene {

const std::string& body_series_header() {
  static const std::string header =
      "step,time,id,x,y,z,vx,vy,vz,wx,wy,wz,fx_hydro,fy_hydro,fz_hydro,tx_hydro,ty_hydro,"
      "tz_hydro,fx_contact,fy_contact,fz_contact";
  return header;
}

namespace {

void add_vector(std::string& row, const Vec3& v) {
  for (int a = 0; a < 3; ++a) row += "," + io::csv_number(v[a]);
}

}  // namespace

BodySeries::BodySeries(const std::filesystem::path& dir)
    : csv_(dir / "bodies.csv", body_series_header()) {}

BodySeries::BodySeries(const std::filesystem::path& dir, StateReader& state)
    : csv_(dir / "bodies.csv", state) {}

void BodySeries::write(long long step, double time_s, const dem::RigidBodies& b) {
  std::vector<std::string> rows;
  rows.reserve(b.size());
  for (std::size_t i = 0; i < b.size(); ++i) {
    std::string row = std::to_string(step) + "," + io::csv_number(time_s) + "," + std::to_string(i);
    add_vector(row, b.position[i]);
    add_vector(row, b.velocity[i]);
    add_vector(row, b.angular_velocity_world(i));
    add_vector(row, b.external_force[i]);
    add_vector(row, b.external_torque[i]);
    add_vector(row, b.contact_force[i]);
    rows.push_back(std::move(row));
  }
  csv_.append(rows);
}

}  // namespace rwmi::scene
