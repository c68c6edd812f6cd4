#pragma once
/// Registration of the vdt subcommands. Each add_* function adds one
/// subcommand (with its --help) to the application and sets its action.

#include <CLI/CLI.hpp>

namespace vdt::cli {

void add_kinematics_commands(CLI::App& app);  // fk, ik, robot
void add_program_commands(CLI::App& app);     // export, import, refine
void add_teach_commands(CLI::App& app);       // teach
void add_operator_commands(CLI::App& app);    // operator
void add_render_commands(CLI::App& app);      // render
void add_gui_commands(CLI::App& app);         // gui
void add_verify_commands(CLI::App& app);      // verify
void add_experiment_commands(CLI::App& app);  // experiment
void add_stream_commands(CLI::App& app);      // stream
void add_driveunit_commands(CLI::App& app);   // drive-unit, send

}  // namespace vdt::cli
