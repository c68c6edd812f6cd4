#include "vdt/world/scene.hpp"

#include <set>

#include "vdt/core/data_path.hpp"
#include "vdt/core/units.hpp"
#include "vdt/world/collision.hpp"

namespace vdt {

double SceneObject::height() const {
  return shape == ObjectShape::Cylinder ? length : size.z();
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

SceneObject read_object(const JsonReader& r) {
  SceneObject o;
  o.name = r.string("name");
  if (o.name.empty())
    r.fail("name", "must not be empty");
  const std::string shape = r.choice("shape", {"box", "cylinder", "block_with_hole"});
  if (shape == "box") {
    o.shape = ObjectShape::Box;
    o.size = positive_size(r, "size");
  } else if (shape == "cylinder") {
    o.shape = ObjectShape::Cylinder;
    o.radius = r.positive("radius") / kMmPerM;
    o.length = r.positive("length") / kMmPerM;
  } else {
    o.shape = ObjectShape::BlockWithHole;
    o.size = positive_size(r, "size");
    o.hole_radius = r.positive("hole_radius") / kMmPerM;
    o.hole_depth = r.positive("hole_depth") / kMmPerM;
    if (2 * o.hole_radius >= std::min(o.size.x(), o.size.y()))
      r.fail("hole_radius", "the hole must fit inside the block's top face");
    if (o.hole_depth >= o.size.z())
      r.fail("hole_depth",
             "the hole must be shallower than the block (a through hole is not supported)");
  }
  const Vector3d p = r.vec3("position") / kMmPerM;
  const Vector3d rpy = r.has("rpy") ? Vector3d(r.vec3("rpy") * (kPi / 180.0)) : Vector3d::Zero();
  o.X_WO = make_pose(p, rpy_to_matrix(rpy));
  o.movable = r.boolean_or("movable", true);
  if (r.has("color"))
    o.color = read_color(r);
  if (r.has("aux_lines")) {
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
    const Vector3d p = r.vec3("position") / kMmPerM;
    const Vector3d rpy = r.has("rpy") ? Vector3d(r.vec3("rpy") * (kPi / 180.0)) : Vector3d::Zero();
    g.X_WO = make_pose(p, rpy_to_matrix(rpy));
    g.tolerance_angle = deg_to_rad(r.has("tolerance_deg") ? r.positive("tolerance_deg") : 1.0);
  }
  r.finish();
  return g;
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
  if (version != kSceneFormatVersion && version != 1)
    r.fail("version", "unsupported version " + std::to_string(version) + ", expected 1 or " +
                          std::to_string(kSceneFormatVersion));
  check_units(r, "mm", "deg");
  r.string_or("description", "");

  // Robot set-up.
  if (r.has("robot")) {
    const JsonReader rr = r.object("robot");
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

  // Objects, with unique names.
  const Json& objs = r.raw("objects");
  if (!objs.is_array())
    r.fail("objects", "expected an array of objects");
  std::set<std::string> names;
  for (size_t i = 0; i < objs.size(); ++i) {
    const InputLocation at = element_location(where, "objects", i);
    SceneObject o = read_object(JsonReader(objs[i], at));
    if (!names.insert(o.name).second) {
      InputLocation f = at;
      f.field += ".name";
      throw InputError(f, "duplicate object name \"" + o.name + "\"");
    }
    scene.objects.push_back(std::move(o));
  }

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
    model = load_bundled_robot_model(scene.robot_model, scene.tool_length);
  } catch (const InputError& e) {
    if (!e.where().file.empty())
      throw;  // a fault of the description itself
    throw InputError({scene.source, 0, "robot.model"}, e.reason());
  }
  // The starting joints must lie in the robot's ranges.
  for (int k = 0; k < kNumJoints; ++k) {
    const double q = scene.initial_joints[k];
    if (q < model.lower[k] || q > model.upper[k]) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "J%d = %g deg outside the robot's range [%g, %g] deg", k + 1,
                    rad_to_deg(q), rad_to_deg(model.lower[k]), rad_to_deg(model.upper[k]));
      throw InputError({scene.source, 0, "robot.joints[" + std::to_string(k) + "]"}, buf);
    }
  }
  // Objects inside each other, under the table or inside the arm at the start.
  check_scene_start(model, scene);
  return model;
}

}  // namespace vdt
