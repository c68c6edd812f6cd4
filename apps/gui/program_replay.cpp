#include "program_replay.hpp"

#include <algorithm>

#include "vdt/core/error.hpp"

namespace vdt::gui {

ProgramReplay::ProgramReplay(Program program, Scene scene, RobotModel robot)
    : program_(std::move(program)), scene_(std::move(scene)), robot_(std::move(robot)) {
  if (program_.waypoints.empty())
    throw InputError({"", 0, "waypoints"}, "the program has no waypoints to replay");
  seek(begin());
}

void ProgramReplay::seek(double t) {
  t_ = std::clamp(t, begin(), end());
  update();
}

void ProgramReplay::advance(double dt) {
  if (!playing)
    return;
  seek(t_ + dt * speed);
  if (t_ >= end())
    playing = false;
}

void ProgramReplay::step_forward() {
  playing = false;
  const auto& w = program_.waypoints;
  const auto next =
      std::upper_bound(w.begin(), w.end(), t_, [](double t, const Waypoint& p) { return t < p.t; });
  seek(next == w.end() ? end() : next->t);
}

void ProgramReplay::step_back() {
  playing = false;
  const auto& w = program_.waypoints;
  const auto first_not_before =
      std::lower_bound(w.begin(), w.end(), t_, [](const Waypoint& p, double t) { return p.t < t; });
  seek(first_not_before == w.begin() ? begin() : std::prev(first_not_before)->t);
}

void ProgramReplay::update() {
  instant_ = viz::program_state_at(robot_, program_, scene_, t_, X_WO_);
}

}  // namespace vdt::gui
