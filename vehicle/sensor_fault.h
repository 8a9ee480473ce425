#pragma once
// Faults of the three actuation sensors — steering potentiometer, wheel speed, steering rate —
// for robustness experiments: a calibration error (gain and offset) and a window in which the
// reading is stuck, a window in which it stops updating (the value and its time stamp held: a
// stale sensor), and a window in which it reads non-finite. The estimators are not told; finding
// out what they make of it is the point. The GPS has its own, richer error model (gps_sensor.h).

#include <limits>

namespace ft {

struct ScalarSensorFaultOptions {
  double bias = 0.0;                  ///< offset added to the reading [the sensor's unit]
  double scale = 1.0;                 ///< gain on the true value [-]; 1 = calibrated
  double stuck_start_s = -1.0;        ///< the reading freezes from here; negative = never [s]
  double stuck_duration_s = 0.0;      ///< for this long [s]
  double stale_start_s = -1.0;        ///< the sensor stops updating from here; negative = never [s]
  double stale_duration_s = 0.0;      ///< for this long [s]
  double nonfinite_start_s = -1.0;    ///< the reading is non-finite from here; negative = never [s]
  double nonfinite_duration_s = 0.0;  ///< for this long [s]
  bool nonfinite_inf = false;         ///< +infinity instead of NaN
};

/// Whether t_s lies in the window [start_s, start_s + duration_s); a negative start is no window.
inline bool inFaultWindow(double t_s, double start_s, double duration_s) {
  return start_s >= 0.0 && t_s >= start_s - 1e-9 && t_s < start_s + duration_s - 1e-9;
}

/// One sensor's fault state (the value it is stuck at). No allocation, deterministic.
class ScalarSensorFault {
 public:
  explicit ScalarSensorFault(const ScalarSensorFaultOptions& o = ScalarSensorFaultOptions{})
      : o_(o) {}

  /// The reading at t_s of a sensor that sees `truth` with additive `noise`:
  /// scale * truth + bias + noise; inside the stuck window, the reading of the window's first
  /// sample, until the window ends.
  /// Inside the stale window, the last reading before it, with its time stamp (stamp_s());
  /// inside the non-finite window, NaN (or +inf).
  double read(double t_s, double truth, double noise) {
    if (inFaultWindow(t_s, o_.nonfinite_start_s, o_.nonfinite_duration_s)) {
      stamp_s_ = t_s;
      return o_.nonfinite_inf ? std::numeric_limits<double>::infinity()
                              : std::numeric_limits<double>::quiet_NaN();
    }
    if (inFaultWindow(t_s, o_.stale_start_s, o_.stale_duration_s) && have_reading_) return last_;
    stamp_s_ = t_s;
    const bool stuck = inFaultWindow(t_s, o_.stuck_start_s, o_.stuck_duration_s);
    if (stuck && holding_) return remember(held_);
    const double reading = o_.scale * truth + o_.bias + noise;
    holding_ = stuck;
    held_ = reading;
    return remember(reading);
  }

  /// When the last reading was taken [s].
  double stamp_s() const { return stamp_s_; }

  const ScalarSensorFaultOptions& options() const { return o_; }

 private:
  double remember(double reading) {
    have_reading_ = true;
    last_ = reading;
    return reading;
  }

  ScalarSensorFaultOptions o_;
  bool holding_ = false;
  double held_ = 0.0;
  bool have_reading_ = false;
  double last_ = 0.0;
  double stamp_s_ = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace ft
