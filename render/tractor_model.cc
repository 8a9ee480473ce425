#include "render/tractor_model.h"

#include <Eigen/Geometry>

#include <cmath>

namespace ft {
namespace {

using Vec3f = Eigen::Vector3f;

void addTriangle(std::vector<LitVertex>& out, const Vec3f& a, const Vec3f& b, const Vec3f& c,
                 const Vec3f& n, const Vec3f& colour) {
  for (const Vec3f* p : {&a, &b, &c}) {
    out.push_back(
        {{p->x(), p->y(), p->z()}, {n.x(), n.y(), n.z()}, {colour.x(), colour.y(), colour.z()}});
  }
}

void addQuad(std::vector<LitVertex>& out, const Vec3f& a, const Vec3f& b, const Vec3f& c,
             const Vec3f& d, const Vec3f& n, const Vec3f& colour) {
  addTriangle(out, a, b, c, n, colour);
  addTriangle(out, a, c, d, n, colour);
}

/// An axis-aligned box from corner lo to corner hi.
void addBox(std::vector<LitVertex>& out, const Vec3f& lo, const Vec3f& hi, const Vec3f& colour) {
  const float x0 = lo.x(), y0 = lo.y(), z0 = lo.z(), x1 = hi.x(), y1 = hi.y(), z1 = hi.z();
  addQuad(out, {x1, y0, z0}, {x1, y1, z0}, {x1, y1, z1}, {x1, y0, z1}, {1, 0, 0}, colour);
  addQuad(out, {x0, y1, z0}, {x0, y0, z0}, {x0, y0, z1}, {x0, y1, z1}, {-1, 0, 0}, colour);
  addQuad(out, {x1, y1, z0}, {x0, y1, z0}, {x0, y1, z1}, {x1, y1, z1}, {0, 1, 0}, colour);
  addQuad(out, {x0, y0, z0}, {x1, y0, z0}, {x1, y0, z1}, {x0, y0, z1}, {0, -1, 0}, colour);
  addQuad(out, {x0, y0, z1}, {x1, y0, z1}, {x1, y1, z1}, {x0, y1, z1}, {0, 0, 1}, colour);
  addQuad(out, {x0, y1, z0}, {x1, y1, z0}, {x1, y0, z0}, {x0, y0, z0}, {0, 0, -1}, colour);
}

/// A box mirrored to both sides of the x-z plane (lo.y, hi.y > 0 give the left one).
void addBoxPair(std::vector<LitVertex>& out, const Vec3f& lo, const Vec3f& hi,
                const Vec3f& colour) {
  addBox(out, lo, hi, colour);
  addBox(out, {lo.x(), -hi.y(), lo.z()}, {hi.x(), -lo.y(), hi.z()}, colour);
}

/// A tyre on its rim about the origin, axle along y: the tread alternates two shades every
/// segment so that the wheel's spin shows, and both sidewalls carry a rim disc.
std::vector<LitVertex> wheelMesh(double radius_m, double width_m) {
  constexpr int kSegments = 28;
  const Vec3f tread_a(0.05f, 0.05f, 0.05f), tread_b(0.16f, 0.16f, 0.15f);
  const Vec3f sidewall(0.08f, 0.08f, 0.08f), rim(0.86f, 0.72f, 0.12f);
  const float r = static_cast<float>(radius_m), w = static_cast<float>(0.5 * width_m);
  const float r_rim = 0.58f * r;
  std::vector<LitVertex> out;
  for (int i = 0; i < kSegments; ++i) {
    const float a0 = 2.0f * static_cast<float>(M_PI) * i / kSegments;
    const float a1 = 2.0f * static_cast<float>(M_PI) * (i + 1) / kSegments;
    const float am = 0.5f * (a0 + a1);
    // Angle a measured in the x-z plane from +x, so (cos a, sin a) is (x, z).
    const Vec3f d0(std::cos(a0), 0, std::sin(a0)), d1(std::cos(a1), 0, std::sin(a1));
    const Vec3f dm(std::cos(am), 0, std::sin(am));
    const Vec3f left(0, w, 0), right(0, -w, 0);
    addQuad(out, r * d0 + right, r * d1 + right, r * d1 + left, r * d0 + left, dm,
            i % 2 ? tread_a : tread_b);
    for (float side : {1.0f, -1.0f}) {
      const Vec3f off(0, side * w, 0), n(0, side, 0);
      addQuad(out, r_rim * d0 + off, r * d0 + off, r * d1 + off, r_rim * d1 + off, n, sidewall);
      addTriangle(out, off, r_rim * d0 + off, r_rim * d1 + off, n, rim);
    }
  }
  return out;
}

Eigen::Matrix3d bodyRotation(const TractorPose& p) {
  return (Eigen::AngleAxisd(p.yaw_rad, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(-p.pitch_rad, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(p.roll_rad, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

}  // namespace

TractorPose placeOnTerrain(const Terrain& terrain, const TractorGeometry& g, double x_m, double y_m,
                           double yaw_rad, double steer_rad, double travel_m) {
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  auto ground = [&](double bx, double by) {
    return terrain.height(x_m + c * bx - s * by, y_m + s * bx + c * by);
  };
  const double h_rl = ground(0.0, 0.5 * g.rear_track_m);
  const double h_rr = ground(0.0, -0.5 * g.rear_track_m);
  const double h_front = 0.5 * (ground(g.wheelbase_m, 0.5 * g.front_track_m) +
                                ground(g.wheelbase_m, -0.5 * g.front_track_m));
  const double h_rear = 0.5 * (h_rl + h_rr);
  TractorPose p;
  p.p_W_axle = Eigen::Vector3d(x_m, y_m, h_rear + g.rear_radius_m);
  p.yaw_rad = yaw_rad;
  p.roll_rad = std::atan2(h_rl - h_rr, g.rear_track_m);
  p.pitch_rad = std::atan2(h_front - h_rear, g.wheelbase_m);
  p.steer_rad = steer_rad;
  p.travel_m = travel_m;
  return p;
}

std::array<double, 2> ackermannAngles(const TractorGeometry& g, double steer_rad) {
  const double l = g.wheelbase_m, t = std::tan(steer_rad), h = 0.5 * g.front_track_m;
  return {std::atan2(l * t, l - h * t), std::atan2(l * t, l + h * t)};
}

TractorModel::TractorModel(const TractorGeometry& g) : g_(g) {
  const Vec3f red = chassisColour(), dark(0.13f, 0.13f, 0.14f), black(0.04f, 0.04f, 0.04f);
  const Vec3f orange(0.92f, 0.52f, 0.04f), white(0.92f, 0.92f, 0.90f);
  const float rr = static_cast<float>(g.rear_radius_m);
  const float l = static_cast<float>(g.wheelbase_m);
  const float tr = static_cast<float>(0.5 * g.rear_track_m);
  // Chassis: frame rails, bonnet with grille and exhaust, dashboard and steering wheel.
  addBox(body_, {-0.15f, -0.22f, -0.15f}, {l + 0.25f, 0.22f, 0.12f}, dark);
  addBox(body_, {0.45f, -0.30f, 0.05f}, {l + 0.35f, 0.30f, 0.55f}, red);
  addBox(body_, {l + 0.35f, -0.26f, 0.08f}, {l + 0.38f, 0.26f, 0.50f}, dark);
  addBox(body_, {l - 0.2f, 0.18f, 0.55f}, {l - 0.15f, 0.23f, 0.95f}, black);
  addBox(body_, {0.22f, -0.26f, 0.05f}, {0.45f, 0.26f, 0.66f}, red);
  addBox(body_, {0.16f, -0.03f, 0.60f}, {0.22f, 0.03f, 0.74f}, black);
  addBox(body_, {0.10f, -0.16f, 0.74f}, {0.24f, 0.16f, 0.77f}, black);
  // Operator platform, seat, fenders over the rear wheels.
  addBox(body_, {-0.45f, -0.40f, 0.10f}, {0.25f, 0.40f, 0.16f}, dark);
  addBox(body_, {-0.36f, -0.21f, 0.32f}, {-0.04f, 0.21f, 0.44f}, black);
  addBox(body_, {-0.42f, -0.21f, 0.44f}, {-0.34f, 0.21f, 0.76f}, black);
  addBoxPair(body_, {-0.42f, tr - 0.18f, rr + 0.05f}, {0.42f, tr + 0.18f, rr + 0.11f}, red);
  addBoxPair(body_, {-0.42f, tr - 0.20f, 0.10f}, {0.42f, tr - 0.16f, rr + 0.11f}, red);
  // Roll bar behind the seat and the GPS antenna on it.
  const float bar_x = -0.50f, bar_top = 1.45f;
  addBoxPair(body_, {bar_x, tr - 0.16f, 0.10f}, {bar_x + 0.06f, tr - 0.10f, bar_top}, dark);
  addBox(body_, {bar_x, -(tr - 0.10f), bar_top - 0.06f}, {bar_x + 0.06f, tr - 0.10f, bar_top},
         dark);
  const float ax = static_cast<float>(-g.antenna_offset_m);
  const float az = static_cast<float>(g.antenna_height_m - g.rear_radius_m);
  addBox(body_, {std::min(ax, bar_x) - 0.02f, -0.02f, bar_top - 0.04f},
         {std::max(ax, bar_x + 0.06f) + 0.02f, 0.02f, bar_top}, dark);
  addBox(body_, {ax - 0.02f, -0.02f, bar_top}, {ax + 0.02f, 0.02f, az - 0.03f}, dark);
  addBox(body_, {ax - 0.09f, -0.09f, az - 0.03f}, {ax + 0.09f, 0.09f, az + 0.03f}, white);
  // Mounted implement: lower links, toolbar, tines down to the soil.
  const float ix = static_cast<float>(-g.implement_offset_m);
  const float iw = static_cast<float>(0.5 * g.implement_width_m);
  addBoxPair(body_, {ix + 0.10f, 0.20f, -0.10f}, {-0.30f, 0.26f, -0.04f}, orange);
  addBox(body_, {ix + 0.10f, -0.04f, 0.02f}, {-0.30f, 0.04f, 0.08f}, orange);
  addBox(body_, {ix - 0.08f, -iw, -0.14f}, {ix + 0.10f, iw, 0.04f}, orange);
  for (float y = -iw + 0.15f; y <= iw - 0.14f; y += 0.3f) {
    addBox(body_, {ix - 0.03f, y - 0.025f, -rr + 0.02f}, {ix + 0.04f, y + 0.025f, -0.14f}, dark);
  }
  front_wheel_ = wheelMesh(g.front_radius_m, g.front_width_m);
  rear_wheel_ = wheelMesh(g.rear_radius_m, g.rear_width_m);
}

std::array<Eigen::Matrix4f, kTractorParts> TractorModel::partTransforms(
    const TractorPose& pose, const Eigen::Vector3d& origin_W) const {
  Eigen::Matrix4d body = Eigen::Matrix4d::Identity();
  body.topLeftCorner<3, 3>() = bodyRotation(pose);
  body.topRightCorner<3, 1>() = pose.p_W_axle - origin_W;
  const std::array<double, 2> steer = ackermannAngles(g_, pose.steer_rad);
  const double dz_front = g_.front_radius_m - g_.rear_radius_m;
  const Eigen::Vector3d centre_B[4] = {{g_.wheelbase_m, 0.5 * g_.front_track_m, dz_front},
                                       {g_.wheelbase_m, -0.5 * g_.front_track_m, dz_front},
                                       {0.0, 0.5 * g_.rear_track_m, 0.0},
                                       {0.0, -0.5 * g_.rear_track_m, 0.0}};
  std::array<Eigen::Matrix4f, kTractorParts> out;
  out[kBody] = body.cast<float>();
  for (int w = 0; w < 4; ++w) {
    const bool front = w < 2;
    const double radius = front ? g_.front_radius_m : g_.rear_radius_m;
    Eigen::Matrix4d local = Eigen::Matrix4d::Identity();
    local.topLeftCorner<3, 3>() =
        (Eigen::AngleAxisd(front ? steer[w] : 0.0, Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(pose.travel_m / radius, Eigen::Vector3d::UnitY()))
            .toRotationMatrix();
    local.topRightCorner<3, 1>() = centre_B[w];
    out[kWheelFL + w] = (body * local).cast<float>();
  }
  return out;
}

Eigen::Vector3d TractorModel::antenna_W(const TractorPose& pose) const {
  return pose.p_W_axle +
         bodyRotation(pose) *
             Eigen::Vector3d(-g_.antenna_offset_m, 0.0, g_.antenna_height_m - g_.rear_radius_m);
}

}  // namespace ft
