#include "render/terrain_mesh.h"

#include <algorithm>
#include <cmath>

namespace ft {

Eigen::Vector4f soilColour(SoilType t) {
  switch (t) {
    case SoilType::kDryGrass:
      return {0.47f, 0.55f, 0.18f, 0.0f};
    case SoilType::kWetGrass:
      return {0.16f, 0.40f, 0.11f, 0.45f};
    case SoilType::kMud:
      return {0.33f, 0.21f, 0.10f, 1.0f};
    case SoilType::kHard:
      return {0.50f, 0.50f, 0.48f, 0.0f};
  }
  return {1.0f, 0.0f, 1.0f, 0.0f};
}

namespace {

/// The field's extent: its south-west corner in the world and its size [m].
struct FieldExtent {
  double x0 = 0.0, y0 = 0.0, size_x = 0.0, size_y = 0.0;
  Eigen::Vector3d origin;  ///< the terrain's origin, subtracted from every vertex
};

/// The grid of (nx + 1) x (ny + 1) vertices of the field, its heights' range in m.
void addFieldVertices(const Terrain& terrain, const FieldExtent& e, int nx, int ny,
                      TerrainMesh& m) {
  const double dx = e.size_x / nx, dy = e.size_y / ny;
  m.cols = nx + 1;
  m.rows = ny + 1;
  m.vertices.resize(static_cast<std::size_t>(m.cols) * m.rows);
  float lo = 1e30f, hi = -1e30f;
  for (int j = 0; j < m.rows; ++j) {
    for (int i = 0; i < m.cols; ++i) {
      const double x = e.x0 + i * dx, y = e.y0 + j * dy;
      const TerrainSample s = terrain.sample(x, y);
      const Eigen::Vector3d n = s.normal();
      TerrainVertex& v = m.vertices[static_cast<std::size_t>(j) * m.cols + i];
      v = {{static_cast<float>(x - e.origin.x()), static_cast<float>(y - e.origin.y()),
            static_cast<float>(s.height_m - e.origin.z())},
           {static_cast<float>(n.x()), static_cast<float>(n.y()), static_cast<float>(n.z())},
           {0, 0, 0, 0}};
      lo = std::min(lo, v.p[2]);
      hi = std::max(hi, v.p[2]);
    }
  }
  m.min_height_m = lo;
  m.max_height_m = hi;
}

/// The tiles at full resolution, two triangles a cell, each with its bounding box.
void addFullTiles(int nx, int ny, int tile_cells, TerrainMesh& m) {
  m.indices.reserve(static_cast<std::size_t>(nx) * ny * 6 * 5 / 4 + 6);
  for (int tj = 0; tj < ny; tj += tile_cells) {
    for (int ti = 0; ti < nx; ti += tile_cells) {
      TerrainTile tile;
      tile.first_index = static_cast<std::uint32_t>(m.indices.size());
      for (int j = tj; j < std::min(ny, tj + tile_cells); ++j) {
        for (int i = ti; i < std::min(nx, ti + tile_cells); ++i) {
          const auto a = static_cast<std::uint32_t>(j * m.cols + i);
          const auto b = a + 1, c = a + static_cast<std::uint32_t>(m.cols), d = c + 1;
          for (std::uint32_t k : {a, b, d, a, d, c}) {
            m.indices.push_back(k);
            tile.box.extend(Eigen::Map<const Eigen::Vector3f>(m.vertices[k].p));
          }
        }
      }
      tile.index_count = static_cast<std::uint32_t>(m.indices.size()) - tile.first_index;
      m.tiles.push_back(tile);
    }
  }
}

/// Each tile's coarse level, after all full ones so that neighbouring full tiles stay
/// contiguous: cells of 2 x 2 grid cells.
void addCoarseLevels(int nx, int ny, int tile_cells, TerrainMesh& m) {
  std::size_t t = 0;
  for (int tj = 0; tj < ny; tj += tile_cells) {
    for (int ti = 0; ti < nx; ti += tile_cells, ++t) {
      TerrainTile& tile = m.tiles[t];
      tile.coarse_first_index = static_cast<std::uint32_t>(m.indices.size());
      const int i_end = std::min(nx, ti + tile_cells), j_end = std::min(ny, tj + tile_cells);
      for (int j = tj; j < j_end; j += 2) {
        for (int i = ti; i < i_end; i += 2) {
          const int i1 = std::min(i + 2, i_end), j1 = std::min(j + 2, j_end);
          const auto a = static_cast<std::uint32_t>(j * m.cols + i);
          const auto b = static_cast<std::uint32_t>(j * m.cols + i1);
          const auto c = static_cast<std::uint32_t>(j1 * m.cols + i);
          const auto d = static_cast<std::uint32_t>(j1 * m.cols + i1);
          for (std::uint32_t k : {a, b, d, a, d, c}) m.indices.push_back(k);
        }
      }
      tile.coarse_index_count =
          static_cast<std::uint32_t>(m.indices.size()) - tile.coarse_first_index;
    }
  }
}

/// A skirt: one large quad just below the lowest point, so that the world does not end at the
/// field's edge; it takes the colour of the soil texels at the edge (the texture clamps).
void addSkirt(const FieldExtent& e, TerrainMesh& m) {
  const float pad = 1000.0f, z = m.min_height_m - 0.02f;
  const float ex0 = static_cast<float>(e.x0 - e.origin.x()),
              ey0 = static_cast<float>(e.y0 - e.origin.y());
  const float ex1 = ex0 + static_cast<float>(e.size_x), ey1 = ey0 + static_cast<float>(e.size_y);
  const auto base = static_cast<std::uint32_t>(m.vertices.size());
  for (const auto& c :
       {Eigen::Vector2f(ex0 - pad, ey0 - pad), Eigen::Vector2f(ex1 + pad, ey0 - pad),
        Eigen::Vector2f(ex1 + pad, ey1 + pad), Eigen::Vector2f(ex0 - pad, ey1 + pad)}) {
    m.vertices.push_back({{c.x(), c.y(), z}, {0.0f, 0.0f, 1.0f}, {0, 0, 0, 0}});
  }
  TerrainTile skirt;
  skirt.first_index = static_cast<std::uint32_t>(m.indices.size());
  for (std::uint32_t k : {0u, 1u, 2u, 0u, 2u, 3u}) {
    m.indices.push_back(base + k);
    skirt.box.extend(Eigen::Map<const Eigen::Vector3f>(m.vertices[base + k].p));
  }
  skirt.index_count = 6;
  skirt.coarse_first_index = skirt.first_index;
  skirt.coarse_index_count = 6;
  m.tiles.push_back(skirt);
}

/// The soil map, one texel per soil cell, read back through the terrain's own query.
void addSoilMap(const Terrain& terrain, const FieldExtent& e, TerrainMesh& m) {
  const double cell_m = terrain.options().soil_cell_m;
  m.soil_cell_m = static_cast<float>(cell_m);
  m.soil_cols = std::max(1, static_cast<int>(std::ceil(e.size_x / cell_m)));
  m.soil_rows = std::max(1, static_cast<int>(std::ceil(e.size_y / cell_m)));
  m.soil_origin = Eigen::Vector2f(static_cast<float>(e.x0 - e.origin.x()),
                                  static_cast<float>(e.y0 - e.origin.y()));
  m.soil_rgba.resize(static_cast<std::size_t>(m.soil_cols) * m.soil_rows * 4);
  for (int j = 0; j < m.soil_rows; ++j) {
    for (int i = 0; i < m.soil_cols; ++i) {
      const Eigen::Vector4f c =
          soilColour(terrain.soilAt(e.x0 + (i + 0.5) * cell_m, e.y0 + (j + 0.5) * cell_m));
      std::uint8_t* t = &m.soil_rgba[(static_cast<std::size_t>(j) * m.soil_cols + i) * 4];
      for (int k = 0; k < 4; ++k) t[k] = static_cast<std::uint8_t>(std::lround(255.0f * c[k]));
    }
  }
}

/// The texture at every vertex of the field (the skirt samples it per pixel): bilinear between
/// texel centres, clamped at the edges, as GL_LINEAR with GL_CLAMP_TO_EDGE.
void sampleSoilAtVertices(TerrainMesh& m) {
  const std::size_t field_vertices = static_cast<std::size_t>(m.cols) * m.rows;
  for (std::size_t k = 0; k < field_vertices; ++k) {
    TerrainVertex& v = m.vertices[k];
    const float u = (v.p[0] - m.soil_origin.x()) / m.soil_cell_m - 0.5f;
    const float w = (v.p[1] - m.soil_origin.y()) / m.soil_cell_m - 0.5f;
    const int i0 = static_cast<int>(std::floor(u)), j0 = static_cast<int>(std::floor(w));
    const float fu = u - i0, fw = w - j0;
    auto texel = [&](int i, int j, int c) {
      i = std::clamp(i, 0, m.soil_cols - 1);
      j = std::clamp(j, 0, m.soil_rows - 1);
      return static_cast<float>(
          m.soil_rgba[(static_cast<std::size_t>(j) * m.soil_cols + i) * 4 + c]);
    };
    for (int c = 0; c < 4; ++c) {
      const float a = texel(i0, j0, c) + fu * (texel(i0 + 1, j0, c) - texel(i0, j0, c));
      const float b = texel(i0, j0 + 1, c) + fu * (texel(i0 + 1, j0 + 1, c) - texel(i0, j0 + 1, c));
      v.soil[c] =
          static_cast<std::uint8_t>(std::lround(std::clamp(a + fw * (b - a), 0.0f, 255.0f)));
    }
  }
}

}  // namespace

TerrainMesh buildTerrainMesh(const Terrain& terrain, int target_triangles, int tile_cells) {
  const TerrainOptions& o = terrain.options();
  FieldExtent e;
  e.x0 = terrain.x0_m();
  e.y0 = terrain.y0_m();
  e.size_x = (terrain.cols() - 1) * o.cell_m;
  e.size_y = (terrain.rows() - 1) * o.cell_m;
  e.origin = terrain.origin();
  TerrainMesh m;
  // Two triangles a cell: cells = target / 2 over the field's area, square cells, not finer than
  // the terrain's own grid.
  const double cells = std::max(4.0, 0.5 * target_triangles);
  m.step_m = std::max(o.cell_m, std::sqrt(e.size_x * e.size_y / cells));
  const int nx = std::max(1, static_cast<int>(std::round(e.size_x / m.step_m)));
  const int ny = std::max(1, static_cast<int>(std::round(e.size_y / m.step_m)));
  addFieldVertices(terrain, e, nx, ny, m);
  addFullTiles(nx, ny, tile_cells, m);
  addCoarseLevels(nx, ny, tile_cells, m);
  addSkirt(e, m);
  addSoilMap(terrain, e, m);
  sampleSoilAtVertices(m);
  return m;
}

}  // namespace ft
