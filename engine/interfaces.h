#pragma once
// The three roles of the lockstep loop (docs/design.md, section 2). The simulator alone decides the
// order of calls: plant ticks at the physics rate, commands reach the actuators on actuation
// ticks, and every sample period the sensors sample, the estimator's estimation phase and the
// controller's feedback phase run, then both preparation phases.

#include <cstdint>
#include <string>

#include "engine/types.h"

namespace ft {

/// Why the loop stopped the tractor for good (docs/design.md, section 2, "Safe stops"). kNone
/// while it drives. Each reason is a check on what the tractor itself knows (measurements,
/// estimate, command, reference), never on the ground truth.
enum class SafeStopReason : std::uint8_t {
  kNone,
  kQpFailures,    ///< the controller's QP failed its limit of times in a row
  kGpsLost,       ///< no valid GPS fix for longer than the limit
  kSensorFrozen,  ///< a noisy sensor's reading has not changed for longer than the limit
  kSensorStale,   ///< a sensor's time stamp has not advanced for longer than the limit
  kDivergence,    ///< the estimated position is farther from the reference than the limit
  kLeftField,     ///< the estimated position left the field (the reference's box and a margin)
  kStalled,       ///< commanded to drive, the tractor has not moved for longer than the limit
};

/// The reason's name in summary.json and in the report.
inline const char* safeStopReasonName(SafeStopReason r) {
  switch (r) {
    case SafeStopReason::kNone:
      return "none";
    case SafeStopReason::kQpFailures:
      return "qp_failures";
    case SafeStopReason::kGpsLost:
      return "gps_lost";
    case SafeStopReason::kSensorFrozen:
      return "sensor_frozen";
    case SafeStopReason::kSensorStale:
      return "sensor_stale";
    case SafeStopReason::kDivergence:
      return "divergence";
    case SafeStopReason::kLeftField:
      return "left_field";
    case SafeStopReason::kStalled:
      return "stalled";
  }
  return "unknown";
}

/// Solver health of one sample, recorded by the simulator (docs/design.md, section 6).
struct SolverHealth {
  int qp_status = 0;  ///< 0 optimal; see ocp::QpStatus
  int qp_iterations = 0;
  int active_constraints = 0;
  double step_norm = 0.0;
  bool fallback = false;  ///< the shifted previous plan was applied
  bool safe_stop = false;
  double slack_rad = 0.0;               ///< steering-angle slack of the plan
  double plan_max_abs_delta_rad = 0.0;  ///< largest |delta_i|, i = 1..N, of the plan
  double plan_max_abs_u2_radps = 0.0;   ///< largest |u2_i| of the plan
};

/// What an estimator reports about its last estimation phase.
struct EstimatorHealth {
  int qp_status = 0;
  int qp_iterations = 0;
  double chi2 = 0.0;                  ///< weighted residual sum of squares of the window
  bool param_out_of_bounds = false;   ///< the unclamped (kappa, mu) left [p_min, p_max]
  ParamVec p_raw = ParamVec::Ones();  ///< unclamped (kappa, mu) before any safety clamp [-]
  int rejected_readings = 0;          ///< non-finite readings kept from the estimator [-]
  bool gps_fix_gated = false;         ///< the fix was held out by the GPS jump gate [-]
};

/// The loop's health checks (docs/design.md, section 2, "Safe stops"), consulted by the
/// simulator after every feedback phase with what the tractor itself knows.
class Supervisor {
 public:
  virtual ~Supervisor() = default;
  /// kNone while the tractor may drive on; otherwise why it must stop for good. The command is
  /// the one the controller has just issued. No allocation.
  virtual SafeStopReason check(const Measurement& y, const Estimate& estimate,
                               const Command& command, double t_s) = 0;
  /// What tripped the last check that returned a reason, in words (after the run).
  virtual std::string detail() const { return {}; }
};

/// Where the ground truth comes from: the plant, and nothing else. Only the `truth` estimator and
/// the recorder read it; no estimator is handed the truth through its interface.
class TruthSource {
 public:
  virtual ~TruthSource() = default;
  /// Ground truth at the last sample.
  virtual Truth truth() const = 0;
};

class Plant : public TruthSource {
 public:
  /// An actuation tick: the command in force (the newest that has reached the actuators; zero
  /// until the first one arrives) is handed over, and the plant runs its actuation controllers
  /// (the wheel-speed PID). Called on every actuation tick, before that tick's step; the plant
  /// keeps no actuation schedule of its own.
  virtual void actuate(const Command& cmd) = 0;
  /// Advance the physics by one tick of dt_s.
  virtual void step(double dt_s) = 0;
  /// Sensor sample at the current time (closes the interval statistics for the truth).
  virtual Measurement sample() = 0;
  virtual double time_s() const = 0;
};

class Estimator {
 public:
  virtual ~Estimator() = default;
  virtual std::string name() const = 0;
  /// Estimation phase: embed the newest measurement.
  virtual Estimate estimate(const Measurement& y) = 0;
  /// Preparation phase for the next sample, knowing the command just issued.
  virtual void prepare(const Command& issued) = 0;
  virtual bool hasPhases() const { return false; }
  virtual EstimatorHealth health() const { return {}; }
};

class Controller {
 public:
  virtual ~Controller() = default;
  virtual std::string name() const = 0;
  /// Feedback phase at sample time t_s.
  virtual Command feedback(const Estimate& estimate, double t_s) = 0;
  /// Preparation phase for the sample at t_next_s.
  virtual void prepare(double t_next_s) = 0;
  virtual bool hasPhases() const { return false; }
  virtual SolverHealth health() const { return {}; }
};

}  // namespace ft
