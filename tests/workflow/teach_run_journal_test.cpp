// A journal that cannot be written (a full disk; here a file-size limit,
// which fails the write the same way) must not lose the session's work
// (issue 27, item 7): a run from a trace goes on without it, a live run ends
// at once, and both keep their program.

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <csignal>
#include <cstdlib>
#include <fstream>

#include "support/bundled_files.hpp"
#include "support/temp_dir.hpp"
#include "vdt/core/error.hpp"
#include "vdt/hand/sample_source.hpp"
#include "vdt/workflow/teach_run.hpp"

namespace vdt {
namespace {

// Largest file the child processes below may write [bytes]: the journal's
// header (the scene) fits, its waypoints do not.
constexpr rlim_t kFileSizeLimit = 16 * 1024;

// In a child: writes past kFileSizeLimit fail with EFBIG (no SIGXFSZ).
void limit_file_size() {
  std::signal(SIGXFSZ, SIG_IGN);
  const rlimit limit{kFileSizeLimit, kFileSizeLimit};
  if (::setrlimit(RLIMIT_FSIZE, &limit) != 0)
    std::_Exit(4);
}

// Exits 0 when the run kept its program and said why the journal stopped.
[[noreturn]] void exit_with(const workflow::TeachRun& run) {
  const bool ok = !run.journal_failure.empty() && !run.program.waypoints.empty() &&
                  run.journal_failure.find("File too large") != std::string::npos;
  std::_Exit(ok ? 0 : 3);
}

TEST(TeachRunJournal, ATraceRunGoesOnWithoutAJournalThatCannotBeWritten) {
  const test::TempDir dir;
  const std::string journal = dir.file("out.json.journal");
  EXPECT_EXIT(
      {
        limit_file_size();
        const Scene scene = load_scene(test::default_scene_path());
        std::ifstream in(test::default_trace_path());
        workflow::TeachRunOptions run;
        run.trace_name = test::default_trace_path();
        run.journal_path = journal;
        int warnings = 0;
        run.warn = [&](const std::string&) { ++warnings; };
        const workflow::TeachRun taught =
            workflow::teach_from_trace(load_scene_robot(scene), scene, in, TeachOptions{}, run);
        if (warnings != 1)
          std::_Exit(5);
        exit_with(taught);
      },
      ::testing::ExitedWithCode(0), "");
}

TEST(TeachRunJournal, ALiveRunEndsWithItsProgramWhenTheJournalFails) {
  const test::TempDir dir;
  const std::string journal = dir.file("out.json.journal");
  EXPECT_EXIT(
      {
        limit_file_size();
        const Scene scene = load_scene(test::default_scene_path());
        auto workspace = std::make_unique<workflow::TeachWorkspace>(scene, load_scene_robot(scene),
                                                                    TeachOptions{});
        const auto source =
            hand::open_sample_source("trace:" + test::default_trace_path() + "?rate=20");
        const std::atomic<bool> stop{false};
        LiveTeachResult result;
        const workflow::TeachRun taught = workflow::teach_live(
            std::move(workspace), *source, "test", {journal, false}, {}, stop, {}, result);
        if (result.end != LiveEnd::Stopped)
          std::_Exit(6);
        exit_with(taught);
      },
      ::testing::ExitedWithCode(0), "");
}

}  // namespace
}  // namespace vdt
