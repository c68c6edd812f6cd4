#include "vdt/world/scene.hpp"

#include <algorithm>
#include <filesystem>
#include <set>

#include "vdt/core/data_path.hpp"
#include "vdt/core/units.hpp"
#include "vdt/robot/arm_model.hpp"
#include "vdt/robot/urdf_reader.hpp"
#include "vdt/world/collision.hpp"
#include "vdt/world/mesh.hpp"

namespace vdt {

namespace {
// The shapes by their names in the file: the one table used both ways.
struct ShapeName {
  ObjectShape shape;
  const char* name;
};
constexpr ShapeName kShapeNames[] = {
    {ObjectShape::Box, "box"},         {ObjectShape::Cylinder, "cylinder"},
    {ObjectShape::BlockWithHole, "block_with_hole"}, {ObjectShape::Sphere, "sphere"},
    {ObjectShape::Compound, "compound"}, {ObjectShape::Mesh, "mesh"},
};

// Grams in a kilogram: the scene's "mass" is in grams.
constexpr double kGramsPerKg = 1000.0;

// Volume of a sphere, 4/3 pi r^3, and of a cylinder, pi r^2 l [m^3].
double sphere_volume(double r) { return 4.0 / 3.0 * kPi * r * r * r; }
double cylinder_volume(double r, double l) { return kPi * r * r * l; }

// Local box of a shape whose frame is at its bottom centre [m].
Eigen::AlignedBox3d primitive_box(ObjectShape shape, const Vector3d& size, double radius,
                                  double length) {
  switch (shape) {
    case ObjectShape::Cylinder:
      return {Vector3d(-radius, -radius, 0), Vector3d(radius, radius, length)};
    case ObjectShape::Sphere:
      return {Vector3d(-radius, -radius, 0), Vector3d(radius, radius, 2 * radius)};
    default:
      return {Vector3d(-0.5 * size.x(), -0.5 * size.y(), 0),
              Vector3d(0.5 * size.x(), 0.5 * size.y(), size.z())};
  }
}

// The 8 corners of `box` moved by X, bounded.
Eigen::AlignedBox3d moved_box(const Eigen::AlignedBox3d& box, const Isometry3d& X) {
  Eigen::AlignedBox3d out;
  for (int c = 0; c < 8; ++c)
    out.extend(X * box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)));
  return out;
}
}  // namespace

const char* to_string(ObjectShape shape) {
  for (const auto& entry : kShapeNames)
    if (entry.shape == shape)
      return entry.name;
  return "?";
}

double ObjectPart::volume() const {
  switch (shape) {
    case ObjectShape::Cylinder:
      return cylinder_volume(radius, length);
    case ObjectShape::Sphere:
      return sphere_volume(radius);
    default:
      return size.prod();
  }
}

Eigen::AlignedBox3d ObjectPart::bounds_O() const {
  return moved_box(primitive_box(shape, size, radius, length), X_OP);
}

Eigen::AlignedBox3d SceneObject::bounds_O() const {
  Eigen::AlignedBox3d box;
  switch (shape) {
    case ObjectShape::Compound:
      for (const ObjectPart& p : parts)
        box.extend(p.bounds_O());
      return box;
    case ObjectShape::Mesh:
      if (mesh)
        for (const Vector3d& v : mesh->vertices_O)
          box.extend(v);
      return box;
    default:
      return primitive_box(shape, size, radius, length);
  }
}

double SceneObject::yaw_symmetry() const {
  const bool square = std::abs(size.x() - size.y()) < 1e-9;
  switch (shape) {
    case ObjectShape::Cylinder:
    case ObjectShape::Sphere:
      return 0;
    case ObjectShape::Box:
      return square ? kPi / 2 : kPi;
    case ObjectShape::BlockWithHole:
      if (hole_offset.isZero())
        return square ? kPi / 2 : kPi;
      return 2 * kPi;
    case ObjectShape::Compound:
    case ObjectShape::Mesh:
      return 2 * kPi;
  }
  return 2 * kPi;
}

double SceneObject::height() const {
  switch (shape) {
    case ObjectShape::Cylinder:
      return length;
    case ObjectShape::Sphere:
      return 2 * radius;
    case ObjectShape::Compound:
    case ObjectShape::Mesh:
      return bounds_O().max().z();
    default:
      return size.z();
  }
}

double SceneObject::volume() const {
  switch (shape) {
    case ObjectShape::Cylinder:
      return cylinder_volume(radius, length);
    case ObjectShape::Sphere:
      return sphere_volume(radius);
    case ObjectShape::BlockWithHole:
      return size.prod() - cylinder_volume(hole_radius, hole_depth);
    case ObjectShape::Compound: {
      double v = 0;
      for (const ObjectPart& p : parts)
        v += p.volume();
      return v;
    }
    case ObjectShape::Mesh:
      return mesh ? mesh->volume : 0.0;
    case ObjectShape::Box:
      break;
  }
  return size.prod();
}

int Scene::find(const std::string& object_name) const {
  for (size_t i = 0; i < objects.size(); ++i)
    if (objects[i].name == object_name)
      return static_cast<int>(i);
  return -1;
}

namespace {

// Longest tool accepted [m]: the robot description's own bound (robot_model.cpp).
constexpr double kMaxToolLength = 1.0;

Vector3d positive_size(const JsonReader& r, const std::string& key) {
  const Vector3d s = r.vec3(key);
  for (int i = 0; i < 3; ++i)
    if (!(s[i] > 0)) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "sizes must be positive, got %g", s[i]);
      r.fail(key, buf);
    }
  return s / kMmPerM;
}

Vector3d read_color(const JsonReader& r) {
  const auto rgb = r.numbers("color", 3);
  for (double v : rgb)
    if (v < 0 || v > 1)
      r.fail("color", "components must lie in [0, 1]");
  return {rgb[0], rgb[1], rgb[2]};
}

// Reads `shape` among `allowed` (a subset of kShapeNames, in its order).
ObjectShape read_shape_name(const JsonReader& r, const std::vector<ObjectShape>& allowed) {
  std::vector<std::string> names;
  for (ObjectShape a : allowed)
    names.push_back(to_string(a));
  const std::string name = r.choice("shape", names);
  for (ObjectShape a : allowed)
    if (name == to_string(a))
      return a;
  return allowed.front();
}

// Largest mass accepted [g]: 100 kg, beyond anything a 1.2 kg-payload arm's cell holds.
constexpr double kMaxMassG = 1e5;
// Densities accepted [kg/m^3]: from aerogel-light foam to above osmium (22 590).
constexpr double kMaxDensity = 25000;
// Largest Coulomb friction coefficient accepted (rubber on rubber is about 1.2).
constexpr double kMaxFriction = 10;
// Largest mesh scale accepted: the file's unit may be metres (1000) at most.
constexpr double kMaxMeshScale = 1000;

// An "at" goal's default angle tolerances [deg]: 1 for a full orientation
// (`rpy`), 5 for a yaw (issue 29).
constexpr double kAtToleranceDeg = 1.0;
constexpr double kAtYawToleranceDeg = 5.0;

Isometry3d read_pose(const JsonReader& r) {
  const Vector3d p = r.vec3("position") / kMmPerM;
  const Vector3d rpy = r.has("rpy") ? Vector3d(r.vec3("rpy") * (kPi / 180.0)) : Vector3d::Zero();
  return make_pose(p, rpy_to_matrix(rpy));
}

// One part of a compound: a box, a cylinder or a sphere, posed in O.
ObjectPart read_part(const JsonReader& r) {
  ObjectPart part;
  part.shape = read_shape_name(r, {ObjectShape::Box, ObjectShape::Cylinder, ObjectShape::Sphere});
  if (part.shape == ObjectShape::Box) {
    part.size = positive_size(r, "size");
  } else {
    part.radius = r.positive("radius") / kMmPerM;
    if (part.shape == ObjectShape::Cylinder)
      part.length = r.positive("length") / kMmPerM;
  }
  part.X_OP = read_pose(r);
  r.finish();
  return part;
}

void read_parts(const JsonReader& r, SceneObject& o) {
  const Json& parts = r.raw("parts");
  if (!parts.is_array() || parts.empty())
    r.fail("parts", "expected a non-empty array of parts");
  for (size_t i = 0; i < parts.size(); ++i)
    o.parts.push_back(read_part(JsonReader(parts[i], element_location(r.where(), "parts", i))));
}

void read_mesh(const JsonReader& r, const std::string& base_dir, SceneObject& o) {
  o.mesh_file = r.string("file");
  if (o.mesh_file.empty())
    r.fail("file", "must not be empty");
  if (r.has("scale")) {
    o.mesh_scale = r.positive("scale");
    if (o.mesh_scale > kMaxMeshScale)
      r.fail("scale", "scale " + describe_json(r.raw("scale")) + " out of range (0, 1000]");
  }
  const std::filesystem::path file(o.mesh_file);
  o.mesh_path = file.is_absolute() || base_dir.empty() ? file.string()
                                                       : (std::filesystem::path(base_dir) / file).string();
  o.mesh = std::make_shared<const TriangleMesh>(
      load_triangle_mesh(o.mesh_path, o.mesh_scale, r.at("file"), o.name));
}

// The shape's own fields.
void read_shape(const JsonReader& r, const std::string& base_dir, SceneObject& o) {
  o.shape = read_shape_name(r, {ObjectShape::Box, ObjectShape::Cylinder, ObjectShape::BlockWithHole,
                                ObjectShape::Sphere, ObjectShape::Compound, ObjectShape::Mesh});
  switch (o.shape) {
    case ObjectShape::Box:
      o.size = positive_size(r, "size");
      return;
    case ObjectShape::Cylinder:
      o.radius = r.positive("radius") / kMmPerM;
      o.length = r.positive("length") / kMmPerM;
      return;
    case ObjectShape::Sphere:
      o.radius = r.positive("radius") / kMmPerM;
      return;
    case ObjectShape::Compound:
      read_parts(r, o);
      return;
    case ObjectShape::Mesh:
      read_mesh(r, base_dir, o);
      return;
    case ObjectShape::BlockWithHole:
      break;
  }
  o.size = positive_size(r, "size");
  o.hole_radius = r.positive("hole_radius") / kMmPerM;
  o.hole_depth = r.positive("hole_depth") / kMmPerM;
  if (r.has("hole_offset")) {
    const std::vector<double> d = r.numbers("hole_offset", 2);
    o.hole_offset = Eigen::Vector2d(d[0], d[1]) / kMmPerM;
  }
  if (std::abs(o.hole_offset.x()) + o.hole_radius >= 0.5 * o.size.x() ||
      std::abs(o.hole_offset.y()) + o.hole_radius >= 0.5 * o.size.y())
    r.fail(r.has("hole_offset") ? "hole_offset" : "hole_radius",
           "the hole must fit inside the block's top face");
  if (o.hole_depth >= o.size.z())
    r.fail("hole_depth",
           "the hole must be shallower than the block (a through hole is not supported)");
}

// Mass [g] or density [kg/m^3] (not both), and friction.
void read_physical(const JsonReader& r, SceneObject& o) {
  if (r.has("mass") && r.has("density"))
    r.fail("density", "give either \"mass\" or \"density\", not both");
  if (r.has("density")) {
    o.density = r.positive("density");
    if (o.density > kMaxDensity)
      r.fail("density", "density " + describe_json(r.raw("density")) +
                            " kg/m^3 out of range (0, 25000]");
  }
  if (r.has("mass")) {
    const double grams = r.positive("mass");
    if (grams > kMaxMassG)
      r.fail("mass", "mass " + describe_json(r.raw("mass")) + " g out of range (0, 100000]");
    o.mass = grams / kGramsPerKg;
    o.mass_given = true;
  } else {
    o.mass = o.density * o.volume();
  }
  if (r.has("friction"))
    o.friction = r.number_in("friction", 0, kMaxFriction);
}

void read_aux_lines(const JsonReader& r, SceneObject& o) {
  const Json& a = r.raw("aux_lines");
  if (a.is_string()) {
    const std::string mode = r.choice("aux_lines", {"auto", "none"});
    o.aux_mode = mode == "auto" ? AuxLinesMode::Auto : AuxLinesMode::None;
  } else if (a.is_array()) {
    o.aux_mode = AuxLinesMode::Explicit;
    for (size_t i = 0; i < a.size(); ++i) {
      const JsonReader s(a[i], element_location(r.where(), "aux_lines", i));
      Segment seg{s.vec3("from") / kMmPerM, s.vec3("to") / kMmPerM};
      if ((seg.b - seg.a).norm() < 1e-6)
        s.fail("to", "segment has zero length");
      s.finish();
      o.aux_lines.push_back(seg);
    }
  } else {
    r.fail("aux_lines",
           "expected \"auto\", \"none\" or an array of {\"from\", \"to\"} segments, got " +
               describe_json(a));
  }
}

SceneObject read_object(const JsonReader& r, const std::string& base_dir) {
  SceneObject o;
  o.name = r.string("name");
  if (o.name.empty())
    r.fail("name", "must not be empty");
  read_shape(r, base_dir, o);
  o.X_WO = read_pose(r);
  o.movable = r.boolean_or("movable", true);
  if (r.has("color"))
    o.color = read_color(r);
  if (r.has("aux_lines"))
    read_aux_lines(r, o);
  read_physical(r, o);
  r.finish();
  return o;
}

Goal read_goal(const JsonReader& r, const Scene& scene) {
  Goal g;
  const std::string type = r.choice("type", {"on_top_of", "inside", "touching", "at"});
  const auto object_ref = [&](const std::string& key) {
    const std::string n = r.string(key);
    if (scene.find(n) < 0)
      r.fail(key, "unknown object \"" + n + "\"");
    return n;
  };
  g.object = object_ref("object");
  g.tolerance = (r.has("tolerance") ? r.positive("tolerance") : 2.0) / kMmPerM;
  if (type == "on_top_of") {
    g.type = GoalType::OnTopOf;
    g.support = object_ref("support");
    if (g.support == g.object)
      r.fail("support", "an object cannot rest on itself");
  } else if (type == "inside") {
    g.type = GoalType::Inside;
    g.hole = object_ref("hole");
    if (!scene.objects[scene.find(g.hole)].has_hole())
      r.fail("hole", "object \"" + g.hole + "\" has no hole");
  } else if (type == "touching") {
    g.type = GoalType::Touching;
    const Json& w = r.raw("with");
    if (!w.is_array() || w.empty())
      r.fail("with", "expected a non-empty array of object names");
    for (size_t i = 0; i < w.size(); ++i) {
      if (!w[i].is_string() || scene.find(w[i].get<std::string>()) < 0)
        throw InputError(element_location(r.where(), "with", i),
                         "unknown object " + describe_json(w[i]));
      g.with.push_back(w[i].get<std::string>());
    }
  } else {
    g.type = GoalType::At;
    g.yaw_only = r.has("yaw");
    if (g.yaw_only && r.has("rpy"))
      r.fail("yaw", "give either \"yaw\" or \"rpy\", not both");
    g.X_WO = g.yaw_only
                 ? make_pose(r.vec3("position") / kMmPerM, rot_z(deg_to_rad(r.number("yaw"))))
                 : read_pose(r);
    const double default_deg = g.yaw_only ? kAtYawToleranceDeg : kAtToleranceDeg;
    g.tolerance_angle =
        deg_to_rad(r.has("tolerance_deg") ? r.positive("tolerance_deg") : default_deg);
  }
  r.finish();
  return g;
}

// The robot of a scene whose "urdf" names any arm's URDF (version 3): the
// file relative to the scene's, its tool link, and its starting joints in
// degrees (revolute) and millimetres (prismatic), as many as its chain has.
void read_urdf_robot(const JsonReader& rr, Scene& scene) {
  const std::filesystem::path file(rr.string("urdf"));
  const std::string base_dir = std::filesystem::path(scene.source).parent_path().string();
  scene.robot_urdf = std::filesystem::absolute(file.is_absolute() || base_dir.empty()
                                                   ? file
                                                   : std::filesystem::path(base_dir) / file)
                         .lexically_normal()
                         .string();
  scene.robot_tool_link = rr.string_or("tool_link", "");
  const ArmDescription arm = load_urdf_arm(scene.robot_urdf, UrdfOptions{scene.robot_tool_link, {}});
  scene.robot_model = arm.name;
  scene.initial_joints = Joints(arm.dof());
  for (int k = 0; k < arm.dof(); ++k)
    scene.initial_joints[k] = std::clamp(0.0, arm.joints[arm.chain[k]].lower,
                                         arm.joints[arm.chain[k]].upper);
  if (rr.has("joints")) {
    const auto j = rr.numbers("joints", arm.dof());
    for (int k = 0; k < arm.dof(); ++k)
      scene.initial_joints[k] = arm.joints[arm.chain[k]].type == ArmJointType::Prismatic
                                    ? mm_to_m(j[k])
                                    : deg_to_rad(j[k]);
  }
  // Programs embed the scene: the URDF by its absolute path, as mesh files.
  scene.json["robot"]["urdf"] = scene.robot_urdf;
}

// The "robot" object: a bundled description by name, or a URDF (version 3).
void read_scene_robot(const JsonReader& rr, int version, Scene& scene) {
  if (rr.has("urdf")) {
    if (version < kSceneFormatUrdfVersion)
      rr.fail("urdf", "a robot from a URDF needs scene version " +
                          std::to_string(kSceneFormatUrdfVersion));
    if (rr.has("model") || rr.has("tool_length"))
      rr.fail(rr.has("model") ? "model" : "tool_length", "not with \"urdf\"");
    read_urdf_robot(rr, scene);
    rr.finish();
    return;
  }
  scene.robot_model = rr.string_or("model", "rv-m1");
  // A name among the bundled descriptions, never a path.
  try {
    bundled_robot_path(scene.robot_model);
  } catch (const InputError& e) {
    rr.fail("model", e.reason());
  }
  if (rr.has("tool_length")) {
    scene.tool_length = rr.positive("tool_length") / kMmPerM;
    if (scene.tool_length > kMaxToolLength)
      rr.fail("tool_length", "tool length " + describe_json(rr.raw("tool_length")) +
                                 " mm out of range (0, 1000]");
  }
  if (rr.has("joints")) {
    const auto j = rr.numbers("joints", kNumJoints);
    for (int k = 0; k < kNumJoints; ++k)
      scene.initial_joints[k] = deg_to_rad(j[k]);
    // Version 1 turned J1 the other way (counter-clockwise seen from above).
    if (version == 1 && scene.initial_joints[0] != 0)
      scene.initial_joints[0] = -scene.initial_joints[0];
  }
  rr.finish();
}

}  // namespace

Scene parse_scene(const Json& json, const std::string& source) {
  const InputLocation where{source};
  const JsonReader r(json, where);
  Scene scene;
  scene.source = source;
  scene.json = json;
  if (r.string("format") != "vdt-scene")
    r.fail("format", "expected \"vdt-scene\"");
  const int version = r.integer("version");
  if (version < 1 || version > kSceneFormatUrdfVersion)
    r.fail("version", "unsupported version " + std::to_string(version) + ", expected 1, " +
                          std::to_string(kSceneFormatVersion) + " or " +
                          std::to_string(kSceneFormatUrdfVersion));
  check_units(r, "mm", "deg");
  r.string_or("description", "");

  // Robot set-up.
  if (r.has("robot"))
    read_scene_robot(r.object("robot"), version, scene);

  // The table top.
  if (r.has("table")) {
    const JsonReader tr = r.object("table");
    if (tr.has("friction"))
      scene.table_friction = tr.number_in("friction", 0, kMaxFriction);
    tr.finish();
  }

  // Objects, with unique names; mesh files relative to the scene file.
  const std::string base_dir = std::filesystem::path(source).parent_path().string();
  const Json& objs = r.raw("objects");
  if (!objs.is_array())
    r.fail("objects", "expected an array of objects");
  std::set<std::string> names;
  for (size_t i = 0; i < objs.size(); ++i) {
    const InputLocation at = element_location(where, "objects", i);
    SceneObject o = read_object(JsonReader(objs[i], at), base_dir);
    if (!names.insert(o.name).second) {
      InputLocation f = at;
      f.field += ".name";
      throw InputError(f, "duplicate object name \"" + o.name + "\"");
    }
    scene.objects.push_back(std::move(o));
  }
  // The JSON embedded in programs names each mesh file as found (an absolute
  // path), so a program finds it wherever the program itself is kept.
  for (size_t i = 0; i < scene.objects.size(); ++i)
    if (scene.objects[i].shape == ObjectShape::Mesh)
      scene.json["objects"][i]["file"] =
          std::filesystem::absolute(scene.objects[i].mesh_path).lexically_normal().string();

  // Goals.
  if (r.has("goals")) {
    const Json& goals = r.raw("goals");
    if (!goals.is_array())
      r.fail("goals", "expected an array of goals");
    for (size_t i = 0; i < goals.size(); ++i)
      scene.goals.push_back(
          read_goal(JsonReader(goals[i], element_location(where, "goals", i)), scene));
  }
  r.finish();
  return scene;
}

Scene load_scene(const std::string& path) {
  return parse_scene(load_json_file(path, kMaxTextFileBytes), path);
}

RobotModel load_scene_robot(const Scene& scene) {
  RobotModel model;
  try {
    model = scene.robot_urdf.empty()
                ? load_bundled_robot_model(scene.robot_model, scene.tool_length)
                : load_arm_model(scene.robot_urdf, UrdfOptions{scene.robot_tool_link, {}});
  } catch (const InputError& e) {
    if (!e.where().file.empty())
      throw;  // a fault of the description itself
    throw InputError({scene.source, 0, "robot.model"}, e.reason());
  }
  // Start joints in range and clear of the arm itself, objects apart and
  // clear of the arm.
  check_scene_start(model, scene);
  return model;
}

}  // namespace vdt
