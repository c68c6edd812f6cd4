// vdt fk / vdt ik: forward and inverse kinematics from the command line;
// vdt robot: the robot description for other tools (URDF).

#include <iostream>
#include <memory>

#include "cli_util.hpp"
#include "commands.hpp"
#include "vdt/core/error.hpp"
#include "vdt/core/units.hpp"
#include "vdt/core/atomic_file.hpp"
#include "vdt/robot/arm_kinematics.hpp"
#include "vdt/robot/kinematics.hpp"
#include "vdt/robot/urdf.hpp"
#include "vdt/robot/urdf_reader.hpp"

namespace vdt::cli {

namespace {

struct KinematicsOptions {
  std::vector<std::string> values;
  double tool_length_mm = -1;
  std::string robot = "rv-m1";
  std::string tool_link;                   ///< URDF robots only
  std::vector<std::string> package_paths;  ///< URDF robots only
};

void add_common(CLI::App* cmd, KinematicsOptions& o) {
  cmd->add_option("--tool-length", o.tool_length_mm,
                  "Flange to fingertip centre [mm] (default: the robot description's, 110)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--robot", o.robot, "Robot description: a name, a path to a JSON file, or a URDF (ARM.urdf)")
      ->capture_default_str();
}

/// --tool-link and --package-path, for a robot given as a URDF.
void add_urdf_options(CLI::App* cmd, KinematicsOptions& o) {
  cmd->add_option("--tool-link", o.tool_link,
                  "URDF robots: the tool link (default: the side file's, else tool0 when the URDF has\n"
                  "it (REP 199's flange frame, z out of the flange), else the leaf link with the most\n"
                  "movable joints above it that is not behind a finger, docs/robots.md)");
  cmd->add_option("--package-path", o.package_paths,
                  "URDF robots: a folder holding packages for package:// mesh paths (repeatable)");
}

RobotModel load(const KinematicsOptions& o) {
  if (!o.tool_link.empty() || !o.package_paths.empty())
    throw InputError(InputLocation("", 0, "--tool-link"),
                     "--tool-link and --package-path are for a robot given as a URDF (--robot ARM.urdf)");
  return load_robot_model(o.robot, o.tool_length_mm > 0 ? mm_to_m(o.tool_length_mm) : -1);
}

ArmDescription load_arm(const KinematicsOptions& o) {
  if (o.tool_length_mm > 0)
    throw InputError(InputLocation("", 0, "--tool-length"),
                     "--tool-length is for the RV-M1; a URDF robot's tool is its --tool-link");
  return load_urdf_arm(o.robot, {o.tool_link, o.package_paths});
}

/// Checks that `count` values were given, naming what they are.
void expect_count(const KinematicsOptions& o, size_t count, const std::string& what) {
  if (o.values.size() != count)
    throw InputError(InputLocation("", 0, what),
                     "expected " + std::to_string(count) + " values, got " +
                         std::to_string(o.values.size()));
}

/// {"position": [mm], "quaternion": [w, x, y, z]} of a pose, w >= 0.
nlohmann::ordered_json pose_json(const Isometry3d& X) {
  Quaterniond r(X.linear());
  r.normalize();
  if (r.w() < 0) r.coeffs() *= -1;
  const Vector3d p = X.translation();
  return {{"position", {tidy(m_to_mm(p.x())), tidy(m_to_mm(p.y())), tidy(m_to_mm(p.z()))}},
          {"quaternion", {tidy(r.w()), tidy(r.x()), tidy(r.y()), tidy(r.z())}}};
}

/// A chain joint's value from the command line: degrees or millimetres.
double joint_from_cli(const ArmJoint& j, double value) {
  return j.type == ArmJointType::Prismatic ? mm_to_m(value) : deg_to_rad(value);
}
double joint_to_cli(const ArmJoint& j, double value) {
  return j.type == ArmJointType::Prismatic ? m_to_mm(value) : rad_to_deg(value);
}

ExitCode fk_urdf(const KinematicsOptions& o) {
  const ArmDescription arm = load_arm(o);
  expect_count(o, static_cast<size_t>(arm.dof()), "Q1..Q" + std::to_string(arm.dof()));
  ArmJoints q(arm.dof());
  for (int i = 0; i < arm.dof(); ++i)
    q[i] = joint_from_cli(arm.joints[arm.chain[i]], parse_number(o.values[i], "Q" + std::to_string(i + 1)));
  print_json(pose_json(arm_tool_pose(arm, q)));
  if (!arm_within_limits(arm, q))
    std::cerr << "warning: the joints lie outside the robot's ranges\n";
  return kExitOk;
}

ExitCode ik_urdf(const KinematicsOptions& o) {
  const ArmDescription arm = load_arm(o);
  expect_count(o, 7, "X Y Z QW QX QY QZ");
  static const char* names[] = {"X", "Y", "Z", "QW", "QX", "QY", "QZ"};
  double v[7];
  for (int i = 0; i < 7; ++i) v[i] = parse_number(o.values[i], names[i]);
  const Quaterniond r(v[3], v[4], v[5], v[6]);
  if (r.norm() < 1e-9)
    throw InputError(InputLocation("", 0, "QW QX QY QZ"), "the quaternion must not be zero");
  const Isometry3d X_target = make_pose(Vector3d(mm_to_m(v[0]), mm_to_m(v[1]), mm_to_m(v[2])),
                                        r.normalized().toRotationMatrix());
  const ArmIkResult res = arm_solve_ik(arm, X_target, ArmJoints::Zero(arm.dof()));
  if (!res.ok()) {
    std::cerr << res.message() << "\n";
    return kExitUnreachable;
  }
  nlohmann::ordered_json joints = nlohmann::ordered_json::array();
  for (int i = 0; i < arm.dof(); ++i) joints.push_back(tidy(joint_to_cli(arm.joints[arm.chain[i]], res.q[i])));
  print_json({{"joints", joints}});
  return kExitOk;
}

}  // namespace

namespace {

// vdt fk J1 J2 J3 J4 J5 (or Q1..QN with --robot ARM.urdf)
void add_fk(CLI::App& app) {
  auto fk_opts = std::make_shared<KinematicsOptions>();
  CLI::App* fk = app.add_subcommand(
      "fk",
      "Forward kinematics: joint angles [deg] to the tool pose.\n"
      "Prints {\"x\",\"y\",\"z\" [mm], \"pitch\",\"roll\" [deg], \"position\" [mm],\n"
      "\"quaternion\" [w, x, y, z]} of the fingertip centre. With --robot ARM.urdf: Q1..QN\n"
      "(the movable joints from the root link to the tool link; revolute in deg, prismatic\n"
      "in mm) to {\"position\", \"quaternion\"} of the tool link in the root link's frame.");
  fk->add_option("joints", fk_opts->values, "J1 J2 J3 J4 J5 [deg], or Q1..QN for a URDF robot")
      ->expected(1, kMaxArmJoints)
      ->required();
  add_common(fk, *fk_opts);
  add_urdf_options(fk, *fk_opts);
  set_action(fk, [fk_opts]() {
    if (is_urdf_path(fk_opts->robot)) return fk_urdf(*fk_opts);
    expect_count(*fk_opts, kNumJoints, "J1 J2 J3 J4 J5");
    Joints q;
    for (int j = 0; j < kNumJoints; ++j)
      q[j] = deg_to_rad(parse_number(fk_opts->values[j], "J" + std::to_string(j + 1)));
    const RobotModel model = load(*fk_opts);
    const Pose5 pose = tool_pose5(model, q);
    print_json({{"x", tidy(m_to_mm(pose.p_WT.x()))},
                {"y", tidy(m_to_mm(pose.p_WT.y()))},
                {"z", tidy(m_to_mm(pose.p_WT.z()))},
                {"pitch", tidy(rad_to_deg(pose.pitch))},
                {"roll", tidy(rad_to_deg(pose.roll))},
                {"position", pose_json(tool_pose(model, q))["position"]},
                {"quaternion", pose_json(tool_pose(model, q))["quaternion"]}});
    if (!model.within_limits(q))
      std::cerr << "warning: the joints lie outside the robot's ranges\n";
    return kExitOk;
  });
}

// vdt ik X Y Z PITCH ROLL (or X Y Z QW QX QY QZ with --robot ARM.urdf)
void add_ik(CLI::App& app) {
  auto ik_opts = std::make_shared<KinematicsOptions>();
  CLI::App* ik = app.add_subcommand(
      "ik",
      "Inverse kinematics: tool pose (X Y Z [mm], PITCH ROLL [deg]) to joint angles.\n"
      "Prints {\"joints\": [J1..J5]} [deg]; exits 3 with the reason on stderr when the\n"
      "pose cannot be reached. With --robot ARM.urdf: X Y Z [mm] QW QX QY QZ (the tool\n"
      "link's pose in the root link's frame) to {\"joints\": [Q1..QN]}, numerically, within\n"
      "the joint limits (not checked for self-collision or the table).");
  ik->add_option("pose", ik_opts->values, "X Y Z [mm] PITCH ROLL [deg], or X Y Z QW QX QY QZ for a URDF robot")
      ->expected(5, 7)
      ->required();
  add_common(ik, *ik_opts);
  add_urdf_options(ik, *ik_opts);
  set_action(ik, [ik_opts]() {
    if (is_urdf_path(ik_opts->robot)) return ik_urdf(*ik_opts);
    expect_count(*ik_opts, 5, "X Y Z PITCH ROLL");
    static const char* names[] = {"X", "Y", "Z", "PITCH", "ROLL"};
    double v[5];
    for (int i = 0; i < 5; ++i)
      v[i] = parse_number(ik_opts->values[i], names[i]);
    const RobotModel model = load(*ik_opts);
    Pose5 target;
    target.p_WT = Vector3d(mm_to_m(v[0]), mm_to_m(v[1]), mm_to_m(v[2]));
    target.pitch = deg_to_rad(v[3]);
    target.roll = deg_to_rad(v[4]);
    const IkResult res = solve_ik(model, target, Joints{});
    if (!res.ok()) {
      std::cerr << res.message(model) << "\n";
      return kExitUnreachable;
    }
    nlohmann::ordered_json joints = nlohmann::ordered_json::array();
    for (double q : res.q)
      joints.push_back(tidy(rad_to_deg(q)));
    print_json({{"joints", joints}});
    return kExitOk;
  });
}

// vdt robot --urdf OUT
void add_robot(CLI::App& app) {
  auto robot_opts = std::make_shared<KinematicsOptions>();
  auto urdf_path = std::make_shared<std::string>();
  CLI::App* robot = app.add_subcommand(
      "robot",
      "The robot description for other tools. --urdf OUT writes it as URDF (SI units):\n"
      "one link per component with its collision and visual shapes (meshes by their\n"
      "files), the arm's joints (J1..J5 on the RV-M1) with their ranges and top speeds,\n"
      "the fingers prismatic (the second mimics the first), the rest fixed. For RViz,\n"
      "MoveIt or any URDF tool; vdt reads it back as the same arm (the RV-M1's with\n"
      "--tool-link hand). Prints {\"urdf\": OUT, \"robot\": NAME}.");
  robot->add_option("--urdf", *urdf_path, "Write the URDF to this file")->required();
  add_common(robot, *robot_opts);
  set_action(robot, [robot_opts, urdf_path]() {
    const RobotModel model = load(*robot_opts);
    write_file_atomically(*urdf_path, robot_to_urdf(model));
    print_json({{"urdf", *urdf_path}, {"robot", model.name}});
    return kExitOk;
  });
}

}  // namespace

void add_kinematics_commands(CLI::App& app) {
  add_fk(app);
  add_ik(app);
  add_robot(app);
}

}  // namespace vdt::cli
