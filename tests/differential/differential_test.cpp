// The differential test (issue 24, item 8): seeded random cells (boxes,
// cylinders, spheres, meshes, blocks with holes) and pick-and-place programs
// (some placing the part on the table, on a fixed part or in a hole, some
// driving it into a solid), each replayed three ways: geometrically
// (verify_program), on MuJoCo (physics::simulate) and on the drive-unit
// emulator from the program's MOVEMASTER export. A seed fails, by name, when
// physics finds an overlap deeper than 0.5 mm where the replay found no
// collision, when the emulator does not stop on a collision the replay
// found, or when the emulator's end state differs from the replay's by more
// than 0.1 mm. The unit stopping is compared with the replay finding a
// collision or a move out of reach (unreachable, joint_limit).
//
// The seeds run: VDT_DIFFERENTIAL_SEEDS (a count from seed 1; default
// kDefaultSeeds), so that the default suite runs a few and the long test
// (label "long", CMake option VDT_LONG_TESTS) all 300; VDT_DIFFERENTIAL_SEED
// runs that one seed alone (to reproduce a failure).

#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>
#include <random>
#include <sstream>

#include "support/program_builder.hpp"
#include "support/scene_builder.hpp"
#include "support/temp_dir.hpp"
#include "vdt/core/units.hpp"
#include "vdt/driveunit/emulator.hpp"
#include "vdt/movemaster/export.hpp"
#include "vdt/physics/physics.hpp"
#include "vdt/verify/verify.hpp"

namespace vdt {
namespace {

using test::ProgramBuilder;

// Seeds of the default suite: a few, so that it stays under a minute.
constexpr int kDefaultSeeds = 8;
// Physics' overlap that the replay must have seen [m]: 0.5 mm (issue 24),
// above the fraction of a millimetre soft contacts sink under load
// (physics::kPhysicsRestingTolerance).
constexpr double kPhysicsOverlap = 0.0005;
// The emulator's end state against the replay's [m]: 0.1 mm (issue 24), the
// unit's position resolution; the programs' points lie on its 0.1 mm grid.
constexpr double kEndStateTolerance = 0.0001;

// Physics' settling after the program [s]: 0.5 s, as what is compared is
// the overlaps during the motions (the unstable check is not used here).
constexpr double kSettleTime = 0.5;
// Tool heights [m]: the fingertips 12 mm over a part's bottom at the grasp
// (as physics_test's), carrying at 150 mm, a part let go 0.5 mm over its support.
constexpr double kGraspHeight = 0.012;
constexpr double kCarryHeight = 0.15;
constexpr double kReleaseGap = 0.0005;
// A part let go farther than this above where the replay puts it to rest
// falls [m]: 1 mm, twice the release gap. It lands at sqrt(2 g fall) (0.3 m/s
// after 4.4 mm into a hole), and MuJoCo's soft contact (its 6 ms time
// constant, three steps, physics/mjcf.cpp) sinks by about that speed times
// the time constant over e for a step or two: 0.50 and 0.53 mm for a
// cylinder let go 4.4 and 7.2 mm above a hole's floor (seeds 253 and 50),
// an impact the geometric replay, which settles parts straight down, has no
// counterpart for. As for a dropped part, physics' overlap is not compared.
constexpr double kFallTolerance = 0.001;

// Places on the table [mm] within the arm's reach pointing down at the
// heights used (physics_test's span, y 250 to 360 mm on x = 0), 95 mm or
// more apart before a jitter of up to 5 mm: no object here reaches more than
// 42 mm from its centre.
const std::vector<Vector3d> kSlots = {
    {-100, 250, 0}, {0, 250, 0}, {100, 250, 0}, {-60, 345, 0}, {60, 345, 0}};

// Yaw [deg] that turns a part's x axis along the jaws' closing direction at
// (x, y) [mm], the hand pointing down with roll 0.
double jaw_yaw_deg(const Vector3d& p_mm) {
  return rad_to_deg(std::atan2(p_mm.y(), p_mm.x())) - 90;
}

// Rounds to the drive unit's 0.1 mm [m], so that the export keeps the points exactly.
Vector3d on_unit_grid(const Vector3d& p) {
  return (p * 1e4).array().round() / 1e4;
}

// One generated cell: the scene's JSON and the program.
struct GeneratedCell {
  Json scene;
  Program program;
  std::string what;  // what the program does, for the failure message
  double release_bottom = 0;  // height of the part's bottom where it is let go [m]
};

class CellMaker {
 public:
  CellMaker(const RobotModel& robot, const std::string& dir, int seed)
      : robot_(robot), dir_(dir), rng_(seed) {}

  GeneratedCell make() {
    std::vector<Vector3d> slots = kSlots;
    std::shuffle(slots.begin(), slots.end(), rng_);
    for (Vector3d& s : slots)
      s += Vector3d(jitter(), jitter(), 0);
    Json objects = Json::array();
    // The part: a box, an upright cylinder or a mesh cube, movable.
    const Vector3d from = slots[0];
    const int part_kind = pick(3);
    double part_height = 0.03, part_radius = 0;
    if (part_kind == 0) {
      part_height = uniform(0.025, 0.04);
      objects.push_back(test::box_json("part", {uniform(20, 30), uniform(20, 30), m_to_mm(part_height)},
                                       from, true, jaw_yaw_deg(from)));
    } else if (part_kind == 1) {
      part_radius = pick(2) == 0 ? 0.01425 : uniform(0.008, 0.014);
      part_height = uniform(0.03, 0.045);
      objects.push_back(test::cylinder_json("part", m_to_mm(part_radius), m_to_mm(part_height),
                                            from, true));
    } else {
      objects.push_back(mesh("part", 30, from, true));
    }
    // The fixed parts: a solid to place on or drive into, and one or two
    // more. A ball is never a support (a part set on it rolls off and falls).
    const int target_kind = pick(5);
    const Vector3d at = slots[1];
    double target_top = 0;
    objects.push_back(fixed("target", target_kind, at, &target_top));
    const int others = 1 + pick(2);
    for (int k = 0; k < others; ++k) {
      double top = 0;
      objects.push_back(fixed("fixed" + std::to_string(k), pick(5), slots[2 + k], &top));
    }
    GeneratedCell cell;
    cell.scene = test::scene_json_pointing_down_at(Vector3d(0, 0.25, kCarryHeight), objects);
    // Where the part goes: on the table, on the target (in its hole for a
    // cylinder that fits), or driven into the target.
    ProgramBuilder b(robot_, cell.scene);
    const Vector3d grasp = mm_to_m(from) + Vector3d(0, 0, kGraspHeight);
    const int plan = pick(4);
    Vector3d release;
    if (plan == 0) {
      release = mm_to_m(slots[4]) + Vector3d(0, 0, kGraspHeight + kReleaseGap);
      cell.what = "placed on the table";
    } else if (plan == 1 && target_kind == 4 && part_kind == 1 && part_radius < 0.0142) {
      release = mm_to_m(at) + Vector3d(0, 0, target_top - kHoleDepth + kGraspHeight + kReleaseGap);
      cell.what = "put into the hole";
    } else if (plan == 1 && target_kind != 2) {
      // Beside a block's hole, its centre over the block's top.
      const Vector3d off = target_kind == 4 ? Vector3d(0.025, 0, 0) : Vector3d::Zero();
      release = mm_to_m(at) + off + Vector3d(0, 0, target_top + kGraspHeight + kReleaseGap);
      cell.what = "placed on the target";
    } else if (plan == 1) {
      release = mm_to_m(slots[4]) + Vector3d(0, 0, kGraspHeight + kReleaseGap);
      cell.what = "placed on the table";
    } else {
      const double into = uniform(0.002, 0.02);
      release = mm_to_m(at) + Vector3d(0, 0, target_top + kGraspHeight - into);
      cell.what = "driven " + std::to_string(m_to_mm(into)) + " mm into the target";
    }
    pick_and_place(b, on_unit_grid(grasp), on_unit_grid(release));
    cell.release_bottom = on_unit_grid(release).z() - kGraspHeight;
    cell.program = b.program();
    cell.what += " (part kind " + std::to_string(part_kind) + ", target kind " +
                 std::to_string(target_kind) + ")";
    return cell;
  }

 private:
  // The hole of a block [m]: 14.5 mm radius, 10 mm deep (a part in it is
  // held with the fingertips above the block's top).
  static constexpr double kHoleDepth = 0.01;

  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  int pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng_); }
  double jitter() { return std::round(uniform(-5, 5) * 10) / 10; }
  static Vector3d mm_to_m(const Vector3d& p_mm) { return p_mm / 1000.0; }

  // A mesh cube of side `side_mm` read from an STL file beside the scene.
  Json mesh(const std::string& name, double side_mm, const Vector3d& p_mm, bool movable) {
    const std::string file = name + ".stl";
    test::write_stl(dir_ + "/" + file, test::cube_triangles(side_mm));
    Json j = test::mesh_json(name, file, p_mm, movable);
    j["rpy"] = {0, 0, jaw_yaw_deg(p_mm)};
    return j;
  }

  // A fixed object of kind 0 box, 1 cylinder, 2 sphere, 3 mesh, 4 block with
  // a hole at p_mm; its top's height [m].
  Json fixed(const std::string& name, int kind, const Vector3d& p_mm, double* top) {
    switch (kind) {
      case 0: {
        const double h = uniform(20, 60);
        *top = h / 1000;
        return test::box_json(name, {uniform(30, 55), uniform(30, 55), h}, p_mm, false,
                              uniform(-45, 45));
      }
      case 1: {
        const double h = uniform(20, 60);
        *top = h / 1000;
        return test::cylinder_json(name, uniform(15, 35), h, p_mm, false);
      }
      case 2: {
        const double r = uniform(15, 35);
        *top = 2 * r / 1000;
        Json j = test::box_json(name, {1, 1, 1}, p_mm, false);
        j.erase("size");
        j["shape"] = "sphere";
        j["radius"] = r;
        return j;
      }
      case 3:
        *top = 0.04;
        return mesh(name, 40, p_mm, false);
      default:
        *top = 0.05;
        return test::block_with_hole_json(name, {80, 80, 50}, 14.5, m_to_mm(kHoleDepth), p_mm,
                                          false);
    }
  }

  // Picks the part with the tool at `grasp` and lets it go at `release`:
  // down and up in straight lines (MS), across by joint interpolation.
  static void pick_and_place(ProgramBuilder& b, const Vector3d& grasp, const Vector3d& release) {
    const double down = -ProgramBuilder::kHalfTurn;
    const Motion line = Motion::Straight;
    const auto above = [](const Vector3d& p) { return Vector3d(p.x(), p.y(), kCarryHeight); };
    b.to(above(grasp)).to(grasp, down, 0, line).close("part");
    b.to(above(grasp), down, 0, line);
    b.to(above(release)).to(release, down, 0, line).open("part");
    b.to(above(release), down, 0, line);
  }

  const RobotModel& robot_;
  std::string dir_;
  std::mt19937 rng_;
};

bool has(const VerifyReport& report, ProblemKind kind) {
  return std::any_of(report.problems.begin(), report.problems.end(),
                     [&](const Problem& p) { return p.kind == kind; });
}

// The emulator fed the program's MOVEMASTER export, line by line.
struct Emulated {
  bool error = false;                  // the unit went into its error mode
  std::string why;                     // the line that put it there, and the unit's message
  std::vector<Isometry3d> object_poses;  // per scene object at the end
};

Emulated emulate(const Program& program, const Scene& scene, const RobotModel& robot) {
  const ExportResult exported = export_program(program, robot);
  EXPECT_TRUE(exported.ok()) << exported.failure;
  Emulator unit(robot, scene);
  std::istringstream lines(exported.text);
  Emulated e;
  for (std::string line; std::getline(lines, line);) {
    nlohmann::ordered_json record;
    unit.handle_line(line, &record);
    if (e.why.empty() && unit.error_state() != 0)
      e.why = line + ": " + record.value("message", std::string());
  }
  e.error = unit.error_state() != 0;
  const CollisionWorld& world = unit.arm().cell().world;
  for (size_t o = 0; o < scene.objects.size(); ++o)
    e.object_poses.push_back(world.pose(world.object_body(static_cast<int>(o))));
  return e;
}

// The largest distance [m] a corner of object o's box moves between two poses.
double corner_distance(const SceneObject& o, const Isometry3d& X_a, const Isometry3d& X_b) {
  const Eigen::AlignedBox3d box = o.bounds_O();
  double worst = 0;
  for (int k = 0; k < 8; ++k) {
    const Vector3d c = box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(k));
    worst = std::max(worst, (X_a * c - X_b * c).norm());
  }
  return worst;
}

int seed_count() {
  const char* n = std::getenv("VDT_DIFFERENTIAL_SEEDS");
  return n ? std::max(1, std::atoi(n)) : kDefaultSeeds;
}

// The first seed run: VDT_DIFFERENTIAL_SEED when given (then it alone), else 1.
int first_seed() {
  const char* n = std::getenv("VDT_DIFFERENTIAL_SEED");
  return n ? std::max(1, std::atoi(n)) : 1;
}

TEST(Differential, SeededCellsAgreeInEveryReplay) {
  const RobotModel robot = load_robot_model("rv-m1", 0.110);
  const bool alone = std::getenv("VDT_DIFFERENTIAL_SEED") != nullptr;
  const int first = first_seed(), seeds = alone ? 1 : seed_count();
  int collided = 0;
  for (int seed = first; seed < first + seeds; ++seed) {
    test::TempDir dir;
    const GeneratedCell cell = CellMaker(robot, dir.path().string(), seed).make();
    const Scene scene = test::build_scene(cell.scene, dir.file("scene.json"));
    const std::string where = "seed " + std::to_string(seed) + ", part " + cell.what;

    const VerifyReport replay = verify_program(cell.program, scene, robot);
    const bool collision = has(replay, ProblemKind::Collision);
    collided += collision;
    // The unit stops (error mode) on a collision, and before a move whose
    // straight line or end leaves the reach or the joint ranges: the replay's
    // unreachable and joint_limit (both replays apply the one motion rule).
    const bool stops = collision || has(replay, ProblemKind::Unreachable) ||
                       has(replay, ProblemKind::JointLimit);
    std::cout << where << (collision ? ": collision\n" : ": no collision\n");
    physics::PhysicsOptions options;
    options.settle_time = kSettleTime;
    const physics::PhysicsResult physical = physics::simulate(cell.program, scene, robot, options);
    const physics::PhysicalOverlap& overlap = physical.deepest_overlap;
    // A part that fell (dropped, or let go above a hole's floor) hits its
    // support hard enough for MuJoCo's soft contacts to sink into it for a
    // step or two: no missed collision.
    const double fall = cell.release_bottom - replay.final_object_poses[0].translation().z();
    if (fall > kFallTolerance)
      std::cout << "  fell " << m_to_mm(fall) << " mm: physics' overlap not compared\n";
    if (!collision && !has(replay, ProblemKind::Dropped) && fall <= kFallTolerance) {
      EXPECT_LE(overlap.depth, kPhysicsOverlap)
          << where << ": physics found " << overlap.parts[0] << " " << m_to_mm(overlap.depth)
          << " mm into " << overlap.parts[1] << " at " << overlap.t
          << " s, the geometric replay no collision";
    }
    const Emulated emulated = emulate(cell.program, scene, robot);
    EXPECT_EQ(emulated.error, stops)
        << where << ": the replay " << (stops ? "found" : "found no")
        << " collision or unreachable move, the emulator "
        << (emulated.error ? "stopped at " + emulated.why : "did not stop");
    if (stops || emulated.error)
      continue;
    for (size_t o = 0; o < scene.objects.size(); ++o) {
      const double d =
          corner_distance(scene.objects[o], replay.final_object_poses[o], emulated.object_poses[o]);
      EXPECT_LE(d, kEndStateTolerance) << where << ": " << scene.objects[o].name << " ends "
                                       << m_to_mm(d) << " mm from where the replay put it";
    }
  }
  // The cells drive parts into solids as well as place them.
  if (seeds >= kDefaultSeeds) {
    EXPECT_GT(collided, 0);
    EXPECT_LT(collided, seeds);
  }
}

}  // namespace
}  // namespace vdt
