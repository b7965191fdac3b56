#include "tests/validation/coupling/radial_reference.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace rwmi::validation {

namespace {

constexpr double kPi = 3.14159265358979323846;

double shell_volume(double a, double b) {
  return 4.0 / 3.0 * kPi * (b * b * b - a * a * a);
}

// ∫_a^b c(r) 4π r² dr of the free-space shell solution, 3-point Gauss (exact to O(dr⁶)).
double free_shell_mass(double a, double b, const RadialProblem& p) {
  const double mid = 0.5 * (a + b), half = 0.5 * (b - a), x = std::sqrt(0.6);
  double sum = 0.0;
  const double nodes[3] = {mid - half * x, mid, mid + half * x};
  const double weights[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
  for (int q = 0; q < 3; ++q)
    sum += weights[q] * 4.0 * kPi * nodes[q] * nodes[q] *
           free_shell_density(nodes[q], p.shell_radius, p.diffusion, p.t0);
  return sum * half;
}

// Solves the tridiagonal system lower[i] x[i-1] + diag[i] x[i] + upper[i] x[i+1] = rhs[i]
// (Thomas algorithm; the matrix is diagonally dominant, so no pivoting is needed).
std::vector<double> solve_tridiagonal(std::vector<double> lower, std::vector<double> diag,
                                      std::vector<double> upper, std::vector<double> rhs) {
  const std::size_t n = diag.size();
  for (std::size_t i = 1; i < n; ++i) {
    const double w = lower[i] / diag[i - 1];
    diag[i] -= w * upper[i - 1];
    rhs[i] -= w * rhs[i - 1];
  }
  std::vector<double> x(n);
  x[n - 1] = rhs[n - 1] / diag[n - 1];
  for (std::size_t i = n - 1; i-- > 0;) x[i] = (rhs[i] - upper[i] * x[i + 1]) / diag[i];
  return x;
}

}  // namespace

double free_shell_density(double r, double r0, double diffusion, double t) {
  const double four_dt = 4.0 * diffusion * t;
  const double g =
      std::exp(-(r - r0) * (r - r0) / four_dt) - std::exp(-(r + r0) * (r + r0) / four_dt);
  return g / (4.0 * kPi * r * r0 * std::sqrt(kPi * four_dt));
}

RadialSolution::RadialSolution(std::vector<double> edges, std::vector<double> mass)
    : edges_(std::move(edges)), mass_(std::move(mass)) {}

double RadialSolution::probability(double a, double b) const {
  double sum = 0.0;
  for (std::size_t i = 0; i < mass_.size(); ++i) {
    const double lo = std::max(a, edges_[i]), hi = std::min(b, edges_[i + 1]);
    if (hi <= lo) continue;
    sum += mass_[i] * shell_volume(lo, hi) / shell_volume(edges_[i], edges_[i + 1]);
  }
  return sum;
}

double RadialSolution::total_mass() const {
  double sum = 0.0;
  for (double m : mass_) sum += m;
  return sum;
}

RadialSolution solve_radial(const RadialProblem& p) {
  if (p.cells < 2 || p.steps < 1 || p.t_end <= p.t0 || p.outer_radius <= p.shell_radius)
    throw std::invalid_argument("solve_radial: inconsistent problem");
  const int n = p.cells;
  const double dr = (p.outer_radius - p.radius) / n, dt = (p.t_end - p.t0) / p.steps;
  std::vector<double> edges(n + 1), volume(n), c(n), conductance(n, 0.0);
  for (int i = 0; i <= n; ++i) edges[i] = p.radius + i * dr;
  for (int i = 0; i < n; ++i) {
    volume[i] = shell_volume(edges[i], edges[i + 1]);
    c[i] = free_shell_mass(edges[i], edges[i + 1], p) / volume[i];
  }
  // conductance[i]: D A / dr through the face between cells i and i + 1 (0 at r_out and, by
  // leaving the face at R out, no flux through the sphere).
  for (int i = 0; i + 1 < n; ++i)
    conductance[i] = p.diffusion * 4.0 * kPi * edges[i + 1] * edges[i + 1] / dr;
  std::vector<double> lower(n, 0.0), diag(n), upper(n, 0.0), rhs(n);
  for (int i = 0; i < n; ++i) {
    const double left = i > 0 ? conductance[i - 1] : 0.0, right = conductance[i];
    diag[i] = volume[i] / dt + 0.5 * (left + right);
    if (i > 0) lower[i] = -0.5 * left;
    if (i + 1 < n) upper[i] = -0.5 * right;
  }
  for (int s = 0; s < p.steps; ++s) {
    for (int i = 0; i < n; ++i) {
      const double left = i > 0 ? conductance[i - 1] * (c[i - 1] - c[i]) : 0.0;
      const double right = i + 1 < n ? conductance[i] * (c[i + 1] - c[i]) : 0.0;
      rhs[i] = volume[i] / dt * c[i] + 0.5 * (left + right);
    }
    c = solve_tridiagonal(lower, diag, upper, rhs);
  }
  std::vector<double> mass(n);
  for (int i = 0; i < n; ++i) mass[i] = c[i] * volume[i];
  return RadialSolution(std::move(edges), std::move(mass));
}

}  // namespace rwmi::validation
