#pragma once
/// The paper's three experiments end to end, headless: the virtual operator's
/// trace, teaching (with the One Euro filter), the program, refinement,
/// verification, the MOVEMASTER export, a storyboard of the key states, and a
/// summary beside the paper's figures.

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "vdt/experiment/operator.hpp"

namespace vdt::experiment {

/// Settings of a run.
struct ExperimentOptions {
  /// 1, 2 or 3 (the paper's section 4.1-4.3); 0: from the scene's goals (a
  /// "touching" goal runs as 2, an "inside" goal as 3, anything else as 1).
  int experiment = 1;
  int trials = 10;                     ///< trials per variant
  uint64_t seed = 1;                   ///< trial k uses seed + k
  std::string out_dir = "experiment";  ///< where everything is written
  std::string scene_path;              ///< default: scenes/experimentN.json in the data tree
  bool pictures = true;                ///< write the storyboard PNGs of the first trial
  int picture_width = 960;             ///< [pixels]
  int picture_height = 540;            ///< [pixels]
  bool show_hand = true;               ///< the storyboard shows the operator's hand
  bool sweep = false;                  ///< experiment 2: also the judgement x bias sweep
  int sweep_trials = 10;               ///< trials per sweep setting and condition
  std::vector<double> sweep_judgement_mm{0, 1, 2, 4, 6, 8};  ///< the sweep's judgement errors [mm]
  std::vector<double> sweep_bias_mm{0, 1, 2, 3};             ///< its stopping-short biases [mm]
  OperatorOptions operator_options;  ///< noise model (its seed is set per trial)
  /// Progress lines (to stderr in the CLI); may be empty.
  std::function<void(const std::string&)> progress;
};

/// Runs the experiment and writes its files; returns summary.json's content.
/// Throws InputError for a bad scene or options.
nlohmann::ordered_json run_experiment(const ExperimentOptions& options);

/// The path of the bundled scene of experiment n (1..3).
std::string experiment_scene_path(int n);

/// The paper's experiment whose bundled scene `path` is (1..3), or 0.
int paper_experiment_of(const std::string& path);

}  // namespace vdt::experiment
