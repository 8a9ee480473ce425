#pragma once
// The lockstep loop (docs/design.md, section 2): integer tick counters so no time drifts; the plant
// ticks at the physics rate; on actuation ticks the latest command whose latency has elapsed
// reaches the actuators; every sample period: sensors, estimation phase, feedback phase, then the
// preparation phases, each timed on its own.

#include <stdexcept>

#include "engine/interfaces.h"
#include "engine/recorder.h"

namespace ft {

enum class LatencyMode {
  kNextTick,  ///< the command takes effect at the next actuation tick (deterministic, default)
  kMeasured,  ///< at the first actuation tick after the measured feedback time (not bit-exact)
};

/// Longest simulated time of one run [s]: an hour of field work is 5 km of strips at the paper's
/// 1.5 m/s, and the recorder keeps every sample in memory, so memory grows with the duration.
inline constexpr double kMaxRunDuration_s = 3600.0;

struct SimulatorOptions {
  double physics_rate_hz = 1000.0;
  double actuation_period_s = 0.005;
  double sample_period_s = 0.2;
  double duration_s = 140.0;
  LatencyMode latency = LatencyMode::kNextTick;
};

struct SimulatorError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Simulator {
 public:
  /// Throws SimulatorError when the periods are not whole multiples of the physics tick, or the
  /// duration is not in [0, kMaxRunDuration_s].
  Simulator(const SimulatorOptions& options, Plant& plant, Estimator& estimator,
            Controller& controller, Recorder& recorder);

  /// Runs the closed loop to the end. Returns the wall time of the loop [s].
  double run();

  long ticksPerSample() const { return ticks_per_sample_; }

 private:
  SimulatorOptions options_;
  Plant& plant_;
  Estimator& estimator_;
  Controller& controller_;
  Recorder& recorder_;
  long ticks_per_actuation_;
  long ticks_per_sample_;
  long total_ticks_;
};

}  // namespace ft
