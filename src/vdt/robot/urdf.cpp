#include "vdt/robot/urdf.hpp"

#include <cstdio>
#include <sstream>

#include "vdt/core/units.hpp"
#include "vdt/robot/arm.hpp"

namespace vdt {

namespace {

// `text` safe inside an XML attribute.
std::string xml_escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

// `text` as the body of an XML comment, which may hold no "--" (XML 1.0,
// section 2.5): each '-' after a '-' is preceded by a space, and no
// '-' ends it. (Entities mean nothing in a comment, so nothing else changes.)
std::string comment_text(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '-' && !out.empty() && out.back() == '-')
      out += ' ';
    out += c;
  }
  if (!out.empty() && out.back() == '-')
    out += ' ';
  return out;
}

// A number with enough digits to round-trip a double.
std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// <origin xyz rpy/> of a pose [m, rad].
std::string origin(const Isometry3d& X) {
  const Vector3d p = X.translation();
  const Vector3d rpy = matrix_to_rpy(X.linear());
  return "<origin xyz=\"" + num(p.x()) + " " + num(p.y()) + " " + num(p.z()) + "\" rpy=\"" +
         num(rpy.x()) + " " + num(rpy.y()) + " " + num(rpy.z()) + "\"/>";
}

std::string xyz(const Vector3d& v) { return num(v.x()) + " " + num(v.y()) + " " + num(v.z()); }

std::string geometry(const Geometry& g) {
  switch (g.shape) {
    case Geometry::Shape::Box:
      return "<geometry><box size=\"" + xyz(g.size) + "\"/></geometry>";
    case Geometry::Shape::Cylinder:
      return "<geometry><cylinder radius=\"" + num(g.radius) + "\" length=\"" + num(g.length) +
             "\"/></geometry>";
    case Geometry::Shape::Sphere:
      return "<geometry><sphere radius=\"" + num(g.radius) + "\"/></geometry>";
    case Geometry::Shape::Mesh:
      return "<geometry><mesh filename=\"" + xml_escape(g.mesh_path) + "\" scale=\"" +
             xyz(g.mesh_scale) + "\"/></geometry>";
  }
  return "";
}

void write_link(const Component& c, std::ostringstream& out) {
  out << "  <link name=\"" << xml_escape(c.name) << "\">\n";
  for (const Geometry& g : c.geometry) {
    out << "    <visual>" << origin(g.X_LG) << geometry(g) << "<material name=\""
        << xml_escape(c.name) << "_color\"><color rgba=\"" << num(c.color.x()) << " "
        << num(c.color.y()) << " " << num(c.color.z()) << " 1\"/></material></visual>\n";
    out << "    <collision>" << origin(g.X_LG) << geometry(g) << "</collision>\n";
  }
  out << "  </link>\n";
}

// The joint that carries component i from its parent (`parent_name`).
void write_joint(const RobotModel& robot, int i, const std::string& parent_name,
                 std::ostringstream& out) {
  const Component& c = robot.components[i];
  std::string name = c.name + "_fixed", type = "fixed", extra;
  if (c.joint == JointType::Revolute || c.joint == JointType::Prismatic) {
    const int k = c.joint_index;
    name = robot.joint_names[k];
    type = c.joint == JointType::Revolute ? "revolute" : "prismatic";
    // Effort: vdt knows no joint torques; URDF requires the field.
    extra = "<limit lower=\"" + num(robot.lower[k]) + "\" upper=\"" + num(robot.upper[k]) +
            "\" effort=\"0\" velocity=\"" + num(robot.joint_speed[k]) + "\"/>";
  } else if (c.joint == JointType::Finger) {
    name = c.name + "_slide";
    // Each finger moves at half the opening's speed.
    type = "prismatic";
    extra = "<limit lower=\"0\" upper=\"" + num(0.5 * robot.max_opening) +
            "\" effort=\"0\" velocity=\"" + num(0.5 * robot.finger_speed) + "\"/>";
    // The coupled jaws: the second finger follows the first.
    if (i == robot.finger_index[1] && robot.finger_index[0] >= 0)
      extra += "<mimic joint=\"" + xml_escape(robot.components[robot.finger_index[0]].name) +
               "_slide\" multiplier=\"1\" offset=\"0\"/>";
  }
  out << "  <joint name=\"" << xml_escape(name) << "\" type=\"" << type << "\">"
      << "<parent link=\"" << xml_escape(parent_name) << "\"/><child link=\""
      << xml_escape(c.name) << "\"/>" << origin(c.X_PL0);
  if (type != "fixed")
    out << "<axis xyz=\"" << num(c.axis.x()) << " " << num(c.axis.y()) << " " << num(c.axis.z())
        << "\"/>";
  out << extra << "</joint>\n";
}

// Whether component i is a finger of the default gripper vdt gave an arm
// whose URDF has none: not written, so that read back the arm is as given.
bool added_finger(const RobotModel& robot, int i) {
  return robot.arm && !robot.arm->gripper.modelled && robot.components[i].joint == JointType::Finger;
}

}  // namespace

std::string robot_to_urdf(const RobotModel& robot) {
  std::ostringstream out;
  out << "<?xml version=\"1.0\"?>\n"
      << "<!-- " << comment_text(robot.name + " written by `vdt robot` from " +
                                 robot.source_path + "; SI units (m, rad).")
      << " -->\n"
      << "<robot name=\"" << xml_escape(robot.name) << "\">\n";
  int roots = 0;
  for (const Component& c : robot.components)
    roots += c.parent < 0;
  if (roots > 1)
    out << "  <link name=\"world\"/>\n";
  for (int i = 0; i < static_cast<int>(robot.components.size()); ++i)
    if (!added_finger(robot, i))
      write_link(robot.components[i], out);
  for (int i = 0; i < static_cast<int>(robot.components.size()); ++i) {
    const Component& c = robot.components[i];
    if (added_finger(robot, i))
      continue;
    if (c.parent >= 0)
      write_joint(robot, i, robot.components[c.parent].name, out);
    else if (roots > 1)
      write_joint(robot, i, "world", out);
  }
  out << "</robot>\n";
  return out.str();
}

}  // namespace vdt
