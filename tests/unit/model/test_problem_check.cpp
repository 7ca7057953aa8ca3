// SPDX-License-Identifier: Apache-2.0
// describe(ProblemCheck): both indices in the text, truncation, and real validate() outcomes.
#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <limits>
#include <string>

#include "boundloc/problem.hpp"

namespace {

using boundloc::Interval;
using boundloc::ProblemCheck;
using boundloc::ProblemError;
using boundloc::ProblemField;

std::string text(const ProblemCheck& c) {
  std::array<char, 128> buf{};
  const std::size_t n = boundloc::describe(c, buf);
  EXPECT_EQ(n, std::strlen(buf.data()));
  return std::string(buf.data());
}

boundloc::Problem two_robot_problem() {
  boundloc::Problem p;
  p.camera.R_cam_robot = {0, -1, 0, 0, 0, -1, 1, 0, 0};
  (void)p.add_landmark(7, boundloc::Box3{std::array<Interval, 3>{Interval(1.0), Interval(2.0), Interval(1.0)}});
  boundloc::PoseBox prior;
  for (std::size_t k = 0; k < 6; ++k) prior[k] = Interval(-1.0, 1.0);
  (void)p.add_robot(1, prior);
  (void)p.add_robot(2, prior);
  return p;
}

TEST(ProblemCheckText, NamesTheRobotAndTheImagePoint) {
  ProblemCheck c{ProblemError::UnknownLandmark, ProblemField::ImagePoint, 1, 3};
  EXPECT_EQ(text(c), "unknown landmark id at robots[1].image_points[3]");
}

TEST(ProblemCheckText, NamesThePoseComponentOfAPrior) {
  ProblemCheck c{ProblemError::UnboundedPrior, ProblemField::RobotPrior, 0, 5};
  EXPECT_EQ(text(c), "prior component empty or not finite at robots[0].prior.yaw");
}

TEST(ProblemCheckText, ItemWithoutSubIndexAndFieldWithoutItem) {
  EXPECT_EQ(text({ProblemError::SelfRange, ProblemField::InterRange, 2, std::nullopt}),
            "range from a robot to itself at inter_ranges[2]");
  EXPECT_EQ(text({ProblemError::BadInterval, ProblemField::BaseStation, 0, 2}),
            "empty, reversed, NaN or infinite interval at base_station.position[2]");
  EXPECT_EQ(text({ProblemError::NoRobot, ProblemField::RobotCount, std::nullopt, std::nullopt}), "no robot at robots");
  EXPECT_EQ(text({}), "ok");
}

TEST(ProblemCheckText, TruncatesAndTerminates) {
  ProblemCheck c{ProblemError::UnknownLandmark, ProblemField::ImagePoint, 1, 3};
  std::array<char, 8> small{};
  small.fill('#');
  EXPECT_EQ(boundloc::describe(c, small), 7u);
  EXPECT_STREQ(small.data(), "unknown");
  std::array<char, 1> one{'#'};
  EXPECT_EQ(boundloc::describe(c, one), 0u);
  EXPECT_EQ(one[0], '\0');
  EXPECT_EQ(boundloc::describe(c, std::span<char>{}), 0u);
}

TEST(ProblemCheckText, FromValidateOfARealProblem) {
  boundloc::Problem p = two_robot_problem();
  (void)p.robots[1].image_points.resize(1);
  p.robots[1].image_points[0] = boundloc::ImagePoint{99, Interval(10.0, 11.0), Interval(20.0, 21.0)};
  EXPECT_EQ(text(p.validate()), "unknown landmark id at robots[1].image_points[0]");
  p = two_robot_problem();
  p.robots[0].prior[boundloc::pose::kPitch] = Interval::empty();
  EXPECT_EQ(text(p.validate()), "prior component empty or not finite at robots[0].prior.pitch");
}

}  // namespace

namespace {

// Camera::mount: the optical centre placed at the lever arm projects to the camera origin.
TEST(CameraMount, LeverArmIsTheOpticalCentreInTheRobotFrame) {
  boundloc::Camera cam;
  const std::array<double, 9> forward{0, -1, 0, 0, 0, -1, 1, 0, 0};
  cam.mount(forward, {0.10, -0.02, 0.05});  // 10 cm ahead, 2 cm right, 5 cm up
  // X_c of the lever arm point is zero.
  for (std::size_t i = 0; i < 3; ++i) {
    const double xc =
        forward[3 * i] * 0.10 + forward[3 * i + 1] * -0.02 + forward[3 * i + 2] * 0.05 + cam.t_cam_robot[i];
    EXPECT_EQ(xc, 0.0) << i;
  }
  // A point 2 m ahead of the camera along the robot's x axis is on the optical axis.
  boundloc::Pose pose{0, 0, 0, 0, 0, 0};
  double u = 0, v = 0;
  ASSERT_TRUE(boundloc::project_point(cam, pose, {2.10, -0.02, 0.05}, u, v));
  EXPECT_DOUBLE_EQ(u, cam.cx);
  EXPECT_DOUBLE_EQ(v, cam.cy);
  // The default (forward camera at the origin) is a zero lever arm.
  boundloc::Camera def;
  def.mount(forward, {0, 0, 0});
  for (double t : def.t_cam_robot) EXPECT_EQ(t, 0.0);
}

// A plain number is not a measurement: the setters take intervals only.
template <class T>
concept RangeSettable = requires(boundloc::RobotInput r, T v) {
  r.set_range_to_base(v);
};
static_assert(RangeSettable<Interval>);
static_assert(!RangeSettable<double>);
static_assert(!RangeSettable<int>);

TEST(Measurement, ValuePlusBoundRoundedOutward) {
  const double value = 12.3, bound = 0.1;
  const Interval r = Interval::measurement(value, bound);
  // The exact value - bound is not a double: the lower end lies below the nearest one.
  EXPECT_LT(r.lb(), value - bound);
  EXPECT_GE(r.ub(), value + bound);
  EXPECT_LT(r.ub() - r.lb(), 2 * bound + 1e-14);
  const Interval p = Interval::measurement(1.0, 0.0);
  EXPECT_EQ(p.lb(), 1.0);
  EXPECT_EQ(p.ub(), 1.0);
  EXPECT_TRUE(Interval::measurement(1.0, -0.1).is_empty());
  EXPECT_TRUE(Interval::measurement(1.0, std::numeric_limits<double>::quiet_NaN()).is_empty());
  EXPECT_TRUE(Interval::measurement(std::numeric_limits<double>::quiet_NaN(), 1.0).is_empty());
  EXPECT_TRUE(Interval::measurement(1.0, std::numeric_limits<double>::infinity()).is_empty());
}

}  // namespace
