#pragma once
// Reference trajectories: the paper's field pattern (four slightly curved strips joined by headland
// U-turns, docs/design.md, section 9) and references read from CSV files. A reference is a polyline
// of points with arc length, time, heading, curvature, speed and a segment label; it answers the
// time-based reference at(t) (the NMPC's, Sec. 4.1) and windowed nearest-point queries project()
// (cross-track error, pure pursuit, Stanley).
// Frames: world W, x east, y north, z up. Heading is measured from +x towards +y and never wrapped
// along the path. Curvature is d(heading)/ds, positive for a left turn. SI units throughout.

#include "engine/types.h"

#include <Eigen/Core>

#include <cstddef>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace ft {

/// One sample of a reference trajectory.
struct ReferencePoint {
  double t_s = 0.0;            ///< time at which the tractor should be here [s], from 0
  double s_m = 0.0;            ///< arc length from the first point [m]
  double x_m = 0.0;            ///< position east [m]
  double y_m = 0.0;            ///< position north [m]
  double heading_rad = 0.0;    ///< tangent direction [rad], unwrapped along the path
  double curvature_1pm = 0.0;  ///< d(heading)/ds [1/m], + = turning left
  double speed_mps = 0.0;      ///< ds/dt [m/s]
  Segment segment = Segment::kStrip;
};

/// The paper scenario's field pattern (docs/design.md, section 9). The defaults are pinned: they
/// are the scenario, not tuning knobs.
struct PaperPatternOptions {
  int strips = 4;                    ///< number of strips [-], >= 1
  double strip_length_m = 45.0;      ///< extent of a strip along y [m], > 0
  double strip_spacing_m = 10.0;     ///< distance between neighbouring strips along x [m], > 0
  double turn_radius_m = 5.0;        ///< requested minimum radius of the headland U-turn [m], > 0
  double curve_amplitude_m = 1.0;    ///< lateral (+x) bulge in the middle of each strip [m]
  double transition_length_m = 3.0;  ///< clothoid (linear-curvature) transition [m], >= 0
  double speed_mps = 1.5;            ///< constant reference speed [m/s], > 0
  double spacing_ds_m = 0.05;        ///< polyline resolution [m], > 0
};

/// Geometry of one headland U-turn of the paper pattern, as chosen by Reference::paperTurn().
struct HeadlandTurn {
  /// Radius of the constant-curvature arcs [m]; the turn's minimum radius.
  double arc_radius_m = 0.0;
  /// Straight between two quarter turns at the apex [m]; 0 for a single 180 deg arc.
  double apex_straight_m = 0.0;
  /// Arc length of the whole turn, transitions included [m].
  double length_m = 0.0;
};

/// Largest |x| or |y| of a CSV reference point [m]: a field's coordinates live in a flat local
/// frame, and 100 km from its origin the Earth's surface has dropped 0.8 km below that plane.
inline constexpr double kReferenceCoordinateLimit_m = 1e5;
/// Largest speed a CSV reference's time column may imply between two points [m/s]: the bound of
/// reference.speed_mps, beyond which the reference is not a field task for this tractor.
inline constexpr double kReferenceSpeedLimit_mps = 10.0;

/// A reference that cannot be built: bad options, or a CSV file that is missing or malformed (the
/// message names the file and line).
struct ReferenceError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Nearest point of a reference to a query position.
struct Projection {
  double s_m = 0.0;  ///< arc length of the nearest point [m]
  /// Component of (query - nearest point) along the left normal of the path's polyline segment
  /// there [m]: + = query left of the path; equal to +-distance_m except where the nearest point
  /// is clipped to an end of the search window or of the path.
  double lateral_m = 0.0;
  double distance_m = 0.0;  ///< |query - nearest point| [m]
  ReferencePoint point;     ///< the reference interpolated at s_m
};

/// A stretch of a reference that turns tighter than some radius.
struct TightStretch {
  double s_begin_m = 0.0, s_end_m = 0.0;  ///< arc lengths of its first and last point [m]
  double x_m = 0.0, y_m = 0.0;            ///< position of its tightest point [m]
  double radius_m = 0.0;                  ///< the tightest curvature radius in it [m]
};

/// A reference trajectory: an immutable polyline with timing. Between points every field is
/// interpolated linearly (heading and curvature included, so they stay continuous).
class Reference {
 public:
  /// The paper pattern (docs/design.md, section 9; the paper's Fig. 5). Strip i (i = 0 .. strips-1)
  /// lies at x = i * strip_spacing_m and runs from y = 0 to y = strip_length_m (north) for even i,
  /// back (south) for odd i, bent by the lateral bulge
  ///   x = x_i + A sin^4(pi y / L),  A = curve_amplitude_m, L = strip_length_m,
  /// whose offset, slope and curvature are all zero at both strip ends. The first strip starts at
  /// the origin heading north; the turns go right at the top and left at the bottom. Each headland
  /// U-turn is clothoid (curvature linear in s over transition_length_m) -> arc -> clothoid, so the
  /// curvature is continuous everywhere; see paperTurn() for how its radius is chosen. Timing is
  /// t = s / speed_mps. Points on strips are labelled kStrip, the points strictly between the end
  /// of one strip and the start of the next kHeadland.
  /// Pinned defaults: turn arc radius 4.924 m, total length 235.7 m, duration 157.1 s. Steering
  /// needed (wheelbase l = 1.4 m, docs/design.md, section 3): delta = atan(l kappa) <= 15.9 deg,
  /// and d(delta)/dt <= l v (1/R) / transition = 1.4 * 1.5 * 0.203 / 3 = 0.142 rad/s = 8.1 deg/s,
  /// under half the 35 deg/s steering-rate limit.
  /// @throws ReferenceError when an option is out of range (the message names it) or the strips
  ///         are too close for the transitions.
  static Reference paperPattern(const PaperPatternOptions& o = PaperPatternOptions{});

  /// The headland U-turn of the paper pattern. A symmetric clothoid-arc-clothoid turn of 180 deg
  /// with arc radius R is W(R) ~ 2 R + T^2 / (12 R) wide (T = transition_length_m): the transitions
  /// widen it beyond 2 R. The strips are pinned strip_spacing_m apart, so:
  ///  - W(turn_radius_m) > spacing (the pinned defaults: 10.15 m > 10 m): the arc is tightened,
  ///    R solved numerically (bisection) from W(R) = spacing: 4.924 m for the defaults, the largest
  ///    radius with which a turn of this shape fits (keeping 5 m would need a bulb turn with
  ///    reverse curvature, or wider strips);
  ///  - two quarter turns of turn_radius_m, each with both transitions, fit: they are joined by a
  ///    straight at the apex, so R = turn_radius_m exactly;
  ///  - in between: a single 180 deg arc with R solved from W(R) = spacing (R > turn_radius_m).
  /// @throws ReferenceError for options out of range, or a spacing narrower than the turn made of
  ///         the two transitions alone (R = T / pi).
  static HeadlandTurn paperTurn(const PaperPatternOptions& o = PaperPatternOptions{});

  /// Reads a reference from a CSV file with a header row and columns x,y (metres; the timing is
  /// then t = s / speed_mps) or x,y,t (t in seconds, strictly increasing, taken relative to the
  /// first row; speed_mps is then unused and each point's speed is the mean of its neighbouring
  /// intervals' ds/dt). Blank lines are skipped. Heading is the tangent of a quadratic through each
  /// point and its neighbours; curvature is the least-squares slope of heading over arc length
  /// within +-0.5 m of the point (at least one neighbour each side), which smooths over about 1 m
  /// of arc. Points whose curvature radius exceeds strip_min_radius_m are labelled kStrip, all
  /// others kHeadland (docs/design.md, section 9).
  /// @param path               the file; named in every error
  /// @param speed_mps          constant speed for x,y files [m/s], > 0
  /// @param strip_min_radius_m radius above which a point is strip [m], > 0
  /// @throws ReferenceError naming the file and line: missing file, no header, a field that is not
  ///         a finite number, a coordinate beyond kReferenceCoordinateLimit_m, a row with a column
  ///         count other than the header's, fewer than 2 points, t not strictly increasing, a
  ///         speed implied by t beyond kReferenceSpeedLimit_mps, two consecutive points at the
  ///         same position.
  static Reference fromCsv(const std::string& path, double speed_mps,
                           double strip_min_radius_m = 15.0);

  /// The time-based reference at t_s, interpolated linearly between points. Before the first point
  /// the first point; after the last, the last point with speed 0. The label between two points of
  /// different labels is kHeadland, so headland stretches span exactly from the end of a strip to
  /// the start of the next. A reference that restarts (restartedAt) answers at(t_s - restart_s())
  /// from its restart on. Allocation-free, O(log n).
  ReferencePoint at(double t_s) const;

  /// This reference restarting at restart_s [s] >= 0 (a fault: the task source starting the job
  /// over): from then on its time-based point is the one restart_s earlier, so it jumps back to
  /// its start and runs the path again. Paths (atS, project) are unchanged.
  Reference restartedAt(double restart_s) const;
  /// When the time-based reference restarts [s]; NaN when it does not.
  double restart_s() const { return restarts_ ? restart_s_ : std::numeric_limits<double>::quiet_NaN(); }

  /// The reference at arc length s_m (clamped to [0, length_m()]), interpolated as at().
  /// Allocation-free, O(log n).
  ReferencePoint atS(double s_m) const;

  /// Time of the last point [s].
  double duration_s() const { return points_.back().t_s; }
  /// Arc length of the whole path [m].
  double length_m() const { return points_.back().s_m; }

  /// The point of the path nearest to p_W, searched only over arc lengths in
  /// [s_hint_m - window_m, s_hint_m + window_m] (clipped to the path), so that a path crossing
  /// itself resolves to the branch near the current progress. A non-finite s_hint_m searches the
  /// whole path. Allocation-free, O(log n + points in the window).
  Projection project(const Eigen::Vector2d& p_W, double s_hint_m, double window_m) const;

  /// The first stretch of consecutive points whose curvature radius 1/|curvature_1pm| is below
  /// radius_m [m] (e.g. the tractor's tightest turn), or nothing when there is none.
  std::optional<TightStretch> firstStretchTighterThan(double radius_m) const;

  /// All points, in order of arc length (at least 2).
  const std::vector<ReferencePoint>& points() const { return points_; }

  /// Start pose (x, y, heading) of the tractor (docs/design.md, section 9): the first point shifted
  /// by lateral_offset_m to the left (+) of the initial heading [m], heading rotated by
  /// heading_error_rad [rad].
  Eigen::Vector3d startPose(double lateral_offset_m, double heading_error_rad) const;

 private:
  explicit Reference(std::vector<ReferencePoint> points) : points_(std::move(points)) {}

  /// Interpolates between points_[i] and points_[i + 1] with weight w in [0, 1).
  ReferencePoint interpolate(std::size_t i, double w) const;

  std::vector<ReferencePoint> points_;
  bool restarts_ = false;
  double restart_s_ = 0.0;
};

}  // namespace ft
