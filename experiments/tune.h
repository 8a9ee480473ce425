#pragma once
// `fieldtrack tune`: the honest tuning of the baselines (docs/design.md, section 7). A coordinate
// search over the controller's gains, each gain scaled by factors of 2^(+-1/2) until no move
// improves the objective: the median over seeds of the mean true time-based error over the scoring
// window (strips and headlands together). Run on whatever scenario is given (docs/results.md
// records a tuning on the kinematic plant with true slip kappa = 0.9, mu = 0.8 and the paper's
// sensor noise).

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "experiments/scenario.h"

namespace ft {

/// One accepted step of the search.
struct TuneMove {
  std::string key;
  double from = 0.0, to = 0.0;                               ///< the gain before, after
  double objective_before_m = 0.0, objective_after_m = 0.0;  ///< the score before, after [m]
};

struct TuneResult {
  std::vector<std::pair<std::string, double>> gains;  ///< key, tuned value
  double objective_m = 0.0;
  double initial_objective_m = 0.0;
  int evaluations = 0;
  /// Sweeps over the gains the search ran (at most max_rounds).
  int rounds = 0;
  /// The last sweep moved no gain: no single step of 2^(+-1/2) on any gain (within its key's
  /// bounds) improves the objective. False where the search stopped at max_rounds while still
  /// moving, so more rounds may still improve it (a comparison of controllers tuned with one
  /// budget is only as fair as their searches are finished).
  bool converged = false;
  std::vector<TuneMove> moves;  ///< the accepted steps, in order
};

/// The gains tuned for `controller`: the tunable keys it registers (ScenarioError if none).
std::vector<std::string> tunedKeys(const std::string& controller);

/// Objective of a scenario over `seeds` seeds starting at the scenario's seed.
double tuneObjective(const Scenario& sc, int seeds);

/// The keys a tuning searches: `requested` where given (each a real-valued scenario key whose
/// values are positive, since the search scales them; ScenarioError naming the key otherwise),
/// else tunedKeys(controller).
std::vector<std::string> tuneKeys(const std::string& controller,
                                  const std::vector<std::string>& requested);

/// The coordinate search over `keys` (tuneKeys(controller, {}) where empty).
TuneResult tuneController(const Scenario& base, int seeds, int max_rounds,
                          const std::vector<std::string>& keys = {});

/// `fieldtrack tune --json`: the search's budget and outcome (rounds, converged, the scores, the
/// gains and every accepted step) with the seeds it scored on and the resolved scenario it
/// started from, so that the tuning can be rerun and its gains checked.
nlohmann::json tuneJson(const Scenario& base, int seeds, int max_rounds, const TuneResult& r);

}  // namespace ft
