#include "controller/loop_supervisor.h"

#include <cmath>
#include <cstdio>

namespace ft {
namespace {

// Time comparisons against rounding of the sample times.
constexpr double kTol = 1e-9;

}  // namespace

bool LoopSupervisor::Frozen::update(double v, double t_s, double limit_s) {
  if (!seen) {
    seen = true;
    since_s = t_s;
    last = v;
    return false;
  }
  if (std::isfinite(v) && v != last) {
    last = v;
    since_s = t_s;
  }
  return limit_s > 0.0 && t_s - since_s >= limit_s - kTol;
}

LoopSupervisor::LoopSupervisor(const LoopSupervisorOptions& options, const Reference& reference)
    : o_(options), reference_(reference), box_min_m_(1e300, 1e300), box_max_m_(-1e300, -1e300) {
  for (const ReferencePoint& p : reference.points()) {
    box_min_m_ = box_min_m_.cwiseMin(Eigen::Vector2d(p.x_m, p.y_m));
    box_max_m_ = box_max_m_.cwiseMax(Eigen::Vector2d(p.x_m, p.y_m));
  }
}

SafeStopReason LoopSupervisor::trip(SafeStopReason reason, const char* what, double value) {
  reason_ = reason;
  what_ = what;
  value_ = value;
  return reason;
}

SafeStopReason LoopSupervisor::check(const Measurement& y, const Estimate& e, const Command& cmd,
                                     double t_s) {
  if (!started_) {
    started_ = true;
    last_fix_s_ = t_s;
  }
  // GPS lost.
  if (y.gps_valid && y.gps_W_m.allFinite()) last_fix_s_ = t_s;
  if (o_.gps_lost_s > 0.0 && t_s - last_fix_s_ >= o_.gps_lost_s - kTol)
    return trip(SafeStopReason::kGpsLost, "no valid GPS fix for", t_s - last_fix_s_);

  // Frozen sensors. An invalid fix repeats the last valid one by design: not a frozen GPS.
  const bool fix = y.gps_valid;
  const double gx = fix ? y.gps_W_m.x() : std::nan(""), gy = fix ? y.gps_W_m.y() : std::nan("");
  if (!fix) gps_x_.since_s = gps_y_.since_s = t_s;
  // Both axes are updated every sample; the fix is frozen when neither changed.
  const bool x_frozen = gps_x_.update(gx, t_s, o_.frozen_s);
  const bool y_frozen = gps_y_.update(gy, t_s, o_.frozen_s);
  if (o_.gps_noisy && x_frozen && y_frozen && fix)
    return trip(SafeStopReason::kSensorFrozen, "GPS fix unchanged for", t_s - gps_x_.since_s);
  if (delta_.update(y.delta_rad, t_s, o_.frozen_s) && o_.delta_noisy)
    return trip(SafeStopReason::kSensorFrozen, "steering potentiometer unchanged for",
                t_s - delta_.since_s);
  if (u1_.update(y.u1_mps, t_s, o_.frozen_s) && o_.u1_noisy)
    return trip(SafeStopReason::kSensorFrozen, "wheel-speed sensor unchanged for",
                t_s - u1_.since_s);
  if (u2_.update(y.u2_radps, t_s, o_.frozen_s) && o_.u2_noisy)
    return trip(SafeStopReason::kSensorFrozen, "steering-rate sensor unchanged for",
                t_s - u2_.since_s);

  // Stale time stamps (NaN: the plant stamps nothing).
  if (o_.stale_s > 0.0) {
    const struct {
      double stamp_s;
      const char* what;
    } stamps[] = {{y.gps_stamp_s, "GPS time stamp stale by"},
                  {y.delta_stamp_s, "steering potentiometer time stamp stale by"},
                  {y.u1_stamp_s, "wheel-speed sensor time stamp stale by"},
                  {y.u2_stamp_s, "steering-rate sensor time stamp stale by"}};
    for (const auto& s : stamps) {
      if (std::isfinite(s.stamp_s) && t_s - s.stamp_s >= o_.stale_s - kTol)
        return trip(SafeStopReason::kSensorStale, s.what, t_s - s.stamp_s);
    }
  }

  // Divergence and leaving the field, on the estimate the tractor trusts.
  const Eigen::Vector2d p = e.x.head<2>();
  if (e.valid && p.allFinite()) {
    const ReferencePoint r = reference_.at(t_s);
    const double error_m = (p - Eigen::Vector2d(r.x_m, r.y_m)).norm();
    armed_ = armed_ || error_m < o_.divergence_m || t_s >= o_.arm_s - kTol;
    if (o_.divergence_m > 0.0 && armed_ && error_m > o_.divergence_m)
      return trip(SafeStopReason::kDivergence, "estimated position off the reference by", error_m);
    if (o_.field_margin_m > 0.0) {
      const Eigen::Vector2d m = Eigen::Vector2d::Constant(o_.field_margin_m);
      if ((p.array() < (box_min_m_ - m).array()).any() ||
          (p.array() > (box_max_m_ + m).array()).any()) {
        const Eigen::Vector2d out =
            (box_min_m_ - p).cwiseMax(p - box_max_m_).cwiseMax(Eigen::Vector2d::Zero());
        return trip(SafeStopReason::kLeftField, "estimated position outside the reference's box by",
                    out.norm());
      }
    }
  }

  // A tractor that does not move while commanded to.
  if (o_.stall_s > 0.0) {
    const bool commanded = !cmd.brake && cmd.u1_mps > o_.stall_speed_mps;
    const bool have_fix = y.gps_valid && y.gps_W_m.allFinite();
    if (!commanded || !have_fix || !stall_anchored_ ||
        (y.gps_W_m - stall_anchor_m_).norm() >= o_.stall_distance_m) {
      stall_anchored_ = commanded && have_fix;
      stall_anchor_m_ = y.gps_W_m;
      stall_since_s_ = t_s;
    } else if (t_s - stall_since_s_ >= o_.stall_s - kTol) {
      return trip(SafeStopReason::kStalled, "commanded to drive, the antenna stayed put for",
                  t_s - stall_since_s_);
    }
  }
  return SafeStopReason::kNone;
}

std::string LoopSupervisor::detail() const {
  if (reason_ == SafeStopReason::kNone) return {};
  const bool metres =
      reason_ == SafeStopReason::kDivergence || reason_ == SafeStopReason::kLeftField;
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s %.1f %s", what_, value_, metres ? "m" : "s");
  return buf;
}

}  // namespace ft
