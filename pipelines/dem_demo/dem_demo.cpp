// rwmi-dem-demo: the dry DEM demo of issue 5. Mixed metaball particles (the shape files of the
// scene, e.g. sphere and A-D) are poured into an open box under gravity and settle; the demo
// reports the packing fraction of the settled bed and writes the particle surfaces as a .vtp
// series (point arrays particle_id, shape_id, velocity) and the particle centres as a second
// series, each with a .pvd collection.
//
//   rwmi-dem-demo [scene.json] [--particles N] [--duration T] [--box L] [--out DIR]
//                 [--no-output] [--check]
//
// --check exits with status 1 unless the particles came to rest above the floor (kinetic
// energy < 1e-4 of m g R_eq summed, max overlap < 0.5 R_s, every centre above the floor).
#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkIntArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLPolyDataWriter.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "solver/common/error.hpp"
#include "solver/common/timer.hpp"
#include "solver/dem/contact_shape_metaball.hpp"
#include "solver/dem/dem_system.hpp"
#include "solver/dem/mass_properties.hpp"
#include "solver/dem/shape_file.hpp"
#include "solver/imaging/metaball_surface.hpp"
#include "solver/io/atomic_file.hpp"
#include "solver/io/pvd_collection.hpp"

namespace fs = std::filesystem;
using namespace rwmi;
using namespace rwmi::dem;

namespace {

struct Options {
  std::string scene = "pipelines/dem_demo/dem_pour.json";
  int particles = -1;
  double duration = -1.0;
  double box = -1.0;  // --box: square base side [m] (overrides domain.box x and y)
  std::string out;
  bool output = true;
  bool check = false;
};

Options parse_arguments(int argc, char** argv) {
  Options o;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    auto next = [&]() -> std::string {
      if (a + 1 >= argc) throw InputError(arg, "", "a value after " + arg);
      return argv[++a];
    };
    if (arg == "--particles")
      o.particles = std::stoi(next());
    else if (arg == "--duration")
      o.duration = std::stod(next());
    else if (arg == "--out")
      o.out = next();
    else if (arg == "--box")
      o.box = std::stod(next());
    else if (arg == "--no-output")
      o.output = false;
    else if (arg == "--check")
      o.check = true;
    else if (!arg.empty() && arg[0] != '-')
      o.scene = arg;
    else
      throw InputError(
          "argument", arg,
          "scene.json --particles N --duration T --box L --out DIR --no-output --check");
  }
  return o;
}

struct Shape {
  Metaball metaball;  // scaled, shape-file frame
  ContactShape contact;
  vtkSmartPointer<vtkPolyData> mesh;  // shape-file frame
};

Material read_material(const nlohmann::json& j) {
  Material m;
  m.density = j.value("density", m.density);
  m.normal_stiffness = j.value("normal_stiffness", m.normal_stiffness);
  m.tangential_stiffness_ratio =
      j.value("tangential_stiffness_ratio", m.tangential_stiffness_ratio);
  m.restitution = j.value("restitution", m.restitution);
  m.friction = j.value("friction", m.friction);
  m.rolling_friction = j.value("rolling_friction", m.rolling_friction);
  validate_material(m, "particles.material");
  return m;
}

void write_polydata(const fs::path& path, vtkPolyData* data) {
  io::write_atomically(path, [&](const fs::path& tmp) {
    auto writer = vtkSmartPointer<vtkXMLPolyDataWriter>::New();
    writer->SetFileName(tmp.c_str());
    writer->SetInputData(data);
    writer->SetDataModeToAppended();
    writer->EncodeAppendedDataOff();
    writer->SetHeaderTypeToUInt64();
    writer->SetCompressorTypeToLZ4();
    if (writer->Write() != 1) throw std::runtime_error("cannot write " + tmp.string());
  });
}

void add_time(vtkPolyData* data, double t) {
  auto time = vtkSmartPointer<vtkDoubleArray>::New();
  time->SetName("TimeValue");
  time->InsertNextValue(t);
  data->GetFieldData()->AddArray(time);
}

// All particle surfaces posed, with per-point particle_id, shape_id and velocity.
vtkSmartPointer<vtkPolyData> surfaces(const DemSystem& dem, const std::vector<Shape>& shapes) {
  auto points = vtkSmartPointer<vtkPoints>::New();
  auto polys = vtkSmartPointer<vtkCellArray>::New();
  auto id = vtkSmartPointer<vtkIntArray>::New();
  auto shape_id = vtkSmartPointer<vtkIntArray>::New();
  auto velocity = vtkSmartPointer<vtkFloatArray>::New();
  id->SetName("particle_id");
  shape_id->SetName("shape_id");
  velocity->SetName("velocity");
  velocity->SetNumberOfComponents(3);
  const RigidBodies& b = dem.bodies();
  for (std::size_t i = 0; i < b.size(); ++i) {
    vtkPolyData* mesh = shapes[b.shape[i]].mesh;
    const Pose pose = dem.shape_frame_pose(i);
    const vtkIdType base = points->GetNumberOfPoints();
    for (vtkIdType p = 0; p < mesh->GetNumberOfPoints(); ++p) {
      double q[3];
      mesh->GetPoint(p, q);
      const Vec3 x = pose.to_world(Vec3(q[0], q[1], q[2]));
      const Vec3 v = b.point_velocity(i, x);
      points->InsertNextPoint(x.data());
      id->InsertNextValue(static_cast<int>(i));
      shape_id->InsertNextValue(b.shape[i]);
      velocity->InsertNextTuple3(v.x(), v.y(), v.z());
    }
    vtkCellArray* cells = mesh->GetPolys();
    cells->InitTraversal();
    vtkIdType n;
    const vtkIdType* ids;
    std::vector<vtkIdType> shifted;
    while (cells->GetNextCell(n, ids)) {
      shifted.assign(ids, ids + n);
      for (auto& s : shifted) s += base;
      polys->InsertNextCell(n, shifted.data());
    }
  }
  auto data = vtkSmartPointer<vtkPolyData>::New();
  data->SetPoints(points);
  data->SetPolys(polys);
  data->GetPointData()->AddArray(id);
  data->GetPointData()->AddArray(shape_id);
  data->GetPointData()->SetVectors(velocity);
  return data;
}

vtkSmartPointer<vtkPolyData> centres(const DemSystem& dem) {
  auto points = vtkSmartPointer<vtkPoints>::New();
  auto verts = vtkSmartPointer<vtkCellArray>::New();
  auto id = vtkSmartPointer<vtkIntArray>::New();
  auto shape_id = vtkSmartPointer<vtkIntArray>::New();
  auto velocity = vtkSmartPointer<vtkFloatArray>::New();
  auto omega = vtkSmartPointer<vtkFloatArray>::New();
  id->SetName("particle_id");
  shape_id->SetName("shape_id");
  velocity->SetName("velocity");
  velocity->SetNumberOfComponents(3);
  omega->SetName("angular_velocity");
  omega->SetNumberOfComponents(3);
  const RigidBodies& b = dem.bodies();
  for (std::size_t i = 0; i < b.size(); ++i) {
    const vtkIdType p = points->InsertNextPoint(b.position[i].data());
    verts->InsertNextCell(1, &p);
    id->InsertNextValue(static_cast<int>(i));
    shape_id->InsertNextValue(b.shape[i]);
    velocity->InsertNextTuple3(b.velocity[i].x(), b.velocity[i].y(), b.velocity[i].z());
    const Vec3 w = b.angular_velocity_world(i);
    omega->InsertNextTuple3(w.x(), w.y(), w.z());
  }
  auto data = vtkSmartPointer<vtkPolyData>::New();
  data->SetPoints(points);
  data->SetVerts(verts);
  data->GetPointData()->AddArray(id);
  data->GetPointData()->AddArray(shape_id);
  data->GetPointData()->SetVectors(velocity);
  data->GetPointData()->AddArray(omega);
  return data;
}

// Solid fraction of the settled bed by sampling: the central column (20%-80% of the box
// width, away from the walls) between 20% and 80% of the bed height (mean top of the
// highest 10% of particles).
double packing_fraction(const DemSystem& dem, const std::vector<Shape>& shapes, const Vec3& box,
                        double& bed_height) {
  const RigidBodies& b = dem.bodies();
  std::vector<double> tops;
  for (std::size_t i = 0; i < b.size(); ++i)
    tops.push_back(b.position[i].z() + shapes[b.shape[i]].contact.equivalent_radius());
  std::sort(tops.rbegin(), tops.rend());
  const std::size_t top = std::max<std::size_t>(1, tops.size() / 10);
  bed_height = 0.0;
  for (std::size_t k = 0; k < top; ++k) bed_height += tops[k] / top;
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0.2, 0.8);
  const int samples = 20000;
  int inside = 0;
  std::vector<Pose> poses(b.size());
  for (std::size_t i = 0; i < b.size(); ++i) poses[i] = dem.shape_frame_pose(i);
  for (int s = 0; s < samples; ++s) {
    const Vec3 x(u(rng) * box.x(), u(rng) * box.y(), u(rng) * bed_height);
    for (std::size_t i = 0; i < b.size(); ++i) {
      const double r = shapes[b.shape[i]].contact.bounding_radius;
      if ((x - b.position[i]).squaredNorm() > r * r) continue;
      if (shapes[b.shape[i]].metaball.inside(poses[i].to_body(x))) {
        ++inside;
        break;
      }
    }
  }
  return static_cast<double>(inside) / samples;
}

int run(const Options& opt) {
  std::ifstream in(opt.scene);
  if (!in) throw InputError("scene", opt.scene, "a readable JSON file");
  const nlohmann::json scene = nlohmann::json::parse(in);
  const auto& jp = scene.at("particles");
  const int count = opt.particles > 0 ? opt.particles : jp.value("count", 500);
  const double radius = jp.value("equivalent_radius", 0.005);
  const double dilation = jp.value("dilation_fraction", 0.2);
  const Material material = read_material(jp.value("material", nlohmann::json::object()));
  const auto box_json = scene.at("domain").at("box");
  const Vec3 box(opt.box > 0 ? opt.box : box_json.at(0).get<double>(),
                 opt.box > 0 ? opt.box : box_json.at(1).get<double>(),
                 box_json.at(2).get<double>());
  const double pour_height = scene.at("domain").value("pour_height", 3.0 * box.z());
  const double duration =
      opt.duration > 0 ? opt.duration : scene.at("numerics").value("duration", 1.5);
  const double interval = scene.at("output").value("interval", 0.05);
  const fs::path out = opt.out.empty()
                           ? fs::path(scene.at("output").value("directory", "out/dem_pour"))
                           : fs::path(opt.out);

  Stopwatch setup;
  std::vector<Shape> shapes;
  std::vector<ContactShape> contact_shapes;
  for (const auto& file : jp.at("shapes")) {
    Shape s;
    s.metaball =
        scaled_to_equivalent_radius(read_shape_file(file.get<std::string>()).shape, radius);
    s.contact = contact_shape_from_metaball(s.metaball, dilation * radius);
    if (opt.output) s.mesh = metaball_surface_mesh(s.metaball, SurfaceMeshOptions{14, true});
    contact_shapes.push_back(s.contact);
    std::printf("shape %-28s %2zu core points, R_s %.2e m, bounding radius %.2e m\n",
                file.get<std::string>().c_str(), s.contact.size(), s.contact.dilation,
                s.contact.bounding_radius);
    shapes.push_back(std::move(s));
  }

  DemConfig config;
  config.domain.lo = Vec3::Zero();
  config.domain.hi = Vec3(box.x(), box.y(), pour_height);
  config.body_forces.gravity = Vec3(0, 0, -9.81);
  config.materials = {material};
  config.safety = scene.at("numerics").value("dem_safety", 0.2);
  auto wall = [](Vec3 point, Vec3 normal) {
    PlaneWall w;
    w.point = point;
    w.normal = normal;
    return w;
  };
  config.walls = {wall(Vec3::Zero(), Vec3::UnitZ()), wall(Vec3::Zero(), Vec3::UnitX()),
                  wall(Vec3::Zero(), Vec3::UnitY()), wall(box, -Vec3::UnitX()),
                  wall(box, -Vec3::UnitY())};
  DemSystem dem(config, contact_shapes);
  // Pour: a loose lattice of randomly oriented particles above the floor.
  double r_max = 0.0;
  for (const auto& s : contact_shapes) r_max = std::max(r_max, s.bounding_radius);
  const double spacing = 2.05 * r_max;
  const int nx = static_cast<int>(box.x() / spacing), ny = static_cast<int>(box.y() / spacing);
  std::mt19937 rng(2024);
  std::normal_distribution<double> g;
  for (int k = 0; k < count; ++k) {
    const int layer = k / (nx * ny), in_layer = k % (nx * ny);
    const Vec3 x((in_layer % nx + 0.5) * box.x() / nx, (in_layer / nx + 0.5) * box.y() / ny,
                 r_max * 1.1 + layer * spacing);
    if (x.z() + r_max > pour_height)
      throw InputError(
          "domain.pour_height", format_number(pour_height),
          ">= " + format_number(x.z() + r_max) + " m for " + std::to_string(count) + " particles");
    dem.add_particle(k % static_cast<int>(shapes.size()), 0, x,
                     Quat(g(rng), g(rng), g(rng), g(rng)).normalized(),
                     0.05 * Vec3(g(rng), g(rng), 0.0));
  }
  const double dt_json = scene.at("numerics").value("dem_dt", 0.0);
  dem.config().dt = dt_json > 0.0 ? dt_json : dem.config().safety * dem.critical_time_step();
  dem.config().validate(dem.bodies(), dem.shapes());
  const long steps = static_cast<long>(std::ceil(duration / dem.config().dt));
  const long every = std::max(1L, static_cast<long>(std::lround(interval / dem.config().dt)));
  std::printf("%d particles, dt %.3e s (critical %.3e s), %ld steps, setup %.1f s\n", count,
              dem.config().dt, dem.critical_time_step(), steps, setup.seconds());

  std::unique_ptr<io::PvdCollection> surface_pvd, centre_pvd;
  if (opt.output) {
    fs::create_directories(out);
    surface_pvd = std::make_unique<io::PvdCollection>(out / "particle_surfaces.pvd");
    centre_pvd = std::make_unique<io::PvdCollection>(out / "particles.pvd");
  }
  auto write = [&](long step) {
    if (!opt.output) return;
    char name[64];
    std::snprintf(name, sizeof name, "surfaces_%06ld.vtp", step / every);
    auto s = surfaces(dem, shapes);
    add_time(s, dem.time());
    write_polydata(out / name, s);
    surface_pvd->add(dem.time(), name);
    std::snprintf(name, sizeof name, "particles_%06ld.vtp", step / every);
    auto c = centres(dem);
    add_time(c, dem.time());
    write_polydata(out / name, c);
    centre_pvd->add(dem.time(), name);
  };
  Stopwatch clock;
  dem.compute_forces();
  write(0);
  double ke_peak = 0.0, contacts = 0.0;
  std::size_t approximate = 0, failed = 0;
  for (long s = 1; s <= steps; ++s) {
    dem.step();
    contacts += dem.stats().contacts;
    approximate += dem.stats().approximate;
    failed += dem.stats().failed;
    ke_peak = std::max(ke_peak, total_kinetic_energy(dem.bodies()));
    if (s % every == 0 || s == steps) {
      write(s);
      std::printf("t %.3f s  kinetic %.3e J  contacts %zu  max overlap %.3f R_s\n", dem.time(),
                  total_kinetic_energy(dem.bodies()), dem.stats().contacts,
                  dem.stats().max_overlap_ratio);
    }
  }
  const double wall_s = clock.seconds();
  double bed = 0.0;
  const double phi = packing_fraction(dem, shapes, box, bed);
  const double ke = total_kinetic_energy(dem.bodies());
  double mgr = 0.0, lowest = 1e30;
  for (std::size_t i = 0; i < dem.bodies().size(); ++i) {
    mgr += dem.bodies().mass[i] * 9.81 * radius;
    lowest = std::min(lowest, dem.bodies().position[i].z());
  }
  std::printf("packing fraction %.3f (bed height %.4f m)\n", phi, bed);
  std::printf("kinetic energy %.3e J (peak %.3e J, m g R_eq %.3e J), max overlap %.3f R_s\n", ke,
              ke_peak, mgr, dem.stats().max_overlap_ratio);
  std::printf("approximate solves %zu, failed %zu, %.0f steps/s, %.3g contacts/s\n", approximate,
              failed, steps / wall_s, contacts / wall_s);
  if (opt.check) {
    bool ok = true;
    auto require = [&](bool c, const char* what) {
      if (!c) std::printf("CHECK FAILED: %s\n", what);
      ok = ok && c;
    };
    require(ke < 1e-4 * mgr, "kinetic energy < 1e-4 sum m g R_eq (at rest)");
    require(dem.stats().max_overlap_ratio < 0.5, "max overlap < 0.5 R_s");
    require(lowest > 0.3 * radius, "every centre above the floor");
    require(failed == 0, "no failed contact solves");
    return ok ? 0 : 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // progress lines appear at once in logs
  try {
    return run(parse_arguments(argc, argv));
  } catch (const InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitInput;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitInternal;
  }
}
