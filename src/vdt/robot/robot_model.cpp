#include "vdt/robot/robot_model.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "vdt/core/data_path.hpp"
#include "vdt/core/hash.hpp"
#include "vdt/core/json_reader.hpp"
#include "vdt/core/json_stream.hpp"
#include "vdt/core/units.hpp"
#include "vdt/robot/arm_model.hpp"

namespace vdt {

Vector3d Geometry::half_extents() const {
  switch (shape) {
    case Shape::Box:
      return 0.5 * size;
    case Shape::Cylinder:
      return {radius, radius, 0.5 * length};
    case Shape::Sphere:
      return {radius, radius, radius};
    case Shape::Mesh:
      break;
  }
  return Vector3d::Zero();
}

int RobotModel::find(const std::string& component_name) const {
  for (size_t i = 0; i < components.size(); ++i)
    if (components[i].name == component_name)
      return static_cast<int>(i);
  return -1;
}

Isometry3d RobotModel::X_FT() const {
  if (!closed_form())
    return X_FT_numeric;
  return make_pose(Vector3d(dims.tool_length, 0, 0));
}

bool RobotModel::same_description(const std::string& hash) const {
  return hash == content_hash ||
         std::find(equivalent_hashes.begin(), equivalent_hashes.end(), hash) !=
             equivalent_hashes.end();
}

bool RobotModel::within_limits(const Joints& q, double slack) const {
  for (int j = 0; j < dof(); ++j)
    if (q[j] < lower[j] - slack || q[j] > upper[j] + slack)
      return false;
  return true;
}

namespace {

// The converter's table: what versions 1 and 2 of the format meant without
// writing it down, the values the code held for every such file until
// version 3 put them into the file. In the file's units. They are the
// RV-M1's: its top joint speeds (tompa-lab/FORTRONIQ ar/rv-m1/rvm1_podaci.js
// VMAX, its reading of the manual; shared/reference/rv-m1.md lists them as
// unverified), its hand's 40 mm/s and GO's 0.4 s (FORTRONIQ's assumption),
// and each jaw's force at GP 15: the force with which both jaws (friction
// 0.5) hold the arm's payload, "about 1.2 kgf including the hand"
// (shared/reference/rv-m1.md): 2 * 0.5 * F = 1.2 * 9.80665 N (assumed).
struct ImpliedBeforeVersion3 {
  double joint_speed_deg_s[kNumJoints];  // J1..J5 [deg/s]
  double finger_speed_mm_s;              // the opening, both fingers together [mm/s]
  double go_time_s;                      // GO [s]
  double grip_force_n;                   // each jaw at GP 15 [N]
};
constexpr ImpliedBeforeVersion3 kImpliedBeforeVersion3 = {
    {120, 72, 109, 100, 163}, 40.0, 0.4, 1.2 * 9.80665 / (2 * 0.5)};

// The first version that writes the speeds and GO's time into the file.
constexpr int kVersionWithSpeeds = 3;

Isometry3d read_origin(const JsonReader& r) {
  const Vector3d xyz = r.has("xyz") ? Vector3d(r.vec3("xyz") / kMmPerM) : Vector3d::Zero();
  const Vector3d rpy = r.has("rpy") ? Vector3d(r.vec3("rpy") * (kPi / 180.0)) : Vector3d::Zero();
  r.finish();
  return make_pose(xyz, rpy_to_matrix(rpy));
}

Geometry read_geometry(const JsonReader& r) {
  Geometry g;
  const std::string shape = r.choice("shape", {"box", "cylinder"});
  if (shape == "box") {
    g.shape = Geometry::Shape::Box;
    const Vector3d size = r.vec3("size");
    for (int i = 0; i < 3; ++i)
      if (!(size[i] > 0))
        r.fail("size", "box sizes must be positive, got " + std::to_string(size[i]));
    g.size = size / kMmPerM;
  } else {
    g.shape = Geometry::Shape::Cylinder;
    g.radius = r.positive("radius") / kMmPerM;
    g.length = r.positive("length") / kMmPerM;
  }
  const Vector3d xyz = r.has("xyz") ? Vector3d(r.vec3("xyz") / kMmPerM) : Vector3d::Zero();
  const Vector3d rpy = r.has("rpy") ? Vector3d(r.vec3("rpy") * (kPi / 180.0)) : Vector3d::Zero();
  g.X_LG = make_pose(xyz, rpy_to_matrix(rpy));
  r.finish();
  return g;
}

Vector3d read_unit_axis(const JsonReader& r, const std::string& key) {
  const Vector3d axis = r.vec3(key);
  if (axis.norm() < 1e-9)
    r.fail(key, "axis must not be zero");
  return axis.normalized();
}

// "J<number>", built without "J" + a temporary string, on which GCC 12 warns
// falsely at -O3 (-Wrestrict, bug 105329).
std::string joint_label(int number) {
  std::string label = "J";
  label += std::to_string(number);
  return label;
}

std::string fmt_vec_mm(const Vector3d& v) {
  std::ostringstream ss;
  ss.precision(6);
  const auto mm = [](double m) {
    const double r = std::round(m_to_mm(m) * 1e6) / 1e6;
    return r == 0 ? 0.0 : r;
  };
  ss << "(" << mm(v.x()) << ", " << mm(v.y()) << ", " << mm(v.z()) << ") mm";
  return ss.str();
}

// Checks that the hierarchy has the RV-M1's kinematic structure (the
// closed-form inverse kinematics depends on it) and derives its dimensions.
void derive_arm_dimensions(RobotModel& model, const InputLocation& where) {
  const auto fail = [&](const std::string& what) {
    InputLocation loc = where;
    loc.field = "components";
    throw InputError(loc, "not the RV-M1 kinematic structure: " + what);
  };
  std::array<int, kNumJoints> comp{-1, -1, -1, -1, -1};
  for (size_t i = 0; i < model.components.size(); ++i) {
    const Component& c = model.components[i];
    if (c.joint == JointType::Revolute)
      comp[c.joint_index] = static_cast<int>(i);
  }
  for (int j = 0; j < kNumJoints; ++j)
    if (comp[j] < 0)
      fail("no component carries joint " + joint_label(j + 1));

  // Zero-pose world frames of every component.
  std::vector<Isometry3d> X_WL(model.components.size());
  for (size_t i = 0; i < model.components.size(); ++i) {
    const Component& c = model.components[i];
    X_WL[i] = (c.parent < 0 ? Isometry3d::Identity() : X_WL[c.parent]) * c.X_PL0;
  }
  // Each joint's component must descend from the previous joint's component.
  for (int j = 1; j < kNumJoints; ++j) {
    int k = comp[j];
    while (k >= 0 && k != comp[j - 1])
      k = model.components[k].parent;
    if (k < 0)
      fail(joint_label(j + 1) + " does not descend from " + joint_label(j));
  }
  const auto origin = [&](int j) -> Vector3d { return X_WL[comp[j]].translation(); };
  const auto axis_W = [&](int j) -> Vector3d {
    return X_WL[comp[j]].linear() * model.components[comp[j]].axis;
  };
  constexpr double kTol = 1e-9;
  if ((axis_W(0) + Vector3d::UnitZ()).norm() > kTol)
    fail("J1 must turn about -Z (positive clockwise seen from above, as the drive unit)");
  if (origin(0).head<2>().norm() > kTol)
    fail("J1 must lie on the Z axis");
  for (int j = 1; j <= 3; ++j)
    if ((axis_W(j) - Vector3d::UnitX()).norm() > kTol)
      fail(joint_label(j + 1) +
           " must turn about +X at the zero pose (link axis -y with the arm along +Y)");
  if ((axis_W(4) - Vector3d::UnitY()).norm() > kTol)
    fail("J5 must turn about the approach axis, +Y at the zero pose");
  if (origin(1).head<2>().norm() > kTol)
    fail("the shoulder J2 must lie above the J1 axis, found at " + fmt_vec_mm(origin(1)));
  const auto along_y = [&](int a, int b) {
    const Vector3d d = origin(b) - origin(a);
    if (std::abs(d.x()) > kTol || std::abs(d.z()) > kTol || d.y() <= 0)
      fail(joint_label(b + 1) + " must lie straight out along the arm from " + joint_label(a + 1) +
           ", offset " + fmt_vec_mm(d));
    return d.y();
  };
  model.dims.shoulder_height = origin(1).z();
  model.dims.upper_arm = along_y(1, 2);
  model.dims.forearm = along_y(2, 3);
  model.dims.wrist_to_flange = along_y(3, 4);
  Matrix3d R_expected;
  R_expected << 0, -1, 0, 1, 0, 0, 0, 0, 1;  // columns x_F = +Y, y_F = -X, z_F = +Z
  if ((X_WL[comp[4]].linear() - R_expected).norm() > 1e-9)
    fail("the hand frame must have x along the arm and z up at the zero pose");
  model.hand_index = comp[4];
}

// The header: format, version (returned), units, name.
int read_robot_header(const JsonReader& r, RobotModel& model) {
  if (r.string("format") != "vdt-robot")
    r.fail("format", "expected \"vdt-robot\"");
  const int version = r.integer("version");
  if (version < 1 || version > kRobotFormatVersion)
    r.fail("version", "unsupported version " + std::to_string(version) + ", expected 1 to " +
                          std::to_string(kRobotFormatVersion));
  check_units(r, "mm", "deg");
  model.name = r.string("name");
  if (model.name.empty())
    r.fail("name", "must not be empty");
  r.string_or("description", "");
  r.string_or("source", "");
  return version;
}

// Version 3's "same_model_as": the hashes of earlier files of this
// description that read as this same model.
void read_equivalent_hashes(const JsonReader& r, int version, RobotModel& model) {
  if (version < kVersionWithSpeeds || !r.has("same_model_as"))
    return;
  const Json& list = r.raw("same_model_as");
  if (!list.is_array())
    r.fail("same_model_as", "expected an array of content hashes");
  for (size_t i = 0; i < list.size(); ++i) {
    if (!list[i].is_string() || list[i].get<std::string>().rfind("fnv1a64:", 0) != 0)
      throw InputError(element_location(r.where(), "same_model_as", i),
                       "expected a content hash \"fnv1a64:...\", got " + describe_json(list[i]));
    model.equivalent_hashes.push_back(list[i].get<std::string>());
  }
}

// The tool as the file gives it: its length [m] and the components that move with it.
struct FileTool {
  double length = 0;
  std::vector<std::string> moves_with_tool;
};

// The "tool" and "gripper" objects: the gripper's speed and GO's time from
// version 3 on, before it the converter's table.
FileTool read_tool_and_gripper(const JsonReader& r, int version, RobotModel& model) {
  FileTool out;
  const JsonReader tool = r.object("tool");
  out.length = tool.positive("length") / kMmPerM;
  if (tool.has("moves_with_tool")) {
    const Json& list = tool.raw("moves_with_tool");
    if (!list.is_array())
      tool.fail("moves_with_tool", "expected an array of component names");
    for (size_t i = 0; i < list.size(); ++i) {
      if (!list[i].is_string())
        throw InputError(element_location(tool.where(), "moves_with_tool", i),
                         "expected a component name, got " + describe_json(list[i]));
      out.moves_with_tool.push_back(list[i].get<std::string>());
    }
  }
  tool.finish();
  const JsonReader gripper = r.object("gripper");
  model.max_opening = gripper.positive("max_opening") / kMmPerM;
  const bool written = version >= kVersionWithSpeeds;
  model.finger_speed = (written ? gripper.positive("speed")
                                : kImpliedBeforeVersion3.finger_speed_mm_s) /
                       kMmPerM;
  model.go_time = written ? gripper.positive("go_time") : kImpliedBeforeVersion3.go_time_s;
  model.grip_force = written ? gripper.positive("force") : kImpliedBeforeVersion3.grip_force_n;
  gripper.finish();
  return out;
}

// A revolute joint J1..J5 of component `comp`: axis and range.
void read_revolute_joint(const JsonReader& j, int version, RobotModel& model, Component& comp) {
  const std::string jn = j.choice("name", {"J1", "J2", "J3", "J4", "J5"});
  const int ji = jn[1] - '1';
  for (const auto& other : model.components)
    if (other.joint == JointType::Revolute && other.joint_index == ji)
      j.fail("name", "joint " + jn + " appears twice");
  comp.joint = JointType::Revolute;
  comp.joint_index = ji;
  comp.axis = read_unit_axis(j, "axis");
  // Version 1 turned J1 the other way (counter-clockwise seen from
  // above); its axis, reversed, describes the same arm in today's sense.
  if (version == 1 && ji == 0)
    comp.axis = -comp.axis;
  const auto range = j.numbers("range", 2);
  if (!(range[0] < range[1]))
    j.fail("range", "lower limit " + std::to_string(range[0]) + " must be below upper " +
                        std::to_string(range[1]));
  model.lower[ji] = deg_to_rad(range[0]);
  model.upper[ji] = deg_to_rad(range[1]);
  // Its top speed [deg/s]: the file's from version 3 on, before it the converter's table.
  model.joint_speed[ji] = deg_to_rad(version >= kVersionWithSpeeds
                                         ? j.positive("max_speed")
                                         : kImpliedBeforeVersion3.joint_speed_deg_s[ji]);
  model.joint_names[ji] = jn;
}

// A component's "joint": revolute, finger (counted in `fingers`) or fixed.
void read_joint(const JsonReader& c, int version, size_t i, int& fingers, RobotModel& model,
                Component& comp) {
  const JsonReader j = c.object("joint");
  const std::string type = j.choice("type", {"revolute", "finger", "fixed"});
  if (type == "revolute") {
    read_revolute_joint(j, version, model, comp);
  } else if (type == "finger") {
    j.string_or("name", "gripper");
    comp.joint = JointType::Finger;
    comp.axis = read_unit_axis(j, "axis");
    if (fingers >= 2)
      c.fail("joint", "at most two fingers");
    model.finger_index[fingers++] = static_cast<int>(i);
  } else {
    j.string_or("name", "");
  }
  j.finish();
}

// A component's geometry and colour.
void read_looks(const JsonReader& c, Component& comp) {
  if (c.has("geometry")) {
    const Json& geoms = c.raw("geometry");
    if (!geoms.is_array())
      c.fail("geometry", "expected an array of shapes");
    for (size_t g = 0; g < geoms.size(); ++g)
      comp.geometry.push_back(
          read_geometry(JsonReader(geoms[g], element_location(c.where(), "geometry", g))));
  }
  if (c.has("color")) {
    const auto rgb = c.numbers("color", 3);
    for (double v : rgb)
      if (v < 0 || v > 1)
        c.fail("color", "components must lie in [0, 1]");
    comp.color = {rgb[0], rgb[1], rgb[2]};
  }
}

// The "components" array, parents before children; exactly two fingers.
// `lines[i]`: the line component i ends on (0 when unknown).
void read_components(const JsonReader& r, const InputLocation& where, int version,
                     const std::vector<int>& lines, RobotModel& model) {
  const Json& comps = r.raw("components");
  if (!comps.is_array() || comps.empty())
    r.fail("components", "expected a non-empty array of components");
  std::map<std::string, int> index;
  int fingers = 0;
  for (size_t i = 0; i < comps.size(); ++i) {
    InputLocation at = element_location(where, "components", i);
    at.line = i < lines.size() ? lines[i] : 0;
    const JsonReader c(comps[i], at);
    Component comp;
    comp.name = c.string("name");
    if (comp.name.empty() || comp.name == "world")
      c.fail("name", "invalid component name");
    if (index.count(comp.name))
      c.fail("name", "duplicate component name \"" + comp.name + "\"");
    const std::string parent = c.string("parent");
    if (parent == "world") {
      comp.parent = -1;
    } else if (auto it = index.find(parent); it != index.end()) {
      comp.parent = it->second;
    } else {
      c.fail("parent", "unknown parent \"" + parent + "\" (parents must come before children)");
    }
    if (c.has("origin"))
      comp.X_PL0 = read_origin(c.object("origin"));
    if (c.has("joint"))
      read_joint(c, version, i, fingers, model, comp);
    read_looks(c, comp);
    c.finish();
    index[comp.name] = static_cast<int>(i);
    model.components.push_back(std::move(comp));
  }
  if (fingers != 2)
    r.fail("components", "expected exactly two components with a finger joint");
}

// Tool length: the file's, or the override [m], moving the listed components.
void apply_tool_length(const FileTool& file_tool, double tool_length, const InputLocation& where,
                       RobotModel& model) {
  model.dims.tool_length = file_tool.length;
  if (tool_length > 0) {
    if (!std::isfinite(tool_length) || tool_length > 1.0)
      throw InputError(where, "tool length " + std::to_string(m_to_mm(tool_length)) +
                                  " mm out of range (0, 1000]");
    model.dims.tool_length = tool_length;
  }
  for (const auto& n : file_tool.moves_with_tool) {
    const int k = model.find(n);
    if (k < 0) {
      InputLocation loc = where;
      loc.field = "tool.moves_with_tool";
      throw InputError(loc, "unknown component \"" + n + "\"");
    }
    model.components[k].X_PL0.translation().x() += model.dims.tool_length - file_tool.length;
  }
}

}  // namespace

RobotModel parse_robot_model(const std::string& text, const std::string& where_name,
                             double tool_length) {
  const InputLocation where{where_name, 0, ""};
  // The line each component ends on, for messages (the components stay in the document).
  std::vector<int> component_lines;
  const Json doc = parse_json_streaming(
      text, where, [&](const std::string& key, size_t, const Json&, int line) {
        if (key == "components")
          component_lines.push_back(line);
        return false;
      });
  const JsonReader r(doc, where);
  RobotModel model;
  model.source_path = where_name;
  model.content_hash = content_hash(text);
  model.joint_names.assign(kNumJoints, "");
  model.joint_prismatic.assign(kNumJoints, false);
  model.joint_speed = Joints(kNumJoints);
  const int version = read_robot_header(r, model);
  read_equivalent_hashes(r, version, model);
  const FileTool file_tool = read_tool_and_gripper(r, version, model);
  read_components(r, where, version, component_lines, model);
  r.finish();
  derive_arm_dimensions(model, where);
  apply_tool_length(file_tool, tool_length, where, model);
  return model;
}

RobotModel load_robot_model(const std::string& name_or_path, double tool_length) {
  if (is_urdf_path(name_or_path))
    return load_arm_model(name_or_path);
  const std::string path = resolve_robot_path(name_or_path);
  return parse_robot_model(read_text_file(path, kMaxRobotFileBytes), path, tool_length);
}

RobotModel load_bundled_robot_model(const std::string& name, double tool_length) {
  const std::string path = bundled_robot_path(name);
  return parse_robot_model(read_text_file(path, kMaxRobotFileBytes), path, tool_length);
}

const RobotModel& bundled_rv_m1_model() {
  static const RobotModel model = load_bundled_robot_model("rv-m1");
  return model;
}

}  // namespace vdt
