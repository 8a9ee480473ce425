#include "controller/reference.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "engine/angles.h"
#include "engine/csv_reader.h"

namespace ft {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// Two consecutive CSV points closer than this are duplicates [m].
constexpr double kDuplicatePoint_m = 1e-9;
/// Half-width of the arc-length window of the CSV curvature fit [m] (about 1 m of arc in all).
constexpr double kCurvatureFitHalfWindow_m = 0.5;
/// Relative width at which the radius bisection of the headland turn stops [-].
constexpr double kRadiusBisectionTol = 1e-14;

/// Five-point Gauss-Legendre rule on [-1, 1]: exact for polynomials up to degree 9, so the
/// position of a step of a clothoid (heading quadratic in s, steps of a few centimetres) is
/// integrated to rounding error.
constexpr double kGaussNode[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                                  0.9061798459386640};
constexpr double kGaussWeight[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                                    0.4786286704993665, 0.2369268850561891};

/// Integral of g over [a, b] by the five-point Gauss-Legendre rule.
template <class G>
auto gaussLegendre(double a, double b, G&& g) {
  const double half = 0.5 * (b - a);
  const double mid = 0.5 * (a + b);
  auto sum = kGaussWeight[0] * g(mid + half * kGaussNode[0]);
  for (int k = 1; k < 5; ++k) sum += kGaussWeight[k] * g(mid + half * kGaussNode[k]);
  return half * sum;
}

std::string formatNumber(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

// ---------------------------------------------------------------------------------------------
// The paper pattern.

/// Planar pose along a path: position [m] and unwrapped heading [rad].
struct Pose {
  double x_m = 0.0;
  double y_m = 0.0;
  double heading_rad = 0.0;
};

/// A piece of path whose curvature goes linearly from k0 to k1 over its length: a clothoid
/// (k0 != k1), an arc (k0 == k1 != 0) or a straight.
struct Piece {
  double length_m = 0.0;
  double k0_1pm = 0.0;
  double k1_1pm = 0.0;

  double curvature(double sigma_m) const { return k0_1pm + (k1_1pm - k0_1pm) * sigma_m / length_m; }
  /// Heading change from the piece's start to sigma_m: integral of the curvature.
  double turned(double sigma_m) const {
    return k0_1pm * sigma_m + 0.5 * (k1_1pm - k0_1pm) * sigma_m * sigma_m / length_m;
  }
};

/// Walks the pieces from `start` in steps of at most ds_m, each piece ending exactly on a step,
/// calling on_step(pose, step_m, curvature_1pm) after every step. Heading is exact; positions are
/// integrated by Gauss-Legendre over each step. Returns the final pose.
template <class OnStep>
Pose walk(const std::vector<Piece>& pieces, Pose p, double ds_m, OnStep&& on_step) {
  for (const Piece& c : pieces) {
    if (c.length_m <= 0.0) continue;
    const int n = std::max(1, static_cast<int>(std::ceil(c.length_m / ds_m - 1e-9)));
    const double h = c.length_m / n;
    const Pose p0 = p;
    for (int k = 1; k <= n; ++k) {
      const double a = (k - 1) * h;
      const double b = k * h;
      p.x_m +=
          gaussLegendre(a, b, [&](double s) { return std::cos(p0.heading_rad + c.turned(s)); });
      p.y_m +=
          gaussLegendre(a, b, [&](double s) { return std::sin(p0.heading_rad + c.turned(s)); });
      p.heading_rad = p0.heading_rad + c.turned(b);
      on_step(p, h, c.curvature(b));
    }
  }
  return p;
}

/// How a turn is shaped: arc radius, apex straight, and whether it is one 180 deg arc or two
/// quarter turns around the straight.
struct TurnPlan {
  double radius_m = 0.0;
  double straight_m = 0.0;
  bool quarters = false;
};

/// The turn's pieces; sign = +1 turns left, -1 right.
std::vector<Piece> turnPieces(const TurnPlan& plan, double transition_m, double sign) {
  const double k = sign / plan.radius_m;
  const double T = transition_m;
  if (!plan.quarters) {
    // Heading turned: T / (2R) + arc / R + T / (2R) = pi.
    const double arc = std::max(0.0, kPi * plan.radius_m - T);
    return {{T, 0.0, k}, {arc, k, k}, {T, k, 0.0}};
  }
  // Each quarter turns pi / 2 and ends straight, so the apex straight joins curvature 0 to 0.
  const double arc = std::max(0.0, 0.5 * kPi * plan.radius_m - T);
  return {{T, 0.0, k}, {arc, k, k}, {T, k, 0.0}, {plan.straight_m, 0.0, 0.0},
          {T, 0.0, k}, {arc, k, k}, {T, k, 0.0}};
}

/// Lateral displacement of a left turn (along its initial heading it returns to 0 by symmetry).
double turnWidth(const TurnPlan& plan, const PaperPatternOptions& o) {
  return walk(turnPieces(plan, o.transition_length_m, 1.0), Pose{}, o.spacing_ds_m,
              [](const Pose&, double, double) {})
      .y_m;
}

/// Radius in [lo, hi] at which a single 180 deg turn is exactly spacing wide (width grows with R).
double solveRadius(double lo, double hi, const PaperPatternOptions& o) {
  for (int it = 0; it < 200 && hi - lo > kRadiusBisectionTol * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (turnWidth({mid, 0.0, false}, o) < o.strip_spacing_m ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

void requireOption(bool ok, const char* name, const char* what, double found) {
  if (!ok) {
    throw ReferenceError(std::string("PaperPatternOptions.") + name + " must be " + what +
                         ", found " + formatNumber(found));
  }
}

void validate(const PaperPatternOptions& o) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  requireOption(o.strips >= 1, "strips", "at least 1", o.strips);
  requireOption(positive(o.strip_length_m), "strip_length_m", "positive", o.strip_length_m);
  requireOption(positive(o.strip_spacing_m), "strip_spacing_m", "positive", o.strip_spacing_m);
  requireOption(positive(o.turn_radius_m), "turn_radius_m", "positive", o.turn_radius_m);
  requireOption(std::isfinite(o.curve_amplitude_m), "curve_amplitude_m", "finite",
                o.curve_amplitude_m);
  requireOption(std::isfinite(o.transition_length_m) && o.transition_length_m >= 0.0,
                "transition_length_m", "zero or positive", o.transition_length_m);
  requireOption(positive(o.speed_mps), "speed_mps", "positive", o.speed_mps);
  requireOption(positive(o.spacing_ds_m), "spacing_ds_m", "positive", o.spacing_ds_m);
}

[[noreturn]] void throwTooNarrow(const PaperPatternOptions& o) {
  throw ReferenceError("PaperPatternOptions: strip_spacing_m " + formatNumber(o.strip_spacing_m) +
                       " m is narrower than a U-turn made of the two transitions of " +
                       formatNumber(o.transition_length_m) + " m alone; shorten " +
                       "transition_length_m or widen strip_spacing_m");
}

/// Chooses the turn so that it joins strips exactly strip_spacing_m apart (see paperTurn()).
TurnPlan planTurn(const PaperPatternOptions& o) {
  const double T = o.transition_length_m;
  const double R0 = o.turn_radius_m;
  const double W = o.strip_spacing_m;
  const double r_single_min = T / kPi;  // below it the two transitions alone turn more than pi
  if (R0 >= r_single_min && turnWidth({R0, 0.0, false}, o) >= W) {
    if (turnWidth({r_single_min, 0.0, false}, o) > W) {
      throwTooNarrow(o);
    }
    return {solveRadius(r_single_min, R0, o), 0.0, false};
  }
  if (R0 >= 2.0 * T / kPi) {
    const double quarters_width = turnWidth({R0, 0.0, true}, o);
    if (quarters_width <= W) return {R0, W - quarters_width, true};
  }
  const double lo = std::max(R0, r_single_min);
  if (turnWidth({lo, 0.0, false}, o) > W) {
    throwTooNarrow(o);
  }
  return {solveRadius(lo, std::max(lo, W), o), 0.0, false};
}

/// Lateral bulge of a strip, x offset at y: A sin^4(pi y / L), and its first two derivatives.
struct Bulge {
  double amplitude_m;
  double length_m;

  double offset(double y) const {
    const double sn = std::sin(kPi * y / length_m);
    return amplitude_m * sn * sn * sn * sn;
  }
  double slope(double y) const {
    const double a = kPi * y / length_m;
    const double sn = std::sin(a);
    return 4.0 * amplitude_m * (kPi / length_m) * sn * sn * sn * std::cos(a);
  }
  double second(double y) const {
    const double a = kPi * y / length_m;
    const double s2 = std::sin(a) * std::sin(a);
    return 4.0 * amplitude_m * (kPi / length_m) * (kPi / length_m) * s2 * (3.0 - 4.0 * s2);
  }
};

/// Appends strip i (its start point included), advancing s_m by its arc length.
void appendStrip(std::vector<ReferencePoint>& pts, const PaperPatternOptions& o, int i,
                 double& s_m) {
  const Bulge bulge{o.curve_amplitude_m, o.strip_length_m};
  const bool north = i % 2 == 0;
  const double d = north ? 1.0 : -1.0;  // dy/du along the strip
  const double x0 = i * o.strip_spacing_m;
  const double nominal = north ? 0.5 * kPi : -0.5 * kPi;
  const double L = o.strip_length_m;
  const int n = std::max(1, static_cast<int>(std::ceil(L / o.spacing_ds_m - 1e-9)));
  const double du = L / n;
  const auto yAt = [&](double u) { return north ? u : L - u; };
  for (int k = 0; k <= n; ++k) {
    const double u = k * du;
    if (k > 0) {
      s_m += gaussLegendre(u - du, u, [&](double v) {
        const double fp = bulge.slope(yAt(v));
        return std::sqrt(1.0 + fp * fp);
      });
    }
    const double y = yAt(u);
    const double fp = bulge.slope(y);
    ReferencePoint p;
    p.s_m = s_m;
    p.x_m = x0 + bulge.offset(y);
    p.y_m = y;
    // Direction (d f', d): heading = nominal - atan(f'), curvature = -d f'' / (1 + f'^2)^(3/2).
    p.heading_rad = nominal - std::atan(fp);
    p.curvature_1pm = -d * bulge.second(y) / std::pow(1.0 + fp * fp, 1.5);
    p.segment = Segment::kStrip;
    pts.push_back(p);
  }
}

// ---------------------------------------------------------------------------------------------
// CSV references.

/// A CSV field as a finite number; false for anything else (nan and inf included).
bool finiteNumber(const std::string& field, double& out) {
  return parseCsvNumber(field, out) && std::isfinite(out);
}

/// Unit tangent heading at point i from the quadratic through i and its neighbours (the three
/// nearest nodes at the ends), as a raw angle in (-pi, pi].
double tangentHeading(const std::vector<Eigen::Vector2d>& p, const std::vector<double>& s,
                      std::size_t i) {
  const std::size_t n = p.size();
  if (n == 2) return std::atan2(p[1].y() - p[0].y(), p[1].x() - p[0].x());
  const std::size_t j = std::min(std::max<std::size_t>(i, 1), n - 2) - 1;
  const double a = s[j], b = s[j + 1], c = s[j + 2], x = s[i];
  const double la = ((x - b) + (x - c)) / ((a - b) * (a - c));
  const double lb = ((x - a) + (x - c)) / ((b - a) * (b - c));
  const double lc = ((x - a) + (x - b)) / ((c - a) * (c - b));
  const Eigen::Vector2d t = la * p[j] + lb * p[j + 1] + lc * p[j + 2];
  return std::atan2(t.y(), t.x());
}

/// Least-squares slope of heading over arc length within kCurvatureFitHalfWindow_m of point i
/// (at least one neighbour on each side that exists).
double fittedCurvature(const std::vector<ReferencePoint>& pts, std::size_t i) {
  std::size_t lo = i;
  std::size_t hi = i;
  while (lo > 0 && (lo == i || pts[i].s_m - pts[lo - 1].s_m <= kCurvatureFitHalfWindow_m)) --lo;
  while (hi + 1 < pts.size() &&
         (hi == i || pts[hi + 1].s_m - pts[i].s_m <= kCurvatureFitHalfWindow_m)) {
    ++hi;
  }
  double s_mean = 0.0, h_mean = 0.0;
  for (std::size_t j = lo; j <= hi; ++j) {
    s_mean += pts[j].s_m;
    h_mean += pts[j].heading_rad;
  }
  const double m = static_cast<double>(hi - lo + 1);
  s_mean /= m;
  h_mean /= m;
  double sxy = 0.0, sxx = 0.0;
  for (std::size_t j = lo; j <= hi; ++j) {
    const double ds = pts[j].s_m - s_mean;
    sxy += ds * (pts[j].heading_rad - h_mean);
    sxx += ds * ds;
  }
  return sxy / sxx;
}

}  // namespace

// -----------------------------------------------------------------------------------------------

HeadlandTurn Reference::paperTurn(const PaperPatternOptions& o) {
  validate(o);
  const TurnPlan plan = planTurn(o);
  HeadlandTurn turn;
  turn.arc_radius_m = plan.radius_m;
  turn.apex_straight_m = plan.straight_m;
  for (const Piece& c : turnPieces(plan, o.transition_length_m, 1.0)) turn.length_m += c.length_m;
  return turn;
}

Reference Reference::paperPattern(const PaperPatternOptions& o) {
  validate(o);
  const TurnPlan plan = planTurn(o);
  std::vector<ReferencePoint> pts;
  double s_m = 0.0;
  for (int i = 0; i < o.strips; ++i) {
    appendStrip(pts, o, i, s_m);
    if (i + 1 == o.strips) break;
    const ReferencePoint& end = pts.back();
    // Right at the top (after a strip heading north), left at the bottom.
    const double sign = i % 2 == 0 ? -1.0 : 1.0;
    walk(turnPieces(plan, o.transition_length_m, sign), Pose{end.x_m, end.y_m, end.heading_rad},
         o.spacing_ds_m, [&](const Pose& p, double step_m, double k) {
           s_m += step_m;
           ReferencePoint r;
           r.s_m = s_m;
           r.x_m = p.x_m;
           r.y_m = p.y_m;
           r.heading_rad = p.heading_rad;
           r.curvature_1pm = k;
           r.segment = Segment::kHeadland;
           pts.push_back(r);
         });
    pts.pop_back();  // the turn ends on the next strip's first point (within rounding)
  }
  for (ReferencePoint& p : pts) {
    p.t_s = p.s_m / o.speed_mps;
    p.speed_mps = o.speed_mps;
  }
  return Reference(std::move(pts));
}

Reference Reference::fromCsv(const std::string& path, double speed_mps, double strip_min_radius_m) {
  CsvLines csv;
  try {
    csv = readCsvFile(path);
  } catch (const CsvError& e) {
    throw ReferenceError(e.what());
  }
  const auto fail = [&](std::size_t line, const std::string& what) {
    throw ReferenceError(csv.where(line) + what);
  };
  if (!(std::isfinite(strip_min_radius_m) && strip_min_radius_m > 0.0)) {
    throw ReferenceError(path + ": strip_min_radius_m must be positive, found " +
                         formatNumber(strip_min_radius_m));
  }
  if (!csv.has_header) {
    fail(std::max<std::size_t>(csv.lines, 1), "expected a header row (x,y or x,y,t), found none");
  }
  const std::vector<std::string>& header = csv.header.fields;
  if (header.size() < 2 || header.size() > 3) {
    fail(csv.header.line, "expected a header row with 2 or 3 columns (x,y or x,y,t), found " +
                              std::to_string(header.size()));
  }
  double number = 0.0;
  if (std::all_of(header.begin(), header.end(),
                  [&](const std::string& f) { return finiteNumber(f, number); })) {
    fail(csv.header.line, "expected a header row (x,y or x,y,t), found numbers");
  }
  const std::size_t columns = header.size();
  const char* names = columns == 2 ? "x,y" : "x,y,t";

  std::vector<Eigen::Vector2d> xy;
  std::vector<double> t_raw;
  std::vector<std::size_t> lines;
  for (const CsvRecord& row : csv.rows) {
    const std::vector<std::string>& fields = row.fields;
    double v[3] = {0.0, 0.0, 0.0};
    for (std::size_t k = 0; k < fields.size() && k < 3; ++k) {
      if (!finiteNumber(fields[k], v[k])) {
        fail(row.line, "expected " + std::to_string(columns) + " numbers (" + names + "), found '" +
                           fields[k] + "'");
      }
    }
    if (fields.size() != columns) {
      fail(row.line, "expected " + std::to_string(columns) + " numbers (" + names +
                         ", as in the header), found " + std::to_string(fields.size()));
    }
    const Eigen::Vector2d p(v[0], v[1]);
    for (std::size_t k = 0; k < 2; ++k) {
      if (std::abs(v[k]) > kReferenceCoordinateLimit_m) {
        fail(row.line, std::string("expected ") + (k == 0 ? "x" : "y") + " within +-" +
                           formatNumber(kReferenceCoordinateLimit_m) +
                           " m of the field's origin (a flat local frame), found " +
                           formatNumber(v[k]) + " m");
      }
    }
    if (!xy.empty() && (p - xy.back()).norm() <= kDuplicatePoint_m) {
      fail(row.line, "point (" + formatNumber(p.x()) + ", " + formatNumber(p.y()) +
                         ") repeats the previous point (line " + std::to_string(lines.back()) +
                         "); consecutive points must differ");
    }
    if (columns == 3 && !t_raw.empty() && !(v[2] > t_raw.back())) {
      fail(row.line, "expected t to increase strictly, found " + formatNumber(v[2]) + " s after " +
                         formatNumber(t_raw.back()) + " s (line " + std::to_string(lines.back()) +
                         ")");
    }
    if (columns == 3 && !t_raw.empty()) {
      const double speed = (p - xy.back()).norm() / (v[2] - t_raw.back());
      if (!(speed <= kReferenceSpeedLimit_mps)) {
        fail(row.line, "the time column implies " + formatNumber(speed) + " m/s from line " +
                           std::to_string(lines.back()) + " to here, beyond the " +
                           formatNumber(kReferenceSpeedLimit_mps) +
                           " m/s a reference may ask of the tractor");
      }
    }
    xy.push_back(p);
    if (columns == 3) t_raw.push_back(v[2]);
    lines.push_back(row.line);
  }
  if (xy.size() < 2) {
    fail(csv.lines, "expected at least 2 points, found " + std::to_string(xy.size()));
  }
  if (columns == 2 && !(std::isfinite(speed_mps) && speed_mps > 0.0)) {
    throw ReferenceError(path + ": speed_mps must be positive for an x,y reference, found " +
                         formatNumber(speed_mps));
  }

  const std::size_t n = xy.size();
  std::vector<double> s(n, 0.0);
  for (std::size_t i = 1; i < n; ++i) s[i] = s[i - 1] + (xy[i] - xy[i - 1]).norm();

  std::vector<ReferencePoint> pts(n);
  for (std::size_t i = 0; i < n; ++i) {
    ReferencePoint& p = pts[i];
    p.s_m = s[i];
    p.x_m = xy[i].x();
    p.y_m = xy[i].y();
    const double raw = tangentHeading(xy, s, i);
    p.heading_rad = i == 0 ? raw : pts[i - 1].heading_rad + wrapPi(raw - pts[i - 1].heading_rad);
    if (columns == 3) {
      p.t_s = t_raw[i] - t_raw[0];
    } else {
      p.t_s = s[i] / speed_mps;
      p.speed_mps = speed_mps;
    }
  }
  if (columns == 3) {
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t a = i == 0 ? 0 : i - 1;
      const std::size_t b = i + 1 == n ? n - 1 : i + 1;
      // Mean of the neighbouring intervals' ds/dt, weighted by their durations.
      pts[i].speed_mps = (s[b] - s[a]) / (pts[b].t_s - pts[a].t_s);
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    pts[i].curvature_1pm = fittedCurvature(pts, i);
    pts[i].segment = std::abs(pts[i].curvature_1pm) * strip_min_radius_m < 1.0 ? Segment::kStrip
                                                                               : Segment::kHeadland;
  }
  return Reference(std::move(pts));
}

std::optional<TightStretch> Reference::firstStretchTighterThan(double radius_m) const {
  const auto tight = [&](const ReferencePoint& p) {
    return std::abs(p.curvature_1pm) * radius_m > 1.0;
  };
  const auto first = std::find_if(points_.begin(), points_.end(), tight);
  if (first == points_.end()) return std::nullopt;
  const auto end = std::find_if_not(first, points_.end(), tight);
  const auto tightest =
      std::max_element(first, end, [](const ReferencePoint& a, const ReferencePoint& b) {
        return std::abs(a.curvature_1pm) < std::abs(b.curvature_1pm);
      });
  TightStretch t;
  t.s_begin_m = first->s_m;
  t.s_end_m = (end - 1)->s_m;
  t.x_m = tightest->x_m;
  t.y_m = tightest->y_m;
  t.radius_m = 1.0 / std::abs(tightest->curvature_1pm);
  return t;
}

ReferencePoint Reference::interpolate(std::size_t i, double w) const {
  const ReferencePoint& a = points_[i];
  if (w <= 0.0) return a;
  const ReferencePoint& b = points_[i + 1];
  if (w >= 1.0) return b;
  const auto lerp = [w](double u, double v) { return u + w * (v - u); };
  ReferencePoint r;
  r.t_s = lerp(a.t_s, b.t_s);
  r.s_m = lerp(a.s_m, b.s_m);
  r.x_m = lerp(a.x_m, b.x_m);
  r.y_m = lerp(a.y_m, b.y_m);
  r.heading_rad = lerp(a.heading_rad, b.heading_rad);
  r.curvature_1pm = lerp(a.curvature_1pm, b.curvature_1pm);
  r.speed_mps = lerp(a.speed_mps, b.speed_mps);
  r.segment = a.segment == b.segment ? a.segment : Segment::kHeadland;
  return r;
}

Reference Reference::restartedAt(double restart_s) const {
  if (!(std::isfinite(restart_s) && restart_s >= 0.0)) {
    throw ReferenceError("a reference restart must be at a finite time >= 0 s, found " +
                         formatNumber(restart_s));
  }
  Reference r = *this;
  r.restarts_ = true;
  r.restart_s_ = restart_s;
  return r;
}

ReferencePoint Reference::at(double t_s) const {
  if (restarts_ && t_s >= restart_s_) t_s -= restart_s_;
  const ReferencePoint& first = points_.front();
  if (!(t_s > first.t_s)) return first;
  if (t_s >= points_.back().t_s) {
    ReferencePoint last = points_.back();
    last.speed_mps = 0.0;
    return last;
  }
  const auto it = std::upper_bound(points_.begin(), points_.end(), t_s,
                                   [](double t, const ReferencePoint& p) { return t < p.t_s; });
  const std::size_t i = static_cast<std::size_t>(it - points_.begin()) - 1;
  return interpolate(i, (t_s - points_[i].t_s) / (points_[i + 1].t_s - points_[i].t_s));
}

ReferencePoint Reference::atS(double s_m) const {
  if (!(s_m > 0.0)) return points_.front();
  if (s_m >= length_m()) return points_.back();
  const auto it = std::upper_bound(points_.begin(), points_.end(), s_m,
                                   [](double s, const ReferencePoint& p) { return s < p.s_m; });
  const std::size_t i = static_cast<std::size_t>(it - points_.begin()) - 1;
  return interpolate(i, (s_m - points_[i].s_m) / (points_[i + 1].s_m - points_[i].s_m));
}

Projection Reference::project(const Eigen::Vector2d& p_W, double s_hint_m, double window_m) const {
  const double length = length_m();
  double lo = 0.0;
  double hi = length;
  if (std::isfinite(s_hint_m)) {
    const double w = std::isnan(window_m) ? 0.0 : std::max(window_m, 0.0);
    lo = std::clamp(s_hint_m - w, 0.0, length);
    hi = std::clamp(s_hint_m + w, 0.0, length);
  }
  const auto segmentOf = [&](double s) {
    const auto it = std::upper_bound(points_.begin(), points_.end(), s,
                                     [](double v, const ReferencePoint& p) { return v < p.s_m; });
    const std::size_t i =
        static_cast<std::size_t>(std::max<std::ptrdiff_t>(it - points_.begin(), 1));
    return std::min(i - 1, points_.size() - 2);
  };
  const std::size_t i_lo = segmentOf(lo);
  const std::size_t i_hi = segmentOf(hi);

  std::size_t best_i = i_lo;
  double best_w = 0.0;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (std::size_t i = i_lo; i <= i_hi; ++i) {
    const ReferencePoint& a = points_[i];
    const ReferencePoint& b = points_[i + 1];
    const Eigen::Vector2d pa(a.x_m, a.y_m);
    const Eigen::Vector2d ab(b.x_m - a.x_m, b.y_m - a.y_m);
    const double ds = b.s_m - a.s_m;
    const double w_lo = std::clamp((lo - a.s_m) / ds, 0.0, 1.0);
    const double w_hi = std::clamp((hi - a.s_m) / ds, 0.0, 1.0);
    const double w = std::clamp((p_W - pa).dot(ab) / ab.squaredNorm(), w_lo, w_hi);
    const double d2 = (p_W - pa - w * ab).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best_i = i;
      best_w = w;
    }
  }
  const ReferencePoint& a = points_[best_i];
  const ReferencePoint& b = points_[best_i + 1];
  const Eigen::Vector2d ab(b.x_m - a.x_m, b.y_m - a.y_m);
  const Eigen::Vector2d q = Eigen::Vector2d(a.x_m, a.y_m) + best_w * ab;
  const Eigen::Vector2d d = p_W - q;
  Projection r;
  r.point = interpolate(best_i, best_w);
  r.s_m = r.point.s_m;
  r.distance_m = d.norm();
  r.lateral_m = (ab.x() * d.y() - ab.y() * d.x()) / ab.norm();
  return r;
}

Eigen::Vector3d Reference::startPose(double lateral_offset_m, double heading_error_rad) const {
  const ReferencePoint& p = points_.front();
  return {p.x_m - lateral_offset_m * std::sin(p.heading_rad),
          p.y_m + lateral_offset_m * std::cos(p.heading_rad), p.heading_rad + heading_error_rad};
}

}  // namespace ft
