#pragma once
/// Experiment 2's by-eye gap as a curve (internal to vdt_experiment): the
/// operator's judgement error against its stopping-short bias, with and
/// without contact constraints, a few trials each, and the plot sweep.png.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "vdt/experiment/operator.hpp"

namespace vdt::experiment::internal {

/// The sweep's grid and size.
struct SweepOptions {
  std::vector<double> judgement_mm{0, 1, 2, 4, 6, 8};  ///< RMS judgement errors [mm]
  std::vector<double> bias_mm{0, 1, 2, 3};             ///< stopping-short biases [mm]
  int trials = 10;                                     ///< trials per setting and condition
  uint64_t seed = 1;                                   ///< trial k uses seed + k
};

/// The scene's pole and plates (the first "touching" goal's object and faces).
struct PolePlates {
  int pole = -1, plate_a = -1, plate_b = -1;
  std::string name_a, name_b;
};
PolePlates pole_plates(const Scene& scene);

/// Runs the sweep: per setting `{"judgement_mm", "bias_mm", "contact": {...},
/// "vision_only": {...}}`, each condition per plate {"mean", "min", "max",
/// "overlaps"} [mm] plus "abs_mean" (mean magnitude over both plates).
/// `base` gives the other operator settings.
nlohmann::ordered_json run_sweep(const Scene& scene, const RobotModel& robot,
                                 const OperatorOptions& base, const SweepOptions& options,
                                 const std::function<void(const std::string&)>& progress);

/// Draws sweep.png at `path`: mean gap magnitude (both plates) against the
/// judgement error, one line per condition and bias, the paper's figures as
/// dashed lines.
void write_sweep_plot(const std::string& path, const nlohmann::ordered_json& sweep,
                      double paper_a_mm, double paper_b_mm);

/// summary.md's section on the sweep: the table, which settings come closest
/// to the paper's figures, and what is modelled.
std::string sweep_markdown(const nlohmann::ordered_json& sweep, const PolePlates& plates,
                           double paper_a_mm, double paper_b_mm, int trials);

}  // namespace vdt::experiment::internal
