#pragma once
// The lockstep loop (docs/design.md, section 2): integer tick counters so no time drifts; the plant
// ticks at the physics rate; on actuation ticks the latest command whose latency has elapsed
// reaches the actuators; every sample period: sensors, estimation phase, feedback phase, then the
// preparation phases, each timed on its own. A safe stop (the controller's, or a supervisor's
// check) replaces every later command by the brake.
//
// The loop can be driven one sample at a time (the Python module's Simulation): start() takes the
// first sample's measurement and estimate; feedback() runs the controller's feedback phase for the
// current sample, or the caller brings a command of its own; issue(command) runs the preparation
// phases, records the sample and advances the physics to the next sample, whose measurement and
// estimate it takes. run() is exactly that sequence, so both give the same bits.

#include <array>
#include <chrono>
#include <cstddef>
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

/// Longest simulated time of one run [s]: an hour of field work is 5 km of strips at the paper's
/// 1.5 m/s, and the recorder keeps every sample in memory, so memory grows with the duration.
inline constexpr double kMaxRunDuration_s = 3600.0;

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
  /// Throws SimulatorError when the periods are not whole multiples of the physics tick, or the
  /// duration is not in [0, kMaxRunDuration_s].
  /// @param supervisor the loop's health checks, or nullptr for none. Either way the controller's
  ///        own safe stop (SolverHealth::safe_stop) is a stop of the loop, for good.
  Simulator(const SimulatorOptions& options, Plant& plant, Estimator& estimator,
            Controller& controller, Recorder& recorder, Supervisor* supervisor = nullptr);

  /// Runs the closed loop to the end: start(), then feedback() and issue() for every sample.
  /// Returns the wall time of the loop [s].
  double run();

  /// Reserves the record and takes the first sample (measurement, truth, estimation phase).
  /// Call once, before anything else.
  void start();
  /// True once the last sample has been issued and the physics has reached the end.
  bool finished() const { return finished_; }
  /// The sample in progress: time, measurement, truth and estimate; its command, health and
  /// timings are filled in by feedback() and issue().
  const SampleRecord& current() const { return current_; }
  /// The controller's feedback phase for the current sample (timed); returns its command.
  /// SimulatorError when not started or finished.
  Command feedback();
  /// Issues `command` for the current sample: the preparation phases (timed), the record, the
  /// command queued for the actuators, then the physics up to the next sample, whose measurement
  /// and estimate it takes (or to the end). SimulatorError when not started or finished.
  void issue(const Command& command);

  long ticksPerSample() const { return ticks_per_sample_; }

 private:
  using Clock = std::chrono::steady_clock;

  /// Fixed-capacity FIFO of the commands in flight (no allocation in the loop). Due ticks are kept
  /// non-decreasing, so commands take effect in the order they were issued.
  class CommandQueue {
   public:
    struct Entry {
      Command command;
      long due_tick = 0;
    };
    bool full() const { return count_ == kCapacity; }
    bool due(long tick) const { return count_ > 0 && entries_[head_].due_tick <= tick; }
    void push(const Command& command, long due_tick);
    Entry pop();

   private:
    static constexpr std::size_t kCapacity = 16;
    std::array<Entry, kCapacity> entries_{};
    std::size_t head_ = 0;
    std::size_t count_ = 0;
  };

  void requireSample(const char* what) const;
  /// Sensors and the estimation phase at the current tick.
  void beginSample();
  /// Actuation and physics ticks up to the next sample tick (then beginSample) or to the end.
  void advance();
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

  // The loop's state.
  long tick_ = 0;
  bool started_ = false, finished_ = false, fed_back_ = false;
  SampleRecord current_;
  Clock::time_point estimation_start_, estimation_end_, feedback_end_;
  // Commands in flight, oldest first. A command issued at a sample may still be in flight at the
  // next one (when the latency reaches a whole sample period, e.g. an actuation period equal to
  // the sample period): it is queued, never overwritten, so every command takes effect in order.
  CommandQueue in_flight_;
  Command in_force_;  // what the actuators hold; zero until the first command arrives
  Command frozen_;  // what a frozen actuator holds
  bool frozen_valid_ = false;
  SafeStopReason stop_ = SafeStopReason::kNone;  // latched: a safe stop is for good
};

}  // namespace ft
