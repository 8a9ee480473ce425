#pragma once
// The MHE as the loop's Estimator (docs/design.md, sections 2 and 4): start-up, the time alignment
// of the loop's measurements, and the two phases. Until the GPS course is known (the tractor has
// moved StartupOptions::course_min_distance_m) the estimate is the GPS position with the guessed
// heading, the measured steering angle and p = 1, marked not valid; then the window starts at the
// oldest buffered sample (at most M intervals back) with the course as heading and the moderate
// prior P_0, and grows by one interval per sample until it is full. The new interval's input guess
// is the command just issued (zero when braking).

#include <vector>

#include "engine/interfaces.h"
#include "estimator/course_initializer.h"
#include "estimator/estimator_registry.h"
#include "estimator/gyro_heading.h"
#include "estimator/mhe.h"
#include "estimator/terrain_compensation.h"

namespace ft {

class MheEstimator final : public Estimator {
 public:
  /// @param fixed_params kappa = mu = 1 fixed (the no-adaptation ablation).
  MheEstimator(const KinematicModel& model, const MheOptions& options, bool fixed_params,
               const TerrainCompensationOptions& terrain = TerrainCompensationOptions{},
               const GyroHeadingOptions& gyro_heading = GyroHeadingOptions{},
               const GyroSteeringOptions& gyro_steering = GyroSteeringOptions{});

  std::string name() const override { return "mhe"; }
  Estimate estimate(const Measurement& y) override;
  void prepare(const Command& issued) override;
  bool hasPhases() const override { return true; }
  /// The solver's part of it (its QP and chi2) is read from the MHE here or at the next
  /// prepare(), outside the estimation phase.
  EstimatorHealth health() const override {
    refreshSolverHealth();
    return health_;
  }

  const Mhe& mhe() const { return mhe_; }
  Mhe& mhe() { return mhe_; }
  /// True once the window has started (the course is known).
  bool started() const { return started_; }

 private:
  Estimate fromSolver(const Measurement& y);
  Estimate standing(const Measurement& y);
  void startWindow();
  /// health_'s QP status, iterations and chi2 from the last feedback, if not yet read.
  void refreshSolverHealth() const;

  KinematicModel model_;
  MheOptions options_;
  Mhe mhe_;
  CourseInitializer course_;
  std::vector<Measurement> buffer_;  // ring of the last M + 1 samples before the start
  TerrainCompensation terrain_;
  std::vector<Eigen::Vector2d> correction_;  // the terrain correction c_B of each buffered sample
  GyroHeading gyro_heading_;
  GyroSteering gyro_steering_;
  double last_beta_rad_ = 0.0;  // heading and kappa of the last estimate, for the correction
  double last_kappa_ = 1.0;
  int buffered_ = 0;
  int head_ = 0;  // slot of the next sample
  bool started_ = false;
  Eigen::Vector2d last_fix_ = Eigen::Vector2d::Zero();
  mutable EstimatorHealth health_;
  mutable bool solver_health_pending_ = false;  // a feedback whose stats health_ has not read
};

/// The MHE's options from the scenario (mhe.*, the sensor sigmas as its weights, Ts). Throws
/// ScenarioError naming the key for a sensor sigma of 0.
MheOptions mheOptionsFrom(const ScenarioReader& sc);

/// The MHE's registration: its keys (mhe.*) and factory.
EstimatorComponent mheComponent();

}  // namespace ft
