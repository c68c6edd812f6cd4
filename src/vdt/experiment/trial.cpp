#include "vdt/experiment/trial.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "vdt/core/atomic_file.hpp"
#include "vdt/core/units.hpp"
#include "vdt/workflow/teach_run.hpp"

namespace vdt::experiment::internal {

using J = nlohmann::ordered_json;

double r3(double v) {
  return std::round(v * 1000.0) / 1000.0;
}

Taught teach(const RobotModel& robot, const Scene& scene,
             const std::vector<hand::HandSample>& trace, const TeachOptions& options) {
  Taught out;
  int grasps = 0, captures = 0;
  size_t events = 0;
  // The key moments, seen after each sample.
  const auto after_step = [&](size_t i, const TeachSession& session) {
    if (session.counters().grasps > grasps)
      out.grasp_samples.push_back(static_cast<int>(i));
    if (session.counters().aux_captures > captures)
      out.capture_samples.push_back(static_cast<int>(i));
    for (; events < session.program().events.size(); ++events)
      if (session.program().events[events].action == GripperAction::Open &&
          !session.program().events[events].object.empty())
        out.release_samples.push_back(static_cast<int>(i));
    grasps = session.counters().grasps;
    captures = session.counters().aux_captures;
  };
  const workflow::TeachRun run =
      workflow::teach_from_samples(robot, scene, trace, options, after_step);
  out.program = run.program;
  out.counters = run.session->counters();
  for (size_t i = 0; i < scene.objects.size(); ++i)
    out.final_poses.push_back(run.session->object_pose(static_cast<int>(i)));
  return out;
}

double signed_gap(const RobotModel& robot, const Scene& scene, const std::vector<Isometry3d>& poses,
                  int a, int b) {
  CollisionWorld world(robot, scene.objects);
  for (size_t i = 0; i < poses.size(); ++i)
    world.set_pose(world.object_body(static_cast<int>(i)), poses[i]);
  const int ba = world.object_body(a), bb = world.object_body(b);
  if (world.collide(ba, bb))
    return -world.penetration(ba, bb);
  return world.distance(ba, bb);
}

void write_trace(const std::string& path, const std::vector<hand::HandSample>& trace,
                 const std::string& source, const std::string& scene) {
  std::ostringstream ss;
  hand::TraceWriter w(ss);
  w.write_header({source, scene});
  for (const auto& s : trace)
    w.write(s);
  write_file_atomically(path, ss.str());
}

J stats_json(const std::vector<double>& values_m) {
  double sum = 0, mx = 0, sum_signed = 0;
  for (double v : values_m) {
    sum += std::abs(v);
    sum_signed += v;
    mx = std::max(mx, std::abs(v));
  }
  const double n = values_m.empty() ? 1.0 : static_cast<double>(values_m.size());
  J raw = J::array();
  for (double v : values_m)
    raw.push_back(r3(m_to_mm(v)));
  return {{"mean", r3(m_to_mm(sum / n))},
          {"max", r3(m_to_mm(mx))},
          {"mean_signed", r3(m_to_mm(sum_signed / n))},
          {"values", raw}};
}

J signed_stats_json(const std::vector<double>& values_m) {
  if (values_m.empty())
    return {{"mean", 0.0}, {"min", 0.0}, {"max", 0.0}, {"overlaps", 0}};
  double sum = 0;
  int overlaps = 0;
  for (double v : values_m) {
    sum += v;
    overlaps += v < 0;
  }
  const auto [lo, hi] = std::minmax_element(values_m.begin(), values_m.end());
  return {{"mean", r3(m_to_mm(sum / static_cast<double>(values_m.size())))},
          {"min", r3(m_to_mm(*lo))},
          {"max", r3(m_to_mm(*hi))},
          {"overlaps", overlaps}};
}

double abs_mean_mm(const std::vector<double>& values_m) {
  double sum = 0;
  for (double v : values_m)
    sum += std::abs(v);
  return r3(m_to_mm(sum / std::max<size_t>(1, values_m.size())));
}

J mean_max_json(const std::vector<double>& values) {
  double sum = 0, mx = 0;
  for (double v : values) {
    sum += v;
    mx = std::max(mx, v);
  }
  return {{"mean", r3(sum / std::max<size_t>(1, values.size()))}, {"max", r3(mx)}};
}

}  // namespace vdt::experiment::internal
