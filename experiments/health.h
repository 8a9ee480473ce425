#pragma once
// The health of a run (docs/design.md, section 9, "Health"): whether the tractor could follow the
// time-based reference at all, and if not, when and why, from the record alone. The definitions:
//
//   at the speed bound    cmd_u1 >= nmpc.speed_max_mps - health.bound_tolerance_mps
//   ground speed          v_g,k = |p_k - p_{k-1}| / Ts, p the true rear-axle centre
//   traction-limited      at the speed bound and v_g,k < v_ref(t_k) - health.speed_margin_mps:
//                         the controller asks for all the wheel speed it may and the tractor still
//                         moves slower than the reference
//   lag                   -along_track_true_m, the true error along the reference's tangent
//                         (+ = behind the reference point)
//   speed held            no traction-limited stretch (consecutive samples) lasts
//                         health.hold_s or longer
//
// Every quantity is taken over the scoring window (t >= scoring.start_s), as the metrics are, and
// before a safe stop (a tractor stopped for good lags by design), except the counts of the whole
// run (GPS, estimator and QP failures, safe stops).

#include <limits>
#include <string>
#include <vector>

#include "controller/reference.h"
#include "engine/recorder.h"
#include "experiments/metrics.h"

namespace ft {

struct HealthOptions {
  double scoring_start_s = 15.0;      ///< [s]
  double sample_period_s = 0.2;       ///< Ts [s]
  double speed_max_mps = 2.0;         ///< the controllers' wheel-speed bound [m/s]
  double bound_tolerance_mps = 0.02;  ///< a command this close to the bound is at it [m/s]
  double speed_margin_mps = 0.1;      ///< slower than the reference by more than this [m/s]
  double hold_s = 3.0;                ///< a traction-limited stretch this long: speed not held [s]
  /// End of the last fault window of the run (NaN: none) [s], and whether a fault lasts the
  /// whole run (then no recovery is measured).
  double fault_end_s = std::numeric_limits<double>::quiet_NaN();
  bool persistent_fault = false;
  double recovery_error_m = 0.5;    ///< recovered once the true error is below this [m]
  double recovery_window_s = 10.0;  ///< within this long of the fault's end [s]
};

/// How the tractor came back after the run's last fault window: the first sample at or after
/// its end with the true time-based error below recovery_error_m.
struct Recovery {
  enum class Status {
    kNoFault,       ///< no fault window in the run
    kRecovered,     ///< within recovery_window_s
    kNotRecovered,  ///< later than that, or never while the run went on past the window
    kSafeStop,      ///< the run stopped safely, so nothing recovers
    kPersistent,    ///< a fault lasts the whole run
    kRunEnded,      ///< the run ended within recovery_window_s of the fault's end, unrecovered
  };
  Status status = Status::kNoFault;
  double fault_end_s = std::numeric_limits<double>::quiet_NaN();
  double time_s = std::numeric_limits<double>::quiet_NaN();  ///< after the fault's end [s]
};

const char* recoveryStatusName(Recovery::Status s);

/// One stretch of consecutive samples [t_start_s, t_end_s].
struct Stretch {
  double t_start_s = std::numeric_limits<double>::quiet_NaN();
  double t_end_s = std::numeric_limits<double>::quiet_NaN();
  double duration_s = 0.0;
  double mean_pitch_rad = 0.0;        ///< mean true chassis pitch over it (+ = climbing) [rad]
  Segment segment = Segment::kStrip;  ///< the reference's label at its middle
};

/// A safe stop: when and why the loop stopped the tractor for good.
struct SafeStopEvent {
  double t_s = 0.0;
  SafeStopReason reason = SafeStopReason::kNone;
  std::string detail;  ///< what tripped, in words (filled in by the run, which knows the checks)
};

struct RunHealth {
  bool reference_speed_held = true;
  double speed_limited_s = 0.0;     ///< scored time with the wheel-speed command at its bound [s]
  double traction_limited_s = 0.0;  ///< scored time traction-limited [s]
  Stretch longest_traction_limited;
  double worst_lag_m = 0.0;  ///< largest lag behind the reference point (0 if never behind) [m]
  double worst_lag_t_s = std::numeric_limits<double>::quiet_NaN();
  double gps_invalid_s = 0.0;       ///< whole run, samples with an invalid fix [s]
  double estimate_invalid_s = 0.0;  ///< after the first valid estimate, samples marked invalid [s]
  int estimator_qp_failures = 0;    ///< samples with a valid estimate and a failed estimator QP
  int qp_failures = 0;              ///< samples at which the controller fell back
  int readings_rejected = 0;        ///< non-finite readings kept from the estimator
  int gps_fixes_gated = 0;          ///< fixes held out by the GPS jump gate
  int nonfinite_values = 0;         ///< non-finite recorded values where none is allowed
  std::vector<SafeStopEvent> safe_stops;  ///< at most one: a stop is for good
  /// When the time-based reference restarted within the run (Reference::restartedAt), and how far
  /// its point jumped back to its start then; NaN when it did not [s, m].
  double reference_restart_s = std::numeric_limits<double>::quiet_NaN();
  double reference_restart_jump_m = std::numeric_limits<double>::quiet_NaN();
  Recovery recovery;
  /// The one-line verdict printed at the end of the run.
  std::string verdict;
};

/// The one-line verdict of a health (its safe stops with their details first).
std::string healthVerdict(const RunHealth& health);

/// The health of a run from its record and derived samples (metrics.h).
RunHealth computeHealth(const std::vector<SampleRecord>& samples,
                        const std::vector<SampleDerived>& derived, const Reference& reference,
                        const HealthOptions& options);

}  // namespace ft
