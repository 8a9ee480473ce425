#include "vehicle/implement.h"

#include <algorithm>

namespace ft {

Implement::Implement(const ImplementOptions& options, const Eigen::Vector3d& p_B_hitch)
    : options_(options), p_B_hitch_(p_B_hitch) {}

void Implement::addDraft(const Terrain& terrain, const Eigen::Vector3d& p_W,
                         const Eigen::Matrix3d& R_WB, const Eigen::Vector3d& v_W,
                         const Eigen::Vector3d& w_W, Eigen::Vector3d& force_n,
                         Eigen::Vector3d& torque_nm) const {
  const ImplementOptions& im = options_;
  if (!im.enabled || !(im.draft_n > 0.0)) return;
  const Eigen::Vector3d e_x = R_WB.col(0);
  const Eigen::Vector3d hitch = p_W + R_WB * p_B_hitch_;
  Eigen::Vector3d dir(e_x.x(), e_x.y(), 0.0);
  const double dn = dir.norm();
  if (!(dn > 1e-6)) return;  // x_B vertical: no direction of travel
  dir /= dn;
  const double v = (v_W + w_W.cross(hitch - p_W)).dot(dir);
  const double factor = terrain.soilParams(terrain.soilAt(hitch.x(), hitch.y())).draft_factor;
  const double mag = im.draft_n * factor * (1.0 + im.speed_coeff_s2pm2 * v * v) /
                     (1.0 + im.speed_coeff_s2pm2 * im.reference_speed_mps * im.reference_speed_mps);
  const Eigen::Vector3d f = -mag * std::clamp(v / im.fade_speed_mps, -1.0, 1.0) * dir;
  force_n += f;
  torque_nm += (hitch - p_W).cross(f);
}

}  // namespace ft
