#pragma once
/// Pieces every experiment run shares (internal to vdt_experiment): teaching a
/// trace through the workflow, with the key moments noted, the signed gap
/// between two parts, the trace file, and the summary's statistics.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "vdt/hand/trace.hpp"
#include "vdt/program/program.hpp"
#include "vdt/teach/session.hpp"

namespace vdt::experiment::internal {

/// One teaching run over a trace, with the sample indices of its key moments.
struct Taught {
  Program program;
  TeachCounters counters;
  std::vector<Isometry3d> final_poses;  ///< per scene object, after the last sample [m]
  std::vector<int> grasp_samples, release_samples, capture_samples;
};

/// Teaches `trace` with workflow::teach_from_samples (as `vdt teach` does).
Taught teach(const RobotModel& robot, const Scene& scene,
             const std::vector<hand::HandSample>& trace, const TeachOptions& options);

/// Signed gap [m] between objects a and b at the given poses: their distance,
/// or minus the penetration when they overlap.
double signed_gap(const RobotModel& robot, const Scene& scene, const std::vector<Isometry3d>& poses,
                  int a, int b);

/// Writes a trace file (format vdt-hand-trace) atomically.
void write_trace(const std::string& path, const std::vector<hand::HandSample>& trace,
                 const std::string& source, const std::string& scene);

/// v rounded to 3 decimals.
double r3(double v);

/// Magnitudes of values [m] in mm: {"mean", "max", "mean_signed", "values"}.
nlohmann::ordered_json stats_json(const std::vector<double>& values_m);

/// Signed values [m] in mm: {"mean", "min", "max", "overlaps"} (overlaps:
/// how many are negative).
nlohmann::ordered_json signed_stats_json(const std::vector<double>& values_m);

/// Mean of |v| [m] in mm, rounded to 3 decimals.
double abs_mean_mm(const std::vector<double>& values_m);

/// {"mean", "max"} of values (unit as given), rounded to 3 decimals.
nlohmann::ordered_json mean_max_json(const std::vector<double>& values);

}  // namespace vdt::experiment::internal
