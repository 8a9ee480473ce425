#pragma once
// Faults of the three actuation sensors — steering potentiometer, wheel speed, steering rate —
// for robustness experiments: a calibration error (gain and offset) and a window in which the
// reading is stuck. The estimators are not told; finding out what they make of it is the point.
// The GPS has its own, richer error model (gps_sensor.h).

namespace ft {

struct ScalarSensorFaultOptions {
  double bias = 0.0;              ///< offset added to the reading [the sensor's unit]
  double scale = 1.0;             ///< gain on the true value [-]; 1 = calibrated
  double stuck_start_s = -1.0;    ///< the reading freezes from here; negative = never [s]
  double stuck_duration_s = 0.0;  ///< for this long [s]
};

/// One sensor's fault state (the value it is stuck at). No allocation, deterministic.
class ScalarSensorFault {
 public:
  explicit ScalarSensorFault(const ScalarSensorFaultOptions& o = ScalarSensorFaultOptions{})
      : o_(o) {}

  /// The reading at t_s of a sensor that sees `truth` with additive `noise`:
  /// scale * truth + bias + noise; inside the stuck window, the reading of the window's first
  /// sample, until the window ends.
  double read(double t_s, double truth, double noise) {
    const bool stuck = o_.stuck_start_s >= 0.0 && t_s >= o_.stuck_start_s - 1e-9 &&
                       t_s < o_.stuck_start_s + o_.stuck_duration_s - 1e-9;
    if (stuck && holding_) return held_;
    const double reading = o_.scale * truth + o_.bias + noise;
    holding_ = stuck;
    held_ = reading;
    return reading;
  }

  const ScalarSensorFaultOptions& options() const { return o_; }

 private:
  ScalarSensorFaultOptions o_;
  bool holding_ = false;
  double held_ = 0.0;
};

}  // namespace ft
