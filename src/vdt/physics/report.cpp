#include "vdt/physics/report.hpp"

#include <cmath>

namespace vdt::physics {

namespace {

double round6(double v) {
  return std::round(v * 1e6) / 1e6;
}

}  // namespace

std::string engine_version_text(int version) {
  return std::to_string(version / 100) + "." + std::to_string(version / 10 % 10) + "." +
         std::to_string(version % 10);
}

nlohmann::ordered_json physics_to_json(const PhysicsResult& r) {
  return {{"engine", "mujoco"},
          {"version", engine_version_text(r.engine_version)},
          {"timestep_s", round6(r.timestep)},
          {"simulated_s", round6(r.simulated)},
          {"wall_s", round6(r.wall)}};
}

bool physically_ok(const VerifyReport& replay, const PhysicsResult& physical) {
  return replay.problems.empty() && physical.ok();
}

nlohmann::ordered_json report_to_json(const VerifyReport& replay, const PhysicsResult& physical,
                                      const Scene& scene) {
  // The replay's report over the physical end state: its goals and poses.
  VerifyReport combined = replay;
  combined.goals = physical.goals;
  combined.final_object_poses.clear();
  for (const ObjectEnd& e : physical.objects)
    combined.final_object_poses.push_back(e.X_WO);
  combined.problems.insert(combined.problems.end(), physical.problems.begin(),
                           physical.problems.end());
  nlohmann::ordered_json json = vdt::report_to_json(combined, scene);
  json["physics"] = physics_to_json(physical);
  return json;
}

}  // namespace vdt::physics
