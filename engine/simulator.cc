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

double microseconds(std::chrono::steady_clock::time_point a,
                    std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double, std::micro>(b - a).count();
}

}  // namespace

Simulator::Simulator(const SimulatorOptions& options, Plant& plant, Estimator& estimator,
                     Controller& controller, Recorder& recorder, Supervisor* supervisor)
    : options_(options),
      plant_(plant),
      estimator_(estimator),
      controller_(controller),
      recorder_(recorder),
      supervisor_(supervisor),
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

void Simulator::CommandQueue::push(const Command& command, long due_tick) {
  if (count_ > 0) {
    const Entry& newest = entries_[(head_ + count_ - 1) % kCapacity];
    due_tick = std::max(due_tick, newest.due_tick);
  }
  entries_[(head_ + count_) % kCapacity] = Entry{command, due_tick};
  ++count_;
}

Simulator::CommandQueue::Entry Simulator::CommandQueue::pop() {
  const Entry e = entries_[head_];
  head_ = (head_ + 1) % kCapacity;
  --count_;
  return e;
}

Command Simulator::actuated(const Command& in_force, double t_s) {
  const ActuatorFault& f = options_.actuator_fault;
  const bool in_window = f.mode != ActuatorFault::Mode::kNone && f.start_s >= 0.0 &&
                         t_s >= f.start_s - 1e-9 && t_s < f.start_s + f.duration_s - 1e-9;
  if (!in_window) {
    frozen_valid_ = false;
    return in_force;
  }
  Command c = in_force;
  if (f.mode == ActuatorFault::Mode::kFreeze) {
    if (!frozen_valid_) frozen_ = in_force;
    frozen_valid_ = true;
    c.u1_mps = frozen_.u1_mps;
    c.u2_radps = frozen_.u2_radps;
  } else {
    c.u1_mps = std::clamp(c.u1_mps, -f.speed_max_mps, f.speed_max_mps);
    c.u2_radps = std::clamp(c.u2_radps, -f.steer_rate_max_radps, f.steer_rate_max_radps);
  }
  return c;
}

double Simulator::run() {
  const auto start_time = Clock::now();
  start();
  while (!finished_) issue(feedback());
  return std::chrono::duration<double>(Clock::now() - start_time).count();
}

void Simulator::start() {
  if (started_) throw SimulatorError("the simulation has already started");
  started_ = true;
  recorder_.reserve(static_cast<std::size_t>(total_ticks_ / ticks_per_sample_ + 2));
  tick_ = 0;
  beginSample();
}

void Simulator::requireSample(const char* what) const {
  if (!started_) throw SimulatorError(std::string(what) + ": the simulation has not started");
  if (finished_) throw SimulatorError(std::string(what) + ": the simulation has finished");
}

void Simulator::beginSample() {
  const double dt = 1.0 / options_.physics_rate_hz;
  current_ = SampleRecord{};
  current_.t_s = static_cast<double>(tick_) * dt;
  current_.y = plant_.sample();
  current_.y.t_s = current_.t_s;
  current_.truth = plant_.truth();
  estimation_start_ = Clock::now();
  current_.estimate = estimator_.estimate(current_.y);
  estimation_end_ = Clock::now();
  fed_back_ = false;
}

Command Simulator::feedback() {
  requireSample("feedback");
  const Command c = controller_.feedback(current_.estimate, current_.t_s);
  feedback_end_ = Clock::now();
  fed_back_ = true;
  return c;
}

void Simulator::issue(const Command& command) {
  requireSample("issue");
  SampleRecord& rec = current_;
  rec.command = command;
  if (stop_ == SafeStopReason::kNone) {
    if (controller_.health().safe_stop) {
      stop_ = SafeStopReason::kQpFailures;
    } else if (supervisor_ != nullptr) {
      stop_ = supervisor_->check(rec.y, rec.estimate, rec.command, rec.t_s);
    }
  }
  if (stop_ != SafeStopReason::kNone) rec.command = Command{0.0, 0.0, true};
  rec.safe_stop = stop_;
  const auto t2 = Clock::now();
  // A command the caller brought had no feedback phase of the controller: 0 us.
  const auto feedback_end = fed_back_ ? feedback_end_ : estimation_end_;
  estimator_.prepare(rec.command);
  const auto t3 = Clock::now();
  controller_.prepare(rec.t_s + options_.sample_period_s);
  const auto t4 = Clock::now();
  rec.times = {microseconds(estimation_start_, estimation_end_),
               microseconds(t2, t3), microseconds(estimation_end_, feedback_end),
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
  // A full queue (latencies of many sample periods) puts its oldest command in force now rather
  // than lose one.
  if (in_flight_.full()) in_force_ = in_flight_.pop().command;
  in_flight_.push(rec.command, tick_ + latency_ticks);
  advance();
}

void Simulator::advance() {
  const double dt = 1.0 / options_.physics_rate_hz;
  for (;;) {
    if (tick_ == total_ticks_) {
      finished_ = true;
      return;
    }
    if (tick_ % ticks_per_actuation_ == 0) {
      // Of the commands due by now, the newest is the one in force.
      while (in_flight_.due(tick_)) in_force_ = in_flight_.pop().command;
      plant_.actuate(in_force_);
    }
    plant_.step(dt);
    ++tick_;
    if (tick_ % ticks_per_sample_ == 0) {
      beginSample();
      return;
    }
  }
}

}  // namespace ft
