#pragma once
// An answer to "are these two robot components apart?" that does not use FCL:
// balls covering every triangle of a component's boxes and meshes give a lower
// bound on the distance between two components' surfaces. With neither box
// inside the other, a positive bound means the two are apart.

#include <algorithm>
#include <array>
#include <vector>

#include "vdt/robot/robot_model.hpp"
#include "vdt/world/collision.hpp"

namespace vdt::test {

/// A ball in the component frame L covering a piece of its surface.
struct SurfaceBall {
  Vector3d c_L = Vector3d::Zero();  ///< centre [m]
  double r = 0;                     ///< radius [m]
};

namespace internal {

// Splits the triangle (in L) at its longest edge's midpoint until each
// piece's ball (centroid, farthest corner) is at most max_r [m], appending
// the balls (a sliver becomes a row of pieces, not a grid).
inline void cover_triangle(const Vector3d& a, const Vector3d& b, const Vector3d& c, double max_r,
                           std::vector<SurfaceBall>& out) {
  const Vector3d m = (a + b + c) / 3.0;
  const double r = std::max({(a - m).norm(), (b - m).norm(), (c - m).norm()});
  if (r <= max_r) {
    out.push_back({m, r});
    return;
  }
  const double ab = (b - a).squaredNorm(), bc = (c - b).squaredNorm(), ca = (a - c).squaredNorm();
  if (ab >= bc && ab >= ca) {
    cover_triangle(a, 0.5 * (a + b), c, max_r, out);
    cover_triangle(0.5 * (a + b), b, c, max_r, out);
  } else if (bc >= ca) {
    cover_triangle(b, 0.5 * (b + c), a, max_r, out);
    cover_triangle(0.5 * (b + c), c, a, max_r, out);
  } else {
    cover_triangle(c, 0.5 * (c + a), b, max_r, out);
    cover_triangle(0.5 * (c + a), a, b, max_r, out);
  }
}

}  // namespace internal

/// Balls of radius at most `max_r` [m] covering the surfaces of the
/// component's box and mesh shapes (cylinders and spheres are not covered:
/// the caller checks there are none).
inline std::vector<SurfaceBall> surface_balls(const Component& component, double max_r) {
  std::vector<SurfaceBall> out;
  for (const Geometry& g : component.geometry) {
    std::vector<Vector3d> v;
    std::vector<Eigen::Vector3i> tris;
    if (g.shape == Geometry::Shape::Mesh) {
      const auto mesh = component_mesh(component, g);
      v = mesh->vertices_O;
      tris = mesh->triangles;
    } else if (g.shape == Geometry::Shape::Box) {
      for (int i = 0; i < 8; ++i)
        v.push_back(0.5 * Vector3d((i & 1) ? g.size.x() : -g.size.x(),
                                   (i & 2) ? g.size.y() : -g.size.y(),
                                   (i & 4) ? g.size.z() : -g.size.z()));
      const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                               {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
      for (const auto& q : quads) {
        tris.emplace_back(q[0], q[1], q[2]);
        tris.emplace_back(q[0], q[2], q[3]);
      }
    }
    for (const Eigen::Vector3i& t : tris)
      internal::cover_triangle(g.X_LG * v[t[0]], g.X_LG * v[t[1]], g.X_LG * v[t[2]], max_r, out);
  }
  return out;
}

/// A lower bound [m] on the distance between the surfaces covered by `a`
/// posed at X_WA and `b` posed at X_WB (negative when they may touch), or
/// `cap` when they lie at least `cap` apart.
inline double surface_distance_lower_bound(const std::vector<SurfaceBall>& a,
                                           const Isometry3d& X_WA,
                                           const std::vector<SurfaceBall>& b,
                                           const Isometry3d& X_WB, double cap) {
  // Each side's balls in W, and their centres' boxes.
  const auto in_world = [](const std::vector<SurfaceBall>& balls, const Isometry3d& X_WL,
                           AlignedBox3d& box, double& r_max) {
    std::vector<SurfaceBall> out(balls.size());
    for (size_t i = 0; i < balls.size(); ++i) {
      out[i] = {X_WL * balls[i].c_L, balls[i].r};
      box.extend(out[i].c_L);
      r_max = std::max(r_max, balls[i].r);
    }
    return out;
  };
  AlignedBox3d box_a, box_b;
  double r_a = 0, r_b = 0;
  const std::vector<SurfaceBall> aw = in_world(a, X_WA, box_a, r_a);
  const std::vector<SurfaceBall> bw = in_world(b, X_WB, box_b, r_b);
  // Only the balls that may come within `cap` of the other side.
  const auto near = [cap](const std::vector<SurfaceBall>& balls, const AlignedBox3d& other,
                          double r_other) {
    std::vector<SurfaceBall> out;
    for (const SurfaceBall& ball : balls)
      if (other.exteriorDistance(ball.c_L) - ball.r - r_other < cap)
        out.push_back(ball);
    return out;
  };
  const std::vector<SurfaceBall> an = near(aw, box_b, r_b);
  const std::vector<SurfaceBall> bn = near(bw, box_a, r_a);
  double best = cap;
  for (const SurfaceBall& p : an)
    for (const SurfaceBall& q : bn)
      best = std::min(best, (p.c_L - q.c_L).norm() - p.r - q.r);
  return best;
}

}  // namespace vdt::test
