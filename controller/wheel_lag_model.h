#pragma once
// Eq. 1 with the drive's wheel-speed loop in it (docs/design.md, section 5): the NMPC's
// prediction model for stack=fieldtrack with nmpc.wheel_lag_s > 0. The paper's model takes the
// commanded wheel speed u1 as delivered; the Bullet tractor's drive delivers it through a PID,
// a pedal lag and the load's swings over the bumps. Here the delivered wheel speed v is a state
// that follows the command with one time constant tau:
//
//   x' = kappa v cos(beta)     y' = kappa v sin(beta)     beta' = kappa v tan(mu delta) / l
//   delta' = u2     v' = (u1 - v) / tau     kappa' = mu' = 0
//
// on z = (x, y, beta, delta, v, kappa, mu). The feedback phase embeds v_0, the WheelSpeedObserver's
// estimate from the wheel-speed readings, like x_0. SI units; the frames of engine/types.h.

#include <Eigen/Core>

#include <cmath>

#include "engine/poly_trig.h"
#include "engine/types.h"

namespace ft {

/// Index names into the wheel-lag model's state (x, y, beta, delta as in Ix).
struct LagIx {
  static constexpr int v = 4;      ///< delivered wheel speed [m/s]
  static constexpr int kappa = 5;  ///< longitudinal slip factor [-]
  static constexpr int mu = 6;     ///< steering slip factor [-]
};

class WheelLagModel {
 public:
  static constexpr int kStates = kNx + 1 + kNp;
  static constexpr int kControls = kNu;
  /// The trailing kNp states (kappa, mu) are constant.
  static constexpr int kConstantStates = kNp;
  using Vz = Eigen::Matrix<double, kStates, 1>;
  using Ms = Eigen::Matrix<double, kStates, kStates + kControls, Eigen::RowMajor>;

  /// @param wheelbase_m l [m], > 0.
  /// @param lag_s tau, the wheel-speed loop's time constant [s], > 0.
  WheelLagModel(double wheelbase_m, double lag_s)
      : inv_l_(1.0 / wheelbase_m), inv_tau_(1.0 / lag_s) {}

  double lag_s() const { return 1.0 / inv_tau_; }

  /// With true, the motion takes its sines, cosines and tangents from engine/poly_trig.h's
  /// polynomials instead of the library's (as KinematicModel::setPolynomialTrig, one interval at
  /// a time). Default false: the library's.
  void setPolynomialTrig(bool on) { polynomial_trig_ = on; }
  friend WheelLagModel withPolynomialTrig(WheelLagModel m, bool on) {
    m.setPolynomialTrig(on);
    return m;
  }

  /// The state from the paper model's x, the delivered wheel speed and p.
  static Vz state(const StateVec& x, double v_mps, const ParamVec& p) {
    Vz z;
    z.head<kNx>() = x;
    z(LagIx::v) = v_mps;
    z.tail<kNp>() = p;
    return z;
  }

  Vz f(const Vz& z, const ControlVec& u) const {
    const double v = z(LagIx::kappa) * z(LagIx::v);
    double cb, sb, t;
    trig::motionTrig(polynomial_trig_, z(Ix::beta), z(LagIx::mu) * z(Ix::delta), cb, sb, t);
    Vz zdot;
    zdot << v * cb, v * sb, v * t * inv_l_, u(Ix::u2), (u(Ix::u1) - z(LagIx::v)) * inv_tau_, 0.0,
        0.0;
    return zdot;
  }

  /// dz/dt and K = J_f_z S + [0 J_f_u] from the model's sparsity (S row-major, kStates x 9).
  void fWithSensitivity(const Vz& z, const ControlVec& u, const Ms& S, Vz& zdot, Ms& K) const {
    const double kappa = z(LagIx::kappa), mu = z(LagIx::mu), delta = z(Ix::delta);
    const double w = z(LagIx::v);
    double cb, sb, t;
    trig::motionTrig(polynomial_trig_, z(Ix::beta), mu * delta, cb, sb, t);
    const double sec2 = 1.0 + t * t;
    const double v = kappa * w;
    zdot << v * cb, v * sb, v * t * inv_l_, u(Ix::u2), (u(Ix::u1) - w) * inv_tau_, 0.0, 0.0;
    constexpr int c_u1 = kStates + Ix::u1, c_u2 = kStates + Ix::u2;
    K.row(Ix::x) = (-v * sb) * S.row(Ix::beta) + (kappa * cb) * S.row(LagIx::v) +
                   (w * cb) * S.row(LagIx::kappa);
    K.row(Ix::y) = (v * cb) * S.row(Ix::beta) + (kappa * sb) * S.row(LagIx::v) +
                   (w * sb) * S.row(LagIx::kappa);
    K.row(Ix::beta) =
        (v * mu * sec2 * inv_l_) * S.row(Ix::delta) + (kappa * t * inv_l_) * S.row(LagIx::v) +
        (w * t * inv_l_) * S.row(LagIx::kappa) + (v * delta * sec2 * inv_l_) * S.row(LagIx::mu);
    K.row(Ix::delta).setZero();
    K(Ix::delta, c_u2) = 1.0;
    K.row(LagIx::v) = (-inv_tau_) * S.row(LagIx::v);
    K(LagIx::v, c_u1) += inv_tau_;
    K.row(LagIx::kappa).setZero();
    K.row(LagIx::mu).setZero();
  }

 private:
  double inv_l_;
  double inv_tau_;
  bool polynomial_trig_ = false;
};

/// The delivered wheel speed v at the sample instants, for the NMPC's v_0: the wheel-speed sensor
/// reads the interval's mean with noise (0.1 m/s on the paper's tractor), which as v_0 directly
/// would feed that noise into every plan. With the command c held over the interval from v, the
/// lag gives the end value and the mean
///   v+ = c + (v - c) a,   m = c + (v - c) tau (1 - a) / Ts,   a = exp(-Ts / tau),
/// and a reading y corrects the prediction by a fixed gain L: v+ += L (y - m). No allocation.
class WheelSpeedObserver {
 public:
  /// @param lag_s tau [s], > 0.  @param period_s Ts [s], > 0.  @param gain L [-], in (0, 1].
  WheelSpeedObserver(double lag_s, double period_s, double gain)
      : a_(std::exp(-period_s / lag_s)),
        mean_factor_(lag_s * (1.0 - std::exp(-period_s / lag_s)) / period_s),
        gain_(gain) {}

  /// The reading y of the interval just ended; returns v at its end. The first reading, or one
  /// after reset(), or one without a command before it, is taken as v.
  double update(double y_mps) {
    if (!have_v_ || !have_command_) {
      v_mps_ = y_mps;
      have_v_ = true;
    } else {
      const double c = command_mps_;
      const double predicted = c + (v_mps_ - c) * a_;
      const double mean = c + (v_mps_ - c) * mean_factor_;
      v_mps_ = predicted + gain_ * (y_mps - mean);
    }
    have_command_ = false;
    return v_mps_;
  }
  /// The wheel-speed command held over the coming interval.
  void commanded(double u1_mps) {
    command_mps_ = u1_mps;
    have_command_ = true;
  }
  void reset() { have_v_ = have_command_ = false; }

 private:
  double a_, mean_factor_, gain_;
  double v_mps_ = 0.0, command_mps_ = 0.0;
  bool have_v_ = false, have_command_ = false;
};

}  // namespace ft
