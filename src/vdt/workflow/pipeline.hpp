#pragma once
/// The pipeline after teaching, as `vdt refine` / `verify` / `export`, the
/// experiments and the window run it: refinement with shortcuts replayed in
/// the scene, verification by replay, and the export for the drive unit
/// written together with its metadata.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "vdt/movemaster/export.hpp"
#include "vdt/program/refine.hpp"
#include "vdt/verify/verify.hpp"

namespace vdt::workflow {

/// Settings of the pipeline.
struct PipelineOptions {
  RefineOptions refine;
  VerifyOptions verify;
  ExportOptions export_options;
};

/// What the pipeline produced.
struct PipelineResult {
  RefineResult refined;   ///< the refined program
  VerifyReport report;    ///< its verification
  ExportResult exported;  ///< its export (check ok())
};

/// Refines `program` (shortcuts replayed in `scene`), verifies the refined
/// program and exports it. Pure: writes nothing.
PipelineResult refine_verify_export(const Program& program, const Scene& scene,
                                    const RobotModel& robot, const PipelineOptions& options = {});

/// The refinement's shortcut check: replayed in `scene` when the program has
/// one, else the joint ranges only (`warning` then says so).
ShortcutCheck shortcut_check_for(const Program& program, const Scene* scene,
                                 const RobotModel& robot, std::string* warning);

/// Writes an export: the text at `path` and, for MOVEMASTER, its metadata at
/// `path`.meta.json, as one pair (core/atomic_file.hpp: both change or
/// neither). Returns the paths written.
std::vector<std::string> write_export(const std::string& path, const ExportResult& exported);

/// The metadata of the export at `path` (`path`.meta.json), or nullopt when
/// there is none, or when it is stale: it does not record the SHA-256 of the
/// program now at `path` (a process killed between the two renames of
/// write_export leaves a new program beside the old metadata; a version 2
/// file records none). Throws InputError when either file cannot be read or
/// the metadata is not JSON.
std::optional<nlohmann::json> read_export_meta(const std::string& path);

}  // namespace vdt::workflow
