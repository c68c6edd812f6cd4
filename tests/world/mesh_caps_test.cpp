// A mesh file's work is bounded before assimp reads it (issue 27, item 6):
// a face of 100k corners took 15 s to be refused, an OBJ of 8 M faces under
// the size cap peaked at 1.75 GB before the triangle cap refused it.

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "support/temp_dir.hpp"
#include "vdt/core/error.hpp"
#include "vdt/world/mesh.hpp"

namespace vdt {
namespace {

// The message of the InputError loading `path` throws, or "".
std::string load_error(const std::string& path) {
  try {
    load_triangle_mesh(path, 1.0, {"scene.json"}, "part");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(MeshCaps, AFaceOfTooManyCornersIsRefusedUnread) {
  const test::TempDir dir;
  const std::string path = dir.file("wide.obj");
  {
    std::ofstream out(path);
    for (int i = 0; i < 100000; ++i)
      out << "v " << i << " " << (i % 7) << " " << (i % 13) << "\n";
    out << "f";
    for (int i = 1; i <= 100000; ++i)
      out << " " << i;
    out << "\n";
  }
  const std::string e = load_error(path);
  EXPECT_NE(e.find("a face of more than 1024 corners"), std::string::npos) << e;
}

TEST(MeshCaps, TooManyFacesAreRefusedBeforeTheyAreRead) {
  const test::TempDir dir;
  const std::string path = dir.file("many.obj");
  {
    std::ofstream out(path);
    out << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n";
    // A quad makes two triangles: one over the cap in all.
    for (int i = 0; i < kMaxMeshTriangles / 2; ++i)
      out << "f 1 2 3 4\n";
    out << "f 1 2 4\n";
    // A face assimp refuses when it reads it (index 0): refused unread, the
    // count is what is reported (read, the file said "cannot be read").
    out << "f 0 0 0\n";
  }
  const std::string e = load_error(path);
  EXPECT_NE(e.find("more than " + std::to_string(kMaxMeshTriangles) + " triangles"),
            std::string::npos)
      << e;
}

TEST(MeshCaps, TooManyVerticesAreRefused) {
  const test::TempDir dir;
  const std::string path = dir.file("cloud.obj");
  {
    std::ofstream out(path);
    for (int i = 0; i <= 3 * kMaxMeshTriangles; ++i)
      out << "v 0 0 0\n";
  }
  EXPECT_NE(load_error(path).find("vertices"), std::string::npos);
}

// A closed OBJ tetrahedron still loads: the scan counts, it does not judge.
TEST(MeshCaps, ASmallObjStillLoads) {
  const test::TempDir dir;
  const std::string path = dir.file("tet.obj");
  std::ofstream(path) << "v 0 0 0\nv 10 0 0\nv 0 10 0\nv 0 0 10\n"
                         "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  const TriangleMesh m = load_triangle_mesh(path, 1.0, {"scene.json"}, "tet");
  EXPECT_EQ(m.triangles.size(), 4u);
}

}  // namespace
}  // namespace vdt
