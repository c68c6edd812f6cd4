#pragma once
/// Reading a scene object's triangle mesh (STL or OBJ, through assimp) and
/// checking that it bounds a solid: not empty, closed and consistently
/// oriented (every edge in exactly two triangles, once in each direction),
/// without degenerate triangles, and within the size limits below.

#include <cstdint>
#include <string>

#include "vdt/core/error.hpp"
#include "vdt/world/scene.hpp"

namespace vdt {

/// Most triangles a mesh may have: 200 000, forty times the 5 000 of the
/// benchmark's parts, so a verification stays interactive.
inline constexpr int kMaxMeshTriangles = 200000;
/// Largest mesh file read [bytes]: 64 MiB (a binary STL of 200 000 triangles
/// is 10 MB; an ASCII one about five times that).
inline constexpr std::uintmax_t kMaxMeshFileBytes = 64u << 20;

/// Reads the mesh at `path` (its coordinates in mm, multiplied by `scale`)
/// into the object frame O [m]. Vertices at the same position are merged;
/// a mesh whose triangles face inwards (negative volume) is turned outside
/// out. Throws InputError at `where` naming `object_name` and the file when
/// the file is missing, too large, not STL or OBJ, unreadable, empty,
/// not closed or not manifold, or has too many triangles.
TriangleMesh load_triangle_mesh(const std::string& path, double scale, const InputLocation& where,
                                const std::string& object_name);

/// Checks a mesh (vertex indices, closedness, orientation, degenerate
/// triangles), computes its volume and turns it outside out when it faces
/// inwards. Throws InputError at `where` with `what` ("object \"a\" mesh
/// file \"f\"") in the message.
void check_triangle_mesh(TriangleMesh& mesh, const InputLocation& where, const std::string& what);

}  // namespace vdt
