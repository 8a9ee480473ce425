#pragma once
// The field as the video draws it (docs/design.md, section 12): the height field resampled on a
// coarser grid of about 100k triangles (the physics grid of 0.1 m would be ~1.2M for the paper
// field), cut into square tiles so that the renderer draws only those inside the view frustum.
// Heights and normals come from the terrain's own bilinear query, so the drawn ground is the
// simulated one. The soil map becomes a small RGBA texture (colour, and wetness in alpha for the
// sheen of mud and wet grass), and the same texture sampled at every vertex: the field is shaded
// per vertex from it (on llvmpipe the texture fetch per pixel costs a quarter of a frame; the
// mesh's 0.35 m cells are finer than the 0.5 m soil cells, so patch edges are as sharp as with
// bilinear filtering), the skirt beyond the field per pixel from the texture.
// Positions are relative to the terrain's origin() (the field's centre), in float.

#include <Eigen/Geometry>

#include <cstdint>
#include <vector>

#include "terrain/terrain.h"

namespace ft {

/// A terrain vertex: position relative to the origin, unit normal, and the soil texture sampled
/// (bilinearly, as GL_LINEAR would) at the vertex: RGB and wetness, 0-255.
struct TerrainVertex {
  float p[3];
  float n[3];
  std::uint8_t soil[4];
};

/// A tile: two contiguous ranges of the index buffer, all of its cells and a coarse level with
/// every other vertex (a quarter of the triangles, for tiles far from the camera), and its
/// bounding box. The levels share their edge vertices every other one; the cracks this leaves
/// where levels meet are at most the bump height across 2 cells, and the skirt under the field
/// fills them with ground colour.
struct TerrainTile {
  std::uint32_t first_index = 0;
  std::uint32_t index_count = 0;
  std::uint32_t coarse_first_index = 0;
  std::uint32_t coarse_index_count = 0;
  Eigen::AlignedBox3f box;
};

struct TerrainMesh {
  std::vector<TerrainVertex> vertices;
  std::vector<std::uint32_t> indices;  ///< triangles: every tile's full level, then the coarse
  std::vector<TerrainTile> tiles;      ///< the grid's tiles, then the skirt (2 triangles)
  int cols = 0, rows = 0;              ///< vertex grid size
  double step_m = 0.0;                 ///< grid spacing of the drawn mesh
  // The soil texture: soil_cols x soil_rows RGBA texels, row 0 at the south edge.
  std::vector<std::uint8_t> soil_rgba;
  int soil_cols = 0, soil_rows = 0;
  Eigen::Vector2f soil_origin = Eigen::Vector2f::Zero();  ///< texel (0,0)'s corner, rel. origin
  float soil_cell_m = 0.5f;
  float min_height_m = 0.0f, max_height_m = 0.0f;

  /// Triangles of the field at full resolution (the coarse levels and the skirt not counted).
  std::size_t triangleCount() const {
    std::size_t n = 0;
    for (std::size_t i = 0; i + 1 < tiles.size(); ++i) n += tiles[i].index_count / 3;
    return n;
  }
};

/// RGB colour of a soil as drawn, and its wetness in [0, 1].
Eigen::Vector4f soilColour(SoilType t);

/// Resamples `terrain` on a grid of about `target_triangles` triangles (at least 2 per cell of a
/// 2x2 grid), tiles of `tile_cells` x `tile_cells` cells.
TerrainMesh buildTerrainMesh(const Terrain& terrain, int target_triangles = 100000,
                             int tile_cells = 32);

}  // namespace ft
