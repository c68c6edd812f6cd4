#include "vdt/robot/urdf_reader.hpp"

#include <console_bridge/console.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <urdf_parser/urdf_parser.h>

#include "vdt/core/error.hpp"
#include "vdt/core/hash.hpp"
#include "vdt/core/json_reader.hpp"
#include "vdt/core/units.hpp"

namespace vdt {

namespace fs = std::filesystem;

namespace {

/// Format name and version of the side file.
constexpr const char* kSideFormat = "vdt-arm";
constexpr int kSideVersion = 1;
/// Largest side file read [bytes].
constexpr size_t kMaxSideFileBytes = size_t{1} << 20;
/// Parents of the URDF's folder searched for a package (robots/NAME/urdf/X.urdf is 2 deep).
constexpr int kPackageParentsSearched = 3;

Isometry3d to_isometry(const urdf::Pose& pose) {
  Isometry3d X = Isometry3d::Identity();
  X.translation() = Vector3d(pose.position.x, pose.position.y, pose.position.z);
  X.linear() = Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  return X;
}

/// urdfdom's messages (console_bridge) go to stderr unasked; vdt names errors itself.
struct QuietConsole {
  QuietConsole() { console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE); }
};

LinkShape read_shape(const urdf::GeometrySharedPtr& geometry, const urdf::Pose& origin,
                     const std::string& path, const UrdfOptions& options,
                     const InputLocation& where) {
  if (!geometry) throw InputError(where, "has no <geometry>");
  LinkShape s;
  s.X_LG = to_isometry(origin);
  switch (geometry->type) {
    case urdf::Geometry::BOX: {
      const auto& d = std::static_pointer_cast<urdf::Box>(geometry)->dim;
      s.kind = LinkShape::Kind::Box;
      s.size = Vector3d(d.x, d.y, d.z);
      if (s.size.minCoeff() < 0) throw InputError(where, "box size must not be negative");
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto c = std::static_pointer_cast<urdf::Cylinder>(geometry);
      s.kind = LinkShape::Kind::Cylinder;
      s.radius = c->radius;
      s.length = c->length;
      break;
    }
    case urdf::Geometry::SPHERE:
      s.kind = LinkShape::Kind::Sphere;
      s.radius = std::static_pointer_cast<urdf::Sphere>(geometry)->radius;
      break;
    case urdf::Geometry::MESH: {
      const auto m = std::static_pointer_cast<urdf::Mesh>(geometry);
      s.kind = LinkShape::Kind::Mesh;
      s.mesh_path = resolve_mesh_uri(m->filename, path, options.package_paths);
      s.mesh_scale = Vector3d(m->scale.x, m->scale.y, m->scale.z);
      break;
    }
  }
  if (s.radius < 0 || s.length < 0) throw InputError(where, "a size must not be negative");
  return s;
}

void read_link_shapes(const urdf::Link& link, const std::string& path,
                      const UrdfOptions& options, ArmLink& out) {
  for (size_t i = 0; i < link.collision_array.size(); ++i) {
    const auto& c = link.collision_array[i];
    const InputLocation where(path, 0,
                              "link " + link.name + " collision[" + std::to_string(i) + "]");
    out.collision.push_back(read_shape(c->geometry, c->origin, path, options, where));
  }
  for (size_t i = 0; i < link.visual_array.size(); ++i) {
    const auto& v = link.visual_array[i];
    const InputLocation where(path, 0, "link " + link.name + " visual[" + std::to_string(i) + "]");
    LinkShape s = read_shape(v->geometry, v->origin, path, options, where);
    if (v->material && v->material->color.a > 0)
      s.rgb = Vector3d(v->material->color.r, v->material->color.g, v->material->color.b);
    out.visual.push_back(std::move(s));
  }
}

ArmJointType joint_type(const urdf::Joint& joint, const InputLocation& where) {
  switch (joint.type) {
    case urdf::Joint::REVOLUTE: return ArmJointType::Revolute;
    case urdf::Joint::CONTINUOUS: return ArmJointType::Continuous;
    case urdf::Joint::PRISMATIC: return ArmJointType::Prismatic;
    case urdf::Joint::FIXED: return ArmJointType::Fixed;
    default:
      throw InputError(where, "type is not one vdt moves (revolute, continuous, prismatic, fixed)");
  }
}

ArmJoint read_joint(const urdf::Joint& joint, const std::map<std::string, int>& link_index,
                    const std::string& path) {
  const InputLocation where(path, 0, "joint " + joint.name);
  ArmJoint j;
  j.name = joint.name;
  j.type = joint_type(joint, where);
  j.parent_link = link_index.at(joint.parent_link_name);
  j.child_link = link_index.at(joint.child_link_name);
  j.X_PJ = to_isometry(joint.parent_to_joint_origin_transform);
  const Vector3d axis(joint.axis.x, joint.axis.y, joint.axis.z);
  if (j.movable() && axis.norm() < 1e-9) throw InputError(where, "axis must not be zero");
  if (j.movable()) j.axis = axis.normalized();
  const bool has_limit = joint.limits != nullptr;
  const double inf = std::numeric_limits<double>::infinity();
  if (j.type == ArmJointType::Continuous) {
    j.lower = -inf;
    j.upper = inf;
  } else if (j.movable()) {
    if (!has_limit) throw InputError(where, "a revolute or prismatic joint needs a <limit>");
    j.lower = joint.limits->lower;
    j.upper = joint.limits->upper;
    if (!(j.lower <= j.upper))
      throw InputError(where, "limit lower " + std::to_string(j.lower) + " is above upper " +
                                  std::to_string(j.upper));
  }
  const double fallback = j.type == ArmJointType::Prismatic ? kDefaultLinearSpeed : kDefaultAngularSpeed;
  j.max_speed = has_limit && joint.limits->velocity > 0 ? joint.limits->velocity : fallback;
  if (joint.mimic) {
    j.mimic_multiplier = joint.mimic->multiplier;
    j.mimic_offset = joint.mimic->offset;
  }
  return j;
}

/// Joints in tree order (depth first from the root, children by name), links indexed by name order.
void read_tree(const urdf::ModelInterface& model, const std::string& path,
               const UrdfOptions& options, ArmDescription& arm) {
  std::map<std::string, int> link_index;
  for (const auto& [name, link] : model.links_) {
    link_index[name] = static_cast<int>(arm.links.size());
    ArmLink l;
    l.name = name;
    read_link_shapes(*link, path, options, l);
    arm.links.push_back(std::move(l));
  }
  arm.root_link = link_index.at(model.getRoot()->name);
  std::vector<int> stack{arm.root_link};
  while (!stack.empty()) {
    const int li = stack.back();
    stack.pop_back();
    const auto& link = model.links_.at(arm.links[li].name);
    std::vector<urdf::JointSharedPtr> children = link->child_joints;
    std::sort(children.begin(), children.end(),
              [](const auto& a, const auto& b) { return a->name > b->name; });
    for (const auto& joint : children) {
      ArmJoint j = read_joint(*joint, link_index, path);
      arm.links[j.child_link].parent_joint = static_cast<int>(arm.joints.size());
      stack.push_back(j.child_link);
      arm.joints.push_back(std::move(j));
    }
  }
  for (const auto& [name, joint] : model.joints_) {
    if (!joint->mimic) continue;
    const int self = arm.find_joint(name);
    const int followed = arm.find_joint(joint->mimic->joint_name);
    if (followed < 0 || followed == self)
      throw InputError(InputLocation(path, 0, "joint " + name + " mimic"),
                       "follows joint \"" + joint->mimic->joint_name + "\", which does not exist");
    arm.joints[self].mimic = followed;
  }
}

/// The joints from the root to `link`, root first.
std::vector<int> path_to(const ArmDescription& arm, int link) {
  std::vector<int> path;
  for (int j = arm.links[link].parent_joint; j >= 0; j = arm.links[arm.joints[j].parent_link].parent_joint)
    path.push_back(j);
  std::reverse(path.begin(), path.end());
  return path;
}

bool mimic_related(const ArmDescription& arm, int j) {
  if (arm.joints[j].mimic >= 0) return true;
  return std::any_of(arm.joints.begin(), arm.joints.end(), [j](const ArmJoint& o) { return o.mimic == j; });
}

/// Whether a movable mimic-coupled joint (a finger's) lies on the path to `link`.
bool behind_finger(const ArmDescription& arm, int link) {
  const std::vector<int> path = path_to(arm, link);
  return std::any_of(path.begin(), path.end(),
                     [&](int j) { return arm.joints[j].movable() && mimic_related(arm, j); });
}

/// Movable joints on the path to `link`.
int movable_above(const ArmDescription& arm, int link) {
  const std::vector<int> path = path_to(arm, link);
  return static_cast<int>(
      std::count_if(path.begin(), path.end(), [&](int j) { return arm.joints[j].movable(); }));
}

/// REP 199's flange frame (ROS-Industrial's "Coordinate Frames for Serial
/// Industrial Manipulators"): z out of the flange, what a gripper is mounted on.
constexpr const char* kFlangeFrameName = "tool0";

/// The default tool link: `tool0` (kFlangeFrameName) when the URDF has it and
/// it is not behind a finger; else, of the leaf links not behind a
/// mimic-coupled joint (a finger), the one with the most movable joints on its
/// path; ties go to the first name in alphabetical order.
int default_tool_link(const ArmDescription& arm) {
  const int flange = arm.find_link(kFlangeFrameName);
  if (flange >= 0 && !behind_finger(arm, flange) && movable_above(arm, flange) > 0) return flange;
  int best = -1;
  int best_count = -1;
  for (size_t li = 0; li < arm.links.size(); ++li) {
    const bool leaf = std::none_of(arm.joints.begin(), arm.joints.end(),
                                   [&](const ArmJoint& j) { return j.parent_link == int(li); });
    if (!leaf || behind_finger(arm, static_cast<int>(li))) continue;
    const int count = movable_above(arm, static_cast<int>(li));
    if (count > best_count) {
      best = static_cast<int>(li);
      best_count = count;
    }
  }
  return best;
}

}  // namespace

int ArmDescription::find_link(const std::string& n) const {
  for (size_t i = 0; i < links.size(); ++i)
    if (links[i].name == n) return static_cast<int>(i);
  return -1;
}

int ArmDescription::find_joint(const std::string& n) const {
  for (size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == n) return static_cast<int>(i);
  return -1;
}

bool ArmDescription::contact_allowed(int a, int b) const {
  return std::any_of(allowed_contacts.begin(), allowed_contacts.end(), [&](const auto& p) {
    return (p.first == a && p.second == b) || (p.first == b && p.second == a);
  });
}

std::vector<std::pair<int, int>> ArmDescription::self_collision_pairs() const {
  std::vector<std::pair<int, int>> pairs;
  for (size_t a = 0; a < links.size(); ++a)
    for (size_t b = a + 1; b < links.size(); ++b)
      if (!links[a].collision.empty() && !links[b].collision.empty() &&
          !contact_allowed(static_cast<int>(a), static_cast<int>(b)))
        pairs.emplace_back(static_cast<int>(a), static_cast<int>(b));
  return pairs;
}

bool is_urdf_path(const std::string& name_or_path) {
  if (name_or_path.size() < 5) return false;
  std::string ext = name_or_path.substr(name_or_path.size() - 5);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".urdf";
}

std::string resolve_mesh_uri(const std::string& uri, const std::string& urdf_path,
                             const std::vector<std::string>& package_paths) {
  const fs::path folder = fs::path(urdf_path).parent_path();
  const auto found = [](const fs::path& p) { return fs::is_regular_file(p); };
  const std::string package = "package://";
  const std::string file = "file://";
  std::vector<fs::path> candidates;
  if (uri.rfind(package, 0) == 0) {
    const std::string rest = uri.substr(package.size());
    const size_t slash = rest.find('/');
    const std::string name = rest.substr(0, slash);
    const std::string inside = slash == std::string::npos ? "" : rest.substr(slash + 1);
    for (const auto& dir : package_paths) candidates.push_back(fs::path(dir) / name / inside);
    fs::path up = folder;
    for (int i = 0; i <= kPackageParentsSearched; ++i, up = up.parent_path()) {
      if (up.filename() == name) candidates.push_back(up / inside);
      candidates.push_back(up / name / inside);
    }
    candidates.push_back(folder / inside);
  } else if (uri.rfind(file, 0) == 0) {
    candidates.push_back(uri.substr(file.size()));
  } else {
    candidates.push_back(fs::path(uri).is_absolute() ? fs::path(uri) : folder / uri);
  }
  for (const auto& c : candidates)
    if (found(c)) return c.lexically_normal().string();
  throw InputError(InputLocation(urdf_path, 0, "mesh " + uri),
                   "mesh file not found (package:// is looked for under --package-path, the "
                   "URDF's folder and its parents)");
}

namespace {

void read_side_gripper(const JsonReader& g, ArmGripper& gripper) {
  gripper.stroke = mm_to_m(g.has("stroke") ? g.positive("stroke") : m_to_mm(gripper.stroke));
  gripper.speed = mm_to_m(g.has("speed") ? g.positive("speed") : m_to_mm(gripper.speed));
  gripper.force = g.has("force") ? g.positive("force") : gripper.force;
  gripper.go_time = g.has("go_time") ? g.positive("go_time") : gripper.go_time;
  g.finish();
}

/// The side file `ARM.vdt.json`: tool link, joint speeds, gripper, allowed contacts.
void read_side_file(const std::string& urdf_path, std::string& tool_link,
                    std::vector<double>& speeds, std::vector<std::pair<std::string, std::string>>& allowed,
                    ArmGripper& gripper) {
  fs::path side = fs::path(urdf_path);
  side.replace_extension(".vdt.json");
  if (!fs::exists(side)) return;
  const Json doc = load_json_file(side.string(), kMaxSideFileBytes);
  const JsonReader r(doc, InputLocation(side.string()));
  if (r.string("format") != kSideFormat) r.fail("format", std::string("must be \"") + kSideFormat + "\"");
  if (r.integer("version") != kSideVersion) r.fail("version", "must be 1");
  check_units(r, "mm", "deg");
  tool_link = r.string_or("tool_link", "");
  if (r.has("joint_speeds")) speeds = r.numbers("joint_speeds");
  if (r.has("gripper")) read_side_gripper(r.object("gripper"), gripper);
  if (r.has("allowed_contacts")) {
    const Json& pairs = r.raw("allowed_contacts");
    if (!pairs.is_array()) r.fail("allowed_contacts", "must be an array of [link, link] pairs");
    for (const Json& p : pairs) {
      if (!p.is_array() || p.size() != 2 || !p[0].is_string() || !p[1].is_string())
        r.fail("allowed_contacts", "each entry must be a pair of link names");
      allowed.emplace_back(p[0].get<std::string>(), p[1].get<std::string>());
    }
  }
  r.finish();
}

/// The chain to the tool link, the fingers below it, the default gripper.
void resolve_chain(ArmDescription& arm, const std::string& tool_link, const std::string& path) {
  arm.tool_link = tool_link.empty() ? default_tool_link(arm) : arm.find_link(tool_link);
  if (arm.tool_link < 0)
    throw InputError(InputLocation(path, 0, "tool_link"),
                     tool_link.empty() ? "the URDF has no link that can be the tool"
                                       : "no link called \"" + tool_link + "\"");
  for (int j : path_to(arm, arm.tool_link)) {
    if (!arm.joints[j].movable()) continue;
    if (arm.joints[j].mimic >= 0)
      throw InputError(InputLocation(path, 0, "joint " + arm.joints[j].name),
                       "a mimic joint on the chain to the tool link is not supported");
    arm.chain.push_back(j);
  }
  if (arm.chain.empty() || arm.dof() > kMaxArmJoints)
    throw InputError(InputLocation(path, 0, "tool_link " + arm.links[arm.tool_link].name),
                     "the chain to the tool has " + std::to_string(arm.dof()) +
                         " movable joints; vdt moves 1 to " + std::to_string(kMaxArmJoints));
  const int last_link = arm.joints[arm.chain.back()].child_link;
  for (size_t j = 0; j < arm.joints.size(); ++j) {
    if (!arm.joints[j].movable() || std::count(arm.chain.begin(), arm.chain.end(), int(j))) continue;
    const std::vector<int> p = path_to(arm, arm.joints[j].child_link);
    const bool below = std::any_of(p.begin(), p.end(), [&](int k) { return arm.joints[k].parent_link == last_link; });
    if (below) arm.gripper.joints.push_back(static_cast<int>(j));
  }
  arm.gripper.modelled = !arm.gripper.joints.empty();
}

}  // namespace

ArmDescription parse_urdf_arm(const std::string& text, const std::string& path,
                              const UrdfOptions& options) {
  static const QuietConsole quiet;
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(text);
  if (!model || !model->getRoot())
    throw InputError(InputLocation(path), "not a URDF that urdfdom can read (check the XML, "
                                          "that every joint names existing links, and one root link)");
  ArmDescription arm;
  arm.name = model->getName();
  arm.source_path = path;
  arm.content_hash = content_hash(text);
  arm.gripper = {{}, false, kDefaultGripperStroke, kDefaultGripperSpeed, kDefaultGripperForce, kDefaultGoTime};
  read_tree(*model, path, options, arm);

  std::string tool_link = options.tool_link;
  std::string side_tool;
  std::vector<double> speeds;
  std::vector<std::pair<std::string, std::string>> allowed;
  read_side_file(path, side_tool, speeds, allowed, arm.gripper);
  if (tool_link.empty()) tool_link = side_tool;
  resolve_chain(arm, tool_link, path);

  if (!speeds.empty()) {
    if (static_cast<int>(speeds.size()) != arm.dof())
      throw InputError(InputLocation(path, 0, "joint_speeds"),
                       "gives " + std::to_string(speeds.size()) + " speeds for " +
                           std::to_string(arm.dof()) + " joints");
    for (int i = 0; i < arm.dof(); ++i) {
      ArmJoint& j = arm.joints[arm.chain[i]];
      if (!(speeds[i] > 0)) throw InputError(InputLocation(path, 0, "joint_speeds"), "must be positive");
      j.max_speed = j.angular() ? deg_to_rad(speeds[i]) : mm_to_m(speeds[i]);
    }
  }
  for (const ArmJoint& j : arm.joints) arm.allowed_contacts.emplace_back(j.parent_link, j.child_link);
  for (const auto& [a, b] : allowed) {
    const int ia = arm.find_link(a);
    const int ib = arm.find_link(b);
    if (ia < 0 || ib < 0)
      throw InputError(InputLocation(path, 0, "allowed_contacts"),
                       "no link called \"" + (ia < 0 ? a : b) + "\"");
    arm.allowed_contacts.emplace_back(ia, ib);
  }
  return arm;
}

ArmDescription load_urdf_arm(const std::string& path, const UrdfOptions& options) {
  return parse_urdf_arm(read_text_file(path, kMaxUrdfFileBytes), path, options);
}

}  // namespace vdt
