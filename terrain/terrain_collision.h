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

  /// Highest point of the collision shape over the W rectangle [x_lo, x_hi] x [y_lo, y_hi] [m],
  /// conservative: the maximum over whole blocks of the grid that hold the vertices of every cell
  /// the rectangle touches; -infinity where the rectangle misses the grid. A body whose lowest
  /// point is above it cannot touch the ground. A few dozen lookups, no allocation.
  double maxHeightOver(double x_lo, double y_lo, double x_hi, double y_hi) const;

 private:
  const Terrain& terrain_;
  EdgeHandling edges_;
  std::vector<float> heights_;
  int cols_ = 0, rows_ = 0;
  double spacing_m_ = 0.0;
  // Maximum height of each block of kBlock x kBlock grid cells (vertices on block edges count in
  // both blocks), for maxHeightOver().
  static constexpr int kBlock = 2;
  std::vector<float> block_max_;
  int block_cols_ = 0, block_rows_ = 0;
  std::unique_ptr<btHeightfieldTerrainShape> shape_;
  std::unique_ptr<btTriangleInfoMap> info_map_;
  std::unique_ptr<btCollisionObject> object_;
};

}  // namespace ft
