#include "vehicle/bullet_tractor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <vector>

#include "vehicle/kinematic_model.h"

namespace ft {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kSamplePeriod = 0.2;

/// The paper's field with its default bumps, but only as large as the tests drive on.
TerrainOptions field(SoilType soil, double bump_rms_m = 0.03) {
  TerrainOptions o;
  o.size_x_m = 40.0;
  o.size_y_m = 50.0;
  o.centre_x_m = 5.0;
  o.centre_y_m = 15.0;
  o.base_soil = soil;
  o.bump_rms_m = bump_rms_m;
  return o;
}

TractorOptions quietTractor(bool draft) {
  TractorOptions o;
  o.implement.enabled = draft;
  o.sensors.noise = false;
  return o;
}

using CommandFn = std::function<Command(double t_s)>;
using SampleFn = std::function<void(const Truth&, const Measurement&)>;

/// The simulator's loop, in short: commands on 5 ms ticks, samples every 0.2 s.
void drive(BulletTractor& plant, double duration_s, double dt_s, const CommandFn& command,
           const SampleFn& on_sample = nullptr, const std::function<void()>& on_tick = nullptr) {
  const long ticks = std::lround(duration_s / dt_s);
  const long per_act = std::lround(0.005 / dt_s), per_sample = std::lround(kSamplePeriod / dt_s);
  for (long k = 0; k <= ticks; ++k) {
    if (k % per_sample == 0) {
      const Measurement y = plant.sample();
      if (on_sample) on_sample(plant.truth(), y);
    }
    if (k == ticks) break;
    if (k % per_act == 0) plant.actuate(command(static_cast<double>(k) * dt_s));
    plant.step(dt_s);
    if (on_tick) on_tick();
  }
}

/// Distance-weighted kappa and mean mu over |delta| > 10 deg, as experiments/metrics.cc scores
/// them, from t0_s on.
struct SlipStats {
  double kappa_num = 0.0, kappa_den = 0.0, mu_sum = 0.0;
  int mu_count = 0;
  double t0_s = 5.0;
  void add(const Truth& t) {
    if (t.t_s < t0_s - 1e-9) return;
    if (t.u1_mps > 0.2) {
      const double dist = t.kappa * t.u1_mps * kSamplePeriod;
      kappa_num += t.kappa * dist;
      kappa_den += dist;
    }
    if (std::abs(t.x(Ix::delta)) > 10.0 * kDeg && std::isfinite(t.mu)) {
      mu_sum += t.mu;
      ++mu_count;
    }
  }
  double kappa() const { return kappa_num / kappa_den; }
  double mu() const { return mu_count > 0 ? mu_sum / mu_count : std::nan(""); }
};

double kappaMean(SoilType soil, bool draft, bool four_wheel_drive = false) {
  const double u1 = 1.5;
  const Terrain terrain(field(soil));
  TractorOptions o = quietTractor(draft);
  o.driveline.four_wheel_drive = four_wheel_drive;
  BulletTractor plant(o, terrain, StateVec(0.0, 0.0, M_PI / 2, 0.0), 3);
  SlipStats stats;
  drive(
      plant, 25.0, 0.001,
      [&](double) {
        Command c;
        c.u1_mps = u1;
        return c;
      },
      [&](const Truth& t, const Measurement&) { stats.add(t); });
  return stats.kappa();
}

// Hard ground, slowly, no draft: the tractor is the kinematic model with kappa = mu = 1. The
// model is integrated with the plant's own realized wheel speed (r_e mean(omega_RL, omega_RR))
// and bicycle-equivalent steering angle, through a steering sweep of +-20 deg.
TEST(BulletTractorTest, HardGroundSlowlyFollowsTheKinematicModel) {
  const Terrain terrain(field(SoilType::kHard, 0.0));
  const StateVec x0(0.0, 0.0, M_PI / 2, 0.0);
  BulletTractor plant(quietTractor(false), terrain, x0, 1);
  const KinematicModel model(1.4, 0.4);
  AugVec z = augment(x0, ParamVec(1.0, 1.0));
  const double dt = 0.001;
  SlipStats stats;
  drive(
      plant, 30.0, dt,
      [](double t) {
        Command c;
        c.u1_mps = 0.5;
        c.u2_radps = 0.2 * std::cos(0.4 * t);
        return c;
      },
      [&](const Truth& t, const Measurement&) { stats.add(t); },
      [&]() {
        const double u1 = plant.sensorRollingRadius_m() * 0.5 *
                          (plant.wheel(kRL).omega_radps + plant.wheel(kRR).omega_radps);
        z(Ix::delta) = plant.steeringAngle_rad();
        z += dt * model.f(z, ControlVec(u1, 0.0));
      });
  const Truth t = plant.truth();
  const double pos_err = std::hypot(t.x(Ix::x) - z(Ix::x), t.x(Ix::y) - z(Ix::y));
  const double heading_err = std::abs(t.x(Ix::beta) - z(Ix::beta));
  RecordProperty("position_error_m", std::to_string(pos_err));
  RecordProperty("heading_error_rad", std::to_string(heading_err));
  RecordProperty("kappa_mean", std::to_string(stats.kappa()));
  RecordProperty("mu_mean", std::to_string(stats.mu()));
  std::printf(
      "kinematic agreement after 15 m: position %.4f m, heading %.5f rad, kappa %.5f, mu %.5f\n",
      pos_err, heading_err, stats.kappa(), stats.mu());
  EXPECT_LT(pos_err, 0.05);  // after 15 m
  EXPECT_LT(heading_err, 0.01);
  EXPECT_NEAR(stats.kappa(), 1.0, 0.003);
  EXPECT_NEAR(stats.mu(), 1.0, 0.01);
}

// At constant wheel speed with the default draft, kappa falls from dry to wet to mud, and rises
// when the draft is removed.
TEST(BulletTractorTest, KappaLowerOnWetThanDryLowerStillOnMudAndRisesWithoutDraft) {
  const double dry = kappaMean(SoilType::kDryGrass, true);
  const double wet = kappaMean(SoilType::kWetGrass, true);
  const double mud = kappaMean(SoilType::kMud, true);
  const double wet_free = kappaMean(SoilType::kWetGrass, false);
  RecordProperty("kappa_dry", std::to_string(dry));
  RecordProperty("kappa_wet", std::to_string(wet));
  RecordProperty("kappa_mud", std::to_string(mud));
  RecordProperty("kappa_wet_no_draft", std::to_string(wet_free));
  std::printf("kappa dry %.4f wet %.4f mud %.4f wet-no-draft %.4f\n", dry, wet, mud, wet_free);
  EXPECT_LT(wet, dry - 0.02);
  EXPECT_LT(mud, wet - 0.02);
  EXPECT_GT(wet_free, wet + 0.02);
  EXPECT_LE(dry, 1.0);
  EXPECT_GT(mud, 0.3);
}

// Four-wheel drive with its front lead: the front wheels turn faster than the rear ones by the
// lead (at equal ground speed), the rear wheels slip less, and the drive still holds the speed.
TEST(BulletTractorTest, FourWheelDriveLeadsTheFrontAndSlipsLessOnMud) {
  const double rwd = kappaMean(SoilType::kMud, true, false);
  const double awd = kappaMean(SoilType::kMud, true, true);
  std::printf("mud kappa rwd %.4f 4wd %.4f\n", rwd, awd);
  RecordProperty("kappa_mud_rwd", std::to_string(rwd));
  RecordProperty("kappa_mud_4wd", std::to_string(awd));
  EXPECT_GT(awd, rwd + 0.02);

  const Terrain terrain(field(SoilType::kDryGrass, 0.0));
  TractorOptions o = quietTractor(false);
  o.driveline.four_wheel_drive = true;
  BulletTractor plant(o, terrain, StateVec(0.0, 0.0, M_PI / 2, 0.0), 3);
  drive(plant, 10.0, 0.001, [](double) {
    Command c;
    c.u1_mps = 1.5;
    return c;
  });
  const double front = 0.5 * (plant.wheel(kFL).omega_radps + plant.wheel(kFR).omega_radps);
  const double rear = 0.5 * (plant.wheel(kRL).omega_radps + plant.wheel(kRR).omega_radps);
  EXPECT_NEAR(front * o.front.radius_m / (rear * o.rear.radius_m), 1.0 + o.driveline.front_lead,
              1e-6);
  EXPECT_NEAR(plant.truth().u1_mps, 1.5, 0.02);
}

/// Radius of the circle through points (Kasa's algebraic least-squares fit).
double fitRadius(const std::vector<Eigen::Vector2d>& p) {
  Eigen::MatrixXd a(p.size(), 3);
  Eigen::VectorXd b(p.size());
  for (std::size_t k = 0; k < p.size(); ++k) {
    a(k, 0) = 2.0 * p[k].x();
    a(k, 1) = 2.0 * p[k].y();
    a(k, 2) = 1.0;
    b(k) = p[k].squaredNorm();
  }
  const Eigen::Vector3d c = a.colPivHouseholderQr().solve(b);
  return std::sqrt(c(2) + c(0) * c(0) + c(1) * c(1));
}

double steadyTurnRadius(SoilType soil, double delta) {
  const Terrain terrain(field(soil, 0.0));
  BulletTractor plant(quietTractor(false), terrain, StateVec(0.0, 0.0, 0.0, delta), 1);
  std::vector<Eigen::Vector2d> lap;
  const double settle = 5.0, lap_s = 2.0 * M_PI * 1.4 / std::tan(delta) / 0.8;
  drive(
      plant, settle + lap_s * 1.1, 0.001,
      [](double) {
        Command c;
        c.u1_mps = 0.8;
        return c;
      },
      [&](const Truth& t, const Measurement&) {
        if (t.t_s >= settle) lap.emplace_back(t.x(Ix::x), t.x(Ix::y));
      });
  EXPECT_NEAR(plant.steeringAngle_rad(), delta, 1e-12);
  return fitRadius(lap);
}

// Steady turn at a fixed bicycle-equivalent angle, rear drive, 0.8 m/s: on hard ground the radius
// is l / tan(delta) within 5 %; on wet grass it is larger (the front ribs plough on: mu < 1).
TEST(BulletTractorTest, SteadyTurnRadiusMatchesAckermannOnHardAndGrowsOnWet) {
  const double delta = 25.0 * kDeg;
  const double ideal = 1.4 / std::tan(delta);
  const double hard = steadyTurnRadius(SoilType::kHard, delta);
  const double wet = steadyTurnRadius(SoilType::kWetGrass, delta);
  RecordProperty("radius_ideal_m", std::to_string(ideal));
  RecordProperty("radius_hard_m", std::to_string(hard));
  RecordProperty("radius_wet_m", std::to_string(wet));
  std::printf("radius ideal %.4f hard %.4f wet %.4f\n", ideal, hard, wet);
  EXPECT_NEAR(hard / ideal, 1.0, 0.05);
  EXPECT_GT(wet, hard * 1.005);
}

// Brake locked on a 10 % slope of dry grass: after 2 s of settling the tractor creeps less than
// 1 cm in 10 s. Drive disengaged and brake released, it rolls down.
TEST(BulletTractorTest, BrakeHoldsOnTenPercentDrySlopeAndReleasedItRollsDown) {
  TerrainOptions to = field(SoilType::kDryGrass, 0.0);
  to.slope = 0.1;
  const Terrain terrain(to);
  BulletTractor plant(quietTractor(false), terrain, StateVec(0.0, 0.0, 0.0, 0.0), 1);
  auto braked = [](double) {
    Command c;
    c.brake = true;
    return c;
  };
  drive(plant, 2.0, 0.001, braked);
  const Eigen::Vector3d p2 = plant.rearAxleCentre_W();
  drive(plant, 10.0, 0.001, braked);
  const double creep = (plant.rearAxleCentre_W() - p2).norm();
  RecordProperty("creep_m", std::to_string(creep));
  std::printf("brake creep in 10 s: %.5f m\n", creep);
  EXPECT_LT(creep, 0.01);

  plant.setDriveEngaged(false);
  const Eigen::Vector3d p12 = plant.rearAxleCentre_W();
  drive(plant, 5.0, 0.001, [](double) { return Command{}; });
  const Eigen::Vector3d d = plant.rearAxleCentre_W() - p12;
  EXPECT_LT(d.x(), -0.5);  // downhill is -x
  EXPECT_LT(d.z(), -0.05);
}

// Coasting on bumps with no drive (and no rolling resistance, so only numerical energy could
// appear): kinetic + potential + spring energy never grows by more than 1 %.
TEST(BulletTractorTest, CoastingOnBumpsNeverGainsEnergy) {
  TerrainOptions to = field(SoilType::kHard);
  for (SoilParams& s : to.soils) s.rolling_resistance = 0.0;
  const Terrain terrain(to);
  BulletTractor plant(quietTractor(false), terrain, StateVec(0.0, 0.0, M_PI / 2, 0.0), 1);
  drive(plant, 4.0, 0.001, [](double) {
    Command c;
    c.u1_mps = 2.0;
    return c;
  });
  plant.setDriveEngaged(false);
  const double e0 = plant.energy().total();
  const double scale = e0 - plant.energy().potential_j;  // kinetic + spring at the start
  double lowest = e0, worst_gain = 0.0;
  drive(
      plant, 10.0, 0.001, [](double) { return Command{}; }, nullptr,
      [&]() {
        const double e = plant.energy().total();
        lowest = std::min(lowest, e);
        worst_gain = std::max(worst_gain, e - lowest);
      });
  RecordProperty("worst_energy_gain_share", std::to_string(worst_gain / scale));
  std::printf("energy: start %.1f J (kinetic+spring %.1f J), worst gain %.3f J = %.4f %%\n", e0,
              scale, worst_gain, 100.0 * worst_gain / scale);
  EXPECT_LT(worst_gain, 0.01 * scale);
  EXPECT_GT(plant.velocity_W().norm(), 0.5);  // still coasting
}

// 60 s at 3 m/s with full steering sweeps on the wet, bumpy field: nothing non-finite, the chassis
// never inside the ground, speeds, spin, loads and attitude within physical bounds.
TEST(BulletTractorTest, SixtySecondsOfFullSteeringSweepsStayFiniteAndPhysical) {
  const Terrain terrain(TerrainOptions{});
  BulletTractor plant(quietTractor(true), terrain, StateVec(15.0, 20.0, 0.0, 0.0), 1);
  double min_clearance = 1.0, max_speed = 0.0, max_rim = 0.0, max_tilt = 0.0, max_load = 0.0;
  bool finite = true;
  long tick = 0;
  drive(
      plant, 60.0, 0.001,
      [](double t) {
        Command c;
        c.u1_mps = 3.0;
        c.u2_radps = (std::fmod(t, 4.0) < 2.0 ? 1.0 : -1.0) * 35.0 * kDeg;
        return c;
      },
      [&](const Truth& t, const Measurement& y) {
        finite &= t.x.allFinite() && std::isfinite(t.kappa) && y.gps_W_m.allFinite();
        max_tilt = std::max({max_tilt, std::abs(t.roll_rad), std::abs(t.pitch_rad)});
      },
      [&]() {
        if (++tick % 10 != 0) return;
        min_clearance = std::min(min_clearance, plant.chassisClearance_m());
        max_speed = std::max(max_speed, plant.velocity_W().norm());
        for (int i = 0; i < 4; ++i) {
          max_rim = std::max(max_rim, std::abs(plant.wheel(i).omega_radps) * 0.41);
          max_load = std::max(max_load, plant.normalLoad_n(i));
          finite &=
              std::isfinite(plant.wheel(i).omega_radps) && std::isfinite(plant.wheel(i).slip_x);
        }
      });
  std::printf("clearance %.3f m, speed %.2f m/s, rim %.2f m/s, tilt %.3f rad, load %.0f N\n",
              min_clearance, max_speed, max_rim, max_tilt, max_load);
  EXPECT_TRUE(finite);
  EXPECT_GT(min_clearance, 0.0);
  EXPECT_LT(max_speed, 4.0);
  EXPECT_LT(max_rim, 3.0 * 3.0);  // open differential: one wheel may spin at twice the mean
  EXPECT_LT(max_tilt, 20.0 * kDeg);
  EXPECT_LT(max_load, 4.0 * 0.6 * 850.0 * 9.81 / 2.0);
  EXPECT_LE(std::abs(plant.steeringAngle_rad()), 40.0 * kDeg + 1e-12);
}

// The chassis meets the ground through Bullet only while it is near it (the narrowphase is gated
// off above that, see ChassisGroundDispatcher): a chassis box set 3 cm into flat ground, with the
// tires holding the tractor at its usual height, must be pushed out of it, not left inside.
TEST(BulletTractorTest, AChassisSetIntoTheGroundIsPushedOutOfIt) {
  const Terrain terrain(field(SoilType::kDryGrass, 0.0));
  TractorOptions o = quietTractor(false);
  o.chassis_box.clearance_m = -0.03;
  BulletTractor plant(o, terrain, StateVec(0.0, 0.0, M_PI / 2, 0.0), 7);
  const double start = plant.chassisClearance_m();
  double late_min = 1.0;
  double t = 0.0;
  drive(
      plant, 2.0, 0.001, [](double) { return Command{}; }, nullptr,
      [&]() {
        t += 0.001;
        if (t > 1.0) late_min = std::min(late_min, plant.chassisClearance_m());
      });
  std::printf("chassis clearance %.4f m at the start, at least %.4f m after 1 s\n", start,
              late_min);
  EXPECT_LT(start, -0.025);
  EXPECT_GT(late_min, -0.005);
}

SlipStats slipAtRate(double rate_hz) {
  const Terrain terrain(field(SoilType::kWetGrass));
  BulletTractor plant(quietTractor(true), terrain, StateVec(0.0, 0.0, M_PI / 2, 0.0), 5);
  SlipStats stats;
  drive(
      plant, 20.0, 1.0 / rate_hz,
      [](double t) {
        Command c;
        c.u1_mps = 1.5;
        c.u2_radps = 0.25 * std::cos(0.5 * t);
        return c;
      },
      [&](const Truth& t, const Measurement&) { stats.add(t); });
  return stats;
}

// The slip statistics converge with the physics step: 1, 2 and 4 kHz agree within 0.003.
TEST(BulletTractorTest, SlipStatisticsAgreeAtOneTwoAndFourKilohertz) {
  const SlipStats a = slipAtRate(1000.0), b = slipAtRate(2000.0), c = slipAtRate(4000.0);
  std::printf("kappa %.5f %.5f %.5f  mu %.5f %.5f %.5f (n = %d)\n", a.kappa(), b.kappa(), c.kappa(),
              a.mu(), b.mu(), c.mu(), a.mu_count);
  RecordProperty("kappa_1_2_4_khz", std::to_string(a.kappa()) + " " + std::to_string(b.kappa()) +
                                        " " + std::to_string(c.kappa()));
  RecordProperty("mu_1_2_4_khz", std::to_string(a.mu()) + " " + std::to_string(b.mu()) + " " +
                                     std::to_string(c.mu()));
  EXPECT_GT(a.mu_count, 20);
  EXPECT_NEAR(a.kappa(), c.kappa(), 0.003);
  EXPECT_NEAR(b.kappa(), c.kappa(), 0.003);
  EXPECT_NEAR(a.mu(), c.mu(), 0.003);
  EXPECT_NEAR(b.mu(), c.mu(), 0.003);
}

struct Record {
  Truth truth;
  Measurement y;
};

std::vector<Record> noisyRun(std::uint64_t seed) {
  const Terrain terrain(field(SoilType::kWetGrass));
  TractorOptions o;
  o.sensors.gps.dropout_start_s = 2.0;
  o.sensors.gps.dropout_duration_s = 1.0;
  BulletTractor plant(o, terrain, StateVec(0.0, 0.0, M_PI / 2, 0.0), seed);
  std::vector<Record> out;
  drive(
      plant, 8.0, 0.001,
      [](double t) {
        Command c;
        c.u1_mps = 1.5;
        c.u2_radps = 0.2 * std::sin(t);
        return c;
      },
      [&](const Truth& t, const Measurement& y) {
        out.push_back({t, y});
      });
  return out;
}

bool sameBytes(const Truth& a, const Truth& b) {
  return a.t_s == b.t_s && std::memcmp(a.x.data(), b.x.data(), sizeof(double) * kNx) == 0 &&
         std::memcmp(&a.kappa, &b.kappa, sizeof(double)) == 0 &&
         std::memcmp(&a.mu, &b.mu, sizeof(double)) == 0 && a.roll_rad == b.roll_rad &&
         a.pitch_rad == b.pitch_rad && a.slip_ratio == b.slip_ratio &&
         a.normal_load_n == b.normal_load_n && a.u1_mps == b.u1_mps && a.u2_radps == b.u2_radps;
}

TEST(BulletTractorTest, SameSeedGivesByteIdenticalTruthAndMeasurements) {
  const std::vector<Record> a = noisyRun(11), b = noisyRun(11);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_TRUE(sameBytes(a[k].truth, b[k].truth)) << "sample " << k;
    EXPECT_EQ(a[k].y.gps_W_m, b[k].y.gps_W_m);
    EXPECT_EQ(a[k].y.delta_rad, b[k].y.delta_rad);
  }
}

// The GPS dropout reaches the estimator as invalid fixes; the antenna sits 0.4 m behind the rear
// axle: the fixes' residual to that point has no bias along the heading (an offset of 0.2 or
// 0.6 m would leave one of 0.2 m) and scatters by the noise and the roll bar's sway (2 m up).
TEST(BulletTractorTest, GpsDropoutIsFlaggedAndTheAntennaSitsBehindTheRearAxle) {
  const std::vector<Record> r = noisyRun(12);
  double along_sum = 0.0, sq_sum = 0.0;
  int n = 0;
  for (const Record& s : r) {
    const bool in_dropout = s.y.t_s >= 2.0 - 1e-9 && s.y.t_s < 3.0 - 1e-9;
    EXPECT_EQ(s.y.gps_valid, !in_dropout) << s.y.t_s;
    if (!s.y.gps_valid) continue;
    const double b = s.truth.x(Ix::beta);
    const Eigen::Vector2d heading(std::cos(b), std::sin(b));
    const Eigen::Vector2d h = s.truth.x.head<2>() - 0.4 * heading;
    const Eigen::Vector2d e = s.y.gps_W_m - h;
    along_sum += e.dot(heading);
    sq_sum += e.squaredNorm();
    ++n;
  }
  ASSERT_GT(n, 30);  // 41 samples in 8 s, 5 of them in the dropout
  const double along_mean = along_sum / n, rms = std::sqrt(sq_sum / n);
  std::printf("GPS residual to the antenna: mean along the heading %.4f m, RMS %.4f m (%d fixes)\n",
              along_mean, rms, n);
  EXPECT_LT(std::abs(along_mean), 0.05);
  EXPECT_LT(rms, 0.15);
}

// The pivoting front axle keeps both front wheels loaded on bumps; the rigid rear axle does not.
TEST(BulletTractorTest, PivotingFrontAxleSharesItsLoadEvenlyOnBumps) {
  const Terrain terrain(field(SoilType::kWetGrass));
  BulletTractor plant(quietTractor(true), terrain, StateVec(0.0, 0.0, M_PI / 2, 0.0), 1);
  double front = 0.0, rear = 0.0;
  int n = 0;
  drive(
      plant, 10.0, 0.001,
      [](double) {
        Command c;
        c.u1_mps = 1.5;
        return c;
      },
      nullptr,
      [&]() {
        const double fl = plant.normalLoad_n(kFL), fr = plant.normalLoad_n(kFR);
        const double rl = plant.normalLoad_n(kRL), rr = plant.normalLoad_n(kRR);
        front += std::abs(fl - fr) / (fl + fr);
        rear += std::abs(rl - rr) / (rl + rr);
        ++n;
      });
  std::printf("mean load imbalance front %.4f rear %.4f\n", front / n, rear / n);
  EXPECT_LT(front / n, 0.3 * rear / n);
}

// ---- The IMU (vehicle/imu_sensor.h) on the chassis -------------------------------------------

constexpr double kG = 9.81;
/// Specific force of a chassis at rest against its own rotation's gravity [m/s^2].
constexpr double kRestForceTolerance = 2e-3;

/// The mean IMU reading over the samples of [t0_s, t1_s] of a braked tractor at x0.
struct ImuAtRest {
  Eigen::Vector3d accel = Eigen::Vector3d::Zero(), gyro = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_WB = Eigen::Matrix3d::Identity();
};

ImuAtRest imuAtRest(const TerrainOptions& to, const StateVec& x0) {
  const Terrain terrain(to);
  BulletTractor plant(quietTractor(false), terrain, x0, 1);
  ImuAtRest r;
  int n = 0;
  drive(
      plant, 6.0, 0.001,
      [](double) {
        Command c;
        c.brake = true;
        return c;
      },
      [&](const Truth& t, const Measurement& y) {
        if (t.t_s < 3.0 - 1e-9) return;
        EXPECT_TRUE(y.imu_valid);
        r.accel += y.accel_B_mps2;
        r.gyro += y.gyro_B_radps;
        ++n;
      });
  r.accel /= n;
  r.gyro /= n;
  r.R_WB = plant.rotation_WB();
  return r;
}

// At rest on flat ground the accelerometer reads gravity, straight up in B, and the gyro zero.
TEST(BulletTractorTest, ImuAtRestOnFlatGroundReadsGravityUp) {
  const ImuAtRest r = imuAtRest(field(SoilType::kHard, 0.0), StateVec(0.0, 0.0, 0.3, 0.0));
  std::printf("flat: accel %.5f %.5f %.5f gyro %.2e\n", r.accel.x(), r.accel.y(), r.accel.z(),
              r.gyro.norm());
  EXPECT_NEAR(r.accel.x(), 0.0, 0.01);
  EXPECT_NEAR(r.accel.y(), 0.0, 0.01);
  EXPECT_NEAR(r.accel.z(), kG, 0.01);
  EXPECT_LT(r.gyro.norm(), 1e-3);
}

// On a 10 % plane the accelerometer reads the tilt: facing uphill (east) g sin(theta) forward,
// facing north (the left side downhill) -g sin(theta) sideways, theta = atan(0.1); and at rest
// it reads R_WB' (0, 0, g) of the chassis' own rotation.
TEST(BulletTractorTest, ImuOnAnInclinedPlaneReadsTheTilt) {
  TerrainOptions to = field(SoilType::kDryGrass, 0.0);
  to.slope = 0.1;
  const double along = kG * std::sin(std::atan(0.1));
  const ImuAtRest up = imuAtRest(to, StateVec(0.0, 0.0, 0.0, 0.0));
  const ImuAtRest side = imuAtRest(to, StateVec(0.0, 0.0, M_PI / 2, 0.0));
  std::printf("uphill: accel %.4f %.4f %.4f; north: %.4f %.4f %.4f (g sin %.4f)\n", up.accel.x(),
              up.accel.y(), up.accel.z(), side.accel.x(), side.accel.y(), side.accel.z(), along);
  // The load the slope moves onto the downhill tires deflects them and tilts the chassis further
  // than the plane: across the 0.95 m rear track, m g h sin(alpha) / track at 120 kN/m gives
  // 0.3 deg (measured 0.36 deg; along the 1.4 m wheelbase 0.15 deg); allowed up to 0.5 deg.
  const double tilt_tolerance = kG * std::sin(0.5 * kDeg);
  EXPECT_NEAR(up.accel.x(), along, tilt_tolerance);
  EXPECT_NEAR(up.accel.y(), 0.0, tilt_tolerance);
  EXPECT_NEAR(side.accel.x(), 0.0, tilt_tolerance);
  EXPECT_NEAR(side.accel.y(), -along, tilt_tolerance);
  for (const ImuAtRest* r : {&up, &side}) {
    const Eigen::Vector3d g_B = r->R_WB.transpose() * Eigen::Vector3d(0.0, 0.0, kG);
    EXPECT_LT((r->accel - g_B).norm(), kRestForceTolerance);
  }
}

// A steady turn on hard, flat ground: the gyro's z axis reads the yaw rate, the heading's change
// over each sample interval, and its x, y axes nothing.
TEST(BulletTractorTest, ImuGyroReadsTheYawRateOfASteadyTurn) {
  const Terrain terrain(field(SoilType::kHard, 0.0));
  BulletTractor plant(quietTractor(false), terrain, StateVec(0.0, 0.0, 0.0, 20.0 * kDeg), 1);
  double last_heading = 0.0, worst = 0.0, rate_sum = 0.0, xy_worst = 0.0;
  int n = 0;
  drive(
      plant, 12.0, 0.001,
      [](double) {
        Command c;
        c.u1_mps = 1.0;
        return c;
      },
      [&](const Truth& t, const Measurement& y) {
        if (t.t_s > 6.0 - 1e-9) {
          const double yaw_rate = (t.x(Ix::beta) - last_heading) / kSamplePeriod;
          worst = std::max(worst, std::abs(y.gyro_B_radps.z() - yaw_rate));
          xy_worst = std::max(xy_worst, y.gyro_B_radps.head<2>().norm());
          rate_sum += yaw_rate;
          ++n;
        }
        last_heading = t.x(Ix::beta);
      });
  const double rate = rate_sum / n;
  std::printf("yaw rate %.5f rad/s, worst gyro error %.2e, worst |w_xy| %.2e\n", rate, worst,
              xy_worst);
  EXPECT_GT(rate, 0.1);
  EXPECT_LT(worst, 0.01 * rate);
  EXPECT_LT(xy_worst, 0.01 * rate);
}

}  // namespace
}  // namespace ft
