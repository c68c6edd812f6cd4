#include "vdt/teach/live.hpp"

#include <gtest/gtest.h>

#include <deque>

#include "support/trace_builder.hpp"
#include "vdt/core/units.hpp"

namespace vdt {
namespace {

constexpr double kDown = -kPi / 2;

// A source that hands out queued samples at once and then nothing.
class QueueSource final : public hand::SampleSource {
 public:
  std::optional<hand::LiveSample> next(double timeout_s) override {
    ++calls_;
    if (queue_.empty()) {
      if (!finish_when_empty_)
        std::this_thread::sleep_for(std::chrono::duration<double>(timeout_s));
      return std::nullopt;
    }
    hand::LiveSample s{queue_.front(), "", hand::LiveClock::now()};
    queue_.pop_front();
    ++used_;
    return s;
  }
  bool finished() const override { return finish_when_empty_ && queue_.empty(); }
  std::string describe() const override { return "queue"; }
  hand::SourceCounts counts() const override { return {used_, used_, {}}; }

  std::deque<hand::HandSample> queue_;
  bool finish_when_empty_ = false;
  int calls_ = 0;
  std::uint64_t used_ = 0;
};

class Live : public ::testing::Test {
 protected:
  void SetUp() override {
    const RobotModel robot = load_robot_model("rv-m1");
    const IkResult ik = solve_ik(robot, Pose5{Vector3d(0.25, 0.2, 0.15), kDown, 0}, Joints{});
    Json joints = Json::array();
    for (double q : ik.q)
      joints.push_back(rad_to_deg(q));
    scene_ = parse_scene({{"format", "vdt-scene"},
                          {"version", kSceneFormatVersion},
                          {"units", {{"length", "mm"}, {"angle", "deg"}}},
                          {"robot", {{"model", "rv-m1"}, {"tool_length", 110}, {"joints", joints}}},
                          {"objects", Json::array()}},
                         "live-scene.json");
    q0_ = ik.q;
  }
  std::unique_ptr<TeachSession> make() {
    return std::make_unique<TeachSession>(load_scene_robot(scene_), scene_);
  }
  Scene scene_;
  Joints q0_{};
};

TEST_F(Live, StepsTheSameAsAFileLoopUntilTheSourceEnds) {
  auto live = make();
  auto file = make();
  test::TraceBuilder trace(live->robot(), q0_);
  trace.hold(0.05, 1.0).move_to(Vector3d(0.28, 0.15, 0.12), kDown, 0, 0.5, 1.0).hold(0.05, 0.0);
  QueueSource source;
  source.finish_when_empty_ = true;
  for (const auto& s : trace.samples()) {
    source.queue_.push_back(s);
    file->step(s);
  }
  std::atomic<bool> stop{false};
  int callbacks = 0;
  const LiveTeachResult r =
      run_live_teaching(*live, source, {}, stop,
                        [&](const hand::LiveSample&, hand::LiveClock::time_point) { ++callbacks; });
  EXPECT_EQ(r.end, LiveEnd::SourceFinished);
  EXPECT_EQ(callbacks, static_cast<int>(trace.samples().size()));
  EXPECT_EQ(r.counts.used, trace.samples().size());
  EXPECT_EQ(live->state().q, file->state().q);
  EXPECT_EQ(live->program().waypoints.size(), file->program().waypoints.size());
  EXPECT_GT(live->program().waypoints.size(), 10u);
}

TEST_F(Live, WithoutSamplesTheRobotStaysAndTheIdleTimeoutEndsIt) {
  auto session = make();
  QueueSource source;
  std::atomic<bool> stop{false};
  LiveTeachOptions options;
  options.idle_timeout = 0.05;
  const LiveTeachResult r = run_live_teaching(*session, source, options, stop);
  EXPECT_EQ(r.end, LiveEnd::IdleTimeout);
  EXPECT_GE(r.wall_time, 0.05);
  EXPECT_EQ(session->counters().samples, 0);
  EXPECT_EQ(session->state().q, make()->state().q);
}

TEST_F(Live, TheDurationEndsIt) {
  auto session = make();
  QueueSource source;
  std::atomic<bool> stop{false};
  LiveTeachOptions options;
  options.duration = 0.05;
  EXPECT_EQ(run_live_teaching(*session, source, options, stop).end, LiveEnd::Duration);
}

TEST_F(Live, AStopRequestStillUsesTheSamplesThatHaveArrived) {
  auto session = make();
  QueueSource source;
  hand::HandSample s;
  s.flex_count = 5;
  for (int i = 0; i < 5; ++i, s.t += 0.01)
    source.queue_.push_back(s);
  std::atomic<bool> stop{true};
  const LiveTeachResult r = run_live_teaching(*session, source, {}, stop);
  EXPECT_EQ(r.end, LiveEnd::Stopped);
  EXPECT_EQ(session->counters().samples, 5);
}

TEST_F(Live, ThePalmStartsOnTheRobotsHandSoThatAGraspBinds) {
  auto session = make();
  hand::HandSample s;
  s.X_WP = palm_on_robot_hand(*session);
  s.flex_count = 5;
  s.flex.fill(1.0);
  session->step(s);
  EXPECT_TRUE(session->state().bound);
  EXPECT_STREQ(live_end_name(LiveEnd::IdleTimeout), "idle_timeout");
  EXPECT_STREQ(live_end_name(LiveEnd::SourceFinished), "source_finished");
}

}  // namespace
}  // namespace vdt
