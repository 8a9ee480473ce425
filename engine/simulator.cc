#include "engine/simulator.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <string>

namespace ft {
namespace {

long wholeTicks(double period_s, double rate_hz, const char* what) {
  const double ticks = period_s * rate_hz;
  const long n = std::lround(ticks);
  if (n < 1 || std::abs(ticks - static_cast<double>(n)) > 1e-9 * ticks) {
    throw SimulatorError(std::string(what) + " (" + std::to_string(period_s) +
                         " s) must be a whole number of physics ticks at " +
                         std::to_string(rate_hz) + " Hz");
  }
  return n;
}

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
  void push(const Command& command, long due_tick) {
    if (count_ > 0) {
      const Entry& newest = entries_[(head_ + count_ - 1) % kCapacity];
      due_tick = std::max(due_tick, newest.due_tick);
    }
    entries_[(head_ + count_) % kCapacity] = Entry{command, due_tick};
    ++count_;
  }
  Entry pop() {
    const Entry e = entries_[head_];
    head_ = (head_ + 1) % kCapacity;
    --count_;
    return e;
  }

 private:
  static constexpr std::size_t kCapacity = 16;
  std::array<Entry, kCapacity> entries_{};
  std::size_t head_ = 0;
  std::size_t count_ = 0;
};

double microseconds(std::chrono::steady_clock::time_point a,
                    std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double, std::micro>(b - a).count();
}

}  // namespace

Simulator::Simulator(const SimulatorOptions& options, Plant& plant, Estimator& estimator,
                     Controller& controller, Recorder& recorder)
    : options_(options),
      plant_(plant),
      estimator_(estimator),
      controller_(controller),
      recorder_(recorder),
      ticks_per_actuation_(
          wholeTicks(options.actuation_period_s, options.physics_rate_hz, "actuation period")),
      ticks_per_sample_(
          wholeTicks(options.sample_period_s, options.physics_rate_hz, "sample period")),
      total_ticks_(std::lround(options.duration_s * options.physics_rate_hz)) {
  if (!(options.duration_s >= 0.0 && options.duration_s <= kMaxRunDuration_s)) {
    throw SimulatorError("the duration (" + std::to_string(options.duration_s) +
                         " s) must lie in [0, " + std::to_string(kMaxRunDuration_s) + "] s");
  }
  if (ticks_per_sample_ % ticks_per_actuation_ != 0) {
    throw SimulatorError("the sample period must be a whole number of actuation periods");
  }
}

double Simulator::run() {
  using Clock = std::chrono::steady_clock;
  const double dt = 1.0 / options_.physics_rate_hz;
  recorder_.reserve(static_cast<std::size_t>(total_ticks_ / ticks_per_sample_ + 2));
  // Commands in flight, oldest first. A command issued at a sample may still be in flight at the
  // next one (when the latency reaches a whole sample period, e.g. an actuation period equal to
  // the sample period): it is queued, never overwritten, so every command takes effect in order.
  CommandQueue in_flight;
  Command in_force;  // what the actuators hold; zero until the first command arrives

  const auto start = Clock::now();
  for (long tick = 0; tick <= total_ticks_; ++tick) {
    if (tick % ticks_per_sample_ == 0) {
      SampleRecord rec;
      rec.t_s = static_cast<double>(tick) * dt;
      rec.y = plant_.sample();
      rec.y.t_s = rec.t_s;
      rec.truth = plant_.truth();
      const auto t0 = Clock::now();
      rec.estimate = estimator_.estimate(rec.y);
      const auto t1 = Clock::now();
      rec.command = controller_.feedback(rec.estimate, rec.t_s);
      const auto t2 = Clock::now();
      estimator_.prepare(rec.command);
      const auto t3 = Clock::now();
      controller_.prepare(rec.t_s + options_.sample_period_s);
      const auto t4 = Clock::now();
      rec.times = {microseconds(t0, t1), microseconds(t2, t3), microseconds(t1, t2),
                   microseconds(t3, t4)};
      rec.controller = controller_.health();
      rec.estimator = estimator_.health();
      recorder_.add(rec);

      long latency_ticks = ticks_per_actuation_;
      if (options_.latency == LatencyMode::kMeasured) {
        const double feedback_s =
            (rec.times.estimator_estimation_us + rec.times.controller_feedback_us) * 1e-6;
        const long n = static_cast<long>(std::ceil(feedback_s * options_.physics_rate_hz /
                                                   static_cast<double>(ticks_per_actuation_)));
        latency_ticks = std::max(1L, n) * ticks_per_actuation_;
      }
      // A full queue (latencies of many sample periods) puts its oldest command in force now
      // rather than lose one.
      if (in_flight.full()) in_force = in_flight.pop().command;
      in_flight.push(rec.command, tick + latency_ticks);
    }
    if (tick == total_ticks_) break;
    if (tick % ticks_per_actuation_ == 0) {
      // Of the commands due by now, the newest is the one in force.
      while (in_flight.due(tick)) in_force = in_flight.pop().command;
      plant_.actuate(in_force);
    }
    plant_.step(dt);
  }
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace ft
