// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "boundloc/problem.hpp"

namespace boundloc {
namespace {

Problem valid() {
  Problem p;
  EXPECT_TRUE(p.add_landmark(7, Box3(std::array<Interval, 3>{Interval(-1.5), Interval(8.0), Interval(1.2)})));
  PoseBox prior;
  prior[pose::kX] = Interval(-4, 4);
  prior[pose::kY] = Interval(0, 8);
  prior[pose::kZ] = Interval(1.49, 1.51);
  prior[pose::kRoll] = Interval(-0.01, 0.01);
  prior[pose::kPitch] = Interval(-0.01, 0.01);
  prior[pose::kYaw] = Interval(1.2, 1.9);
  EXPECT_EQ(p.add_robot(1, prior), 0u);
  EXPECT_EQ(p.add_robot(2, prior), 1u);
  EXPECT_TRUE(p.robots[0].add_image_point(7, Interval(64.3, 65.3), Interval(280.1, 281.1)));
  p.robots[0].set_range_to_base(Interval(4.14, 4.24));
  EXPECT_TRUE(p.add_inter_range(1, 2, Interval(2.45, 2.55)));
  return p;
}

TEST(Problem, ValidProblemIsOk) {
  const Problem p = valid();
  const ProblemCheck c = p.validate();
  EXPECT_TRUE(c.ok()) << to_string(c.error);
  EXPECT_EQ(p.find_landmark(7), 0u);
  EXPECT_EQ(p.find_robot(2), 1u);
  EXPECT_EQ(p.find_robot(3), std::nullopt);
}

TEST(Problem, YawPriorsAnywhereOnTheRealLineAreValid) {
  // formats/problem-v1.md, conventions: angles. Crossing +-pi, beyond it, wider than a turn.
  for (const Interval yaw : {Interval(2.8, 3.6), Interval(-3.48, -2.68), Interval(100.0, 101.0), Interval(-10.0, 10.0),
                             Interval(-3.1416, 3.1416), Interval(6.0, 6.0)}) {
    Problem p = valid();
    p.robots[0].prior[pose::kYaw] = yaw;
    EXPECT_TRUE(p.validate().ok()) << yaw.lb() << " " << yaw.ub();
  }
  Problem p = valid();
  p.robots[0].prior[pose::kYaw] = Interval(0.0, std::numeric_limits<double>::infinity());
  EXPECT_EQ(p.validate().error, ProblemError::UnboundedPrior);
}

TEST(Problem, EachErrorNamesItsField) {
  struct C {
    void (*mutate)(Problem&);
    ProblemError e;
    ProblemField f;
    int index;  // -1: none (the check's index is nullopt)
    int sub;    // -1: none
  };
  const C cases[] = {
      {[](Problem& p) { p.camera.fx = 0.0; }, ProblemError::BadCamera, ProblemField::Camera, -1, -1},
      {[](Problem& p) { p.camera.R_cam_robot[0] = 0.5; }, ProblemError::NonRotationExtrinsic,
       ProblemField::CameraRotation, -1, -1},
      {[](Problem& p) {  // a reflection: orthonormal, determinant -1
         p.camera.R_cam_robot = {1, 0, 0, 0, 1, 0, 0, 0, -1};
       },
       ProblemError::NonRotationExtrinsic, ProblemField::CameraRotation, -1, -1},
      {[](Problem& p) { p.landmarks[0].p_w[1] = Interval(2.0, 1.0); }, ProblemError::BadInterval,
       ProblemField::LandmarkPosition, 0, 1},
      {[](Problem& p) { p.base_p_w[2] = Interval(0.0, kInf); }, ProblemError::BadInterval, ProblemField::BaseStation, 0,
       2},
      {[](Problem& p) { (void)p.add_landmark(7, p.landmarks[0].p_w); }, ProblemError::DuplicateLandmark,
       ProblemField::LandmarkPosition, 1, -1},
      {[](Problem& p) { p.robots[1].id = 1; }, ProblemError::DuplicateRobot, ProblemField::RobotPrior, 1, -1},
      {[](Problem& p) { p.robots[1].prior[pose::kYaw] = Interval(std::numeric_limits<double>::quiet_NaN(), 1.0); },
       ProblemError::UnboundedPrior, ProblemField::RobotPrior, 1, 5},
      {[](Problem& p) { p.robots[0].image_points[0].landmark_id = 99; }, ProblemError::UnknownLandmark,
       ProblemField::ImagePoint, 0, 0},
      {[](Problem& p) { p.robots[0].image_points[0].u_px = Interval(3.0, 2.0); }, ProblemError::BadInterval,
       ProblemField::ImagePoint, 0, 0},
      {[](Problem& p) { p.robots[0].range_to_base_m = Interval::empty(); }, ProblemError::BadInterval,
       ProblemField::RangeToBase, 0, -1},
      {[](Problem& p) { p.inter_ranges[0].b = 5; }, ProblemError::UnknownRobot, ProblemField::InterRange, 0, -1},
      {[](Problem& p) { p.inter_ranges[0].b = 1; }, ProblemError::SelfRange, ProblemField::InterRange, 0, -1},
      {[](Problem& p) { (void)p.add_inter_range(2, 1, Interval(1.0, 2.0)); }, ProblemError::DuplicateRange,
       ProblemField::InterRange, 1, -1},
      {[](Problem& p) { p.robots.clear(); }, ProblemError::NoRobot, ProblemField::RobotCount, -1, -1},
      {[](Problem& p) { p.solver.epsilon_m = -1.0; }, ProblemError::BadSettings, ProblemField::Solver, -1, -1},
      {[](Problem& p) { p.solver.epsilon_yaw_rad = std::numeric_limits<double>::quiet_NaN(); },
       ProblemError::BadSettings, ProblemField::Solver, -1, -1},
  };
  for (const C& c : cases) {
    Problem p = valid();
    c.mutate(p);
    const ProblemCheck r = p.validate();
    EXPECT_EQ(r.error, c.e) << to_string(r.error) << " / " << to_string(c.e);
    EXPECT_EQ(r.field, c.f) << to_string(r.field);
    auto as_int = [](std::optional<std::size_t> i) { return i ? static_cast<int>(*i) : -1; };
    EXPECT_EQ(as_int(r.index), c.index) << to_string(c.e);
    EXPECT_EQ(as_int(r.sub_index), c.sub) << to_string(c.e);
    EXPECT_STRNE(to_string(r.error), "?");
  }
}

TEST(Problem, CapacitiesRefuseInsteadOfOverflowing) {
  Problem p;
  for (std::size_t i = 0; i < kMaxLandmarks; ++i) EXPECT_TRUE(p.add_landmark(static_cast<std::int32_t>(i), Box3()));
  EXPECT_FALSE(p.add_landmark(999, Box3()));
  for (std::size_t i = 0; i < kMaxRobots; ++i) EXPECT_EQ(p.add_robot(static_cast<std::int32_t>(i), PoseBox()), i);
  EXPECT_EQ(p.add_robot(99, PoseBox()), std::nullopt);
  for (std::size_t i = 0; i < kMaxObservationsPerRobot; ++i)
    EXPECT_TRUE(p.robots[0].add_image_point(1, Interval(1.0), Interval(1.0)));
  EXPECT_FALSE(p.robots[0].add_image_point(1, Interval(1.0), Interval(1.0)));
  for (std::size_t i = 0; i < kMaxInterRanges; ++i) EXPECT_TRUE(p.add_inter_range(0, 1, Interval(1.0)));
  EXPECT_FALSE(p.add_inter_range(0, 1, Interval(1.0)));
}

TEST(Problem, ProjectionFollowsTheFormatConventions) {
  Camera cam;  // forward-looking default: camera z = robot x
  // Robot at the origin, yaw 0: a point 5 m ahead and 1 m to the left (+y) appears left of centre.
  Pose p{0, 0, 0, 0, 0, 0};
  double u = 0, v = 0;
  ASSERT_TRUE(project_point(cam, p, {5.0, 1.0, 0.0}, u, v));
  EXPECT_NEAR(u, 320.0 - 550.0 / 5.0, 1e-9);
  EXPECT_NEAR(v, 240.0, 1e-9);
  // A point above appears above (v smaller).
  ASSERT_TRUE(project_point(cam, p, {5.0, 0.0, 1.0}, u, v));
  EXPECT_NEAR(v, 240.0 - 110.0, 1e-9);
  // Behind the camera: no projection.
  EXPECT_FALSE(project_point(cam, p, {-5.0, 0.0, 0.0}, u, v));
  // Yaw pi/2: the robot looks along +y.
  p[pose::kYaw] = 1.5707963267948966;
  ASSERT_TRUE(project_point(cam, p, {0.0, 5.0, 0.0}, u, v));
  EXPECT_NEAR(u, 320.0, 1e-9);
  // R = Rz Ry Rx: check one product element by hand.
  const auto R = rotation_w_r(0.1, 0.2, 0.3);
  EXPECT_NEAR(R[6], -std::sin(0.2), 1e-15);
  EXPECT_NEAR(R[7], std::cos(0.2) * std::sin(0.1), 1e-15);
}

}  // namespace
}  // namespace boundloc
