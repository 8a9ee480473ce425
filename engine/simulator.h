#pragma once
// The lockstep loop (docs/design.md, section 2): integer tick counters so no time drifts; the plant
// ticks at the physics rate; on actuation ticks the latest command whose latency has elapsed
// reaches the actuators; every sample period: sensors, estimation phase, feedback phase, then the
// preparation phases, each timed on its own. A safe stop (the controller's, or a supervisor's
// check) replaces every later command by the brake.

#include <stdexcept>

#include "engine/interfaces.h"
#include "engine/recorder.h"

namespace ft {

enum class LatencyMode {
  kNextTick,  ///< the command takes effect at the next actuation tick (deterministic, default)
  kMeasured,  ///< at the first actuation tick after the measured feedback time (not bit-exact)
};

/// An actuator fault for fault campaigns: inside [start_s, start_s + duration_s) the actuators
/// hold the command in force at the window's start (kFreeze) or clip it to the limits (kSaturate).
/// The brake always acts.
struct ActuatorFault {
  enum class Mode { kNone, kFreeze, kSaturate };
  Mode mode = Mode::kNone;
  double start_s = -1.0;              ///< [s], negative = never
  double duration_s = 0.0;            ///< [s]
  double speed_max_mps = 0.5;         ///< |u1| at most, saturated [m/s]
  double steer_rate_max_radps = 0.1;  ///< |u2| at most, saturated [rad/s]
};

struct SimulatorOptions {
  double physics_rate_hz = 1000.0;
  double actuation_period_s = 0.005;
  double sample_period_s = 0.2;
  double duration_s = 140.0;
  LatencyMode latency = LatencyMode::kNextTick;
  ActuatorFault actuator_fault;
};

struct SimulatorError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Simulator {
 public:
  /// Throws SimulatorError when the periods are not whole multiples of the physics tick.
  /// @param supervisor the loop's health checks, or nullptr for none. Either way the controller's
  ///        own safe stop (SolverHealth::safe_stop) is a stop of the loop, for good.
  Simulator(const SimulatorOptions& options, Plant& plant, Estimator& estimator,
            Controller& controller, Recorder& recorder, Supervisor* supervisor = nullptr);

  /// Runs the closed loop to the end. Returns the wall time of the loop [s].
  double run();

  long ticksPerSample() const { return ticks_per_sample_; }

 private:
  /// The command the actuators realize at t_s under the actuator fault.
  Command actuated(const Command& in_force, double t_s);

  SimulatorOptions options_;
  Plant& plant_;
  Estimator& estimator_;
  Controller& controller_;
  Recorder& recorder_;
  Supervisor* supervisor_;
  long ticks_per_actuation_;
  long ticks_per_sample_;
  long total_ticks_;
  Command frozen_;  // what a frozen actuator holds
  bool frozen_valid_ = false;
};

}  // namespace ft
