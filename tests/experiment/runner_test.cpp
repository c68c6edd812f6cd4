// The paper's experiments end to end at 2 trials: goals met, the comparisons
// the paper makes, files written, and the same seed giving the same bytes.

#include "vdt/experiment/runner.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "vdt/core/json_reader.hpp"

namespace vdt::experiment {
namespace {

namespace fs = std::filesystem;

class Runner : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("vdt_exp_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  nlohmann::ordered_json run(int n, const std::string& sub, bool pictures = false) {
    ExperimentOptions o;
    o.experiment = n;
    o.trials = 2;
    o.seed = 1;
    o.out_dir = (dir_ / sub).string();
    o.scene_path =
        std::string(VDT_SOURCE_DATA_DIR) + "/../scenes/experiment" + std::to_string(n) + ".json";
    o.pictures = pictures;
    return run_experiment(o);
  }
  fs::path dir_;
};

TEST_F(Runner, Experiment1StacksBothCubesAndDrawsTheStoryboard) {
  const auto s = run(1, "e1", true);
  EXPECT_EQ(s["experiment"], 1);
  EXPECT_EQ(s["trials"], 2);
  EXPECT_EQ(s["success"], 2);
  ASSERT_EQ(s["results"].size(), 2u);
  for (const auto& r : s["results"]) {
    EXPECT_TRUE(r["success"].get<bool>());
    EXPECT_LT(r["refine"]["points_after"].get<int>(), r["refine"]["points_before"].get<int>());
  }
  for (const char* f :
       {"summary.json", "summary.md", "trial1/trace.jsonl", "trial1/program.json",
        "trial1/refined.json", "trial1/verify.json", "trial1/program.txt", "trial2/program.txt"})
    EXPECT_TRUE(fs::exists(dir_ / "e1" / f)) << f;
  // The storyboard: initial, per cube picked / being placed / placed, goal.
  EXPECT_GE(s["pictures"].size(), 8u);
  for (const auto& p : s["pictures"]) {
    const std::string file = p.get<std::string>().substr(0, p.get<std::string>().find(':'));
    ASSERT_TRUE(fs::exists(dir_ / "e1" / file)) << file;
    EXPECT_GT(fs::file_size(dir_ / "e1" / file), 20000u) << file;  // a picture, not a blank
  }
  const std::string md = read_text_file((dir_ / "e1" / "summary.md").string());
  EXPECT_NE(md.find("Goals met"), std::string::npos);
}

TEST_F(Runner, Experiment2WithContactsTouchesBothPlatesAndByEyeDoesNot) {
  const auto s = run(2, "e2");
  EXPECT_EQ(s["success"], 2);
  const auto& gap = s["gap_mm"];
  for (const char* plate : {"object4", "object5"}) {
    EXPECT_LE(gap["contact"][plate]["mean"].get<double>(), 0.1) << plate;
    EXPECT_GT(gap["vision_only"][plate]["mean"].get<double>(),
              gap["contact"][plate]["mean"].get<double>());
  }
  EXPECT_DOUBLE_EQ(gap["paper"]["object4"].get<double>(), 3.2);
  EXPECT_DOUBLE_EQ(gap["paper"]["object5"].get<double>(), 2.1);
}

TEST_F(Runner, Experiment3InsertsWithAuxiliaryLines) {
  const auto s = run(3, "e3");
  EXPECT_EQ(s["success"], 2);
  EXPECT_EQ(s["inserted"]["aux_lines"], 2) << s["results"][0].dump(1);
  EXPECT_LE(s["inserted"]["no_aux_lines"].get<int>(), 2);
}

TEST_F(Runner, TheSameSeedGivesTheSameTracesAndPrograms) {
  run(1, "a");
  run(1, "b");
  for (const char* f :
       {"trial1/trace.jsonl", "trial1/program.json", "trial2/refined.json", "trial2/program.txt"})
    EXPECT_EQ(read_text_file((dir_ / "a" / f).string()), read_text_file((dir_ / "b" / f).string()))
        << f;
}

TEST_F(Runner, BadOptionsAreRefused) {
  ExperimentOptions o;
  o.experiment = 4;
  EXPECT_THROW(run_experiment(o), InputError);
  o.experiment = 1;
  o.trials = 0;
  EXPECT_THROW(run_experiment(o), InputError);
}

}  // namespace
}  // namespace vdt::experiment
