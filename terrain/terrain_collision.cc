#include "terrain/terrain_collision.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace ft {
namespace {

// Marks the ground's collision object, so the hook knows which side of a contact it is.
constexpr int kGroundUserIndex = 0x7e11a;

const TerrainCollision* groundOf(const btCollisionObjectWrapper* w) {
  const btCollisionObject* o = w->getCollisionObject();
  if (o->getUserIndex() != kGroundUserIndex) return nullptr;
  return static_cast<const TerrainCollision*>(o->getUserPointer());
}

// Bullet's contact-added hook is one global function pointer; every TerrainCollision installs the
// same function (the ground is found through the objects' user pointers), so installing it again
// is harmless.
bool correctEdgeContact(btManifoldPoint& cp, const btCollisionObjectWrapper* w0, int part0,
                        int index0, const btCollisionObjectWrapper* w1, int part1, int index1) {
  const TerrainCollision* g0 = groundOf(w0);
  const TerrainCollision* g1 = groundOf(w1);
  const TerrainCollision* g = g0 ? g0 : g1;
  if (!g) return true;
  if (g->edges() == EdgeHandling::kTriangleInfo) {
    // btAdjustInternalEdgeContacts returns at once unless its first object is the triangle.
    btAdjustInternalEdgeContacts(cp, w1, w0, part1, index1);
    btAdjustInternalEdgeContacts(cp, w0, w1, part0, index0);
    return true;
  }
  // m_normalWorldOnB points from B towards A; the ground's normal points up, out of the ground.
  const btVector3 p = g1 ? cp.getPositionWorldOnB() : cp.getPositionWorldOnA();
  const Eigen::Vector3d o = g->terrain().origin();
  const Eigen::Vector3d n = g->terrain().sample(p.x() + o.x(), p.y() + o.y()).normal();
  const btVector3 up(static_cast<btScalar>(n.x()), static_cast<btScalar>(n.y()),
                     static_cast<btScalar>(n.z()));
  cp.m_normalWorldOnB = g1 ? up : -up;
  return true;
}

}  // namespace

TerrainCollision::TerrainCollision(const Terrain& terrain, const TerrainCollisionOptions& options)
    : terrain_(terrain), edges_(options.edges) {
  if (options.stride < 1) {
    throw std::invalid_argument("terrain collision stride: expected >= 1, found " +
                                std::to_string(options.stride));
  }
  const int s = options.stride;
  cols_ = (terrain.cols() - 1) / s + 1;
  rows_ = (terrain.rows() - 1) / s + 1;
  spacing_m_ = terrain.options().cell_m * s;
  heights_.resize(static_cast<std::size_t>(cols_) * rows_);
  const HeightGrid& fine = terrain.heights();
  float lo = 1e30f, hi = -1e30f;
  for (int j = 0; j < rows_; ++j) {
    for (int i = 0; i < cols_; ++i) {
      const float h = fine[static_cast<std::size_t>(j * s) * terrain.cols() + i * s];
      heights_[static_cast<std::size_t>(j) * cols_ + i] = h;
      lo = std::min(lo, h);
      hi = std::max(hi, h);
    }
  }
  block_cols_ = std::max(1, (cols_ - 1 + kBlock - 1) / kBlock);
  block_rows_ = std::max(1, (rows_ - 1 + kBlock - 1) / kBlock);
  block_max_.assign(static_cast<std::size_t>(block_cols_) * block_rows_,
                    -std::numeric_limits<double>::infinity());
  for (int j = 0; j < rows_; ++j) {
    for (int i = 0; i < cols_; ++i) {
      const double h =
          static_cast<double>(heights_[static_cast<std::size_t>(j) * cols_ + i]) -
          planeHeight(terrain.x0_m() + i * spacing_m_, terrain.y0_m() + j * spacing_m_);
      // A vertex on a block edge belongs to the blocks on both sides of it.
      for (int bj = std::max(0, (j - 1) / kBlock); bj <= std::min(block_rows_ - 1, j / kBlock);
           ++bj) {
        for (int bi = std::max(0, (i - 1) / kBlock); bi <= std::min(block_cols_ - 1, i / kBlock);
             ++bi) {
          double& m = block_max_[static_cast<std::size_t>(bj) * block_cols_ + bi];
          m = std::max(m, h);
        }
      }
    }
  }
  if (hi - lo < 1e-3f) {  // a flat field: give the AABB some height
    lo -= 0.5e-3f;
    hi += 0.5e-3f;
  }
  shape_ =
      std::make_unique<btHeightfieldTerrainShape>(cols_, rows_, heights_.data(), lo, hi, 2, false);
  shape_->setLocalScaling(
      btVector3(static_cast<btScalar>(spacing_m_), static_cast<btScalar>(spacing_m_), 1.0f));
  if (options.edges == EdgeHandling::kTriangleInfo) {
    info_map_ = std::make_unique<btTriangleInfoMap>();
    btGenerateInternalEdgeInfo(shape_.get(), info_map_.get());
    shape_->setTriangleInfoMap(info_map_.get());
  }
  // The shape's local origin is the centre of its AABB: the middle of the (strided) grid in x, y,
  // and the middle of [lo, hi] in z.
  const Eigen::Vector3d o = terrain.origin();
  const double cx = terrain.x0_m() + 0.5 * (cols_ - 1) * spacing_m_ - o.x();
  const double cy = terrain.y0_m() + 0.5 * (rows_ - 1) * spacing_m_ - o.y();
  const double cz = 0.5 * (static_cast<double>(lo) + static_cast<double>(hi));
  btTransform t;
  t.setIdentity();
  t.setOrigin(
      btVector3(static_cast<btScalar>(cx), static_cast<btScalar>(cy), static_cast<btScalar>(cz)));
  object_ = std::make_unique<btCollisionObject>();
  object_->setCollisionShape(shape_.get());
  object_->setWorldTransform(t);
  object_->setFriction(static_cast<btScalar>(options.friction));
  object_->setUserIndex(kGroundUserIndex);
  object_->setUserPointer(this);
  if (options.edges != EdgeHandling::kNone) {
    object_->setCollisionFlags(object_->getCollisionFlags() |
                               btCollisionObject::CF_CUSTOM_MATERIAL_CALLBACK);
    gContactAddedCallback = correctEdgeContact;
  }
}

TerrainCollision::~TerrainCollision() = default;

double TerrainCollision::maxHeightAbovePlaneOver(double x_lo, double y_lo, double x_hi,
                                                 double y_hi) const {
  const double inv = 1.0 / spacing_m_;
  // The vertices of the grid cells the rectangle touches: the shape over the rectangle is made of
  // these cells' triangles, so it lies below their highest vertex.
  const double fi0 = std::floor((x_lo - terrain_.x0_m()) * inv);
  const double fi1 = std::ceil((x_hi - terrain_.x0_m()) * inv);
  const double fj0 = std::floor((y_lo - terrain_.y0_m()) * inv);
  const double fj1 = std::ceil((y_hi - terrain_.y0_m()) * inv);
  const double last_i = cols_ - 1, last_j = rows_ - 1;
  if (!(fi1 >= 0.0 && fj1 >= 0.0 && fi0 <= last_i && fj0 <= last_j)) {
    return -std::numeric_limits<double>::infinity();  // off the grid, or a NaN position
  }
  const int i0 = static_cast<int>(std::max(fi0, 0.0)), i1 = static_cast<int>(std::min(fi1, last_i));
  const int j0 = static_cast<int>(std::max(fj0, 0.0)), j1 = static_cast<int>(std::min(fj1, last_j));
  const int bi0 = std::min(i0 / kBlock, block_cols_ - 1),
            bi1 = std::min(i1 / kBlock, block_cols_ - 1);
  const int bj0 = std::min(j0 / kBlock, block_rows_ - 1),
            bj1 = std::min(j1 / kBlock, block_rows_ - 1);
  double m = -std::numeric_limits<double>::infinity();
  for (int bj = bj0; bj <= bj1; ++bj) {
    for (int bi = bi0; bi <= bi1; ++bi) {
      m = std::max(m, block_max_[static_cast<std::size_t>(bj) * block_cols_ + bi]);
    }
  }
  return m;
}

}  // namespace ft
