#include "vdt/hand/hand_model.hpp"

#include <gtest/gtest.h>

#include <array>
#include <random>
#include <set>
#include <stdexcept>
#include <string>

#include "vdt/core/units.hpp"

namespace vdt::hand {
namespace {

constexpr double kTol = 1e-12;

// The 8 corners of part i's box in the world.
std::array<Vector3d, 8> corners(const HandPose& pose, int i) {
  std::array<Vector3d, 8> out;
  const Vector3d& h = pose.half_extents[static_cast<size_t>(i)];
  for (int k = 0; k < 8; ++k) {
    const Vector3d s((k & 1) ? 1 : -1, (k & 2) ? 1 : -1, (k & 4) ? 1 : -1);
    out[static_cast<size_t>(k)] = pose.X_WG[static_cast<size_t>(i)] * Vector3d(s.cwiseProduct(h));
  }
  return out;
}

Isometry3d random_pose(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return make_pose(Vector3d(u(rng), u(rng), u(rng)),
                   Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix());
}

std::array<double, 15> random_flex(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::array<double, 15> f;
  for (double& v : f)
    v = u(rng);
  return f;
}

TEST(HandModel, HasNineteenNamedParts) {
  EXPECT_EQ(kHandPartCount, 19);
  EXPECT_EQ(finger_part(0, 0), 4);
  EXPECT_EQ(finger_part(4, 2), 18);
  std::set<std::string> names;
  for (int i = 0; i < kHandPartCount; ++i)
    names.insert(part_name(i));
  EXPECT_EQ(names.size(), 19u);
  EXPECT_STREQ(part_name(kPalmPart), "palm");
  EXPECT_STREQ(part_name(finger_part(1, 1)), "index_middle");

  const HandModel model;
  const HandPose pose = pose_hand(model, Isometry3d::Identity(), std::array<double, 5>{});
  for (int i = 0; i < kHandPartCount; ++i)
    EXPECT_TRUE((pose.half_extents[static_cast<size_t>(i)].array() > 0).all()) << part_name(i);
}

TEST(HandModel, FlatHandAtIdentity) {
  // Hand calculation with the default sizes: a finger's tip is its knuckle
  // plus the three link lengths along +x.
  const HandModel model;
  const HandPose pose = pose_hand(model, Isometry3d::Identity(), std::array<double, 5>{});
  EXPECT_TRUE(fingertip_position(pose, 1).isApprox(
      Vector3d(0.050 + 0.040 + 0.024 + 0.018, 0.021, 0), kTol));
  EXPECT_TRUE(
      fingertip_position(pose, 2).isApprox(Vector3d(0.050 + 0.045 + 0.028 + 0.019, 0.0, 0), kTol));
  EXPECT_TRUE(fingertip_position(pose, 3).isApprox(
      Vector3d(0.050 + 0.042 + 0.027 + 0.019, -0.021, 0), kTol));
  EXPECT_TRUE(fingertip_position(pose, 4).isApprox(
      Vector3d(0.047 + 0.033 + 0.019 + 0.017, -0.036, 0), kTol));
  // Thumb: 0.102 m from the CMC joint, splayed 40 deg; roll does not move a straight finger.
  const double l = 0.045 + 0.032 + 0.025, a = deg_to_rad(40.0);
  EXPECT_LT((fingertip_position(pose, 0) -
             Vector3d(-0.030 + l * std::cos(a), 0.040 + l * std::sin(a), -0.008))
                .norm(),
            kTol);

  // The palm box is the P-aligned box at the origin; middle proximal centred on its link.
  EXPECT_TRUE(palm_box_world(pose).min().isApprox(Vector3d(-0.050, -0.043, -0.015), kTol));
  EXPECT_TRUE(palm_box_world(pose).max().isApprox(Vector3d(0.050, 0.043, 0.015), kTol));
  const size_t mp = static_cast<size_t>(finger_part(2, 0));
  EXPECT_TRUE(pose.X_WG[mp].translation().isApprox(Vector3d(0.050 + 0.0225, 0, 0), kTol));
  EXPECT_TRUE(pose.half_extents[mp].isApprox(Vector3d(0.0225, 0.0095, 0.009), kTol));
}

TEST(HandModel, FiveAndFifteenFlexAgree) {
  const HandModel model;
  const std::array<double, 5> five = {0.1, 0.3, 0.5, 0.7, 0.9};
  std::array<double, 15> fifteen{};
  for (int f = 0; f < 5; ++f)
    for (int j = 0; j < 3; ++j)
      fifteen[static_cast<size_t>(3 * f + j)] = five[static_cast<size_t>(f)];
  const HandPose a = pose_hand(model, Isometry3d::Identity(), five);
  const HandPose b = pose_hand(model, Isometry3d::Identity(), fifteen);
  for (int i = 0; i < kHandPartCount; ++i)
    EXPECT_TRUE(a.X_WG[static_cast<size_t>(i)].isApprox(b.X_WG[static_cast<size_t>(i)], kTol));
  EXPECT_THROW(pose_hand(model, Isometry3d::Identity(), std::array<double, 4>{}),
               std::invalid_argument);
}

TEST(HandModel, OneJointBendsItsLinkOnly) {
  // Index MCP at 90 deg (flex 1): the whole finger points down -z from the knuckle.
  const HandModel model;
  std::array<double, 15> flex{};
  flex[3] = 1.0;
  const HandPose pose = pose_hand(model, Isometry3d::Identity(), flex);
  EXPECT_LT((fingertip_position(pose, 1) - Vector3d(0.050, 0.021, -(0.040 + 0.024 + 0.018))).norm(),
            kTol);
  EXPECT_LT((fingertip_position(pose, 2) - Vector3d(0.142, 0.0, 0.0)).norm(),
            kTol);  // middle unchanged
}

TEST(HandModel, BendingMovesFingertipsTowardsMinusZ) {
  const HandModel model;
  const Isometry3d I = Isometry3d::Identity();
  // Every bend puts the tip below the flat hand's; the tip goes down
  // steadily up to half flex (beyond, a curling finger comes back up under
  // the palm) and comes ever closer to the knuckle.
  for (int f = 0; f < kFingerCount; ++f) {
    const Vector3d base = model.spec().fingers[static_cast<size_t>(f)].p_PK;
    const double flat_z = fingertip_position(pose_hand(model, I, std::array<double, 5>{}), f).z();
    double previous_z = flat_z, previous_reach = 1.0;
    for (double bend : {0.125, 0.25, 0.375, 0.5, 0.75, 1.0}) {
      std::array<double, 5> flex{};
      flex[static_cast<size_t>(f)] = bend;
      const Vector3d tip = fingertip_position(pose_hand(model, I, flex), f);
      EXPECT_LT(tip.z(), flat_z - 0.005) << "finger " << f << " flex " << bend;
      if (bend <= 0.5) {
        EXPECT_LT(tip.z(), previous_z) << "finger " << f << " flex " << bend;
      }
      EXPECT_LT((tip - base).norm(), previous_reach) << "finger " << f << " flex " << bend;
      previous_z = tip.z();
      previous_reach = (tip - base).norm();
    }
  }
  // The thumb bends across the palm, towards the little finger (-y).
  std::array<double, 5> thumb{1, 0, 0, 0, 0};
  EXPECT_LT(fingertip_position(pose_hand(model, I, thumb), 0).y(),
            fingertip_position(pose_hand(model, I, std::array<double, 5>{}), 0).y());
}

TEST(HandModel, FlexIsClamped) {
  const HandModel model;
  const std::array<double, 5> over = {1.5, 2, 3, 4, 5}, one = {1, 1, 1, 1, 1};
  const HandPose a = pose_hand(model, Isometry3d::Identity(), over);
  const HandPose b = pose_hand(model, Isometry3d::Identity(), one);
  for (int i = 0; i < kHandPartCount; ++i)
    EXPECT_TRUE(a.X_WG[static_cast<size_t>(i)].isApprox(b.X_WG[static_cast<size_t>(i)], kTol));
}

TEST(HandModel, BoxesContainAllCorners) {
  const HandModel model;
  std::mt19937 rng(42);
  for (int trial = 0; trial < 200; ++trial) {
    const HandPose pose = pose_hand(model, random_pose(rng), random_flex(rng));
    const Eigen::AlignedBox3d hand = hand_box_world(pose);
    for (int i = 0; i < kHandPartCount; ++i) {
      const Eigen::AlignedBox3d part = part_box_world(pose, i);
      Eigen::AlignedBox3d tight;
      for (const Vector3d& c : corners(pose, i)) {
        const Eigen::AlignedBox3d grown(part.min().array() - 1e-12, part.max().array() + 1e-12);
        ASSERT_TRUE(grown.contains(c)) << part_name(i);
        ASSERT_TRUE(Eigen::AlignedBox3d(hand.min().array() - 1e-12, hand.max().array() + 1e-12)
                        .contains(c));
        tight.extend(c);
      }
      // The part box is the tightest one around its corners.
      ASSERT_TRUE(tight.min().isApprox(part.min(), 1e-9) && tight.max().isApprox(part.max(), 1e-9));
    }
    EXPECT_TRUE(hand.contains(palm_box_world(pose)));
  }
}

TEST(HandModel, PosingIsRigidUnderAPalmTransform) {
  // pose_hand(X_WA * X_AP) = X_WA * pose_hand(X_AP), part by part.
  const HandModel model;
  std::mt19937 rng(7);
  for (int trial = 0; trial < 100; ++trial) {
    const Isometry3d X_AP = random_pose(rng), X_WA = random_pose(rng);
    const auto flex = random_flex(rng);
    const HandPose in_A = pose_hand(model, X_AP, flex);
    const HandPose in_W = pose_hand(model, X_WA * X_AP, flex);
    for (int i = 0; i < kHandPartCount; ++i) {
      const size_t k = static_cast<size_t>(i);
      ASSERT_TRUE((X_WA * in_A.X_WG[k]).isApprox(in_W.X_WG[k], 1e-9)) << part_name(i);
      ASSERT_EQ(in_A.half_extents[k], in_W.half_extents[k]);
    }
    for (int f = 0; f < kFingerCount; ++f)
      ASSERT_TRUE((X_WA * fingertip_position(in_A, f)).isApprox(fingertip_position(in_W, f), 1e-9));
  }
}

TEST(HandModel, FromSample) {
  const HandModel model;
  HandSample s;
  s.X_WP = make_pose(Vector3d(0.1, 0.2, 0.3), rot_z(0.5));
  s.flex_count = 5;
  s.flex = {0.2, 0.4, 0.6, 0.8, 1.0};
  const HandPose a = pose_hand(model, s);
  const HandPose b = pose_hand(model, s.X_WP, std::span<const double>(s.flex.data(), 5));
  for (int i = 0; i < kHandPartCount; ++i)
    EXPECT_TRUE(a.X_WG[static_cast<size_t>(i)].isApprox(b.X_WG[static_cast<size_t>(i)], kTol));
  // No flex (a dropout): a flat hand.
  HandSample dropout;
  dropout.valid = false;
  const HandPose flat = pose_hand(model, dropout);
  EXPECT_TRUE(fingertip_position(flat, 2).isApprox(Vector3d(0.142, 0, 0), kTol));
}

TEST(HandModel, SpecValidated) {
  HandModelSpec spec;
  spec.fingers[2].length[1] = 0.0;
  try {
    HandModel model(spec);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("middle link 1 length"), std::string::npos) << e.what();
  }
  spec = HandModelSpec();
  spec.rigid[kPalmPart].half_extents.y() = -0.01;
  EXPECT_THROW(HandModel{spec}, std::invalid_argument);
  spec = HandModelSpec();
  spec.fingers[0].max_bend[0] = 4.0;
  EXPECT_THROW(HandModel{spec}, std::invalid_argument);
  spec = HandModelSpec();
  spec.fingers[4].yaw = std::nan("");
  EXPECT_THROW(HandModel{spec}, std::invalid_argument);
}

}  // namespace
}  // namespace vdt::hand
