#include "vdt/render/camera.hpp"

#include <random>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "vdt/core/error.hpp"

namespace vdt::render {
namespace {

TEST(Camera, ViewMatrixPutsEyeAtOriginLookingDownMinusZ) {
  Camera camera;
  camera.eye = Eigen::Vector3d(0.3, -1.0, 0.8);
  camera.target = Eigen::Vector3d(0.0, 0.2, 0.1);
  const Eigen::Matrix4d V = camera.view_matrix();
  EXPECT_TRUE((V * camera.eye.homogeneous()).head<3>().isZero(1e-12));
  const Eigen::Vector3d p_CTarget = (V * camera.target.homogeneous()).head<3>();
  EXPECT_NEAR(p_CTarget.x(), 0.0, 1e-12);
  EXPECT_NEAR(p_CTarget.y(), 0.0, 1e-12);
  EXPECT_NEAR(p_CTarget.z(), -(camera.target - camera.eye).norm(), 1e-12);
  // World up points up in the image.
  EXPECT_GT((V * Eigen::Vector4d(0.0, 0.2, 1.1, 1.0)).y(), 0.0);
}

TEST(Camera, ProjectsTargetToImageCentreAndRefusesPointsBehind) {
  Camera camera;
  const auto centre = camera.project_to_pixel(camera.target, 640, 480);
  ASSERT_TRUE(centre.has_value());
  EXPECT_NEAR(centre->x(), 320.0, 1e-9);
  EXPECT_NEAR(centre->y(), 240.0, 1e-9);
  const Eigen::Vector3d behind = camera.eye + (camera.eye - camera.target);
  EXPECT_FALSE(camera.project_to_pixel(behind, 640, 480).has_value());
}

TEST(Camera, RefusesDegenerateCameras) {
  Camera camera;
  camera.target = camera.eye;
  EXPECT_THROW(camera.view_matrix(), std::invalid_argument);
  camera = Camera{};
  camera.up = camera.target - camera.eye;
  EXPECT_THROW(camera.view_matrix(), std::invalid_argument);
  camera = Camera{};
  camera.near = 0.0;
  EXPECT_THROW(camera.projection_matrix(1.0), std::invalid_argument);
  EXPECT_THROW(Camera{}.projection_matrix(0.0), std::invalid_argument);
}

// All 8 corners of box_W inside a width x height image; returns the largest
// |offset from the centre| / half size over the corners (1 = touches an edge).
double framed_extent(const Camera& camera, const Eigen::AlignedBox3d& box_W, int width,
                     int height) {
  double extent = 0.0;
  for (int corner = 0; corner < 8; ++corner) {
    const auto pixel = camera.project_to_pixel(
        box_W.corner(static_cast<Eigen::AlignedBox3d::CornerType>(corner)), width, height);
    EXPECT_TRUE(pixel.has_value());
    if (!pixel) {
      return 2.0;
    }
    extent = std::max({extent, std::abs(pixel->x() / (0.5 * width) - 1.0),
                       std::abs(pixel->y() / (0.5 * height) - 1.0)});
  }
  return extent;
}

TEST(Camera, PresetsFrameRandomBoxesTightly) {
  std::mt19937 rng(20240601);
  std::uniform_real_distribution<double> centre(-0.5, 0.5);
  std::uniform_real_distribution<double> size(0.01, 1.0);
  const std::pair<int, int> sizes[] = {{1280, 720}, {600, 600}, {480, 800}};
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector3d c(centre(rng), centre(rng), 0.5 + centre(rng));
    const Eigen::Vector3d half(size(rng), size(rng), size(rng));
    const Eigen::AlignedBox3d box_W(c - 0.5 * half, c + 0.5 * half);
    for (const auto view :
         {CameraView::kFront, CameraView::kSide, CameraView::kTop, CameraView::kIso}) {
      for (const auto& [width, height] : sizes) {
        const Camera camera = camera_preset(view, box_W, static_cast<double>(width) / height, 0.9);
        const double extent = framed_extent(camera, box_W, width, height);
        SCOPED_TRACE("trial " + std::to_string(trial) + " view " +
                     std::to_string(static_cast<int>(view)) + " " + std::to_string(width));
        EXPECT_LE(extent, 0.9 + 1e-9);
        // Tight: some corner reaches the fill border.
        EXPECT_GE(extent, 0.9 - 1e-6);
        // Near and far enclose the box.
        const Eigen::Matrix4d V = camera.view_matrix();
        for (int corner = 0; corner < 8; ++corner) {
          const double depth =
              -(V *
                box_W.corner(static_cast<Eigen::AlignedBox3d::CornerType>(corner)).homogeneous())
                   .z();
          EXPECT_GT(depth, camera.near);
          EXPECT_LT(depth, camera.far);
        }
      }
    }
  }
}

TEST(Camera, PresetsLookFromTheDocumentedSides) {
  const Eigen::AlignedBox3d box_W(Eigen::Vector3d(-0.3, -0.1, 0.0), Eigen::Vector3d(0.3, 0.6, 0.5));
  const Eigen::Vector3d c = box_W.center();
  const int w = 640;
  const int h = 480;
  // front: from +Y, +X appears to the left.
  Camera front = camera_preset(CameraView::kFront, box_W, 4.0 / 3.0);
  EXPECT_GT(front.eye.y(), c.y());
  EXPECT_LT(front.project_to_pixel(c + Eigen::Vector3d(0.1, 0, 0), w, h)->x(), w / 2.0);
  // side: from +X, +Y appears to the right.
  Camera side = camera_preset(CameraView::kSide, box_W, 4.0 / 3.0);
  EXPECT_GT(side.eye.x(), c.x());
  EXPECT_GT(side.project_to_pixel(c + Eigen::Vector3d(0, 0.1, 0), w, h)->x(), w / 2.0);
  // top: from +Z, +X right and +Y up in the image.
  Camera top = camera_preset(CameraView::kTop, box_W, 4.0 / 3.0);
  EXPECT_GT(top.eye.z(), c.z());
  EXPECT_GT(top.project_to_pixel(c + Eigen::Vector3d(0.1, 0, 0), w, h)->x(), w / 2.0);
  EXPECT_LT(top.project_to_pixel(c + Eigen::Vector3d(0, 0.1, 0), w, h)->y(), h / 2.0);
  // iso: from the +X +Y +Z octant.
  Camera iso = camera_preset(CameraView::kIso, box_W, 4.0 / 3.0);
  EXPECT_TRUE(((iso.eye - c).array() > 0.0).all());
  EXPECT_THROW(camera_preset(CameraView::kIso, Eigen::AlignedBox3d(), 1.0), std::invalid_argument);
  EXPECT_THROW(camera_preset(CameraView::kIso, box_W, 0.0), std::invalid_argument);
}

TEST(Camera, ParsesViewNames) {
  EXPECT_EQ(parse_camera_view("front"), CameraView::kFront);
  EXPECT_EQ(parse_camera_view("side"), CameraView::kSide);
  EXPECT_EQ(parse_camera_view("top"), CameraView::kTop);
  EXPECT_EQ(parse_camera_view("iso"), CameraView::kIso);
  EXPECT_THROW(parse_camera_view("Front"), InputError);
  EXPECT_THROW(parse_camera_view(""), InputError);
}

TEST(Camera, ParsesMillimetreCoordinates) {
  Camera camera = parse_camera_mm("1000,-500,250,0,100,50");
  EXPECT_TRUE(camera.eye.isApprox(Eigen::Vector3d(1.0, -0.5, 0.25)));
  EXPECT_TRUE(camera.target.isApprox(Eigen::Vector3d(0.0, 0.1, 0.05)));
  EXPECT_TRUE(camera.up.isApprox(Eigen::Vector3d::UnitZ()));
  EXPECT_LT(camera.near, 0.1);
  EXPECT_GT(camera.far, 2.0);
  camera = parse_camera_mm("  1e3 , 0 ,\t500.5, -0.5,0 ,0 ");
  EXPECT_TRUE(camera.eye.isApprox(Eigen::Vector3d(1.0, 0.0, 0.5005)));
  EXPECT_TRUE(camera.target.isApprox(Eigen::Vector3d(-0.0005, 0.0, 0.0)));
  // A vertical line of sight gets +Y as the image's up.
  camera = parse_camera_mm("0,0,2000,0,0,0");
  EXPECT_TRUE(camera.up.isApprox(Eigen::Vector3d::UnitY()));
  EXPECT_NO_THROW(camera.view_matrix());
}

TEST(Camera, RefusesBadCoordinateTextWithAClearMessage) {
  const char* bad[] = {"",
                       "1,2,3",
                       "1,2,3,4,5,6,7",
                       "a,b,c,d,e,f",
                       "1,2,3,4,5,",
                       "1,,3,4,5,6",
                       "1,2,3,1,2,3",
                       "nan,0,0,0,0,0",
                       "1,2,3,4,5,6x",
                       "1;2;3;4;5;6",
                       "inf,0,0,0,0,1",
                       "1 2,3,4,5,6,7"};
  for (const char* text : bad) {
    SCOPED_TRACE(text);
    try {
      parse_camera_mm(text);
      ADD_FAILURE() << "accepted";
    } catch (const InputError& error) {
      EXPECT_EQ(error.where().field, "camera");
      EXPECT_NE(std::string(error.what()).find('"' + std::string(text) + '"'), std::string::npos)
          << error.what();
    }
  }
  try {
    parse_camera_mm("1,2,3");
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("got 3"), std::string::npos) << error.what();
  }
}

TEST(Camera, ParseCameraTakesEitherForm) {
  const Eigen::AlignedBox3d box_W(Eigen::Vector3d(-0.2, 0.0, 0.0), Eigen::Vector3d(0.2, 0.5, 0.4));
  EXPECT_TRUE(parse_camera("top", box_W, 1.5)
                  .eye.isApprox(camera_preset(CameraView::kTop, box_W, 1.5).eye));
  EXPECT_TRUE(
      parse_camera(" 0,-1000,500,0,0,0", box_W, 1.5).eye.isApprox(Eigen::Vector3d(0.0, -1.0, 0.5)));
  EXPECT_THROW(parse_camera("diagonal", box_W, 1.5), InputError);
}

}  // namespace
}  // namespace vdt::render
