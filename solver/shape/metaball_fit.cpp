#include "solver/shape/metaball_fit.hpp"

// gcc 12 reports false -Wmaybe-uninitialized inside Eigen's AVX-512 GEMM packing (the
// warning fires at template instantiation, so it is silenced for this file).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "solver/common/parallel.hpp"

namespace rwmi {
namespace {

constexpr double kPi = 3.14159265358979323846;

Vec3 fibonacci_direction(int i, int n) {
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  const double z = 1.0 - (2.0 * i + 1.0) / n;
  const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
  return Vec3(r * std::cos(golden * i), r * std::sin(golden * i), z);
}

// Distance-like residual through g = f^{-1/2} (exactly |x − x_0|/√k for one point):
// r = (g − 1)/|∇g| with |∇g| = ½ f^{-3/2} |∇f|. Unlike (f − 1)/|∇f|, it does not vanish when
// a control point sits on a target (there it tends to √k), so the fit cannot "cheat".
double residual_scale(const ValueGradient& vg) {
  return 2.0 * vg.value * std::sqrt(vg.value) / std::max(vg.gradient.norm(), 1e-300);
}

double residual(const Metaball& m, const Vec3& t) {
  const ValueGradient vg = m.value_gradient(t);
  return (1.0 / std::sqrt(vg.value) - 1.0) * residual_scale(vg);
}

struct FitCost {
  Eigen::VectorXd r;
  double cost = 0.0;
};

// All residual rows: targets (two-sided), then inside / outside constraints (one-sided).
struct FitRows {
  std::vector<Vec3> points;
  std::vector<int> side;  // 0 target, +1 must be inside, −1 must be outside
};

FitCost cost_of(const Metaball& m, const FitRows& rows) {
  FitCost c;
  c.r.resize(static_cast<Eigen::Index>(rows.points.size()));
  for (std::size_t j = 0; j < rows.points.size(); ++j) {
    const double d = residual(m, rows.points[j]);
    c.r[j] = rows.side[j] == 0 ? d : rows.side[j] > 0 ? std::max(0.0, d) : std::min(0.0, d);
  }
  c.cost = c.r.squaredNorm();
  return c;
}

Metaball from_parameters(const Eigen::VectorXd& p, std::size_t n, const Metaball& base,
                         bool positions) {
  std::vector<Vec3> c(n);
  std::vector<double> k(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (positions) {
      c[i] = Vec3(p[4 * i], p[4 * i + 1], p[4 * i + 2]);
      k[i] = std::exp(p[4 * i + 3]);
    } else {
      c[i] = base.centre(i);
      k[i] = std::exp(p[i]);
    }
  }
  return Metaball(c, k);
}

// Parameter vector θ: (x_i, log k_i) per control point, or log k_i alone.
Eigen::VectorXd parameters_of(const Metaball& shape, bool positions) {
  const std::size_t n = shape.size();
  Eigen::VectorXd p(static_cast<Eigen::Index>(positions ? 4 * n : n));
  for (std::size_t i = 0; i < n; ++i) {
    if (positions) {
      p.segment<3>(4 * i) = shape.centre(i);
      p[4 * i + 3] = std::log(shape.weight(i));
    } else {
      p[i] = std::log(shape.weight(i));
    }
  }
  return p;
}

FitRows rows_of(const std::vector<Vec3>& targets, const FitOptions& options) {
  FitRows rows;
  rows.points = targets;
  rows.side.assign(targets.size(), 0);
  for (const Vec3& x : options.inside_points) rows.points.push_back(x), rows.side.push_back(1);
  for (const Vec3& x : options.outside_points) rows.points.push_back(x), rows.side.push_back(-1);
  return rows;
}

// Active rows only (inactive one-sided constraints have zero residual and gradient).
std::vector<Eigen::Index> active_rows(const FitCost& cost, const FitRows& rows) {
  std::vector<Eigen::Index> active;
  for (Eigen::Index j = 0; j < cost.r.size(); ++j)
    if (rows.side[j] == 0 || cost.r[j] != 0.0) active.push_back(j);
  return active;
}

// Jacobian of r_j with the scale 1/|∇g| frozen: ∂r/∂θ = −½ f^{-3/2} ∂f/∂θ × scale, with
// ∂f/∂x_i = 2k d/r⁴ and ∂f/∂log k_i = k/r².
Eigen::MatrixXd residual_jacobian(const Metaball& shape, const FitRows& rows,
                                  const std::vector<Eigen::Index>& active, bool positions) {
  const std::size_t n = shape.size();
  const Eigen::Index m = static_cast<Eigen::Index>(active.size());
  Eigen::MatrixXd jac(m, static_cast<Eigen::Index>(positions ? 4 * n : n));
  for (Eigen::Index j = 0; j < m; ++j) {
    const Vec3& t = rows.points[active[j]];
    const ValueGradient vg = shape.value_gradient(t);
    const double inv_g = -0.5 / (vg.value * std::sqrt(vg.value)) * residual_scale(vg);
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 d = t - shape.centre(i);
      const double inv_r2 = 1.0 / d.squaredNorm();
      const double term = shape.weight(i) * inv_r2;
      if (positions) {
        jac.block<1, 3>(j, 4 * i) = (2.0 * term * inv_r2 * inv_g) * d.transpose();
        jac(j, 4 * i + 3) = term * inv_g;
      } else {
        jac(j, i) = term * inv_g;
      }
    }
  }
  return jac;
}

// Trust region: no control point moves more than 0.1 × (√k_0 + bounding radius), no weight
// changes by more than a factor e per iteration.
void limit_step(Eigen::VectorXd& step, const Metaball& shape, bool positions) {
  const double scale = std::sqrt(shape.weights()[0]) + shape.bounding_radius();
  for (std::size_t i = 0; i < shape.size() && positions; ++i) {
    const double len = step.segment<3>(4 * i).norm();
    if (len > 0.1 * scale) step.segment<3>(4 * i) *= 0.1 * scale / len;
  }
  for (Eigen::Index q = positions ? 3 : 0; q < step.size(); q += positions ? 4 : 1)
    step[q] = std::clamp(step[q], -1.0, 1.0);
}

// The state of the Levenberg–Marquardt iteration.
struct LmState {
  Eigen::VectorXd p;  // θ of `shape`
  Metaball shape;
  FitCost cost;
  double lambda = 1e-3;
};

enum class LmStep { kImproved, kConverged, kStuck };

// One Levenberg–Marquardt iteration: up to 12 damping factors λ (×4 on failure, ÷3 on
// success) until the cost decreases; kConverged when it decreased by less than
// stop_relative_decrease, kStuck when no λ decreased it.
LmStep levenberg_marquardt_step(LmState& s, const FitRows& rows, bool positions,
                                double stop_relative_decrease) {
  const std::vector<Eigen::Index> active = active_rows(s.cost, rows);
  Eigen::VectorXd r_active(static_cast<Eigen::Index>(active.size()));
  for (Eigen::Index a = 0; a < r_active.size(); ++a) r_active[a] = s.cost.r[active[a]];
  const Eigen::MatrixXd jac = residual_jacobian(s.shape, rows, active, positions);
  const Eigen::MatrixXd jtj = jac.transpose() * jac;
  const Eigen::VectorXd jtr = jac.transpose() * r_active;
  for (int tries = 0; tries < 12; ++tries) {
    Eigen::MatrixXd a = jtj;
    a.diagonal() += s.lambda * (jtj.diagonal().array() + 1e-12).matrix();
    Eigen::VectorXd step = a.ldlt().solve(-jtr);
    limit_step(step, s.shape, positions);
    const Eigen::VectorXd trial_p = s.p + step;
    if (!trial_p.allFinite()) {
      s.lambda *= 4.0;
      continue;
    }
    Metaball trial = from_parameters(trial_p, s.shape.size(), s.shape, positions);
    FitCost c = cost_of(trial, rows);
    if (!(c.cost < s.cost.cost)) {
      s.lambda *= 4.0;
      continue;
    }
    const double decrease = (s.cost.cost - c.cost) / std::max(s.cost.cost, 1e-300);
    s.p = trial_p;
    s.shape = std::move(trial);
    s.cost = std::move(c);
    s.lambda = std::max(s.lambda / 3.0, 1e-9);
    return decrease < stop_relative_decrease ? LmStep::kConverged : LmStep::kImproved;
  }
  return LmStep::kStuck;
}

}  // namespace

std::vector<SurfaceSample> sample_surface(const Metaball& shape, int directions,
                                          int radial_samples) {
  const Vec3 o = shape.bounding_centre();
  const double r_max = shape.bounding_radius() * (1.0 + 1e-9);
  std::vector<std::vector<SurfaceSample>> per_ray(static_cast<std::size_t>(directions));
  for_each_index(directions, [&](index_t d) {
    const Vec3 u = fibonacci_direction(static_cast<int>(d), directions);
    bool inside = shape.value(o) > 1.0;
    Vec3 prev = o;
    for (int j = 1; j <= radial_samples; ++j) {
      const Vec3 x = o + (r_max * j / radial_samples) * u;
      const bool now = shape.value(x) > 1.0;
      if (now != inside) {
        const SurfaceCrossing c =
            now ? shape.crossing_newton(prev, x, 1e-12) : shape.crossing_newton(x, prev, 1e-12);
        SurfaceSample s;
        s.point = c.point;
        s.normal = -shape.gradient(c.point).normalized();
        per_ray[d].push_back(s);
        inside = now;
      }
      prev = x;
    }
  });
  std::vector<SurfaceSample> out;
  for (auto& v : per_ray) out.insert(out.end(), v.begin(), v.end());
  return out;
}

double signed_distance(const Metaball& shape, const Vec3& x, int iterations) {
  SurfaceProjection p = shape.project_to_surface(x, 1e-12);
  for (int it = 0; it < iterations; ++it) {
    const Vec3 n = -p.gradient.normalized();
    const double d = (x - p.point).dot(n);
    const SurfaceProjection q = shape.project_to_surface(x - d * n, 1e-12);
    const bool done = (q.point - p.point).norm() < 1e-12 * (1.0 + shape.bounding_radius());
    p = q;
    if (done) break;
  }
  const double dist = (x - p.point).norm();
  return shape.value(x) > 1.0 ? -dist : dist;
}

FitReport fit_metaball(Metaball& shape, const std::vector<Vec3>& targets,
                       const FitOptions& options) {
  const bool positions = options.fit_positions;
  const FitRows rows = rows_of(targets, options);
  LmState s{parameters_of(shape, positions), shape, cost_of(shape, rows)};
  FitReport report;
  for (int it = 0; it < options.max_iterations; ++it) {
    report.iterations = it + 1;
    const LmStep step =
        levenberg_marquardt_step(s, rows, positions, options.stop_relative_decrease);
    if (step != LmStep::kImproved) break;
  }
  shape = s.shape;
  const Eigen::Index nt = static_cast<Eigen::Index>(targets.size());
  report.rms = std::sqrt(s.cost.r.head(nt).squaredNorm() / std::max<Eigen::Index>(nt, 1));
  report.max_abs = nt > 0 ? s.cost.r.head(nt).cwiseAbs().maxCoeff() : 0.0;
  return report;
}

Metaball fit_weights_nnls(const Metaball& shape, const std::vector<Vec3>& targets) {
  const Eigen::Index m = static_cast<Eigen::Index>(targets.size());
  const Eigen::Index n = static_cast<Eigen::Index>(shape.size());
  Eigen::MatrixXd a(m, n);
  Eigen::VectorXd b(m);
  for (Eigen::Index j = 0; j < m; ++j) {
    const double s = 1.0 / std::max(shape.gradient(targets[j]).norm(), 1e-300);
    for (Eigen::Index i = 0; i < n; ++i)
      a(j, i) = s / (targets[j] - shape.centre(static_cast<std::size_t>(i))).squaredNorm();
    b[j] = s;
  }
  // Lawson–Hanson active-set NNLS: min |A k − b|, k >= 0.
  Eigen::VectorXd k = Eigen::VectorXd::Zero(n);
  std::vector<bool> passive(static_cast<std::size_t>(n), false);
  for (int outer = 0; outer < 3 * n + 10; ++outer) {
    const Eigen::VectorXd w = a.transpose() * (b - a * k);
    Eigen::Index best = -1;
    double wmax = 1e-12 * w.cwiseAbs().maxCoeff();
    for (Eigen::Index i = 0; i < n; ++i)
      if (!passive[i] && w[i] > wmax) wmax = w[i], best = i;
    if (best < 0) break;
    passive[best] = true;
    for (int inner = 0; inner < 3 * n + 10; ++inner) {
      std::vector<Eigen::Index> idx;
      for (Eigen::Index i = 0; i < n; ++i)
        if (passive[i]) idx.push_back(i);
      Eigen::MatrixXd ap(m, static_cast<Eigen::Index>(idx.size()));
      for (std::size_t c = 0; c < idx.size(); ++c) ap.col(c) = a.col(idx[c]);
      const Eigen::VectorXd z = ap.colPivHouseholderQr().solve(b);
      bool feasible = true;
      for (Eigen::Index c = 0; c < z.size(); ++c) feasible = feasible && z[c] > 0.0;
      if (feasible) {
        k.setZero();
        for (std::size_t c = 0; c < idx.size(); ++c) k[idx[c]] = z[c];
        break;
      }
      double alpha = 1.0;
      for (std::size_t c = 0; c < idx.size(); ++c)
        if (z[c] <= 0.0) alpha = std::min(alpha, k[idx[c]] / (k[idx[c]] - z[c]));
      for (std::size_t c = 0; c < idx.size(); ++c) k[idx[c]] += alpha * (z[c] - k[idx[c]]);
      for (std::size_t c = 0; c < idx.size(); ++c)
        if (k[idx[c]] <= 1e-15) passive[idx[c]] = false, k[idx[c]] = 0.0;
    }
  }
  std::vector<Vec3> c;
  std::vector<double> kk;
  for (Eigen::Index i = 0; i < n; ++i)
    if (k[i] > 0.0) c.push_back(shape.centre(i)), kk.push_back(k[i]);
  if (c.empty()) return shape;
  return Metaball(c, kk);
}

}  // namespace rwmi
