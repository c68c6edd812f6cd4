// vdt fk / vdt ik: forward and inverse kinematics from the command line;
// vdt robot: the robot description for other tools (URDF).

#include <iostream>
#include <memory>

#include "cli_util.hpp"
#include "commands.hpp"
#include "vdt/core/error.hpp"
#include "vdt/core/units.hpp"
#include "vdt/core/atomic_file.hpp"
#include "vdt/robot/kinematics.hpp"
#include "vdt/robot/urdf.hpp"

namespace vdt::cli {

namespace {

struct KinematicsOptions {
  std::vector<std::string> values;
  double tool_length_mm = -1;
  std::string robot = "rv-m1";
};

void add_common(CLI::App* cmd, KinematicsOptions& o) {
  cmd->add_option("--tool-length", o.tool_length_mm,
                  "Flange to fingertip centre [mm] (default: the robot description's, 110)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--robot", o.robot, "Robot description: a name or a path to a JSON file")
      ->capture_default_str();
}

RobotModel load(const KinematicsOptions& o) {
  return load_robot_model(o.robot, o.tool_length_mm > 0 ? mm_to_m(o.tool_length_mm) : -1);
}

}  // namespace

void add_kinematics_commands(CLI::App& app) {
  // vdt fk J1 J2 J3 J4 J5
  auto fk_opts = std::make_shared<KinematicsOptions>();
  CLI::App* fk = app.add_subcommand(
      "fk",
      "Forward kinematics: joint angles [deg] to the tool pose.\n"
      "Prints {\"x\",\"y\",\"z\" [mm], \"pitch\",\"roll\" [deg]} of the fingertip centre.");
  fk->add_option("joints", fk_opts->values, "J1 J2 J3 J4 J5 [deg]")->expected(5)->required();
  add_common(fk, *fk_opts);
  set_action(fk, [fk_opts]() {
    Joints q;
    for (int j = 0; j < kNumJoints; ++j)
      q[j] = deg_to_rad(parse_number(fk_opts->values[j], "J" + std::to_string(j + 1)));
    const RobotModel model = load(*fk_opts);
    const Pose5 pose = tool_pose5(model, q);
    print_json({{"x", tidy(m_to_mm(pose.p_WT.x()))},
                {"y", tidy(m_to_mm(pose.p_WT.y()))},
                {"z", tidy(m_to_mm(pose.p_WT.z()))},
                {"pitch", tidy(rad_to_deg(pose.pitch))},
                {"roll", tidy(rad_to_deg(pose.roll))}});
    if (!model.within_limits(q))
      std::cerr << "warning: the joints lie outside the robot's ranges\n";
    return kExitOk;
  });

  // vdt ik X Y Z PITCH ROLL
  auto ik_opts = std::make_shared<KinematicsOptions>();
  CLI::App* ik = app.add_subcommand(
      "ik",
      "Inverse kinematics: tool pose (X Y Z [mm], PITCH ROLL [deg]) to joint angles.\n"
      "Prints {\"joints\": [J1..J5]} [deg]; exits 3 with the reason on stderr when the\n"
      "pose cannot be reached.");
  ik->add_option("pose", ik_opts->values, "X Y Z [mm] PITCH ROLL [deg]")->expected(5)->required();
  add_common(ik, *ik_opts);
  set_action(ik, [ik_opts]() {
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

  // vdt robot --urdf OUT
  auto robot_opts = std::make_shared<KinematicsOptions>();
  auto urdf_path = std::make_shared<std::string>();
  CLI::App* robot = app.add_subcommand(
      "robot",
      "The robot description for other tools. --urdf OUT writes it as URDF (SI units):\n"
      "one link per component with its collision and visual shapes, J1..J5 revolute with\n"
      "their ranges, the fingers prismatic (the second mimics the first), the rest fixed;\n"
      "for RViz, MoveIt or any URDF tool. Prints {\"urdf\": OUT, \"robot\": NAME}.");
  robot->add_option("--urdf", *urdf_path, "Write the URDF to this file")->required();
  add_common(robot, *robot_opts);
  set_action(robot, [robot_opts, urdf_path]() {
    const RobotModel model = load(*robot_opts);
    write_file_atomically(*urdf_path, robot_to_urdf(model));
    print_json({{"urdf", *urdf_path}, {"robot", model.name}});
    return kExitOk;
  });
}

}  // namespace vdt::cli
