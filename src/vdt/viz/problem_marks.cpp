#include "vdt/viz/problem_marks.hpp"

#include <algorithm>
#include <cmath>

#include "vdt/sim/cell.hpp"
#include "vdt/world/collision.hpp"

namespace vdt::viz {

std::vector<ContactMark> penetrations_at(const RobotModel& robot, const Scene& scene,
                                         const Joints& q,
                                         const std::array<double, 2>& finger_travel,
                                         const std::vector<Isometry3d>& X_WO, int held,
                                         double tolerance) {
  // The cell posed as drawn, by the Cell's one rule for posing: the fingers
  // at their travel, the robot at q, every object (the held one too) where
  // it is drawn.
  Cell cell(robot, scene);
  cell.gripper.travel = finger_travel;
  cell.pose(q);
  for (size_t i = 0; i < X_WO.size() && i < scene.objects.size(); ++i)
    cell.world.set_pose(cell.world.object_body(static_cast<int>(i)), X_WO[i]);
  return penetrations_in(cell.world, cell.rules, held, tolerance);
}

std::vector<ContactMark> penetrations_in(const CollisionWorld& world,
                                         const RobotCollisionRules& rules, int held,
                                         double tolerance) {
  std::vector<ContactMark> marks;
  for (const auto& [pair, depth] : rules.all_collisions(world, held)) {
    if (depth <= tolerance)
      continue;
    ContactMark m;
    m.pair = pair;
    m.part_a = world.name(pair.a);
    m.part_b = world.name(pair.b);
    m.depth = depth;
    // The overlap of the two boxes; with the table, the part's box below z = 0.
    AlignedBox3d other;
    if (pair.b == kTable) {
      other = world.aabb(pair.a);
      other.max().z() = 0;
    } else {
      other = world.aabb(pair.b);
    }
    const AlignedBox3d overlap = world.aabb(pair.a).intersection(other);
    m.p_W = overlap.isEmpty() ? world.aabb(pair.a).center() : overlap.center();
    marks.push_back(m);
  }
  return marks;
}

void mark_contact(render::Image& image, const render::Camera& camera, const Vector3d& p_W,
                  render::Rgba color) {
  const auto pixel = camera.project_to_pixel(p_W, image.width, image.height);
  if (!pixel)
    return;
  const auto byte = [](float c) {
    return static_cast<std::uint8_t>(std::lround(std::clamp(c, 0.0f, 1.0f) * 255));
  };
  const int r_out = kContactMarkRadiusPx, r_in = kContactMarkRadiusPx - kContactMarkWidthPx;
  const int cx = static_cast<int>(std::lround(pixel->x()));
  const int cy = static_cast<int>(std::lround(pixel->y()));
  for (int y = std::max(0, cy - r_out); y <= std::min(image.height - 1, cy + r_out); ++y)
    for (int x = std::max(0, cx - r_out); x <= std::min(image.width - 1, cx + r_out); ++x) {
      const int d2 = (x - cx) * (x - cx) + (y - cy) * (y - cy);
      if (d2 > r_out * r_out || d2 < r_in * r_in)
        continue;
      std::uint8_t* p = &image.rgba[(static_cast<size_t>(y) * image.width + x) * 4];
      p[0] = byte(color.r);
      p[1] = byte(color.g);
      p[2] = byte(color.b);
      p[3] = 255;
    }
}

double colour_distance(const render::Rgba& a, const render::Rgba& b) {
  const double dr = a.r - b.r, dg = a.g - b.g, db = a.b - b.b;
  return std::sqrt(dr * dr + dg * dg + db * db);
}

}  // namespace vdt::viz
