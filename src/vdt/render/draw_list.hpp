#pragma once
/// A generic list of things to draw: solids (box, cylinder, sphere) with world
/// poses, meshes in their own frames with world poses, triangles, auxiliary
/// line segments and an optional table plane. The renderer
/// knows nothing about robots or scenes; higher layers fill a DrawList each
/// frame. Lengths are in metres, poses in the world frame W (Z up, see
/// docs/notation.md).

#include <memory>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Geometry>

namespace vdt::render {

/// Colour with straight (non-premultiplied) alpha. Components in [0, 1],
/// sRGB-encoded like an ordinary colour picker value. alpha < 1 makes an item
/// translucent: it is drawn after the opaque items, without writing depth.
struct Rgba {
  float r = 1.0f;  ///< red [0, 1]
  float g = 1.0f;  ///< green [0, 1]
  float b = 1.0f;  ///< blue [0, 1]
  float a = 1.0f;  ///< opacity [0, 1]; 1 is opaque

  /// True when the colour is drawn in the translucent pass (a < 1).
  bool translucent() const { return a < 1.0f; }
};

/// The shape of a solid. Every shape is centred on its geometry frame G.
enum class Shape {
  kBox,       ///< box with full extents `size` along G's x, y, z
  kCylinder,  ///< cylinder along G's z: radius size.x() / 2, length size.z()
  kSphere,    ///< sphere of radius size.x() / 2
};

/// One solid primitive.
struct Solid {
  Shape shape = Shape::kBox;
  /// Pose of the geometry frame G (the shape's centre) in W [m].
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
  /// Full extents of the shape's bounding box in G [m]: a box's size; a
  /// cylinder's (2 r, 2 r, length); a sphere's (2 r, 2 r, 2 r).
  Eigen::Vector3d size = Eigen::Vector3d::Ones();
  Rgba color;
  /// Draws an outline around the solid's silhouette in
  /// RenderOptions::highlight_color (e.g. for a selection).
  bool highlight = false;
  /// Draws an outline around the silhouette in this colour when a > 0 (a
  /// state of the thing drawn; it wins over `highlight`'s colour). Every
  /// outline has RenderOptions::outline_edge as its inner band, so it reads
  /// against the solid's own colour whatever that is.
  Rgba outline{0.0f, 0.0f, 0.0f, 0.0f};

  /// True when the solid is outlined (highlight or an outline colour).
  bool outlined() const { return highlight || outline.a > 0.0f; }
};

/// One triangle of a triangle mesh (a CAD part), lit flat and always opaque
/// (drawn in the opaque pass, casting shadows; never outlined).
struct Triangle {
  Eigen::Vector3d p_WA = Eigen::Vector3d::Zero();  ///< first corner in W [m]
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();  ///< second corner in W [m]
  Eigen::Vector3d p_WC = Eigen::Vector3d::Zero();  ///< third corner in W [m]; A, B, C
                                                   ///< counter-clockwise seen from the front
  Rgba color;                                      ///< its alpha is ignored
};

/// A triangle mesh (a CAD part) in its own frame G, drawn whole at a pose:
/// lit flat and always opaque (drawn in the opaque pass, casting shadows;
/// never outlined). Its vertices and triangles are not copied: they belong
/// to `owner`, which the item keeps alive and which names the geometry, so a
/// viewer that keeps a copy of it (the renderer's GPU buffers, the page's
/// three.js geometry) takes it once and then only the pose.
struct MeshSolid {
  std::shared_ptr<const void> owner;             ///< holds the vertices and triangles
  std::span<const Eigen::Vector3d> vertices_G;   ///< vertex positions p_GV [m]
  std::span<const Eigen::Vector3i> triangles;    ///< vertex indices, counter-clockwise
                                                 ///< seen from the front
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();  ///< pose of G in W [m]
  Rgba color;                                              ///< its alpha is ignored

  /// True when `other` draws the same geometry (the same vertices and
  /// triangles of the same owner), whatever its pose and colour.
  bool same_geometry(const MeshSolid& other) const {
    return owner == other.owner && vertices_G.data() == other.vertices_G.data() &&
           vertices_G.size() == other.vertices_G.size() &&
           triangles.data() == other.triangles.data() && triangles.size() == other.triangles.size();
  }
};

/// A line segment for auxiliary drawings (axes, paths, rays). Lit by nothing,
/// depth-tested against the solids.
struct Line {
  Eigen::Vector3d p_WA = Eigen::Vector3d::Zero();  ///< first end point in W [m]
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();  ///< second end point in W [m]
  float width_px = 2.0f;                           ///< width on screen [pixels]
  Rgba color;
};

/// A table top at z = 0 of W, an axis-aligned rectangle with a subtle grid.
/// It receives shadows, casts none and is always opaque.
struct TablePlane {
  Eigen::Vector2d center_xy = Eigen::Vector2d::Zero();  ///< centre (x, y) in W [m]
  Eigen::Vector2d size_xy{1.6, 1.6};                    ///< extents along x, y [m]
  Rgba color{0.62f, 0.63f, 0.65f, 1.0f};                ///< table colour
  Rgba grid_color{0.52f, 0.53f, 0.55f, 1.0f};           ///< grid lines; a scales their strength
  double grid_spacing = 0.1;  ///< distance between grid lines [m]; <= 0 hides the grid
};

/// Everything to draw in one frame. Plain data: fill the vectors directly or
/// through the add_* helpers, which check their arguments.
struct DrawList {
  std::vector<Solid> solids;        ///< boxes, cylinders, spheres
  std::vector<MeshSolid> meshes;    ///< meshes at their poses (back faces culled)
  std::vector<Triangle> triangles;  ///< single triangles in W (back faces culled)
  std::vector<Line> lines;          ///< auxiliary line segments
  std::optional<TablePlane> table;  ///< the table plane, if any

  /// Adds a box of full extents `size` [m] centred on X_WG. Throws
  /// std::invalid_argument for a negative or non-finite size.
  Solid& add_box(const Eigen::Isometry3d& X_WG, const Eigen::Vector3d& size, Rgba color);
  /// Adds a cylinder of `radius` and `length` [m] along G's z axis, centred on
  /// X_WG. Throws std::invalid_argument for a negative or non-finite size.
  Solid& add_cylinder(const Eigen::Isometry3d& X_WG, double radius, double length, Rgba color);
  /// Adds a sphere of `radius` [m] centred on p_WG. Throws
  /// std::invalid_argument for a negative or non-finite radius.
  Solid& add_sphere(const Eigen::Vector3d& p_WG, double radius, Rgba color);
  /// Adds a triangle with corners p_WA, p_WB, p_WC [m], counter-clockwise
  /// seen from its front. Throws std::invalid_argument for a non-finite corner.
  Triangle& add_triangle(const Eigen::Vector3d& p_WA, const Eigen::Vector3d& p_WB,
                         const Eigen::Vector3d& p_WC, Rgba color);
  /// Adds the mesh of `vertices_G` and `triangles` (which `owner` holds, and
  /// which must stay unchanged while it lives) at X_WG. Throws
  /// std::invalid_argument for a null owner or a non-finite pose.
  MeshSolid& add_mesh(std::shared_ptr<const void> owner,
                      std::span<const Eigen::Vector3d> vertices_G,
                      std::span<const Eigen::Vector3i> triangles, const Eigen::Isometry3d& X_WG,
                      Rgba color);
  /// Adds a line segment from p_WA to p_WB [m], `width_px` pixels wide. Throws
  /// std::invalid_argument for a non-positive or non-finite width.
  Line& add_line(const Eigen::Vector3d& p_WA, const Eigen::Vector3d& p_WB, float width_px,
                 Rgba color);

  /// Removes every item, keeping the vectors' capacity (no allocation when the
  /// list is refilled each frame with the same number of items).
  void clear();

  /// Axis-aligned bounds in W [m] of the solids, meshes, triangles and lines (not the table);
  /// empty when there are none.
  Eigen::AlignedBox3d bounds() const;
};

}  // namespace vdt::render
