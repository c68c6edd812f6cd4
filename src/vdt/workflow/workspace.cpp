#include "vdt/workflow/workspace.hpp"

namespace vdt::workflow {

namespace {

/// What a segment can have recorded: waypoints and gripper events.
size_t recorded_size(const Program& p) {
  return p.waypoints.size() + p.events.size();
}

}  // namespace

TeachWorkspace::TeachWorkspace(Scene scene, RobotModel robot, TeachOptions options)
    : scene_(std::move(scene)),
      robot_(std::move(robot)),
      options_(options),
      checker_(robot_, &scene_) {
  reset();
}

void TeachWorkspace::reset() {
  session_ = std::make_unique<TeachSession>(robot_, scene_, options_);
  history_.clear();
  frozen_.reset();
  edits_.clear();
  segment_start_.reset();
}

void TeachWorkspace::feed(const hand::HandSample& sample) {
  const bool was_bound = session_->state().bound;
  const size_t events_before = session_->program().events.size();
  session_->step(sample);
  history_.push_back(sample);
  if (replaying_ || frozen_)
    return;
  const size_t index = history_.size() - 1;
  const bool bound = session_->state().bound;
  // A binding or a gripper event begins a segment; letting go ends it.
  if (bound && (!was_bound || session_->program().events.size() != events_before)) {
    close_segment(index);
    open_segment(index);
  } else if (was_bound && !bound) {
    close_segment(history_.size());
  }
}

void TeachWorkspace::step(const hand::HandSample& sample) {
  feed(sample);
}

void TeachWorkspace::open_segment(size_t start) {
  segment_start_ = start;
  segment_size_ = recorded_size(session_->program());
}

void TeachWorkspace::close_segment(size_t end) {
  if (!segment_start_)
    return;
  const size_t start = *segment_start_;
  segment_start_.reset();
  const size_t recorded = recorded_size(session_->program()) - segment_size_;
  if (recorded == 0 || end <= start)
    return;
  // One step: the segment's samples, dropped by undo and fed again by redo.
  EditStep step;
  step.kind = EditKind::Teach;
  step.description = "teach " + std::to_string(recorded) + " waypoint(s) and event(s)";
  step.samples_before = start;
  step.samples.assign(history_.begin() + static_cast<long>(start),
                      history_.begin() + static_cast<long>(end));
  edits_.push(std::move(step));
}

void TeachWorkspace::record() {
  frozen_.reset();
  // A segment in progress goes on from here.
  if (session_->state().bound)
    open_segment(history_.size());
}

void TeachWorkspace::stop() {
  close_segment(history_.size());
  frozen_ = session_->program();
}

const Program& TeachWorkspace::editable() {
  if (!frozen_)
    stop();
  return *frozen_;
}

EditResult TeachWorkspace::apply(EditKind kind, std::string description, const EditResult& result,
                                 Program edited) {
  if (!result.ok)
    return result;
  // The replay must not add a collision, joint range or reach problem.
  const EditResult checked = checker_.check(*frozen_, edited);
  if (!checked.ok)
    return checked;
  EditStep step;
  step.kind = kind;
  step.description = std::move(description);
  step.before = *frozen_;
  step.after = edited;
  frozen_ = std::move(edited);
  edits_.push(std::move(step));
  return {};
}

EditResult TeachWorkspace::delete_waypoint(int index) {
  Program edited;
  const EditResult r = workflow::delete_waypoint(editable(), index, &edited);
  return apply(EditKind::DeleteWaypoint, "delete waypoint " + std::to_string(index), r,
               std::move(edited));
}

EditResult TeachWorkspace::set_waypoint_pose(int index, const Pose5& pose) {
  Program edited;
  const EditResult r = workflow::set_waypoint_pose(robot_, editable(), index, pose, &edited);
  return apply(EditKind::SetWaypoint, "move waypoint " + std::to_string(index), r,
               std::move(edited));
}

EditResult TeachWorkspace::insert_waypoint(int after) {
  Program edited;
  const SessionState& s = session_->state();
  const double opening = s.gripper.opening();
  const EditResult r = workflow::insert_waypoint(robot_, editable(), after, s.q, opening, &edited);
  return apply(EditKind::InsertWaypoint, "insert a waypoint after " + std::to_string(after), r,
               std::move(edited));
}

EditResult TeachWorkspace::move_event(int event, int waypoint) {
  Program edited;
  const EditResult r = workflow::move_event(editable(), event, waypoint, &edited);
  return apply(EditKind::MoveEvent,
               "move event " + std::to_string(event) + " to waypoint " + std::to_string(waypoint),
               r, std::move(edited));
}

EditResult TeachWorkspace::set_motion(int index, Motion motion) {
  Program edited;
  const EditResult r = workflow::set_motion(editable(), index, motion, &edited);
  return apply(EditKind::SetMotion,
               std::string(motion == Motion::Straight ? "straight" : "joint") +
                   " motion to waypoint " + std::to_string(index),
               r, std::move(edited));
}

void TeachWorkspace::refeed(size_t keep) {
  std::vector<hand::HandSample> kept(history_.begin(), history_.begin() + static_cast<long>(keep));
  session_ = std::make_unique<TeachSession>(robot_, scene_, options_);
  history_.clear();
  replaying_ = true;
  for (const hand::HandSample& s : kept)
    feed(s);
  replaying_ = false;
}

const EditStep* TeachWorkspace::undo() {
  if (recording())
    close_segment(history_.size());
  const EditStep* step = edits_.undo();
  if (!step)
    return nullptr;
  if (step->kind == EditKind::Teach) {
    // The session as it was before the segment; recording resumes.
    refeed(std::min(step->samples_before, history_.size()));
    frozen_.reset();
  } else {
    frozen_ = step->before;
  }
  return step;
}

const EditStep* TeachWorkspace::redo() {
  if (recording())
    close_segment(history_.size());
  const EditStep* step = edits_.redo();
  if (!step)
    return nullptr;
  if (step->kind == EditKind::Teach) {
    // The segment's samples again, after the history it began on.
    if (history_.size() > step->samples_before)
      refeed(step->samples_before);
    replaying_ = true;
    for (const hand::HandSample& s : step->samples)
      feed(s);
    replaying_ = false;
    frozen_.reset();
  } else {
    frozen_ = step->after;
  }
  return step;
}

void TeachWorkspace::restore(std::vector<hand::HandSample> history, std::optional<Program> frozen,
                             std::vector<EditStep> undo, std::vector<EditStep> redo) {
  reset();
  history_ = std::move(history);
  refeed(history_.size());
  frozen_ = std::move(frozen);
  edits_.assign(std::move(undo), std::move(redo));
}

}  // namespace vdt::workflow
