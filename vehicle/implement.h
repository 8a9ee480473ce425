#pragma once
// The implement on the drawbar (docs/design.md, section 8): its draft, a force at the hitch against
// the direction of travel,
//   F_draft = draft_n draft_factor(soil) (1 + c_v v^2) / (1 + c_v v_ref^2) clamp(v / v_fade, -1,
//   1),
// along -x_B projected on the horizontal, v the hitch's speed along it (the speed dependence of
// ASABE D497's A + C S^2 form, faded in below v_fade so that it never pushes the tractor at
// rest). Frames: W (x east, y north, z up); chassis B (x forward, y left, z up). SI units.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "terrain/terrain.h"
#include "vehicle/tractor_params.h"

namespace ft {

class Implement {
 public:
  /// @param p_B_hitch the hitch point in B [m]
  Implement(const ImplementOptions& options, const Eigen::Vector3d& p_B_hitch);

  /// Adds the draft to the force [N] and to the torque [N m] about the chassis' centre of mass,
  /// for the chassis at p_W (its centre of mass) with rotation R_WB, velocity v_W [m/s] and
  /// angular velocity w_W [rad/s]; the soil under the hitch sets the draft factor.
  void addDraft(const Terrain& terrain, const Eigen::Vector3d& p_W, const Eigen::Matrix3d& R_WB,
                const Eigen::Vector3d& v_W, const Eigen::Vector3d& w_W, Eigen::Vector3d& force_n,
                Eigen::Vector3d& torque_nm) const;

 private:
  ImplementOptions options_;
  Eigen::Vector3d p_B_hitch_;
};

}  // namespace ft
