// SPDX-License-Identifier: Apache-2.0
#include "boundloc/camera/landmark_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "support/alloc_guard.hpp"

namespace bc = boundloc::camera;
using Mat3 = std::array<std::array<double, 3>, 3>;
using Vec3 = std::array<double, 3>;

namespace {

const char* kGoodMap =
    "# a comment line\n"
    "boundloc-landmarks 1\n"
    "family tag36h11\n"
    "tag 7 0.16  -1.5 3.0 1.2   0 -1 0   0 0 1   0.002 0.01   # wall y=3, facing -y\n"
    "\n"
    "tag 586 0.2  0 0 0   0 0 1   1 0 0   0 0\n";

Vec3 mul(const Mat3& R, const Vec3& a) {
  Vec3 r{};
  for (std::size_t i = 0; i < 3; ++i) r[i] = R[i][0] * a[0] + R[i][1] * a[1] + R[i][2] * a[2];
  return r;
}

// Rodrigues rotation of angle th about unit axis n.
Mat3 axis_angle(const Vec3& n, double th) {
  const double c = std::cos(th), s = std::sin(th), t = 1 - c;
  return {{{t * n[0] * n[0] + c, t * n[0] * n[1] - s * n[2], t * n[0] * n[2] + s * n[1]},
           {t * n[0] * n[1] + s * n[2], t * n[1] * n[1] + c, t * n[1] * n[2] - s * n[0]},
           {t * n[0] * n[2] - s * n[1], t * n[1] * n[2] + s * n[0], t * n[2] * n[2] + c}}};
}

Mat3 matmul(const Mat3& A, const Mat3& B) {
  Mat3 C{};
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j)
      for (std::size_t k = 0; k < 3; ++k) C[i][j] += A[i][k] * B[k][j];
  return C;
}

bc::MapError parse_error(const std::string& text, std::size_t* line = nullptr) {
  static bc::LandmarkMap map;
  bc::MapParseError err;
  const bool ok = bc::parse_landmark_map(text, map, err);
  EXPECT_EQ(ok, err.error == bc::MapError::Ok);
  if (line) *line = err.line;
  return err.error;
}

}  // namespace

TEST(LandmarkMap, ParsesGoodFile) {
  static bc::LandmarkMap map;
  bc::MapParseError err;
  ASSERT_TRUE(bc::parse_landmark_map(kGoodMap, map, err)) << bc::map_error_text(err.error) << " line " << err.line;
  ASSERT_EQ(map.tags().size(), 2u);
  const bc::TagSurvey* t = map.find(7);
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(map.find(8), nullptr);
  EXPECT_DOUBLE_EQ(t->size_m, 0.16);
  EXPECT_DOUBLE_EQ(t->p_w[1], 3.0);
  // 0.002 rounded up, plus the rounding of the centre and the size to doubles
  EXPECT_GE(t->pos_bound_m, 0.002);
  EXPECT_LE(t->pos_bound_m, 0.002 + 1e-15);
  // Tag frame: x right (+x_w as seen from y < 3 looking at +y), y down (-z_w), z into the wall (+y_w).
  const Mat3 expect{{{1, 0, 0}, {0, 0, 1}, {0, -1, 0}}};
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j) EXPECT_NEAR(t->R_w_tag[i][j], expect[i][j], 1e-15) << i << j;
}

TEST(LandmarkMap, CornerOrderIsLibraryOrder) {
  static bc::LandmarkMap map;
  bc::MapParseError err;
  ASSERT_TRUE(bc::parse_landmark_map(kGoodMap, map, err));
  std::array<bc::LandmarkBox, bc::kLandmarksPerTag> lm;
  bc::tag_landmarks(*map.find(7), lm);
  // Seen upright on the wall: p0 bottom-left, p1 bottom-right, p2 top-right, p3 top-left.
  const double xs[4] = {-1.58, -1.42, -1.42, -1.58}, zs[4] = {1.12, 1.12, 1.28, 1.28};
  for (int k = 0; k < 4; ++k) {
    EXPECT_TRUE(lm[static_cast<std::size_t>(k)].p_w[0].contains(xs[k])) << k;
    EXPECT_TRUE(lm[static_cast<std::size_t>(k)].p_w[2].contains(zs[k])) << k;
    EXPECT_EQ(lm[static_cast<std::size_t>(k)].id, bc::landmark_id(7, k));
  }
  EXPECT_TRUE(lm[4].p_w[0].contains(-1.5));
  EXPECT_EQ(lm[4].id, 7 * 5 + 4);
  EXPECT_EQ(bc::tag_of_landmark(lm[4].id), 7u);
  EXPECT_EQ(bc::point_of_landmark(lm[4].id), bc::kCentre);
  // Width: 2 * (pos_bound + |o| rot_bound) for a corner.
  const double w = 2 * (0.002 + 0.08 * std::sqrt(2.0) * 0.01);
  EXPECT_NEAR(lm[0].p_w[0].diam(), w, 1e-9);
  EXPECT_NEAR(lm[4].p_w[0].diam(), 2 * 0.002, 1e-9);
  bc::LandmarkBox one;
  ASSERT_TRUE(bc::landmark_box(map, bc::landmark_id(7, 2), one));
  EXPECT_EQ(one.id, lm[2].id);
  EXPECT_FALSE(bc::landmark_box(map, bc::landmark_id(8, 2), one));
  EXPECT_FALSE(bc::landmark_box(map, -3, one));
}

TEST(LandmarkMap, RejectsBadFiles) {
  std::size_t line = 0;
  EXPECT_EQ(parse_error("", &line), bc::MapError::BadHeader);
  EXPECT_EQ(parse_error("boundloc-landmarks 2\n"), bc::MapError::BadHeader);
  EXPECT_EQ(parse_error("tag 1 0.1 0 0 0 0 0 1 1 0 0 0 0\n"), bc::MapError::BadHeader);
  EXPECT_EQ(parse_error("boundloc-landmarks 1\nfamily tag99h1\n"), bc::MapError::BadFamily);
  EXPECT_EQ(parse_error("boundloc-landmarks 1\ntag 1 0.1 0 0 0 0 0 1 1 0 0 0\n", &line), bc::MapError::BadRecord);
  EXPECT_EQ(line, 2u);
  EXPECT_EQ(parse_error("boundloc-landmarks 1\nlandmark 1 0.1 0 0 0 0 0 1 1 0 0 0 0\n"), bc::MapError::BadRecord);
  EXPECT_EQ(parse_error("boundloc-landmarks 1\ntag 1 0.1 0 0 0 0 0 1 1 0 0 0 0 0 0 0 0\n"), bc::MapError::BadRecord);
  EXPECT_EQ(parse_error("boundloc-landmarks 1\ntag x 0.1 0 0 0 0 0 1 1 0 0 0 0\n"), bc::MapError::BadNumber);
  EXPECT_EQ(parse_error("boundloc-landmarks 1\ntag -1 0.1 0 0 0 0 0 1 1 0 0 0 0\n"), bc::MapError::BadNumber);
  EXPECT_EQ(parse_error("boundloc-landmarks 1\ntag 1 0.1 0 nan 0 0 0 1 1 0 0 0 0\n"), bc::MapError::BadNumber);
  EXPECT_EQ(parse_error("boundloc-landmarks 1\ntag 1 0.1 0 inf 0 0 0 1 1 0 0 0 0\n"), bc::MapError::BadNumber);
  EXPECT_EQ(parse_error("boundloc-landmarks 1\ntag 1 0.1 0 1.2.3 0 0 0 1 1 0 0 0 0\n"), bc::MapError::BadNumber);
  EXPECT_EQ(parse_error("boundloc-landmarks 1\ntag 1 0 0 0 0 0 0 1 1 0 0 0 0\n"), bc::MapError::BadValue);
  EXPECT_EQ(parse_error("boundloc-landmarks 1\ntag 1 0.1 0 0 0 0 0 1 1 0 0 -0.1 0\n"), bc::MapError::BadValue);
  EXPECT_EQ(parse_error("boundloc-landmarks 1\ntag 1 0.1 0 0 0 0 0 1 1 0 0 0 1.6\n"), bc::MapError::BadValue);
  EXPECT_EQ(parse_error("boundloc-landmarks 1\ntag 1 0.1 0 0 0 0 0 1 0 0 2 0 0\n"), bc::MapError::BadValue);
  EXPECT_EQ(parse_error("boundloc-landmarks 1\ntag 1 0.1 0 0 0 0 0 0 1 0 0 0 0\n"), bc::MapError::BadValue);
  // Sizes, bounds and coordinates over 1e6 m: their corner boxes would not be finite (fuzz).
  EXPECT_EQ(parse_error("boundloc-landmarks 1\ntag 7 5e160 -1500.0 0.3 1e-3 1 8 0 0 0 1 0 0\n"),
            bc::MapError::BadValue);
  EXPECT_EQ(parse_error("boundloc-landmarks 1\ntag 1 0.1 2e6 0 0 0 0 1 1 0 0 0 0\n"), bc::MapError::BadValue);
  EXPECT_EQ(parse_error("boundloc-landmarks 1\ntag 1 0.1 0 0 0 0 0 1 1 0 0 2e6 0\n"), bc::MapError::BadValue);
  EXPECT_EQ(parse_error("boundloc-landmarks 1\ntag 587 0.1 0 0 0 0 0 1 1 0 0 0 0\n", &line),
            bc::MapError::UnknownTagId);
  EXPECT_EQ(line, 2u);
  EXPECT_EQ(parse_error("boundloc-landmarks 1\nfamily tag16h5\ntag 30 0.1 0 0 0 0 0 1 1 0 0 0 0\n"),
            bc::MapError::UnknownTagId);
  EXPECT_EQ(
      parse_error("boundloc-landmarks 1\ntag 3 0.1 0 0 0 0 0 1 1 0 0 0 0\ntag 3 0.1 0 0 0 0 0 1 1 0 0 0 0\n", &line),
      bc::MapError::DuplicateTagId);
  EXPECT_EQ(line, 3u);
  EXPECT_EQ(parse_error("boundloc-landmarks 1\ntag 3 0.1 0 0 0 0 0 1 1 0 0 0 0\nfamily tag36h11\n"),
            bc::MapError::BadRecord);
  std::string big = "boundloc-landmarks 1\n";
  for (std::size_t i = 0; i <= bc::kMaxTags; ++i) big += "tag " + std::to_string(i) + " 0.1 0 0 0 0 0 1 1 0 0 0 0\n";
  EXPECT_EQ(parse_error(big), bc::MapError::CapacityFull);
  // Binary garbage never crashes.
  std::string junk(4096, '\0');
  std::mt19937 rng(3);
  for (char& c : junk) c = static_cast<char>(rng());
  EXPECT_NE(parse_error("boundloc-landmarks 1\n" + junk), bc::MapError::Ok);
}

TEST(LandmarkMap, AddChecksRotation) {
  static bc::LandmarkMap map;
  bc::TagSurvey t;
  t.id = 1;
  t.size_m = 0.1;
  t.R_w_tag = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  EXPECT_EQ(map.add(t), bc::MapError::Ok);
  t.id = 2;
  t.R_w_tag = {{{1, 0, 0}, {0, 1, 0}, {0, 0, -1}}};  // reflection
  EXPECT_EQ(map.add(t), bc::MapError::BadValue);
  t.R_w_tag = {{{1.01, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  EXPECT_EQ(map.add(t), bc::MapError::BadValue);
}

// add() accepts a rotation orthonormal to 1e-9; the tag's orientation is then the rotation
// nearest to it, here the identity, and its corners lie on the unscaled tag.
TEST(LandmarkMap, NearOrthonormalRotationKeepsTheCorners) {
  bc::TagSurvey t;
  t.id = 3;
  t.size_m = 1.0;
  const double k = 1.0 + 4e-10;  // |row|^2 - 1 = 8e-10: accepted
  t.R_w_tag = {{{k, 0, 0}, {0, k, 0}, {0, 0, k}}};
  static bc::LandmarkMap map;
  ASSERT_EQ(map.add(t), bc::MapError::Ok);
  std::array<bc::LandmarkBox, bc::kLandmarksPerTag> lm;
  bc::tag_landmarks(t, lm);
  for (std::int32_t c = 0; c < bc::kLandmarksPerTag; ++c) {
    const Vec3 o = bc::tag_point_t(t.size_m, c);
    EXPECT_TRUE(lm[static_cast<std::size_t>(c)].p_w.contains(o)) << "corner " << c;
    EXPECT_LT(lm[static_cast<std::size_t>(c)].p_w[0].diam(), 1e-8);
  }
}

// Property: truth drawn inside the survey bounds (and on them) is inside every landmark box.
TEST(LandmarkMap, BoxesContainPerturbedTruth) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    bc::TagSurvey t;
    t.id = 5;
    t.size_m = 0.05 + 0.5 * (U(rng) + 1);
    t.p_w = {10 * U(rng), 10 * U(rng), 3 * U(rng)};
    Vec3 facing{U(rng), U(rng), U(rng)}, up{U(rng), U(rng), U(rng)};
    if (!bc::rotation_from_facing_up(facing, up, t.R_w_tag)) continue;
    t.pos_bound_m = trial % 5 == 0 ? 0.0 : 0.01 * (U(rng) + 1);
    t.rot_bound_rad = trial % 7 == 0 ? 0.0 : 0.05 * (U(rng) + 1);
    std::array<bc::LandmarkBox, bc::kLandmarksPerTag> lm;
    {
      boundloc::test::AllocGuard g;
      bc::tag_landmarks(t, lm);
      EXPECT_EQ(g.count(), 0u);
    }
    for (int rep = 0; rep < 8; ++rep) {
      const bool on_bound = rep < 2;
      Vec3 n{U(rng), U(rng), U(rng)};
      const double nn = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      for (double& c : n) c /= nn;
      const double th = on_bound ? t.rot_bound_rad : t.rot_bound_rad * 0.5 * (U(rng) + 1);
      const Mat3 Rtrue = matmul(axis_angle(n, th), t.R_w_tag);
      Vec3 ptrue{};
      for (std::size_t i = 0; i < 3; ++i)
        ptrue[i] = t.p_w[i] + (on_bound ? (rng() % 2 ? 1 : -1) * t.pos_bound_m : t.pos_bound_m * U(rng));
      for (std::int32_t k = 0; k < bc::kLandmarksPerTag; ++k) {
        const Vec3 o = mul(Rtrue, bc::tag_point_t(t.size_m, k));
        const Vec3 c{ptrue[0] + o[0], ptrue[1] + o[1], ptrue[2] + o[2]};
        EXPECT_TRUE(lm[static_cast<std::size_t>(k)].p_w.contains(c)) << "trial " << trial << " k " << k;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 50000);
}
