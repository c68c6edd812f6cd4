// Self-collision (world/self_collision.hpp, through RobotCollisionRules): the
// pairs an arm from its URDF checks, as an SRDF leaves adjacent and allowed
// links out; a folded UR5 hitting itself; random configurations that an
// independent criterion (support/surface_bound.hpp) finds free found free;
// a side file's allowed pair left out; none for the RV-M1.

#include "vdt/world/self_collision.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>

#include "support/surface_bound.hpp"
#include "support/temp_dir.hpp"
#include "vdt/robot/arm.hpp"
#include "vdt/robot/arm_model.hpp"
#include "vdt/robot/kinematics.hpp"
#include "vdt/world/collision.hpp"

namespace vdt {
namespace {

const std::string kUr5 = std::string(VDT_TEST_DATA_DIR) + "/robots/ur5_description/urdf/ur5.urdf";

/// Upper arm straight up, the forearm folded back down along it, so that the
/// forearm's end and the wrist go through the shoulder [rad].
Joints folded_ur5() {
  return Joints{0.0, -M_PI / 2, 3.1, 0.0, 0.0, 0.0};
}

/// The robot posed at q (fingers open) in a world of no objects.
CollisionWorld posed(const RobotModel& robot, const Joints& q) {
  CollisionWorld world(robot, {});
  RobotFrames frames;
  frames.resize(robot);
  forward_kinematics(robot, q, robot.max_opening, frames);
  world.set_robot(frames);
  return world;
}

/// The penetrating pairs of two robot bodies.
std::vector<std::pair<ContactPair, double>> self_hits(const RobotModel& robot,
                                                      const CollisionWorld& world) {
  const RobotCollisionRules rules(robot, world);
  std::vector<std::pair<ContactPair, double>> out;
  for (const auto& hit : rules.all_collisions(world, -1))
    if (hit.first.a >= 0 && hit.first.b >= 0 && hit.first.a < world.num_robot_bodies() &&
        hit.first.b < world.num_robot_bodies())
      out.push_back(hit);
  return out;
}

bool has_pair(const std::vector<SelfCollisionPair>& pairs, const RobotModel& robot,
              const std::string& a, const std::string& b) {
  const int ia = robot.find(a), ib = robot.find(b);
  return std::any_of(pairs.begin(), pairs.end(), [&](const SelfCollisionPair& p) {
    return (p.distal == ia && p.proximal == ib) || (p.distal == ib && p.proximal == ia);
  });
}

TEST(SelfCollision, TheRvM1HasNoSelfPairs) {
  const RobotModel robot = load_robot_model("rv-m1");
  EXPECT_TRUE(self_collision_pairs(robot, CollisionWorld(robot, {})).empty());
  // Nor does any within-limit configuration report one.
  std::mt19937 rng(26);
  for (int k = 0; k < 50; ++k) {
    Joints q = robot.zero_joints();
    for (int j = 0; j < robot.dof(); ++j)
      q[j] = std::uniform_real_distribution<double>(robot.lower[j], robot.upper[j])(rng);
    EXPECT_TRUE(self_hits(robot, posed(robot, q)).empty());
  }
}

TEST(SelfCollision, Ur5PairsLeaveOutAdjacentFixedAndFingerPairs) {
  const RobotModel robot = load_arm_model(kUr5, {"tool0", {}});
  const auto pairs = self_collision_pairs(robot, CollisionWorld(robot, {}));
  EXPECT_TRUE(has_pair(pairs, robot, "forearm_link", "shoulder_link"));
  EXPECT_TRUE(has_pair(pairs, robot, "wrist_3_link", "upper_arm_link"));
  EXPECT_TRUE(has_pair(pairs, robot, "finger_left", "forearm_link"));
  // Joined by a joint, or by fixed joints only, or through them.
  EXPECT_FALSE(has_pair(pairs, robot, "shoulder_link", "base_link"));
  EXPECT_FALSE(has_pair(pairs, robot, "ee_link", "wrist_3_link"));
  EXPECT_FALSE(has_pair(pairs, robot, "ee_link", "wrist_2_link"));
  // The fingers against each other and the tool.
  EXPECT_FALSE(has_pair(pairs, robot, "finger_left", "finger_right"));
  EXPECT_FALSE(has_pair(pairs, robot, "finger_left", "wrist_3_link"));
  EXPECT_FALSE(has_pair(pairs, robot, "finger_right", "ee_link"));
  for (const SelfCollisionPair& p : pairs) {
    EXPECT_GT(p.distal, p.proximal);
    const ArmDescription& arm = *robot.arm;
    const int la = arm.find_link(robot.components[p.distal].name);
    const int lb = arm.find_link(robot.components[p.proximal].name);
    if (la >= 0 && lb >= 0) {
      EXPECT_FALSE(arm.contact_allowed(la, lb));
    }
    EXPECT_FALSE(robot.components[p.distal].geometry.empty());
    EXPECT_FALSE(robot.components[p.proximal].geometry.empty());
  }
}

TEST(SelfCollision, AFoldedUr5HitsItselfNamingBothLinks) {
  const RobotModel robot = load_arm_model(kUr5, {"tool0", {}});
  const CollisionWorld world = posed(robot, folded_ur5());
  const int forearm = robot.find("forearm_link"), shoulder = robot.find("shoulder_link");
  const auto hits = self_hits(robot, world);
  const auto it = std::find_if(hits.begin(), hits.end(), [&](const auto& hit) {
    return hit.first.a == forearm && hit.first.b == shoulder;
  });
  ASSERT_NE(it, hits.end());
  EXPECT_GT(it->second, 0.01);  // tens of mm: the forearm's end is inside the shoulder
  EXPECT_EQ(world.name(it->first.a), "forearm_link");
  EXPECT_EQ(world.name(it->first.b), "shoulder_link");
  // The same depth as the world's own narrow phase gives the pair.
  EXPECT_DOUBLE_EQ(it->second, world.penetration(forearm, shoulder));
  // Teaching's queries see it too.
  const RobotCollisionRules rules(robot, world);
  const std::optional<ContactPair> first = rules.first_collision(world, -1);
  ASSERT_TRUE(first.has_value());
  EXPECT_LT(first->b, world.num_robot_bodies());
  EXPECT_GE(first->b, 0);
  ContactPair deepest;
  Vector3d push;
  double depth = 0;
  ASSERT_TRUE(rules.deepest_penetration(world, -1, &deepest, &push, &depth));
  EXPECT_GE(depth, it->second);
  EXPECT_EQ(rules.min_distance(world, -1, 0.1), 0.0);
}

TEST(SelfCollision, Ur5AtHomeAndRandomFreeConfigurationsHasNone) {
  const RobotModel robot = load_arm_model(kUr5, {"tool0", {}});
  const auto pairs = self_collision_pairs(robot, CollisionWorld(robot, {}));
  // The independent criterion: balls of at most 5 mm over every surface.
  constexpr double kBallRadius = 0.005;
  constexpr double kFreeMargin = 0.001;  // a lower bound this far above 0 is surely apart [m]
  std::vector<std::vector<test::SurfaceBall>> balls;
  for (const Component& c : robot.components) {
    for (const Geometry& g : c.geometry)
      ASSERT_TRUE(g.shape == Geometry::Shape::Mesh || g.shape == Geometry::Shape::Box) << c.name;
    balls.push_back(test::surface_balls(c, kBallRadius));
  }
  const auto known_free = [&](const CollisionWorld& world) {
    for (const SelfCollisionPair& p : pairs) {
      const AlignedBox3d& a = world.aabb(p.distal);
      const AlignedBox3d& b = world.aabb(p.proximal);
      if (a.contains(b) || b.contains(a))
        return false;  // one might lie wholly inside the other
      if (a.exteriorDistance(b) > kFreeMargin)
        continue;  // the world's boxes bound the shapes
      if (test::surface_distance_lower_bound(balls[p.distal], world.pose(p.distal),
                                             balls[p.proximal], world.pose(p.proximal),
                                             2 * kFreeMargin) <= kFreeMargin)
        return false;
    }
    return true;
  };
  // Home (zero): free, and nothing reported.
  const CollisionWorld home = posed(robot, robot.home);
  EXPECT_TRUE(known_free(home));
  EXPECT_TRUE(self_hits(robot, home).empty());
  // Random configurations within the limits until 50 are known free.
  std::mt19937 rng(26);
  int free = 0, tried = 0, colliding = 0;
  const ArmDescription& arm = *robot.arm;
  while (free < 50 && tried < 2000) {
    ++tried;
    Joints q = robot.zero_joints();
    for (int j = 0; j < robot.dof(); ++j)
      q[j] = std::uniform_real_distribution<double>(robot.lower[j], robot.upper[j])(rng);
    const CollisionWorld world = posed(robot, q);
    const auto hits = self_hits(robot, world);
    // Never a pair joined by a joint.
    for (const auto& [pair, depth] : hits)
      for (const ArmJoint& joint : arm.joints) {
        const std::string& parent = arm.links[joint.parent_link].name;
        const std::string& child = arm.links[joint.child_link].name;
        EXPECT_FALSE((world.name(pair.a) == parent && world.name(pair.b) == child) ||
                     (world.name(pair.a) == child && world.name(pair.b) == parent))
            << parent << " " << child;
      }
    colliding += !hits.empty();
    if (!known_free(world))
      continue;
    ++free;
    EXPECT_TRUE(hits.empty()) << "configuration " << tried << ": " << world.name(hits[0].first.a)
                              << " " << world.name(hits[0].first.b);
  }
  EXPECT_EQ(free, 50) << "of " << tried << " tried";
  EXPECT_GT(colliding, 0);  // the random set is not trivially free
}

TEST(SelfCollision, PairsOverlappingAtHomeAreLeftOut) {
  // The Panda's home (joint 4 at its limit next to zero) folds the hand onto link 5.
  const RobotModel panda =
      load_arm_model(std::string(VDT_TEST_DATA_DIR) + "/robots/panda/urdf/panda.urdf");
  const auto panda_pairs = self_collision_pairs(panda, CollisionWorld(panda, {}));
  EXPECT_FALSE(has_pair(panda_pairs, panda, "panda_hand", "panda_link5"));
  EXPECT_TRUE(has_pair(panda_pairs, panda, "panda_hand", "panda_link2"));
  for (const auto& [rel, tool] :
       {std::pair<std::string, std::string>{"ur5_description/urdf/ur5.urdf", "tool0"},
        {"panda/urdf/panda.urdf", ""},
        {"kinova/kinova.urdf", ""}}) {
    const RobotModel robot =
        load_arm_model(std::string(VDT_TEST_DATA_DIR) + "/robots/" + rel, {tool, {}});
    EXPECT_FALSE(self_collision_pairs(robot, CollisionWorld(robot, {})).empty()) << rel;
    const CollisionWorld world = posed(robot, robot.home);
    // Not even touching at home, so that teaching's first_collision passes it.
    for (const SelfCollisionPair& p : self_collision_pairs(robot, world))
      EXPECT_FALSE(world.collide(p.distal, p.proximal))
          << rel << ": " << world.name(p.distal) << " " << world.name(p.proximal);
    for (const auto& [pair, depth] : self_hits(robot, world))
      ADD_FAILURE() << rel << ": " << world.name(pair.a) << " penetrates " << world.name(pair.b)
                    << " by " << depth * 1000 << " mm";
  }
}

TEST(SelfCollision, ASideFilesAllowedPairIsLeftOut) {
  // A copy of the UR5 with a side file allowing the forearm against the shoulder.
  const test::TempDir dir("self_collision");
  const std::filesystem::path ur5_dir = std::filesystem::path(kUr5).parent_path().parent_path();
  std::filesystem::copy(ur5_dir, dir.path() / "ur5_description",
                        std::filesystem::copy_options::recursive);
  const std::string urdf = (dir.path() / "ur5_description/urdf/ur5.urdf").string();
  std::ofstream(dir.path() / "ur5_description/urdf/ur5.vdt.json")
      << R"({"format": "vdt-arm", "version": 1, "units": {"length": "mm", "angle": "deg"},
             "tool_link": "tool0", "allowed_contacts": [["forearm_link", "shoulder_link"]]})";
  const RobotModel robot = load_arm_model(urdf);
  EXPECT_FALSE(has_pair(self_collision_pairs(robot, CollisionWorld(robot, {})), robot,
                        "forearm_link", "shoulder_link"));
  EXPECT_TRUE(has_pair(self_collision_pairs(robot, CollisionWorld(robot, {})), robot,
                       "wrist_2_link", "shoulder_link"));
  const CollisionWorld world = posed(robot, folded_ur5());
  EXPECT_GT(world.penetration(robot.find("forearm_link"), robot.find("shoulder_link")), 0.01);
  for (const auto& [pair, depth] : self_hits(robot, world))
    EXPECT_FALSE(world.name(pair.a) == "forearm_link" && world.name(pair.b) == "shoulder_link");
}

}  // namespace
}  // namespace vdt
