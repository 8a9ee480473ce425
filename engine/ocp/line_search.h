#pragma once
// Backtracking line search along a Gauss–Newton direction, on the exact (nonlinear) cost: the
// globalisation of the solvers' converged solves (Nmpc and Mhe solveToConvergence, which the
// oracle tests compare against Ipopt). Not used in the real-time iteration.

#include <cmath>

namespace ft::ocp {

/// What a backtracking line search found.
struct LineSearchResult {
  bool accepted = false;  ///< a step of no ascent was found; false: the caller must not step
  double alpha = 0.0;     ///< the accepted step length [-], in (0, 1]
  double cost = 0.0;      ///< the cost at the accepted step; the start's cost when not accepted
};

/// Halvings before the search gives up: alpha reaches 2^-39 ~ 1.8e-12, where any direction of
/// descent has shown its decrease.
constexpr int kLineSearchMaxSteps = 40;

/// Tries alpha = 1, 1/2, 1/4, ... (kLineSearchMaxSteps lengths) and accepts the first with
///   cost_at(alpha) <= cost0 + rounding * |cost0|,
/// i.e. no increase beyond the relative rounding level `rounding` of the cost (near the optimum
/// the true decrease drops below it). cost_at(alpha) evaluates the cost at the trial point
/// x + alpha d, which it may keep: on acceptance the last call was at the accepted alpha.
/// When no length is accepted the result says so and the caller keeps its point: a step that
/// raises the cost is never taken.
template <class CostAt>
LineSearchResult backtrackingLineSearch(double cost0, double rounding, CostAt&& cost_at) {
  LineSearchResult r;
  r.cost = cost0;
  double alpha = 1.0;
  for (int k = 0; k < kLineSearchMaxSteps; ++k, alpha *= 0.5) {
    const double c = cost_at(alpha);
    if (c <= cost0 + rounding * std::abs(cost0)) {
      r.accepted = true;
      r.alpha = alpha;
      r.cost = c;
      return r;
    }
  }
  return r;
}

}  // namespace ft::ocp
