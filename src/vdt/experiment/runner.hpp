#pragma once
/// The paper's three experiments end to end, headless: the virtual operator's
/// trace, teaching (with the One Euro filter), the program, refinement,
/// verification, the MOVEMASTER export, a storyboard of the key states, and a
/// summary beside the paper's figures.

#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "vdt/experiment/operator.hpp"

namespace vdt::experiment {

/// Settings of a run.
struct ExperimentOptions {
  int experiment = 1;                  ///< 1, 2 or 3 (the paper's section 4.1-4.3)
  int trials = 10;                     ///< trials per variant
  uint64_t seed = 1;                   ///< trial k uses seed + k
  std::string out_dir = "experiment";  ///< where everything is written
  std::string scene_path;              ///< default: scenes/experimentN.json in the data tree
  bool pictures = true;                ///< write the storyboard PNGs of the first trial
  int picture_width = 960;             ///< [pixels]
  int picture_height = 540;            ///< [pixels]
  OperatorOptions operator_options;    ///< noise model (its seed is set per trial)
  /// Progress lines (to stderr in the CLI); may be empty.
  std::function<void(const std::string&)> progress;
};

/// Runs the experiment and writes its files; returns summary.json's content.
/// Throws InputError for a bad scene or options.
nlohmann::ordered_json run_experiment(const ExperimentOptions& options);

/// The path of the bundled scene of experiment n (1..3).
std::string experiment_scene_path(int n);

}  // namespace vdt::experiment
