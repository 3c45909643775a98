// Contact detection by hand-worked cases: hysteresis, the height gate, the fallback to the slower
// foot, and the load and kinematic detectors.

#include "state_estimator/contact_detector.h"

#include <gtest/gtest.h>

namespace hbmpc::state_estimator {
namespace {

using Pair = std::array<double, 2>;
using Flags = std::array<bool, 2>;

TEST(ContactDetectorTest, StillFeetNearTheFloorStandWithHysteresis) {
  ContactDetector d;  // still: on below 0.2 m/s, off above 0.4 m/s, under 2 cm
  EXPECT_EQ(d.Update({0.001, 0.05}, {}, {0.05, 0.3}), (Flags{true, false}));
  // 0.3 m/s: not still enough to touch down, still enough to stay down.
  EXPECT_EQ(d.Update({0.001, 0.001}, {}, {0.3, 0.3}), (Flags{true, false}));
  EXPECT_EQ(d.Update({0.001, 0.001}, {}, {0.45, 0.1}), (Flags{false, true}));
  // A still foot 3 cm up is not on the floor.
  EXPECT_EQ(d.Update({0.03, 0.001}, {}, {0.0, 0.1}), (Flags{false, true}));
}

TEST(ContactDetectorTest, WithNeitherFootStillTheSlowerOneNearTheFloorStands) {
  ContactDetector d;
  EXPECT_EQ(d.Update({0.001, 0.002}, {}, {0.9, 0.6}), (Flags{false, true}));
  ContactDetector e;
  EXPECT_EQ(e.Update({0.05, 0.06}, {}, {0.9, 0.6}), (Flags{false, false}));  // both in the air
}

TEST(ContactDetectorTest, LoadAndKinematicDetectors) {
  ContactConfig load;
  load.detector = ContactConfig::Detector::kLoad;  // on above 0.2 weights, off below 0.1
  ContactDetector d(load);
  EXPECT_EQ(d.Update({0.0, 0.0}, {0.5, 0.15}, {}), (Flags{true, false}));
  EXPECT_EQ(d.Update({0.0, 0.0}, {0.15, 0.15}, {}), (Flags{true, false}));
  EXPECT_EQ(d.Update({0.05, 0.0}, {0.5, 0.5}, {}), (Flags{false, true}));  // loaded, 5 cm up
  ContactConfig kinematic;
  kinematic.detector = ContactConfig::Detector::kKinematic;  // on 8 mm, off 15 mm, slack 4 cm
  ContactDetector k(kinematic);
  EXPECT_EQ(k.Update({0.005, 0.012}, {}, {}), (Flags{true, false}));
  EXPECT_EQ(k.Update({0.012, 0.03}, {}, {}), (Flags{true, false}));
  EXPECT_EQ(k.Update({0.02, 0.03}, {}, {}), (Flags{true, false}));  // the lower foot, in slack
}

}  // namespace
}  // namespace hbmpc::state_estimator
