#include "vdt/experiment/operator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>

#include "support/cli_runner.hpp"
#include "support/scene_builder.hpp"
#include "support/temp_dir.hpp"
#include "vdt/core/json_reader.hpp"
#include "vdt/core/units.hpp"
#include "vdt/teach/session.hpp"
#include "vdt/verify/verify.hpp"

namespace vdt::experiment {
namespace {

constexpr double kMm = 1e-3;

std::string scene_path(const std::string& name) {
  return std::string(VDT_SOURCE_DATA_DIR) + "/../scenes/" + name;
}

struct Loaded {
  Scene scene;
  RobotModel robot;
};

Loaded load(const std::string& name) {
  Scene scene = load_scene(scene_path(name));
  RobotModel robot = load_scene_robot(scene);
  return {std::move(scene), std::move(robot)};
}

std::string bytes(const std::vector<hand::HandSample>& trace, const OperatorOptions& o) {
  std::ostringstream out;
  hand::TraceWriter writer(out);
  writer.write_header({operator_source(o), "scene.json"});
  for (const auto& s : trace)
    writer.write(s);
  return out.str();
}

// ---------------------------------------------------------------- minimum jerk and Fitts

TEST(MinimumJerk, EndsAtRestAndMonotone) {
  EXPECT_EQ(minimum_jerk(0.0), 0.0);
  EXPECT_EQ(minimum_jerk(1.0), 1.0);
  EXPECT_NEAR(minimum_jerk(0.5), 0.5, 1e-15);
  EXPECT_EQ(minimum_jerk(-0.5), 0.0);  // clamped
  EXPECT_EQ(minimum_jerk(1.5), 1.0);
  // Velocity and acceleration vanish at both ends (finite differences).
  const double h = 1e-4;
  EXPECT_LT(minimum_jerk(h) / h, 1e-6);
  EXPECT_LT((1.0 - minimum_jerk(1.0 - h)) / h, 1e-6);
  // Peak velocity 1.875 at tau = 0.5; symmetric; monotone.
  EXPECT_NEAR((minimum_jerk(0.5 + h) - minimum_jerk(0.5 - h)) / (2 * h), 1.875, 1e-6);
  double previous = 0;
  for (int i = 1; i <= 1000; ++i) {
    const double tau = i / 1000.0;
    const double s = minimum_jerk(tau);
    EXPECT_GE(s, previous);
    EXPECT_NEAR(s + minimum_jerk(1.0 - tau), 1.0, 1e-12);
    previous = s;
  }
}

TEST(ReachDuration, FittsLaw) {
  const OperatorOptions o;
  EXPECT_NEAR(reach_duration(0, 0.01, o), o.fitts_a_s, 1e-12);
  EXPECT_NEAR(reach_duration(0.01, 0.01, o), o.fitts_a_s + o.fitts_b_s, 1e-12);  // one bit
  EXPECT_LT(reach_duration(0.1, 0.01, o), reach_duration(0.2, 0.01, o));
  EXPECT_LT(reach_duration(0.1, 0.01, o), reach_duration(0.1, 0.002, o));
}

// ---------------------------------------------------------------- determinism

// The operator waits for the fingers at the robot's own speed: the RV-M1's
// 40 mm/s by default, and longer for a gripper half as fast.
TEST(Operator, WaitsForTheFingersAtTheRobotsGripperSpeed) {
  Loaded l = load("experiment1.json");
  OperatorOptions o;
  const size_t by_default = operate(l.scene, l.robot, o).size();
  o.grip_speed_mm_s = 40;
  EXPECT_EQ(operate(l.scene, l.robot, o).size(), by_default);
  o.grip_speed_mm_s = 0;
  l.robot.finger_speed *= 0.5;
  EXPECT_GT(operate(l.scene, l.robot, o).size(), by_default + 120);  // a second longer at least
}

TEST(Operator, SameSeedSameBytesOtherSeedOtherBytes) {
  const Loaded l = load("experiment1.json");
  OperatorOptions a;
  a.seed = 7;
  const std::string first = bytes(operate(l.scene, l.robot, a), a);
  const std::string again = bytes(operate(l.scene, l.robot, a), a);
  EXPECT_EQ(first, again);
  OperatorOptions b = a;
  b.seed = 8;
  EXPECT_NE(first, bytes(operate(l.scene, l.robot, b), b));
  // The trace reads back (strictly increasing times, unit quaternions, flex in range).
  std::istringstream in(first);
  hand::TraceReader reader(in, "trace");
  int n = 0;
  while (reader.next())
    ++n;
  EXPECT_GT(n, 1000);
  EXPECT_EQ(reader.header().scene, "scene.json");
}

TEST(OperatorCli, SameSeedSameFile) {
  const test::TempDir dir;
  const auto run = [&](int seed, const std::string& out) {
    const test::CliRun r =
        test::run_vdt("operator --scene " + scene_path("experiment2.json") + " --seed " +
                          std::to_string(seed) + " -o " + dir.file(out),
                      dir.path());
    EXPECT_EQ(r.code, 0) << r.err;
    return read_text_file(dir.file(out));
  };
  const std::string a = run(11, "op_a.jsonl"), b = run(11, "op_b.jsonl");
  EXPECT_GT(a.size(), 100000u);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, run(12, "op_c.jsonl"));
  EXPECT_NE(a.find("\"source\": \"vdt operator seed 11 ("), std::string::npos) << a.substr(0, 300);
  // A bad option value is bad input (exit code 2).
  EXPECT_EQ(test::run_vdt("operator --scene " + scene_path("experiment2.json") + " --seed 1 -o " +
                              dir.file("op_d.jsonl") + " --tremor-mm -1",
                          dir.path())
                .code,
            2);
}

// ---------------------------------------------------------------- the noise model

// Per-axis RMS of the trace's deviation from the plan over hold samples
// (those whose planned pose equals the previous one).
struct Deviation {
  Vector3d position_rms = Vector3d::Zero();  // [m]
  Vector3d rotation_rms = Vector3d::Zero();  // [rad]
  int samples = 0;
};

Deviation deviation(const OperatorPlan& p) {
  Deviation d;
  for (size_t k = 1; k < p.plan.size(); ++k) {
    if (!p.plan[k].X_WP.isApprox(p.plan[k - 1].X_WP, 0))
      continue;
    const Vector3d dp = p.trace[k].X_WP.translation() - p.plan[k].X_WP.translation();
    const Eigen::AngleAxisd aa(p.trace[k].X_WP.linear() * p.plan[k].X_WP.linear().transpose());
    const Vector3d dr = aa.angle() * aa.axis();
    d.position_rms += dp.cwiseProduct(dp);
    d.rotation_rms += dr.cwiseProduct(dr);
    ++d.samples;
  }
  d.position_rms = (d.position_rms / d.samples).cwiseSqrt();
  d.rotation_rms = (d.rotation_rms / d.samples).cwiseSqrt();
  return d;
}

TEST(NoiseModel, TrackerNoiseHasTheRmsAskedFor) {
  const Loaded l = load("experiment1.json");
  OperatorOptions o;
  o.seed = 3;
  o.tremor_mm = 0;
  const OperatorPlan noisy = plan_operator(l.scene, l.robot, o);
  OperatorOptions quiet = o;
  quiet.tracker_noise_mm = 0;
  quiet.tracker_noise_deg = 0;
  const OperatorPlan plain = plan_operator(l.scene, l.robot, quiet);
  // The noiseless plan does not depend on the noise (own random streams).
  ASSERT_EQ(noisy.plan.size(), plain.plan.size());
  for (size_t k = 0; k < plain.plan.size(); ++k)
    ASSERT_TRUE(noisy.plan[k].X_WP.isApprox(plain.plan[k].X_WP, 0)) << k;
  for (size_t k = 0; k < plain.plan.size(); ++k)
    ASSERT_TRUE(plain.trace[k].X_WP.isApprox(plain.plan[k].X_WP, 1e-15)) << k;
  const Deviation d = deviation(noisy);
  ASSERT_GT(d.samples, 1000);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(d.position_rms[a], 0.8 * kMm, 0.15 * 0.8 * kMm) << "axis " << a;
    EXPECT_NEAR(d.rotation_rms[a], deg_to_rad(0.15), 0.15 * deg_to_rad(0.15)) << "axis " << a;
  }
}

TEST(NoiseModel, TremorHasTheRmsAskedForInItsBand) {
  const Loaded l = load("experiment1.json");
  OperatorOptions o;
  o.seed = 4;
  o.tracker_noise_mm = 0;
  o.tracker_noise_deg = 0;
  const OperatorPlan p = plan_operator(l.scene, l.robot, o);
  const Deviation d = deviation(p);
  for (int a = 0; a < 3; ++a)
    EXPECT_NEAR(d.position_rms[a], 0.3 * kMm, 0.2 * 0.3 * kMm) << "axis " << a;
  EXPECT_LT(d.rotation_rms.norm(), 1e-12);
  // In its band: zero crossings of one axis give a mean frequency within 8-12 Hz.
  int crossings = 0;
  double previous = 0;
  for (size_t k = 0; k < p.plan.size(); ++k) {
    const double x = p.trace[k].X_WP.translation().x() - p.plan[k].X_WP.translation().x();
    if (k > 0 && (x > 0) != (previous > 0))
      ++crossings;
    previous = x;
  }
  const double frequency = 0.5 * crossings / p.plan.back().t;
  EXPECT_GT(frequency, 8.0);
  EXPECT_LT(frequency, 12.5);
}

TEST(NoiseModel, JudgementOffsetsHaveTheRmsAskedFor) {
  const Loaded l = load("experiment1.json");  // 4 draws a plan, no display to watch
  double sum = 0;
  int n = 0;
  for (uint64_t seed = 1; seed <= 50; ++seed) {
    OperatorOptions o;
    o.seed = seed;
    for (const Eigen::Vector2d& e : plan_operator(l.scene, l.robot, o).judgement_offsets) {
      sum += e.squaredNorm();
      ++n;
    }
  }
  ASSERT_GE(n, 200);
  EXPECT_NEAR(std::sqrt(sum / n), 2.0 * kMm, 0.15 * 2.0 * kMm);
}

TEST(NoiseModel, RateAndFlexAndKeys) {
  const Loaded l = load("experiment1.json");
  OperatorOptions o;
  const std::vector<hand::HandSample> trace = operate(l.scene, l.robot, o);
  int close = 0, open = 0;
  double max_flex = 0;
  for (size_t k = 0; k < trace.size(); ++k) {
    EXPECT_NEAR(trace[k].t, (k + 1) / 120.0, 1e-12);
    close += trace[k].grip_close;
    open += trace[k].grip_open;
    max_flex = std::max(max_flex, trace[k].mean_flex());
  }
  EXPECT_EQ(close, 2);  // two picks, two places
  EXPECT_EQ(open, 2);
  EXPECT_NEAR(max_flex, 0.9, 1e-12);
  EXPECT_NEAR(trace.front().mean_flex(), 0.1, 1e-12);
  EXPECT_NEAR(trace.back().mean_flex(), 0.1, 1e-12);
}

// ---------------------------------------------------------------- bad tasks

TEST(Operator, RefusesScenesItCannotPlan) {
  Loaded l = load("experiment1.json");
  Scene no_goals = l.scene;
  no_goals.goals.clear();
  try {
    operate(no_goals, l.robot, {});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("experiment1.json: goals: the scene states no goal"),
              std::string::npos)
        << e.what();
  }
  Scene at = l.scene;
  at.goals.resize(1);
  at.goals[0].type = GoalType::At;
  EXPECT_THROW(operate(at, l.robot, {}), InputError);
  // A cube far out of reach.
  Scene far = l.scene;
  far.objects[1].X_WO.translation() = Vector3d(0.6, 0.6, 0);
  try {
    operate(far, l.robot, {});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("reaches object \"object2\""), std::string::npos)
        << e.what();
  }
  OperatorOptions bad;
  bad.tracker_noise_mm = -1;
  EXPECT_THROW(operate(l.scene, l.robot, bad), InputError);
}

// ---------------------------------------------------------------- acceptance: the three
// experiments

std::unique_ptr<TeachSession> teach(const Loaded& l, const std::vector<hand::HandSample>& trace,
                                    TeachOptions options = {}) {
  options.filter = true;
  auto session = std::make_unique<TeachSession>(l.robot, l.scene, options);
  for (const auto& s : trace)
    session->step(s);
  return session;
}

// Horizontal offset of `object`'s bottom centre from `support`'s top centre,
// and its height above that top face [m].
std::pair<double, double> on_top(const TeachSession& s, int object, int support) {
  const Isometry3d X_O = s.object_pose(object);
  const Vector3d top = s.object_pose(support) * Vector3d(0, 0, s.scene().objects[support].height());
  return {(X_O.translation() - top).head<2>().norm(), X_O.translation().z() - top.z()};
}

TEST(Experiment1, StacksBothCubesAtTwoSeeds) {
  const Loaded l = load("experiment1.json");
  for (uint64_t seed : {1u, 2u}) {
    OperatorOptions o;
    o.seed = seed;
    const OperatorPlan plan = plan_operator(l.scene, l.robot, o);
    const auto session = teach(l, plan.trace);
    const auto [off2, dz2] = on_top(*session, 1, 0);
    const auto [off3, dz3] = on_top(*session, 2, 1);
    std::printf(
        "experiment 1 seed %llu: object2 on object1 %.3f mm off centre (dz %.4f mm), "
        "object3 on object2 %.3f mm (dz %.4f mm); pitches %.0f, %.0f deg; grasps %d, "
        "contact %d, out of reach %d\n",
        static_cast<unsigned long long>(seed), off2 / kMm, dz2 / kMm, off3 / kMm, dz3 / kMm,
        rad_to_deg(plan.pitches[0]), rad_to_deg(plan.pitches[1]), session->counters().grasps,
        session->counters().contact, session->counters().out_of_reach);
    EXPECT_EQ(session->counters().grasps, 2) << seed;
    // Resting on the top face: the bottom centre is on it up to the slight tilt
    // the orientation noise leaves at the release (0.1 deg lifts a corner 0.02 mm).
    EXPECT_NEAR(dz2, 0, 0.05 * kMm) << seed;
    EXPECT_NEAR(dz3, 0, 0.05 * kMm) << seed;
    EXPECT_LE(off2, l.scene.goals[0].tolerance) << seed;
    EXPECT_LE(off3, l.scene.goals[1].tolerance) << seed;
    EXPECT_FALSE(session->state().bound);
    EXPECT_EQ(session->state().gripper.held, -1);
  }
}

TEST(Experiment1, WithoutJudgementErrorThePlacementsAreWithinTwoMillimetres) {
  const Loaded l = load("experiment1.json");
  OperatorOptions o;
  o.seed = 5;
  o.judgement_mm = 0;
  const auto session = teach(l, operate(l.scene, l.robot, o));
  EXPECT_LE(on_top(*session, 1, 0).first, 2 * kMm);
  EXPECT_LE(on_top(*session, 2, 1).first, 2 * kMm);
}

// Signed gap between two objects: the distance, or minus the penetration [m].
double gap(const TeachSession& s, int a, int b) {
  const CollisionWorld& w = s.world();
  const int ba = w.object_body(a), bb = w.object_body(b);
  return w.collide(ba, bb) ? -w.penetration(ba, bb) : w.distance(ba, bb);
}

TEST(Experiment2, WithContactsThePoleEndsTouchingBothPlates) {
  const Loaded l = load("experiment2.json");
  for (uint64_t seed : {1u, 2u}) {
    OperatorOptions o;
    o.seed = seed;
    const std::vector<hand::HandSample> trace = operate(l.scene, l.robot, o);
    const auto on = teach(l, trace);
    TeachOptions off_options;
    off_options.contacts = false;
    const auto off = teach(l, trace, off_options);
    const double on4 = gap(*on, 0, 1), on5 = gap(*on, 0, 2);
    const double off4 = gap(*off, 0, 1), off5 = gap(*off, 0, 2);
    std::printf(
        "experiment 2 seed %llu: contacts on: gaps %.4f / %.4f mm (contact cuts %d); "
        "contacts off: %.3f / %.3f mm\n",
        static_cast<unsigned long long>(seed), on4 / kMm, on5 / kMm, on->counters().contact,
        off4 / kMm, off5 / kMm);
    EXPECT_EQ(on->counters().grasps, 1);
    EXPECT_GE(on4, 0);
    EXPECT_GE(on5, 0);
    EXPECT_LE(on4, l.scene.goals[0].tolerance);
    EXPECT_LE(on5, l.scene.goals[0].tolerance);
    // Without contacts the eye alone decides: the pole ends in the plates.
    EXPECT_GT(std::max(std::abs(off4), std::abs(off5)), 1 * kMm);
  }
}

TEST(Experiment2, AimingByEyeWithoutContactsLeavesGapsOfTheJudgementError) {
  const Loaded l = load("experiment2.json");
  double sum = 0;
  int n = 0;
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    OperatorOptions o;
    o.seed = seed;
    o.aim_past_contacts = false;
    TeachOptions off;
    off.contacts = false;
    const auto s = teach(l, operate(l.scene, l.robot, o), off);
    for (int plate : {1, 2}) {
      const double g = gap(*s, 0, plate);
      std::printf("experiment 2 by eye, contacts off, seed %llu: plate %d gap %.3f mm\n",
                  static_cast<unsigned long long>(seed), plate, g / kMm);
      sum += g * g;
      ++n;
    }
  }
  EXPECT_GT(std::sqrt(sum / n), 0.3 * kMm);
}

struct Insertion {
  double depth_error = 0;  // cylinder bottom above the hole's bottom [m]
  double off_axis = 0;     // largest distance of its axis from the hole's [m]
  int captures = 0;
};

Insertion insertion(const TeachSession& s) {
  const Isometry3d X_C = s.object_pose(0), X_H = s.object_pose(1);
  const SceneObject& block = s.scene().objects[1];
  const Vector3d bottom = X_H * Vector3d(0, 0, block.height() - block.hole_depth);
  Insertion r;
  r.depth_error = X_C.translation().z() - bottom.z();
  for (double z : {0.0, s.scene().objects[0].length})
    r.off_axis = std::max(r.off_axis, ((X_C * Vector3d(0, 0, z)) - bottom).head<2>().norm());
  r.captures = s.counters().aux_captures;
  return r;
}

TEST(Experiment3, WithAuxLinesTheCylinderGoesToTheBottomCoaxial) {
  const Loaded l = load("experiment3.json");
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    OperatorOptions o;
    o.seed = seed;
    const OperatorPlan plan = plan_operator(l.scene, l.robot, o);
    const auto with = teach(l, plan.trace);
    const Insertion a = insertion(*with);
    std::printf(
        "experiment 3 seed %llu, aux lines: %d attempts, %.2f s, %.4f mm above the "
        "bottom, %.4f mm off axis, %d captures\n",
        static_cast<unsigned long long>(seed), plan.insert_attempts, plan.insert_time_s,
        a.depth_error / kMm, a.off_axis / kMm, a.captures);
    EXPECT_TRUE(plan.insert_seen_in) << seed;
    EXPECT_GE(a.captures, 1) << seed;
    EXPECT_NEAR(a.depth_error, 0, 1e-5) << seed;
    EXPECT_LE(a.off_axis, l.scene.goals[0].tolerance) << seed;
  }
}

TEST(Experiment3, WithoutAuxLinesTheOperatorKeepsCorrectingFromWhatItSees) {
  const Loaded l = load("experiment3.json");
  OperatorOptions o;
  o.display.aux.enabled = false;
  TeachOptions no_aux;
  no_aux.aux.enabled = false;
  o.insert_time_limit_s = 12;  // keeps the test short; the default is 30 s
  for (uint64_t seed = 1; seed <= 2; ++seed) {
    o.seed = seed;
    const OperatorPlan plan = plan_operator(l.scene, l.robot, o);
    const auto without = teach(l, plan.trace, no_aux);
    const Insertion b = insertion(*without);
    std::printf(
        "experiment 3 seed %llu, no aux lines: %d attempts, %.2f s, seen in %d, %.3f mm "
        "above the bottom\n",
        static_cast<unsigned long long>(seed), plan.insert_attempts, plan.insert_time_s,
        plan.insert_seen_in, b.depth_error / kMm);
    EXPECT_EQ(b.captures, 0) << seed;
    EXPECT_GE(plan.insert_attempts, 1) << seed;
    // It stops when the display shows the shaft in, or at the time limit.
    if (!plan.insert_seen_in) {
      EXPECT_GE(plan.insert_time_s, o.insert_time_limit_s) << seed;
      EXPECT_GT(b.depth_error, 0.05) << seed;  // not at the bottom
    } else {
      // What it saw is what the session has: the shaft below the mouth (at
      // the bottom, or jammed part-way: see "A jammed shaft" in docs/experiments.md).
      const SceneObject& block = l.scene.objects[1];
      EXPECT_LT(b.depth_error, block.hole_depth - 1e-3) << seed;
    }
  }
}

// ---------------------------------------------------------------- scenes a user writes

// Teaches the operator's trace for `scene` at `seed` and verifies the program
// (the replay every client runs); true when every goal is met.
bool operator_teaches(const Scene& scene, const RobotModel& robot, uint64_t seed) {
  OperatorOptions o;
  o.seed = seed;
  TeachOptions t;
  t.filter = true;
  TeachSession session(robot, scene, t);
  for (const auto& s : operate(scene, robot, o))
    session.step(s);
  const VerifyReport report = verify_program(session.program(), scene, robot);
  if (!report.ok())
    std::printf("seed %llu: %s\n", static_cast<unsigned long long>(seed),
                report_to_json(report, scene).dump().substr(0, 400).c_str());
  return report.ok();
}

// A user scene of `objects` whose one goal is `part` on top of `support`.
Scene scene_placing(const Json& objects, const std::string& part, const std::string& support) {
  return test::build_scene(
      test::scene_json(Joints{}, objects, Json::array({test::on_top_of_json(part, support, 5)})));
}

int successes(const Json& objects, const Json& goals) {
  const Scene scene = test::build_scene(test::scene_json(Joints{}, objects, goals));
  const RobotModel robot = load_scene_robot(scene);
  int ok = 0;
  for (uint64_t seed = 1; seed <= 10; ++seed)
    ok += operator_teaches(scene, robot, seed);
  return ok;
}

TEST(UserScene, ACubeGoesIntoAnOpenBoxFromAbove) {
  // A 40 mm cube into a 60 x 60 mm open box (6 mm walls, 20 mm high, on a 4 mm floor).
  Json objects = test::open_box_json({150, 250, 0}, 60, 6, 20);
  objects.push_back(test::box_json("cube", {40, 40, 40}, {250, 150, 0}, true));
  EXPECT_GE(successes(objects, Json::array({test::on_top_of_json("cube", "box_floor", 5)})), 9);
}

TEST(UserScene, AGripIsRaisedWhereTheFullyOpenedFingersWouldStrikeTheWalls) {
  // The RV-M1's hand opens only fully (GO): lowered into the 60 mm box
  // with a low grip, its open fingers (60 mm apart, plus their thickness)
  // would strike the walls, so the operator grips the cube higher and says so.
  Json objects = test::open_box_json({150, 250, 0}, 60, 6, 20);
  objects.push_back(test::box_json("cube", {40, 40, 40}, {250, 150, 0}, true));
  const Scene scene = scene_placing(objects, "cube", "box_floor");
  const RobotModel robot = load_scene_robot(scene);
  OperatorOptions o;
  o.seed = 1;
  const OperatorPlan plan = plan_operator(scene, robot, o);
  ASSERT_EQ(plan.grip_heights.size(), 1u);
  ASSERT_EQ(plan.opening_blocked_by.size(), 1u);
  EXPECT_EQ(plan.opening_blocked_by[0].rfind("box_wall_", 0), 0u) << plan.opening_blocked_by[0];
  // Pointing down, the fingertips (the TCP) clear the walls' top (24 mm up)
  // from the cube's bottom (6 mm up: the floor and the release gap) only
  // from 18 mm up; the lowest grip tried is 3 mm. A tilted grip clears them
  // a little lower.
  EXPECT_GT(plan.grip_heights[0], 0.012) << plan.grip_heights[0];
  // The same cube onto an open plate: the lowest grip is free, nothing is said.
  Json plate = Json::array({test::box_json("plate", {80, 80, 4}, {150, 250, 0}, false),
                            test::box_json("cube", {40, 40, 40}, {250, 150, 0}, true)});
  const Scene open = scene_placing(plate, "cube", "plate");
  const OperatorPlan free = plan_operator(open, robot, o);
  ASSERT_EQ(free.opening_blocked_by.size(), 1u);
  EXPECT_EQ(free.opening_blocked_by[0], "");
  EXPECT_LT(free.grip_heights[0], plan.grip_heights[0]);
}

TEST(UserScene, ABoxTooNarrowForTheFullyOpenedFingersIsRefusedSayingWhy) {
  // A 30 mm cube into a 56 mm box with 60 mm walls: the cube's top stays
  // below the walls'; the fingers closed on it (30 mm plus twice their 8 mm)
  // fit between the walls, the fully opened ones (60 mm plus 16) do not.
  Json objects = test::open_box_json({150, 250, 0}, 56, 6, 60);
  objects.push_back(test::box_json("cube", {30, 30, 30}, {250, 150, 0}, true));
  const Scene scene = scene_placing(objects, "cube", "box_floor");
  const RobotModel robot = load_scene_robot(scene);
  try {
    plan_operator(scene, robot, {});
    FAIL();
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("\"cube\" be let go at its goal"), std::string::npos) << what;
    EXPECT_NE(what.find("opens only fully, on GO (60.0 mm"), std::string::npos) << what;
    EXPECT_NE(what.find("would strike \"box_wall_"), std::string::npos) << what;
  }
}

TEST(UserScene, ACubeIsCarriedRoundAPillarBetweenItAndItsGoal) {
  // A 150 mm pillar half way between the cube and its plate.
  Json objects = Json::array();
  objects.push_back(test::box_json("cube", {25, 25, 25}, {280, 120, 0}, true));
  objects.push_back(test::box_json("plate", {50, 50, 5}, {120, 280, 0}, false));
  objects.push_back(test::box_json("pillar", {40, 40, 150}, {200, 200, 0}, false, 45));
  EXPECT_GE(successes(objects, Json::array({test::on_top_of_json("cube", "plate", 5)})), 9);
}

// ---------------------------------------------------------------- a whole cell

// An "at" goal: the part's bottom centre at position_mm, turned yaw_deg.
Json at_json(const std::string& object, const Vector3d& position_mm, double yaw_deg,
             double tolerance_mm) {
  return {{"type", "at"},
          {"object", object},
          {"position", {position_mm.x(), position_mm.y(), position_mm.z()}},
          {"yaw", yaw_deg},
          {"tolerance", tolerance_mm}};
}

Json inside_json(const std::string& object, const std::string& hole) {
  return {{"type", "inside"}, {"object", object}, {"hole", hole}, {"tolerance", 1.0}};
}

// A block with a hole of `radius_mm`, `depth_mm` deep, its axis offset_mm
// from the top face's centre.
Json holed_block_json(const std::string& name, const Vector3d& size_mm, double radius_mm,
                      double depth_mm, const Eigen::Vector2d& offset_mm,
                      const Vector3d& position_mm) {
  Json j = test::block_with_hole_json(name, size_mm, radius_mm, depth_mm, position_mm, false);
  j["hole_offset"] = {offset_mm.x(), offset_mm.y()};
  return j;
}

TEST(Cell, APartIsNotPutDownOverAHoleAnotherPartMustEnter) {
  // The cube's goal, listed first, covers the hole; the operator inserts the
  // cylinder first, then puts the cube on the block.
  Json objects = Json::array();
  objects.push_back(test::block_with_hole_json("block", {60, 60, 50}, 11, 40, {0, 280, 0}, false));
  objects.push_back(test::cylinder_json("shaft", 10, 30, {150, 230, 0}, true));
  objects.push_back(test::box_json("cube", {30, 30, 30}, {-120, 300, 0}, true));
  const Json goals =
      Json::array({test::on_top_of_json("cube", "block", 5), inside_json("shaft", "block")});
  const Scene scene = test::build_scene(test::scene_json(Joints{}, objects, goals));
  const RobotModel robot = load_scene_robot(scene);
  OperatorOptions o;
  o.seed = 1;
  const OperatorPlan plan = plan_operator(scene, robot, o);
  EXPECT_EQ(plan.task, "cell");
  EXPECT_GE(plan.insert_attempts, 1);
  EXPECT_GE(successes(objects, goals), 9);
}

TEST(Cell, ACubeGoesBesideAnOffsetHoleByAnAtGoal) {
  // The hole 18 mm off the block's centre, the cube at the other side of the
  // top face, turned 30 deg, and the cylinder in the hole.
  Json objects = Json::array();
  objects.push_back(holed_block_json("block", {90, 60, 50}, 11, 40, {-22, 0}, {0, 280, 0}));
  objects.push_back(test::cylinder_json("shaft", 10, 30, {150, 230, 0}, true));
  objects.push_back(test::box_json("cube", {25, 25, 25}, {-120, 300, 0}, true));
  const Json goals =
      Json::array({at_json("cube", {22, 280, 50}, 30, 5), inside_json("shaft", "block")});
  EXPECT_GE(successes(objects, goals), 9);
}

// A generated cell: `goals` goals (2 to 4), each a cube onto a plate, a cube
// to a place on the table at a yaw, or a cylinder into a block whose hole is
// off its centre, their parts and places on slots along two arcs round the
// arm (radius 250 and 320 mm, 40 to 140 deg), drawn from `seed` by the
// generator's raw bits (a portable draw).
struct Cell {
  Json objects = Json::array();
  Json goals = Json::array();
};

Cell generated_cell(uint64_t seed, int goals) {
  std::mt19937_64 random(seed);
  const auto uniform = [&] { return static_cast<double>(random() >> 11) * 0x1.0p-53; };
  std::vector<Vector3d> slots;
  for (double radius : {250.0, 320.0})
    for (int k = 0; k < 6; ++k) {
      const double a = deg_to_rad(40.0 + 20.0 * k);
      slots.emplace_back(radius * std::cos(a), radius * std::sin(a), 0);
    }
  // Shuffled by the raw bits (Fisher-Yates).
  for (size_t k = slots.size() - 1; k > 0; --k)
    std::swap(slots[k], slots[static_cast<size_t>(uniform() * (k + 1))]);
  Cell cell;
  size_t next = 0;
  for (int g = 0; g < goals; ++g) {
    const std::string n = std::to_string(g + 1);
    const Vector3d from = slots[next++], to = slots[next++];
    const int kind = static_cast<int>(uniform() * 3);
    if (kind == 0) {
      cell.objects.push_back(test::box_json("cube" + n, {25, 25, 25}, from, true));
      cell.objects.push_back(test::box_json("plate" + n, {50, 50, 5}, to, false));
      cell.goals.push_back(test::on_top_of_json("cube" + n, "plate" + n, 5));
    } else if (kind == 1) {
      cell.objects.push_back(test::box_json("cube" + n, {25, 25, 25}, from, true));
      cell.goals.push_back(at_json("cube" + n, to, 90 * uniform(), 5));
    } else {
      const Eigen::Vector2d offset(16 * uniform() - 8, 16 * uniform() - 8);
      cell.objects.push_back(test::cylinder_json("shaft" + n, 10, 30, from, true));
      cell.objects.push_back(holed_block_json("block" + n, {50, 50, 50}, 11, 35, offset, to));
      cell.goals.push_back(inside_json("shaft" + n, "block" + n));
    }
  }
  return cell;
}

TEST(Cell, GeneratedCellsOfTwoToFourGoalsAreMetInNineOfTenSeeds) {
  for (int goals = 2; goals <= 4; ++goals) {
    const Cell cell = generated_cell(static_cast<uint64_t>(goals), goals);
    EXPECT_GE(successes(cell.objects, cell.goals), 9) << cell.goals.dump();
  }
}

}  // namespace
}  // namespace vdt::experiment
