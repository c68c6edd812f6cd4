#include "vdt/workflow/edit.hpp"

#include <algorithm>
#include <array>
#include <utility>

namespace vdt::workflow {

namespace {

/// EditKind <-> name, the one table used both ways.
constexpr std::array<std::pair<EditKind, std::string_view>, 6> kEditKindNames = {{
    {EditKind::DeleteWaypoint, "delete_waypoint"},
    {EditKind::SetWaypoint, "set_waypoint"},
    {EditKind::InsertWaypoint, "insert_waypoint"},
    {EditKind::MoveEvent, "move_event"},
    {EditKind::SetMotion, "set_motion"},
    {EditKind::Teach, "teach"},
}};

/// Time of an inserted waypoint after the last one [s].
constexpr double kInsertAfterLastS = 1.0;

EditResult refuse(std::string reason) {
  return {false, std::move(reason)};
}

std::string waypoint_range(const Program& p) {
  return "waypoint " +
         std::string(p.waypoints.empty() ? "none" : "0.." + std::to_string(p.waypoints.size() - 1));
}

bool valid_index(const Program& p, int index) {
  return index >= 0 && static_cast<size_t>(index) < p.waypoints.size();
}

/// Problems an edit must not add: the arm's own (a collision, a joint range,
/// an unreachable straight segment).
bool guarded(ProblemKind kind) {
  return kind == ProblemKind::Collision || kind == ProblemKind::JointLimit ||
         kind == ProblemKind::Unreachable;
}

bool same_problem(const Problem& a, const Problem& b) {
  return a.kind == b.kind && a.parts == b.parts;
}

/// Sets each waypoint's "held" from the events before it: a close holds its
/// object from its waypoint on (the next one), an open ends it.
void derive_held(Program& p) {
  std::string held = p.waypoints.empty() ? "" : p.waypoints.front().held;
  size_t e = 0;
  for (size_t i = 0; i < p.waypoints.size(); ++i) {
    p.waypoints[i].held = held;
    for (; e < p.events.size() && p.events[e].waypoint == static_cast<int>(i); ++e)
      held = p.events[e].action == GripperAction::Close ? p.events[e].object : "";
  }
}

}  // namespace

std::string_view to_string(EditKind kind) {
  for (const auto& [k, name] : kEditKindNames)
    if (k == kind)
      return name;
  return "?";
}

bool edit_kind_from_string(std::string_view name, EditKind* kind) {
  for (const auto& [k, n] : kEditKindNames)
    if (n == name) {
      *kind = k;
      return true;
    }
  return false;
}

EditResult EditChecker::check(const Program& original, const Program& edited) const {
  if (!scene_)
    return {};
  // Replay both; every guarded problem of the edit must have been there before.
  const VerifyReport before = verify_program(original, *scene_, *robot_);
  const VerifyReport after = verify_program(edited, *scene_, *robot_);
  for (const Problem& p : after.problems) {
    if (!guarded(p.kind))
      continue;
    const bool known = std::any_of(before.problems.begin(), before.problems.end(),
                                   [&](const Problem& q) { return same_problem(p, q); });
    if (!known)
      return refuse(std::string(to_string(p.kind)) + ": " + p.message);
  }
  return {};
}

EditResult delete_waypoint(const Program& program, int index, Program* edited) {
  if (!valid_index(program, index))
    return refuse("no waypoint " + std::to_string(index) + " (" + waypoint_range(program) + ")");
  if (program.waypoints.size() == 1)
    return refuse("the program's only waypoint cannot be deleted");
  for (const GripperEvent& e : program.events)
    if (e.waypoint == index)
      return refuse("waypoint " + std::to_string(index) +
                    " has a gripper event: move the event first");
  Program p = program;
  p.waypoints.erase(p.waypoints.begin() + index);
  for (GripperEvent& e : p.events)
    if (e.waypoint > index)
      --e.waypoint;
  *edited = std::move(p);
  return {};
}

EditResult set_waypoint_pose(const RobotModel& robot, const Program& program, int index,
                             const Pose5& pose, Program* edited) {
  if (!valid_index(program, index))
    return refuse("no waypoint " + std::to_string(index) + " (" + waypoint_range(program) + ")");
  const Waypoint& from = program.waypoints[index];
  const IkResult ik = solve_ik(robot, pose, from.q);
  if (!ik.ok())
    return refuse(
        std::string(ik.failure == IkFailure::JointLimit ? "joint limit: " : "unreachable: ") +
        ik.message(robot));
  Program p = program;
  p.waypoints[index].q = ik.q;
  p.waypoints[index].pose = tool_pose5(robot, ik.q);
  *edited = std::move(p);
  return {};
}

EditResult insert_waypoint(const RobotModel& robot, const Program& program, int after,
                           const Joints& q, double opening, Program* edited) {
  if (after < -1 || after >= static_cast<int>(program.waypoints.size()))
    return refuse("cannot insert after waypoint " + std::to_string(after) + " (" +
                  waypoint_range(program) + ")");
  if (!robot.within_limits(q))
    return refuse("joint limit: the robot's joints are outside their ranges");
  const auto& w = program.waypoints;
  const size_t at = static_cast<size_t>(after + 1);
  Waypoint inserted;
  inserted.q = q;
  inserted.pose = tool_pose5(robot, q);
  inserted.opening = opening;
  // Midway in time between its neighbours.
  if (w.empty())
    inserted.t = 0;
  else if (at == w.size())
    inserted.t = w.back().t + kInsertAfterLastS;
  else if (at == 0)
    inserted.t = w.front().t;
  else
    inserted.t = 0.5 * (w[at - 1].t + w[at].t);
  inserted.held = at == 0 ? (w.empty() ? "" : w.front().held) : w[at - 1].held;
  Program p = program;
  p.waypoints.insert(p.waypoints.begin() + static_cast<long>(at), inserted);
  for (GripperEvent& e : p.events)
    if (e.waypoint >= static_cast<int>(at))
      ++e.waypoint;
  *edited = std::move(p);
  return {};
}

EditResult move_event(const Program& program, int event, int waypoint, Program* edited) {
  if (event < 0 || static_cast<size_t>(event) >= program.events.size())
    return refuse("no gripper event " + std::to_string(event));
  if (!valid_index(program, waypoint))
    return refuse("no waypoint " + std::to_string(waypoint) + " (" + waypoint_range(program) + ")");
  Program p = program;
  p.events[event].waypoint = waypoint;
  p.events[event].t = p.waypoints[waypoint].t;
  std::stable_sort(
      p.events.begin(), p.events.end(),
      [](const GripperEvent& a, const GripperEvent& b) { return a.waypoint < b.waypoint; });
  derive_held(p);
  *edited = std::move(p);
  return {};
}

EditResult set_motion(const Program& program, int index, Motion motion, Program* edited) {
  if (!valid_index(program, index) || index == 0)
    return refuse("no segment ends at waypoint " + std::to_string(index) +
                  " (the first waypoint has none)");
  Program p = program;
  p.waypoints[index].motion = motion;
  *edited = std::move(p);
  return {};
}

void EditHistory::push(EditStep step) {
  undo_.push_back(std::move(step));
  redo_.clear();
}

const EditStep* EditHistory::undo() {
  if (undo_.empty())
    return nullptr;
  redo_.push_back(std::move(undo_.back()));
  undo_.pop_back();
  return &redo_.back();
}

const EditStep* EditHistory::redo() {
  if (redo_.empty())
    return nullptr;
  undo_.push_back(std::move(redo_.back()));
  redo_.pop_back();
  return &undo_.back();
}

void EditHistory::assign(std::vector<EditStep> undo, std::vector<EditStep> redo) {
  undo_ = std::move(undo);
  redo_ = std::move(redo);
}

void EditHistory::clear() {
  undo_.clear();
  redo_.clear();
}

}  // namespace vdt::workflow
