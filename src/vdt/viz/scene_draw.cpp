#include "vdt/viz/scene_draw.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "vdt/world/collision.hpp"

namespace vdt::viz {

namespace {

using render::DrawList;
using render::Rgba;

Rgba opaque(const Vector3d& rgb) {
  return {static_cast<float>(rgb.x()), static_cast<float>(rgb.y()), static_cast<float>(rgb.z()),
          1.0f};
}

// `c` blended towards tint's rgb by tint.a; stays opaque.
Rgba blend(Rgba c, const Rgba& tint) {
  const float w = std::clamp(tint.a, 0.0f, 1.0f);
  c.r = (1 - w) * c.r + w * tint.r;
  c.g = (1 - w) * c.g + w * tint.g;
  c.b = (1 - w) * c.b + w * tint.b;
  return c;
}

Rgba shade(Rgba c, float factor) {
  c.r *= factor;
  c.g *= factor;
  c.b *= factor;
  return c;
}

Isometry3d translation(double x, double y, double z) {
  return make_pose(Vector3d(x, y, z));
}

// Calls visit(a, b) with each auxiliary segment of `o` in O, as
// object_aux_lines(o, aux) lists them, without building a vector.
template <typename Visit>
void for_each_aux_segment(const SceneObject& o, const AuxLineOptions& aux, Visit&& visit) {
  if (!aux.enabled || o.aux_mode == AuxLinesMode::None)
    return;
  if (o.aux_mode == AuxLinesMode::Explicit) {
    for (const Segment& s : o.aux_lines)
      visit(s.a, s.b);
    return;
  }
  const double L = aux.length;
  if (o.shape == ObjectShape::Cylinder) {
    visit(Vector3d(0, 0, o.length), Vector3d(0, 0, o.length + L));
    visit(Vector3d(0, 0, 0), Vector3d(0, 0, -L));
  } else if (o.has_hole()) {
    visit(o.hole_floor_O(), o.hole_mouth_O() + Vector3d(0, 0, L));
  }
}

// The first solid of robot component `component` within the robot's range.
int component_first_solid(const RobotModel& robot, const DrawLayout& layout, int component) {
  int index = layout.robot.begin;
  for (int i = 0; i < component; ++i)
    index += static_cast<int>(robot.components[i].geometry.size());
  return index;
}

// The first solid of object `object` within the objects' range.
int object_first_solid(const Scene& scene, const DrawLayout& layout, int object,
                       const VizOptions& options) {
  int index = layout.objects.begin;
  for (int j = 0; j < object; ++j)
    index += object_solid_count(scene.objects[j], options);
  return index;
}

// Outlines the solids of CollisionWorld body `body` (robot components first,
// then objects); the table has none.
void highlight_body(const RobotModel& robot, const Scene& scene, const DrawLayout& layout,
                    const VizOptions& options, int body, DrawList& list) {
  const int num_robot = static_cast<int>(robot.components.size());
  int first = 0, count = 0;
  if (body < 0)
    return;
  if (body < num_robot) {
    first = component_first_solid(robot, layout, body);
    count = static_cast<int>(robot.components[body].geometry.size());
  } else if (body - num_robot < static_cast<int>(scene.objects.size())) {
    first = object_first_solid(scene, layout, body - num_robot, options);
    count = object_solid_count(scene.objects[body - num_robot], options);
  }
  for (int k = first; k < first + count; ++k) {
    list.solids[k].highlight = true;
    list.solids[k].outline = state_color(StateMark::Contact);
  }
}

// Outlines object `object`'s solids in `color`.
void outline_object(const Scene& scene, const DrawLayout& layout, const VizOptions& options,
                    int object, const Rgba& color, DrawList& list) {
  if (object < 0 || object >= static_cast<int>(scene.objects.size()))
    return;
  const int first = object_first_solid(scene, layout, object, options);
  const int count = object_solid_count(scene.objects[object], options);
  for (int k = first; k < first + count; ++k)
    list.solids[k].outline = color;
}

// Radius about O [m] that holds the object's footprint in any orientation
// (boxes and cylinders as always measured; other shapes from their bounds).
double footprint_radius(const SceneObject& o) {
  switch (o.shape) {
    case ObjectShape::Box:
    case ObjectShape::Cylinder:
    case ObjectShape::BlockWithHole:
      return 0.5 * o.size.head<2>().norm() + o.radius;
    default: {
      const Eigen::AlignedBox3d b = o.bounds_O();
      return b.min().cwiseAbs().cwiseMax(b.max().cwiseAbs()).head<2>().norm();
    }
  }
}

// The table: options.table_xy grown to every object (at pose_of(i)) with a margin.
template <typename PoseOf>
render::TablePlane table_for(const std::vector<SceneObject>& objects, PoseOf&& pose_of,
                             const VizOptions& options) {
  Eigen::AlignedBox2d xy = options.table_xy;
  for (int i = 0; i < static_cast<int>(objects.size()); ++i) {
    const Vector3d p = pose_of(i).translation();
    const double r = footprint_radius(objects[i]) + options.table_margin;
    xy.extend(Eigen::Vector2d(p.x() - r, p.y() - r));
    xy.extend(Eigen::Vector2d(p.x() + r, p.y() + r));
  }
  render::TablePlane table;
  table.center_xy = xy.center();
  table.size_xy = xy.sizes();
  return table;
}

// Everything but the contacts, shared by both build_draw_list forms.
// `pose_of(i)` gives object i's pose in W.
template <typename PoseOf>
DrawLayout build_common(const RobotModel& robot, const Scene& scene, const RobotFrames& frames,
                        RobotStatus status, const std::array<double, 2>& finger_travel,
                        PoseOf&& pose_of, const hand::HandPose* hand, const AuxLineOptions& aux,
                        int held, int captured_hole, const VizOptions& options, DrawList& list) {
  list.clear();
  DrawLayout layout;
  const int num_objects = static_cast<int>(scene.objects.size());

  // Table: the reach rectangle grown to every object.
  if (options.show_table)
    list.table = table_for(scene.objects, pose_of, options);

  // Robot, objects, hand and grasp zone, in the layout's order.
  layout.robot.begin = static_cast<int>(list.solids.size());
  add_robot(robot, frames, status, options, list);
  layout.robot.end = layout.objects.begin = static_cast<int>(list.solids.size());
  for (int i = 0; i < num_objects; ++i)
    add_object(scene.objects[i], pose_of(i), options, list);
  layout.objects.end = layout.operator_hand.begin = static_cast<int>(list.solids.size());
  if (options.show_hand && hand != nullptr)
    add_hand(*hand, options, list);
  layout.operator_hand.end = layout.grasp_zone.begin = static_cast<int>(list.solids.size());
  if (options.show_grasp_zone)
    add_grasp_zone(robot, frames, finger_travel, options, list);
  layout.grasp_zone.end = static_cast<int>(list.solids.size());

  // The held part outlined as held (contacts, outlined later, win).
  if (options.outline_state)
    outline_object(scene, layout, options, held, state_color(StateMark::Held), list);

  // Auxiliary lines; the held part and the hole that captured it stand out.
  if (options.show_aux_lines) {
    for (int i = 0; i < num_objects; ++i) {
      const bool captured = captured_hole >= 0 && (i == captured_hole || i == held);
      add_aux_lines(scene.objects[i], pose_of(i), aux, captured, options, list);
    }
  }
  return layout;
}

}  // namespace

render::Rgba state_color(StateMark mark) {
  for (const StateColor& s : kStateColors)
    if (s.mark == mark)
      return s.color;
  return {};
}

int object_solid_count(const SceneObject& object, const VizOptions& options) {
  if (object.shape == ObjectShape::Compound)
    return static_cast<int>(object.parts.size());
  if (object.shape == ObjectShape::Mesh)
    return 0;  // drawn as a mesh
  if (!object.has_hole())
    return 1;
  const bool floor = object.size.z() - object.hole_depth > 0;
  return (floor ? 4 : 3) + 2 * std::max(1, options.hole_strips);
}

render::TablePlane table_plane(const std::vector<SceneObject>& objects,
                               std::span<const Isometry3d> X_WO, const VizOptions& options) {
  assert(X_WO.size() == objects.size());
  return table_for(
      objects, [&](int i) -> const Isometry3d& { return X_WO[i]; }, options);
}

namespace {

// A mesh in its own frame at X_WO (its triangles are not copied: the list
// shares the mesh, so a viewer takes them once and then only the pose).
void add_mesh(std::shared_ptr<const TriangleMesh> mesh, const Isometry3d& X_WO, Rgba color,
              DrawList& list) {
  const TriangleMesh& m = *mesh;
  list.add_mesh(std::move(mesh), m.vertices_O, m.triangles, X_WO, color);
}

// One shape of a robot component at X_WG.
void add_component_shape(const Component& c, const Geometry& g, const Isometry3d& X_WG, Rgba color,
                         Rgba outline, DrawList& list) {
  switch (g.shape) {
    case Geometry::Shape::Box:
      list.add_box(X_WG, g.size, color).outline = outline;
      return;
    case Geometry::Shape::Cylinder:
      list.add_cylinder(X_WG, g.radius, g.length, color).outline = outline;
      return;
    case Geometry::Shape::Sphere:
      list.add_sphere(X_WG.translation(), g.radius, color).outline = outline;
      return;
    case Geometry::Shape::Mesh:
      add_mesh(component_mesh(c, g), X_WG, color, list);
      return;
  }
}

}  // namespace

void add_robot(const RobotModel& robot, const RobotFrames& frames, RobotStatus status,
               const VizOptions& options, DrawList& list) {
  assert(frames.X_WL.size() == robot.components.size());
  for (size_t i = 0; i < robot.components.size(); ++i) {
    const Component& c = robot.components[i];
    // The base fixed to the world keeps its colour; moving links show the status.
    Rgba color = opaque(c.color);
    Rgba outline{0.0f, 0.0f, 0.0f, 0.0f};
    const bool fixed_to_world = c.parent < 0 && c.joint == JointType::Fixed;
    if (!fixed_to_world && status != RobotStatus::Free) {
      const bool bound = status == RobotStatus::Bound;
      if (options.outline_state)
        outline = state_color(bound ? StateMark::Bound : StateMark::Rejected);
      if (options.tint_robot)
        color = blend(color, bound ? options.bound_tint : options.rejected_tint);
    }
    for (const Geometry& g : c.geometry)
      add_component_shape(c, g, frames.X_WL[i] * g.X_LG, color, outline, list);
  }
}

namespace {

// A box, cylinder or sphere whose frame F (bottom centre) is at X_WF.
void add_primitive(ObjectShape shape, const Vector3d& size, double radius, double length,
                   const Isometry3d& X_WF, Rgba color, DrawList& list) {
  switch (shape) {
    case ObjectShape::Cylinder:
      list.add_cylinder(X_WF * translation(0, 0, 0.5 * length), radius, length, color);
      return;
    case ObjectShape::Sphere:
      list.add_sphere(X_WF * Vector3d(0, 0, radius), radius, color);
      return;
    default:
      list.add_box(X_WF * translation(0, 0, 0.5 * size.z()), size, color);
      return;
  }
}

}  // namespace

void add_object(const SceneObject& o, const Isometry3d& X_WO, const VizOptions& options,
                DrawList& list) {
  const Rgba color = opaque(o.color);
  switch (o.shape) {
    case ObjectShape::Box:
    case ObjectShape::Cylinder:
    case ObjectShape::Sphere:
      add_primitive(o.shape, o.size, o.radius, o.length, X_WO, color, list);
      return;
    case ObjectShape::Compound:
      for (const ObjectPart& p : o.parts)
        add_primitive(p.shape, p.size, p.radius, p.length, X_WO * p.X_OP, color, list);
      return;
    case ObjectShape::Mesh:
      if (o.mesh)
        add_mesh(o.mesh, X_WO, color, list);
      return;
    case ObjectShape::BlockWithHole:
      break;
  }
  // A block with a round hole of radius r in its top face, its axis at
  // (cx, cy) from the face's centre.
  const double hx = 0.5 * o.size.x(), hy = 0.5 * o.size.y(), h = o.size.z();
  const double cx = o.hole_offset.x(), cy = o.hole_offset.y();
  const double r = std::clamp(o.hole_radius, 0.0, std::min(hx - std::abs(cx), hy - std::abs(cy)));
  const double depth = std::clamp(o.hole_depth, 0.0, h);
  const double z0 = h - depth, zc = z0 + 0.5 * depth;
  const bool floor = z0 > 0;
  // The floor under the hole.
  if (floor)
    list.add_box(X_WO * translation(0, 0, 0.5 * z0), Vector3d(o.size.x(), o.size.y(), z0), color);
  // Full-width slabs in front of and behind the hole (|y - cy| > r).
  for (int side : {-1, 1}) {
    const double inner = cy + side * r, outer = side * hy;
    list.add_box(X_WO * translation(0, 0.5 * (inner + outer), zc),
                 Vector3d(o.size.x(), std::abs(outer - inner), depth), color);
  }
  // Strips across |y - cy| <= r: a box each side of the hole, from the circle
  // (at the strip's edge nearest the axis, so the drawn hole is nowhere
  // narrower than the round one) out to the block's side.
  const int n = std::max(1, options.hole_strips);
  const double strip = 2 * r / n;
  for (int k = 0; k < n; ++k) {
    const double y0 = -r + k * strip, y1 = y0 + strip;
    const double y_inner = (y0 < 0 && y1 > 0) ? 0.0 : std::min(std::abs(y0), std::abs(y1));
    const double w = std::sqrt(std::max(0.0, r * r - y_inner * y_inner));
    for (int side : {-1, 1}) {
      const double inner = cx + side * w, outer = side * hx;
      list.add_box(X_WO * translation(0.5 * (inner + outer), cy + 0.5 * (y0 + y1), zc),
                   Vector3d(std::abs(outer - inner), strip, depth), color);
    }
  }
  // A darker disc on the hole's bottom, just above the floor's top face.
  if (floor) {
    constexpr double kDisc = 0.0005;  // [m]
    list.add_cylinder(X_WO * translation(cx, cy, z0 + 0.5 * kDisc), r, kDisc,
                      shade(color, options.hole_bottom_shade));
  }
}

void add_hand(const hand::HandPose& hand, const VizOptions& options, DrawList& list) {
  for (int i = 0; i < hand::kHandPartCount; ++i)
    list.add_box(hand.X_WG[i], 2 * hand.half_extents[i], options.skin);
}

void add_aux_lines(const SceneObject& object, const Isometry3d& X_WO, const AuxLineOptions& aux,
                   bool captured, const VizOptions& options, DrawList& list) {
  const Rgba color = captured ? options.captured_line
                              : (object.has_hole() ? options.hole_line : options.shaft_line);
  const float width = captured ? options.captured_line_width_px : options.line_width_px;
  for_each_aux_segment(object, aux, [&](const Vector3d& a_O, const Vector3d& b_O) {
    list.add_line(X_WO * a_O, X_WO * b_O, width, color);
  });
}

void add_grasp_zone(const RobotModel& robot, const RobotFrames& frames,
                    const std::array<double, 2>& finger_travel, const VizOptions& options,
                    DrawList& list) {
  // The same box as TeachSession's grasp test: x in [-finger length, 0] from
  // T, y in [-travel right, travel left], z the finger's height.
  double finger_length = 0.045, finger_height = 0.020;
  if (robot.finger_index[0] >= 0) {
    const Component& finger = robot.components[robot.finger_index[0]];
    if (!finger.geometry.empty()) {
      finger_length = finger.geometry.front().size.x();
      finger_height = finger.geometry.front().size.z();
    }
  }
  const double left = std::max(0.0, finger_travel[0]), right = std::max(0.0, finger_travel[1]);
  if (left + right <= 0)
    return;
  const Isometry3d X_TZ = translation(-0.5 * finger_length, 0.5 * (left - right), 0);
  list.add_box(frames.X_WT * X_TZ, Vector3d(finger_length, left + right, finger_height),
               options.grasp_zone);
}

DrawLayout build_draw_list(const TeachSession& session, const VizOptions& options, DrawList& list) {
  const SessionState& s = session.state();
  const RobotStatus status = s.last_reject != RejectReason::None ? RobotStatus::Rejected
                             : s.bound                           ? RobotStatus::Bound
                                                                 : RobotStatus::Free;
  const int held = s.gripper.held;
  const int captured_hole = s.aux.mode != AuxState::Mode::Free ? s.aux.hole_object : -1;
  // The fingers as shown (moving at the gripper's speed towards the simulated ones).
  RobotFrames shown;
  shown.resize(session.robot());
  forward_kinematics(session.robot(), s.q, s.shown_travel, shown);
  const DrawLayout layout = build_common(
      session.robot(), session.scene(), shown, status, s.shown_travel,
      [&](int i) -> const Isometry3d& { return session.object_pose(i); },
      session.counters().samples > 0 ? &s.hand : nullptr, session.options().aux, held,
      captured_hole, options, list);

  // Contacts: the rule of TeachSession::touching_pairs (the moving set against
  // the objects, closer than the margin), without building a vector.
  if (options.show_contacts) {
    const CollisionWorld& world = session.world();
    const int n = world.num_bodies(), num_robot = world.num_robot_bodies();
    const int held_body = held >= 0 ? world.object_body(held) : -1;
    const double m = options.contact_margin;
    for (int a = 0; a < n; ++a) {
      if (a >= num_robot && a != held_body)
        continue;
      for (int b = num_robot; b < n; ++b) {
        if (b == a || (a < num_robot && b == held_body))
          continue;
        AlignedBox3d grown = world.aabb(a);
        grown.min().array() -= m;
        grown.max().array() += m;
        if (!grown.intersects(world.aabb(b)) || world.distance(a, b) >= m)
          continue;
        highlight_body(session.robot(), session.scene(), layout, options, a, list);
        highlight_body(session.robot(), session.scene(), layout, options, b, list);
      }
    }
  }
  return layout;
}

DrawLayout build_draw_list(const RobotModel& robot, const Scene& scene, const StaticState& state,
                           const VizOptions& options, RobotFrames& frames, DrawList& list) {
  assert(state.X_WO.empty() || state.X_WO.size() == scene.objects.size());
  if (frames.X_WL.size() != robot.components.size())
    frames.resize(robot);
  forward_kinematics(robot, state.q, state.finger_travel, frames);
  const auto pose_of = [&](int i) -> const Isometry3d& {
    return state.X_WO.empty() ? scene.objects[i].X_WO : state.X_WO[i];
  };
  const DrawLayout layout =
      build_common(robot, scene, frames, state.status, state.finger_travel, pose_of, state.hand,
                   options.aux, state.held, state.captured_hole, options, list);
  if (options.show_contacts)
    for (const ContactPair& pair : state.contacts) {
      highlight_body(robot, scene, layout, options, pair.a, list);
      highlight_body(robot, scene, layout, options, pair.b, list);
    }
  return layout;
}

}  // namespace vdt::viz
