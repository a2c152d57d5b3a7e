// Finite-difference gradient checker (central differences), used by the tests of every layer,
// the losses, the unrolled MTRNN and the Cs(0) gradient.
//
//   f : R^n -> R, evaluated in double
//   x : the point (n); analytic : the gradient the code under test computed at x (n)
// For each checked coordinate i: numeric_i = (f(x + h e_i) - f(x - h e_i)) / (2 h) and
// rel_i = |analytic_i - numeric_i| / max(1, |analytic_i|, |numeric_i|) (absolute near zero).
#pragma once
#include <Eigen/Core>
#include <functional>
#include <random>

namespace cslens {

struct GradCheckResult {
  double max_rel_error = 0;  // over the checked coordinates
  Eigen::Index worst = -1;   // coordinate of the largest error
  double analytic = 0, numeric = 0;  // at `worst`
  Eigen::Index checked = 0;
};

// Checks at most `max_coords` coordinates (all when n is smaller), chosen with a fixed seed.
inline GradCheckResult check_gradient(const std::function<double(const Eigen::VectorXd&)>& f,
                                      const Eigen::VectorXd& x, const Eigen::VectorXd& analytic,
                                      double h = 1e-5, Eigen::Index max_coords = 400,
                                      unsigned seed = 1) {
  GradCheckResult r;
  const Eigen::Index n = x.size();
  std::vector<Eigen::Index> coords(n);
  for (Eigen::Index i = 0; i < n; ++i) coords[i] = i;
  if (n > max_coords) {
    std::mt19937 rng(seed);
    std::shuffle(coords.begin(), coords.end(), rng);
    coords.resize(max_coords);
  }
  Eigen::VectorXd xp = x;
  for (Eigen::Index i : coords) {
    const double xi = xp[i];
    xp[i] = xi + h;
    const double fp = f(xp);
    xp[i] = xi - h;
    const double fm = f(xp);
    xp[i] = xi;
    const double numeric = (fp - fm) / (2 * h);
    const double scale = std::max({1.0, std::abs(numeric), std::abs(analytic[i])});
    const double rel = std::abs(numeric - analytic[i]) / scale;
    if (rel > r.max_rel_error || r.worst < 0) {
      r.max_rel_error = std::max(rel, r.max_rel_error);
      if (rel >= r.max_rel_error) { r.worst = i; r.analytic = analytic[i]; r.numeric = numeric; }
    }
    ++r.checked;
  }
  return r;
}

}  // namespace cslens
