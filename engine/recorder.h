#pragma once
// The run recorder: everything that happened at each sample, kept in memory (reserved before the
// loop, so recording never allocates inside it) and written out by the experiments layer.

#include <vector>

#include "engine/interfaces.h"
#include "engine/types.h"

namespace ft {

/// Wall-clock timings of the phases of one sample [us]; never part of the deterministic output.
struct PhaseTimes {
  double estimator_estimation_us = 0.0;
  double estimator_preparation_us = 0.0;
  double controller_feedback_us = 0.0;
  double controller_preparation_us = 0.0;
};

struct SampleRecord {
  double t_s = 0.0;
  Truth truth;
  Measurement y;
  Estimate estimate;
  Command command;
  SolverHealth controller;
  EstimatorHealth estimator;
  /// Set from the sample at which the loop stopped the tractor for good, to the end.
  SafeStopReason safe_stop = SafeStopReason::kNone;
  PhaseTimes times;
};

class Recorder {
 public:
  void reserve(std::size_t samples) { samples_.reserve(samples); }
  void add(const SampleRecord& r) { samples_.push_back(r); }
  const std::vector<SampleRecord>& samples() const { return samples_; }

 private:
  std::vector<SampleRecord> samples_;
};

}  // namespace ft
