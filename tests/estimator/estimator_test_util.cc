#include "tests/estimator/estimator_test_util.h"

#include <algorithm>
#include <cmath>

#include "engine/angles.h"

namespace ft::test {

double weave(double t_s) { return 25.0 * kDeg * std::sin(2.0 * M_PI * t_s / 12.0); }

double turns(double t_s) {
  constexpr double kPeriod = 16.0, kAngle = 25.0 * kDeg;
  const double cycle = std::floor(t_s / kPeriod);
  const double sign = std::fmod(cycle, 2.0) == 0.0 ? 1.0 : -1.0;
  const double s = t_s - cycle * kPeriod;
  double shape = 0.0;
  if (s < 1.0) {
    shape = s;
  } else if (s < 8.0) {
    shape = 1.0;
  } else if (s < 9.0) {
    shape = 9.0 - s;
  }
  return sign * kAngle * shape;
}

double curves(double t_s) { return 22.5 * kDeg + 7.5 * kDeg * std::sin(0.6 * t_s); }

Command patternCommand(const SteeringPattern& pattern, double t_s, double u1_mps) {
  Command c;
  c.u1_mps = u1_mps;
  c.u2_radps = (pattern(t_s + kTs) - pattern(t_s)) / kTs;
  return c;
}

std::vector<SampleResult> drive(Estimator& estimator, const KinematicPlantOptions& plant_options,
                                std::uint64_t seed, double duration_s,
                                const SteeringPattern& pattern, double u1_mps) {
  const StateVec x0(0.0, 0.0, 0.3, pattern(0.0));
  KinematicPlant plant(plant_options, x0, seed);
  const int samples = static_cast<int>(std::lround(duration_s / kTs));
  const int ticks = static_cast<int>(std::lround(kTs * 1000.0));
  std::vector<SampleResult> out;
  out.reserve(samples + 1);
  for (int k = 0; k <= samples; ++k) {
    SampleResult r;
    r.y = plant.sample();
    r.truth = plant.truth();
    r.estimate = estimator.estimate(r.y);
    r.health = estimator.health();
    const Command cmd = patternCommand(pattern, k * kTs, u1_mps);
    estimator.prepare(cmd);
    out.push_back(r);
    plant.actuate(cmd);
    for (int t = 0; t < ticks; ++t) plant.step(1e-3);
  }
  return out;
}

double headingError(double a, double b) { return wrapPi(a - b); }

Rmse rmse(const std::vector<SampleResult>& run, double from_s, double min_abs_delta_rad) {
  Rmse r;
  for (const SampleResult& s : run) {
    if (s.truth.t_s < from_s - 1e-9) continue;
    if (std::abs(s.truth.x(Ix::delta)) <= min_abs_delta_rad) continue;
    const double eb = headingError(s.estimate.x(Ix::beta), s.truth.x(Ix::beta));
    const double ek = s.estimate.p(Ix::p_kappa) - s.truth.kappa;
    const double em = s.estimate.p(Ix::p_mu) - s.truth.mu;
    r.beta_rad += eb * eb;
    r.kappa += ek * ek;
    r.mu += em * em;
    r.position_m += (s.estimate.x.head<2>() - s.truth.x.head<2>()).squaredNorm();
    ++r.samples;
  }
  if (r.samples > 0) {
    r.beta_rad = std::sqrt(r.beta_rad / r.samples);
    r.kappa = std::sqrt(r.kappa / r.samples);
    r.mu = std::sqrt(r.mu / r.samples);
    r.position_m = std::sqrt(r.position_m / r.samples);
  }
  return r;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  if (n == 0) return 0.0;
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace ft::test
