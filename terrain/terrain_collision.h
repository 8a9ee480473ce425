#pragma once
// The field as a Bullet collision object for the chassis (docs/design.md, section 8): a
// btHeightfieldTerrainShape over the terrain's heights (optionally every stride-th grid point,
// since the chassis only meets the ground when something goes wrong), placed so that the shape's
// local origin — the centre of its AABB, half-way up its height range — lands where the grid's
// centre is in the Bullet frame L = W - terrain.origin(); internal-edge contacts are corrected with
// a triangle info map, so a body sliding over the grid does not catch on triangle edges. The tires
// never touch this shape: they query the Terrain directly.

#include <cstdint>
#include <memory>
#include <vector>

#include "terrain/bullet.h"
#include "terrain/terrain.h"

namespace ft {

enum class EdgeHandling : std::uint8_t {
  kNone,          ///< Bullet's raw triangle contacts
  kSmoothNormal,  ///< contact normal = the terrain's bilinear normal at the contact (default)
  kTriangleInfo,  ///< Bullet's triangle info map (slow to build)
};

struct TerrainCollisionOptions {
  int stride = 4;  ///< use every stride-th grid point [-], >= 1
  EdgeHandling edges = EdgeHandling::kSmoothNormal;
  double friction = 0.6;  ///< Bullet friction of the ground for chassis contacts [-]
};

class TerrainCollision {
 public:
  /// The terrain must outlive this object.
  TerrainCollision(const Terrain& terrain, const TerrainCollisionOptions& options);
  ~TerrainCollision();
  TerrainCollision(const TerrainCollision&) = delete;
  TerrainCollision& operator=(const TerrainCollision&) = delete;

  btCollisionObject* object() { return object_.get(); }
  const Terrain& terrain() const { return terrain_; }
  const btHeightfieldTerrainShape& shape() const { return *shape_; }
  int cols() const { return cols_; }
  int rows() const { return rows_; }
  double spacing_m() const { return spacing_m_; }
  EdgeHandling edges() const { return edges_; }

  /// The field's uniform slope as a plane through grid vertex (0, 0): the height
  /// slope (x - x0) + side_slope (y - y0) [m] at W (x, y); 0 on a level field.
  double planeHeight(double x, double y) const {
    const TerrainOptions& o = terrain_.options();
    return o.slope * (x - terrain_.x0_m()) + o.side_slope * (y - terrain_.y0_m());
  }
  /// Highest point of the collision shape above planeHeight() over the W rectangle
  /// [x_lo, x_hi] x [y_lo, y_hi] [m], conservative: the maximum over whole blocks of the grid
  /// that hold the vertices of every cell the rectangle touches; -infinity where the rectangle
  /// misses the grid. Height above a plane is linear on a body as on each of the shape's
  /// triangles, so a body whose every corner lies higher above the plane than this cannot touch
  /// the ground, on a slope as on the level. A few dozen lookups, no allocation.
  double maxHeightAbovePlaneOver(double x_lo, double y_lo, double x_hi, double y_hi) const;

 private:
  const Terrain& terrain_;
  EdgeHandling edges_;
  std::vector<float> heights_;
  int cols_ = 0, rows_ = 0;
  double spacing_m_ = 0.0;
  // Maximum height above the plane of each block of kBlock x kBlock grid cells (vertices on
  // block edges count in both blocks), for maxHeightAbovePlaneOver().
  static constexpr int kBlock = 2;
  std::vector<double> block_max_;
  int block_cols_ = 0, block_rows_ = 0;
  std::unique_ptr<btHeightfieldTerrainShape> shape_;
  std::unique_ptr<btTriangleInfoMap> info_map_;
  std::unique_ptr<btCollisionObject> object_;
};

}  // namespace ft
