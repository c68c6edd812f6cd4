#include "vdt/render/draw_list.hpp"

#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "vdt/core/pose.hpp"
#include "vdt/core/units.hpp"

namespace vdt::render {
namespace {

const Rgba kRed{0.8f, 0.1f, 0.1f, 1.0f};

TEST(DrawList, HelpersStoreFullExtents) {
  DrawList list;
  list.add_box(Eigen::Isometry3d::Identity(), Eigen::Vector3d(0.1, 0.2, 0.3), kRed);
  list.add_cylinder(Eigen::Isometry3d::Identity(), 0.05, 0.4, kRed);
  list.add_sphere(Eigen::Vector3d(1.0, 2.0, 3.0), 0.25, kRed);
  ASSERT_EQ(list.solids.size(), 3u);
  EXPECT_EQ(list.solids[0].shape, Shape::kBox);
  EXPECT_TRUE(list.solids[0].size.isApprox(Eigen::Vector3d(0.1, 0.2, 0.3)));
  EXPECT_EQ(list.solids[1].shape, Shape::kCylinder);
  EXPECT_TRUE(list.solids[1].size.isApprox(Eigen::Vector3d(0.1, 0.1, 0.4)));
  EXPECT_EQ(list.solids[2].shape, Shape::kSphere);
  EXPECT_TRUE(list.solids[2].size.isApprox(Eigen::Vector3d::Constant(0.5)));
  EXPECT_TRUE(list.solids[2].X_WG.translation().isApprox(Eigen::Vector3d(1.0, 2.0, 3.0)));
}

TEST(DrawList, RefusesBadSizesNamingTheValue) {
  DrawList list;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(list.add_box(Eigen::Isometry3d::Identity(), Eigen::Vector3d(-0.1, 1, 1), kRed),
               std::invalid_argument);
  EXPECT_THROW(list.add_cylinder(Eigen::Isometry3d::Identity(), nan, 1.0, kRed),
               std::invalid_argument);
  EXPECT_THROW(list.add_sphere(Eigen::Vector3d::Zero(), -1.0, kRed), std::invalid_argument);
  EXPECT_THROW(list.add_line(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones(), 0.0f, kRed),
               std::invalid_argument);
  try {
    list.add_box(Eigen::Isometry3d::Identity(), Eigen::Vector3d(1, -2.5, 1), kRed);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("-2.5"), std::string::npos) << error.what();
  }
  EXPECT_TRUE(list.solids.empty());
  EXPECT_TRUE(list.lines.empty());
}

TEST(DrawList, BoundsFollowPosesAndLines) {
  DrawList list;
  EXPECT_TRUE(list.bounds().isEmpty());
  // A 0.4 x 0.1 x 0.2 box turned 90 deg about z at (1, 0, 0.1): x and y extents swap.
  list.add_box(make_pose(Eigen::Vector3d(1.0, 0.0, 0.1), rot_z(0.5 * kPi)),
               Eigen::Vector3d(0.4, 0.1, 0.2), kRed);
  Eigen::AlignedBox3d box = list.bounds();
  EXPECT_TRUE(box.min().isApprox(Eigen::Vector3d(0.95, -0.2, 0.0), 1e-12));
  EXPECT_TRUE(box.max().isApprox(Eigen::Vector3d(1.05, 0.2, 0.2), 1e-12));
  list.add_line(Eigen::Vector3d(-1.0, 0.0, 0.0), Eigen::Vector3d(0.0, 0.0, 2.0), 2.0f, kRed);
  box = list.bounds();
  EXPECT_DOUBLE_EQ(box.min().x(), -1.0);
  EXPECT_DOUBLE_EQ(box.max().z(), 2.0);
}

TEST(DrawList, ClearEmptiesAndKeepsCapacity) {
  DrawList list;
  for (int i = 0; i < 10; ++i) {
    list.add_sphere(Eigen::Vector3d::Zero(), 0.1, kRed);
  }
  list.table = TablePlane{};
  const auto capacity = list.solids.capacity();
  list.clear();
  EXPECT_TRUE(list.solids.empty());
  EXPECT_FALSE(list.table.has_value());
  EXPECT_EQ(list.solids.capacity(), capacity);
}

TEST(DrawList, TrianglesCountInBoundsAndMustBeFinite) {
  DrawList list;
  list.add_triangle({0, 0, 0}, {1, 0, 0}, {0, 2, 3}, Rgba{});
  EXPECT_EQ(list.triangles.size(), 1u);
  EXPECT_TRUE(list.bounds().max().isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_THROW(list.add_triangle({0, 0, 0}, {NAN, 0, 0}, {0, 1, 0}, Rgba{}),
               std::invalid_argument);
  list.clear();
  EXPECT_TRUE(list.triangles.empty());
}

TEST(DrawList, AMeshSharesItsOwnersVerticesAndCountsInBoundsAtItsPose) {
  struct Mesh {
    std::vector<Eigen::Vector3d> vertices{{0, 0, 0}, {1, 0, 0}, {0, 2, 0}, {0, 0, 3}};
    std::vector<Eigen::Vector3i> triangles{{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  };
  const auto mesh = std::make_shared<const Mesh>();
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
  X_WG.translation() = Eigen::Vector3d(10, 0, 0);
  DrawList list;
  const MeshSolid& m = list.add_mesh(mesh, mesh->vertices, mesh->triangles, X_WG, Rgba{});
  EXPECT_EQ(m.vertices_G.data(), mesh->vertices.data());
  EXPECT_TRUE(list.bounds().max().isApprox(Eigen::Vector3d(11, 2, 3)));
  EXPECT_TRUE(list.bounds().min().isApprox(Eigen::Vector3d(10, 0, 0)));
  // The same geometry wherever it is; another owner's is another.
  DrawList moved = list;
  moved.meshes[0].X_WG = Eigen::Isometry3d::Identity();
  EXPECT_TRUE(moved.meshes[0].same_geometry(list.meshes[0]));
  const auto copy = std::make_shared<const Mesh>();
  list.add_mesh(copy, copy->vertices, copy->triangles, X_WG, Rgba{});
  EXPECT_FALSE(list.meshes[1].same_geometry(list.meshes[0]));
  EXPECT_THROW(list.add_mesh(nullptr, mesh->vertices, mesh->triangles, X_WG, Rgba{}),
               std::invalid_argument);
  X_WG.translation().x() = NAN;
  EXPECT_THROW(list.add_mesh(mesh, mesh->vertices, mesh->triangles, X_WG, Rgba{}),
               std::invalid_argument);
  list.clear();
  EXPECT_TRUE(list.meshes.empty());
}

TEST(DrawList, TranslucentMeansAlphaBelowOne) {
  EXPECT_FALSE((Rgba{1, 0, 0, 1}).translucent());
  EXPECT_TRUE((Rgba{1, 0, 0, 0.5f}).translucent());
}

}  // namespace
}  // namespace vdt::render
