#pragma once
/// The storyboard of one teaching run (internal to vdt_experiment): pictures
/// of its key states, each from a camera framed on the parts of interest,
/// with the operator's hand shown unless asked otherwise.

#include <filesystem>
#include <string>
#include <vector>

#include "vdt/experiment/trial.hpp"

namespace vdt::experiment::internal {

/// How the pictures are made.
struct StoryOptions {
  int width = 960;           ///< [pixels]
  int height = 540;          ///< [pixels]
  bool show_hand = true;     ///< draw the operator's hand
  bool top_at_goal = false;  ///< the goal state from above (bird's-eye, paper Fig. 9(f))
};

/// Renders the key states of the run over `trace` (taught as `taught` was,
/// replayed by an identical deterministic session) into `dir`/story_*.png;
/// returns "file: caption" per picture, in time order.
std::vector<std::string> storyboard(const RobotModel& robot, const Scene& scene,
                                    const std::vector<hand::HandSample>& trace,
                                    const TeachOptions& options, const Taught& taught,
                                    const StoryOptions& story, const std::filesystem::path& dir);

}  // namespace vdt::experiment::internal
