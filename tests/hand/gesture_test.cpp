#include "vdt/hand/gesture.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

namespace vdt::hand {
namespace {

TEST(GestureRecognizer, StartsOpen) {
  GestureRecognizer g;
  EXPECT_EQ(g.gesture(), Gesture::Open);
  EXPECT_STREQ(to_string(Gesture::Open), "open");
  EXPECT_STREQ(to_string(Gesture::Grasp), "grasp");
}

TEST(GestureRecognizer, AllTransitionsWithHysteresis) {
  GestureRecognizer g;
  // Open stays Open below the grasp threshold, including inside the band.
  EXPECT_EQ(g.update(0.0), Gesture::Open);
  EXPECT_EQ(g.update(0.5), Gesture::Open);
  EXPECT_EQ(g.update(0.6999), Gesture::Open);
  // Open -> Grasp at exactly the grasp threshold.
  EXPECT_EQ(g.update(0.7), Gesture::Grasp);
  // Grasp stays Grasp above the open threshold, including inside the band.
  EXPECT_EQ(g.update(1.0), Gesture::Grasp);
  EXPECT_EQ(g.update(0.5), Gesture::Grasp);
  EXPECT_EQ(g.update(0.3001), Gesture::Grasp);
  // Grasp -> Open at exactly the open threshold.
  EXPECT_EQ(g.update(0.3), Gesture::Open);
  EXPECT_EQ(g.update(0.69), Gesture::Open);
  // Jumps straight across the band both ways.
  EXPECT_EQ(g.update(0.95), Gesture::Grasp);
  EXPECT_EQ(g.update(0.05), Gesture::Open);
  // Reset goes back to Open.
  g.update(0.9);
  g.reset();
  EXPECT_EQ(g.gesture(), Gesture::Open);
}

TEST(GestureRecognizer, CustomThresholds) {
  GestureRecognizer g({0.5, 0.4});
  EXPECT_EQ(g.update(0.49), Gesture::Open);
  EXPECT_EQ(g.update(0.5), Gesture::Grasp);
  EXPECT_EQ(g.update(0.41), Gesture::Grasp);
  EXPECT_EQ(g.update(0.4), Gesture::Open);
}

TEST(GestureRecognizer, NoChatterOnNoiseInsideTheBand) {
  // Seeded noise around 0.5 never changes the gesture, whichever it is.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> around(0.31, 0.69);
  GestureRecognizer open, grasp;
  grasp.update(1.0);
  for (int i = 0; i < 1000; ++i) {
    const double f = around(rng);
    EXPECT_EQ(open.update(f), Gesture::Open);
    EXPECT_EQ(grasp.update(f), Gesture::Grasp);
  }
}

TEST(GestureRecognizer, FromSamples) {
  GestureRecognizer g;
  HandSample s;
  s.flex_count = 15;
  s.flex.fill(0.8);
  EXPECT_EQ(g.update(s), Gesture::Grasp);
  // A dropout keeps the gesture even with stale flat values.
  HandSample dropout;
  dropout.valid = false;
  EXPECT_EQ(g.update(dropout), Gesture::Grasp);
  s.flex_count = 5;
  s.flex.fill(0.1);
  EXPECT_EQ(g.update(s), Gesture::Open);
}

TEST(GestureParams, Validated) {
  const GestureParams bad[] = {
      {0.3, 0.7}, {0.5, 0.5}, {1.2, 0.3}, {0.7, -0.1}, {std::nan(""), 0.3}};
  for (const auto& p : bad) {
    EXPECT_THROW(GestureRecognizer{p}, std::invalid_argument)
        << p.grasp_threshold << " " << p.open_threshold;
  }
  try {
    GestureRecognizer g({0.2, 0.6});
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("0.6"), std::string::npos) << what;
    EXPECT_NE(what.find("0.2"), std::string::npos) << what;
  }
  EXPECT_NO_THROW(GestureRecognizer({1.0, 0.0}));
  GestureRecognizer g;
  EXPECT_THROW(g.update(std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace vdt::hand
