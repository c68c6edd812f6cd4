#pragma once
// Runs the vdt command-line tool for a test and collects its exit code and output.

#include <filesystem>
#include <string>

namespace vdt::test {

/// What a run of vdt did.
struct CliRun {
  int code = -1;    ///< exit code (-1 when killed)
  std::string out;  ///< stdout
  std::string err;  ///< stderr
};

/// Runs `vdt ARGS` (the build's vdt) through the shell with stdout and stderr
/// captured in files in `dir`.
CliRun run_vdt(const std::string& args, const std::filesystem::path& dir);

}  // namespace vdt::test
