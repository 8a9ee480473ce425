// The lockstep loop's timing (docs/design.md, section 2): when each command reaches the actuators.

#include "engine/simulator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace ft {
namespace {

/// A plant that only keeps the tick count and logs each actuation with its tick.
class LoggingPlant : public Plant {
 public:
  struct Actuation {
    long tick;
    double u1_mps;
  };
  void actuate(const Command& cmd) override { log.push_back({ticks_, cmd.u1_mps}); }
  void step(double) override { ++ticks_; }
  Measurement sample() override { return Measurement{}; }
  Truth truth() const override { return Truth{}; }
  double time_s() const override { return 1e-3 * static_cast<double>(ticks_); }
  std::vector<Actuation> log;

 private:
  long ticks_ = 0;
};

class NullEstimator : public Estimator {
 public:
  std::string name() const override { return "null"; }
  Estimate estimate(const Measurement&) override { return Estimate{}; }
  void prepare(const Command&) override {}
};

/// Issues command k (u1 = k + 1) at the k-th sample, so each actuation names its sample and no
/// command looks like the zero command in force before the first arrives.
class CountingController : public Controller {
 public:
  std::string name() const override { return "counting"; }
  Command feedback(const Estimate&, double) override {
    return Command{static_cast<double>(++issued_), 0.0, false};
  }
  void prepare(double) override {}

 private:
  int issued_ = 0;
};

struct Loop {
  LoggingPlant plant;
  NullEstimator estimator;
  CountingController controller;
  Recorder recorder;
  std::vector<LoggingPlant::Actuation> run(double actuation_period_s, double duration_s) {
    SimulatorOptions o;
    o.actuation_period_s = actuation_period_s;
    o.duration_s = duration_s;
    Simulator sim(o, plant, estimator, controller, recorder);
    sim.run();
    return plant.log;
  }
};

/// The ticks at which the command in force changes, with the command then in force.
std::vector<LoggingPlant::Actuation> changes(const std::vector<LoggingPlant::Actuation>& log) {
  std::vector<LoggingPlant::Actuation> out;
  for (const LoggingPlant::Actuation& a : log) {
    if (out.empty() ? a.u1_mps != 0.0 : a.u1_mps != out.back().u1_mps) out.push_back(a);
  }
  return out;
}

TEST(Simulator, ThePlantIsActuatedOnEveryActuationTick) {
  Loop loop;
  const auto log = loop.run(0.005, 2.0);
  ASSERT_EQ(log.size(), 400u);  // ticks 0, 5, ..., 1995; none at the final tick 2000
  for (std::size_t k = 0; k < log.size(); ++k) EXPECT_EQ(log[k].tick, 5L * static_cast<long>(k));
  EXPECT_EQ(log.front().u1_mps, 0.0);  // nothing has arrived at tick 0: the zero command
}

TEST(Simulator, EachCommandTakesEffectAtTheNextActuationTick) {
  Loop loop;
  const auto log = changes(loop.run(0.005, 2.0));  // samples at 0, 0.2, ..., 2.0 s: 11 commands
  ASSERT_EQ(loop.recorder.samples().size(), 11u);
  // The last command is issued at the final tick, after which nothing is stepped.
  ASSERT_EQ(log.size(), 10u);
  for (std::size_t k = 0; k < log.size(); ++k) {
    EXPECT_EQ(log[k].u1_mps, static_cast<double>(k + 1)) << "command " << k;
    EXPECT_EQ(log[k].tick, 200L * static_cast<long>(k) + 5) << "command " << k;
  }
}

TEST(Simulator, ALatencyOfAWholeSamplePeriodDelaysEveryCommandWithoutLosingOne) {
  // With the actuation period equal to the sample period, command k is due exactly when command
  // k + 1 is issued: it must still take effect (were it overwritten by command k + 1, the plant
  // would never receive a command at all).
  Loop loop;
  const auto log = changes(loop.run(0.2, 2.0));
  // Commands 0 .. 8 take effect at 0.2 .. 1.8 s; command 9 would at 2.0 s, where the run ends.
  ASSERT_EQ(log.size(), 9u);
  for (std::size_t k = 0; k < log.size(); ++k) {
    EXPECT_EQ(log[k].u1_mps, static_cast<double>(k + 1)) << "command " << k;
    EXPECT_EQ(log[k].tick, 200L * static_cast<long>(k + 1)) << "command " << k;
  }
}

TEST(Simulator, SteppingOneSampleAtATimeGivesTheSameActuationsAsRun) {
  Loop whole;
  const auto expected = whole.run(0.005, 2.0);
  Loop stepped;
  SimulatorOptions o;
  o.duration_s = 2.0;
  Simulator sim(o, stepped.plant, stepped.estimator, stepped.controller, stepped.recorder);
  EXPECT_THROW(sim.feedback(), SimulatorError);  // not started
  sim.start();
  int samples = 0;
  while (!sim.finished()) {
    EXPECT_EQ(sim.current().t_s, static_cast<double>(200 * samples) * (1.0 / 1000.0));  // tick * dt
    sim.issue(sim.feedback());
    ++samples;
  }
  EXPECT_EQ(samples, 11);
  EXPECT_THROW(sim.issue(Command{}), SimulatorError);  // finished
  ASSERT_EQ(stepped.plant.log.size(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) {
    EXPECT_EQ(stepped.plant.log[k].tick, expected[k].tick);
    EXPECT_EQ(stepped.plant.log[k].u1_mps, expected[k].u1_mps);
  }
}

TEST(Simulator, ACommandTheCallerIssuesReachesTheActuatorsAtTheNextActuationTick) {
  Loop loop;
  SimulatorOptions o;
  o.duration_s = 0.4;
  Simulator sim(o, loop.plant, loop.estimator, loop.controller, loop.recorder);
  sim.start();
  sim.issue(Command{7.0, 0.0, false});  // no feedback phase: the caller's command
  ASSERT_GE(loop.plant.log.size(), 2u);
  EXPECT_EQ(loop.plant.log[0].u1_mps, 0.0);  // tick 0: nothing has arrived yet
  EXPECT_EQ(loop.plant.log[1].tick, 5);
  EXPECT_EQ(loop.plant.log[1].u1_mps, 7.0);
  EXPECT_EQ(loop.recorder.samples().front().command.u1_mps, 7.0);
  EXPECT_EQ(loop.recorder.samples().front().times.controller_feedback_us, 0.0);
}

TEST(Simulator, RejectsASamplePeriodThatIsNotAWholeNumberOfActuationPeriods) {
  Loop loop;
  EXPECT_THROW(loop.run(0.003, 1.0), SimulatorError);
}

}  // namespace
}  // namespace ft
