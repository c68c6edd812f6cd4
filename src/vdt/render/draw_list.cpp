#include "vdt/render/draw_list.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace vdt::render {
namespace {

// Throws when a length is negative or not finite; `what` names the argument.
void check_length(double value, const char* what) {
  if (!std::isfinite(value) || value < 0.0) {
    std::ostringstream message;
    message << "DrawList: " << what << " must be finite and >= 0 [m], got " << value;
    throw std::invalid_argument(message.str());
  }
}

}  // namespace

Solid& DrawList::add_box(const Eigen::Isometry3d& X_WG, const Eigen::Vector3d& size, Rgba color) {
  check_length(size.x(), "box size x");
  check_length(size.y(), "box size y");
  check_length(size.z(), "box size z");
  return solids.emplace_back(Solid{Shape::kBox, X_WG, size, color, false});
}

Solid& DrawList::add_cylinder(const Eigen::Isometry3d& X_WG, double radius, double length,
                              Rgba color) {
  check_length(radius, "cylinder radius");
  check_length(length, "cylinder length");
  const Eigen::Vector3d size(2.0 * radius, 2.0 * radius, length);
  return solids.emplace_back(Solid{Shape::kCylinder, X_WG, size, color, false});
}

Solid& DrawList::add_sphere(const Eigen::Vector3d& p_WG, double radius, Rgba color) {
  check_length(radius, "sphere radius");
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
  X_WG.translation() = p_WG;
  return solids.emplace_back(
      Solid{Shape::kSphere, X_WG, Eigen::Vector3d::Constant(2.0 * radius), color, false});
}

Triangle& DrawList::add_triangle(const Eigen::Vector3d& p_WA, const Eigen::Vector3d& p_WB,
                                 const Eigen::Vector3d& p_WC, Rgba color) {
  if (!p_WA.allFinite() || !p_WB.allFinite() || !p_WC.allFinite())
    throw std::invalid_argument("DrawList: triangle corners must be finite");
  return triangles.emplace_back(Triangle{p_WA, p_WB, p_WC, color});
}

MeshSolid& DrawList::add_mesh(std::shared_ptr<const void> owner,
                              std::span<const Eigen::Vector3d> vertices_G,
                              std::span<const Eigen::Vector3i> triangles,
                              const Eigen::Isometry3d& X_WG, Rgba color) {
  if (!owner)
    throw std::invalid_argument("DrawList: a mesh needs the owner of its vertices");
  if (!X_WG.matrix().allFinite())
    throw std::invalid_argument("DrawList: a mesh's pose must be finite");
  return meshes.emplace_back(MeshSolid{std::move(owner), vertices_G, triangles, X_WG, color});
}

Line& DrawList::add_line(const Eigen::Vector3d& p_WA, const Eigen::Vector3d& p_WB, float width_px,
                         Rgba color) {
  if (!std::isfinite(width_px) || width_px <= 0.0f) {
    throw std::invalid_argument("DrawList: line width must be finite and > 0 [px], got " +
                                std::to_string(width_px));
  }
  return lines.emplace_back(Line{p_WA, p_WB, width_px, color});
}

void DrawList::clear() {
  solids.clear();
  meshes.clear();
  triangles.clear();
  lines.clear();
  table.reset();
}

Eigen::AlignedBox3d DrawList::bounds() const {
  Eigen::AlignedBox3d box_W;  // starts empty
  // Each solid: the 8 corners of its local bounding box, moved into W.
  for (const Solid& solid : solids) {
    const Eigen::Vector3d half = 0.5 * solid.size;
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3d p_GQ((corner & 1) ? half.x() : -half.x(),
                                 (corner & 2) ? half.y() : -half.y(),
                                 (corner & 4) ? half.z() : -half.z());
      box_W.extend(solid.X_WG * p_GQ);
    }
  }
  // Each mesh: its vertices, moved into W.
  for (const MeshSolid& mesh : meshes)
    for (const Eigen::Vector3d& p_GV : mesh.vertices_G)
      box_W.extend(mesh.X_WG * p_GV);
  // Each triangle: its corners.
  for (const Triangle& triangle : triangles) {
    box_W.extend(triangle.p_WA);
    box_W.extend(triangle.p_WB);
    box_W.extend(triangle.p_WC);
  }
  // Each line: its two end points.
  for (const Line& line : lines) {
    box_W.extend(line.p_WA);
    box_W.extend(line.p_WB);
  }
  return box_W;
}

}  // namespace vdt::render
