// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// Contractors of the pose CSP (paper section IV): camera projection (full
/// forward-backward chain, and a bearing/elevation "polar" form), robot-to-base
/// and robot-to-robot ranges, and the per-robot model that precomputes what
/// does not depend on the box. Every contractor keeps all points of the box
/// that satisfy its constraint (it never removes a solution) and returns false
/// when it proved the box empty. All arithmetic on uncertain quantities goes
/// through the interval kernel or its fast operations (interval_fast.hpp), so rounding is
/// outward, with one exception proved in place: the polar form's yaw from the wedge's rays
/// (contractors.cpp, narrow_yaw_by_rays()) tests sides and bounds angles in plain double
/// against one error bound for the whole expression (2e-14 per metre of the box's extent,
/// from the 2^-47 of fast::cos_sin_of_sum() and three roundings), then takes
/// fast::atan_lower() of an outward-rounded quotient and adds it to the yaw rounded outward.
///
/// The camera model is X_c = Rc X_r + t with Rc as given, which validate() accepts
/// when it is orthonormal to 1e-6 only. Where a constraint needs X_r from X_c (the ray
/// and the camera centre of the polar form), it uses an interval enclosure of the exact
/// inverse of that double matrix, adj(Rc) / det(Rc) (enclose_inverse()), never Rc^T:
/// each cofactor, the determinant and the quotient are kernel operations on the exact
/// double entries, each rounded outward, so the enclosure holds the real inverse (a few
/// ulps wide) whatever the orthonormality defect.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "boundloc/box.hpp"
#include "boundloc/capacities.hpp"
#include "boundloc/interval.hpp"
#include "boundloc/problem.hpp"
#include "boundloc/result.hpp"
#include "boundloc/static_vector.hpp"

namespace boundloc {

/// One image point with everything that does not depend on the pose box.
struct ObservationModel {
  std::uint8_t landmark = 0;  ///< index in Problem::landmarks
  Box3 l_w;                   ///< landmark box in W
  Interval u_px;              ///< measured column, pixels
  Interval v_px;              ///< measured row, pixels
  Interval mu;                ///< normalised image coordinate (u - cx) / fx
  Interval nu;                ///< normalised image coordinate (v - cy) / fy
  /// Polar form: the bearing direction e = Ry(pitch) Rx(roll) Rc^-1 (mu, nu, 1) in the
  /// yaw-only frame, over the prior roll and pitch; alpha = atan2(e_y, e_x) is the
  /// bearing relative to yaw, gamma = e_z / |e_xy| the elevation slope.
  Interval alpha;
  Interval gamma;              ///< elevation slope e_z / |e_xy| (see alpha)
  bool has_bearing = false;    ///< false when |e_xy| may be 0 or alpha is wider than pi/2
  bool has_elevation = false;  ///< false when gamma is unbounded
  // libm's cos and sin of alpha's two ends (within rnd::kLibmUlps ulp of the exact values):
  // the wedge's edges are the yaw's ends turned by them (angle-sum formula), so no sine of
  // alpha is taken per box.
  double cos_alpha_lb = 1.0;  ///< cos(alpha.lb()) from libm (within rnd::kLibmUlps ulp)
  double sin_alpha_lb = 0.0;  ///< sin(alpha.lb()) from libm (within rnd::kLibmUlps ulp)
  double cos_alpha_ub = 1.0;  ///< cos(alpha.ub()) from libm (within rnd::kLibmUlps ulp)
  double sin_alpha_ub = 0.0;  ///< sin(alpha.ub()) from libm (within rnd::kLibmUlps ulp)
  Interval inv_gamma;         ///< enclosure of 1 / gamma (entire when gamma may be 0)
  /// Camera centre in the yaw-only frame, f = Ry Rx (-Rc^-1 t); zero when the camera is at the origin.
  std::array<Interval, 3> f{};
  bool camera_offset = false;  ///< true when f is not exactly zero
};

/// A range from this robot to another robot (by index in the Problem).
struct RangeLink {
  std::uint8_t other = 0;  ///< index of the other robot in Problem::robots
  Interval range_m;        ///< measured range, metres
  std::uint8_t range = 0;  ///< index of the range in Problem::inter_ranges
};

/// Measurements of one robot at most: its image points, its base range, its links.
inline constexpr std::size_t kMaxRobotMeasurements = kMaxObservationsPerRobot + 1 + (kMaxRobots - 1);

/// The constraints of one robot, precomputed by build_robot_model().
struct RobotModel {
  StaticVector<ObservationModel, kMaxObservationsPerRobot> obs;  ///< image points with a known landmark
  bool has_base = false;                                         ///< a range to the base station exists
  Interval range_base_m;                                         ///< that range, metres
  StaticVector<RangeLink, kMaxRobots - 1> links;                 ///< ranges to other robots
  /// Extrinsics as intervals: Rc (row-major) and t.
  std::array<Interval, 9> rc{};
  std::array<Interval, 3> tc{};      ///< t_cam_robot as intervals (see rc)
  std::array<Interval, 9> rc_inv{};  ///< enclosure of Rc^-1 (row-major), see enclose_inverse()
  /// Whether yaw enters any constraint (no image point: bisecting yaw removes nothing).
  [[nodiscard]] bool yaw_constrained() const noexcept { return !obs.empty(); }
  /// The robot's measurements, numbered image points first, then the base range, then the links.
  [[nodiscard]] std::size_t n_measurements() const noexcept { return obs.size() + (has_base ? 1u : 0u) + links.size(); }
};

/// The position part (x, y, z) of a pose box.
[[nodiscard]] inline Box3 position_of(const PoseBox& b) noexcept {
  return Box3(std::array<Interval, 3>{b[pose::kX], b[pose::kY], b[pose::kZ]});
}

/// Widths of x, y and yaw of a pose box in units of their epsilons: the measure of
/// progress of the propagation and of the solver's coupling passes.
struct NormalisedWidths {
  double w[3];  ///< x, y widths over epsilon_m, yaw width over epsilon_yaw_rad
  /// The widths of b (x, y in units of epsilon_m, yaw in units of epsilon_yaw_rad).
  [[nodiscard]] static NormalisedWidths of(const PoseBox& b, const SolverSettings& s) noexcept {
    return NormalisedWidths{
        {b[pose::kX].diam() / s.epsilon_m, b[pose::kY].diam() / s.epsilon_m, b[pose::kYaw].diam() / s.epsilon_yaw_rad}};
  }
  /// Largest relative shrink from these widths to after (0 when nothing shrank).
  [[nodiscard]] double shrink_to(const NormalisedWidths& after) const noexcept {
    double r = 0.0;
    for (int i = 0; i < 3; ++i)
      if (w[i] > 0.0) r = std::max(r, (w[i] - after.w[i]) / w[i]);
    return r;
  }
};

/// Encloses the exact inverse of the 3x3 matrix a (row-major) as adj(a) / det(a), outward
/// rounded. False (inv entire) when the determinant's enclosure contains 0 or a is not finite.
[[nodiscard]] bool enclose_inverse(const std::array<double, 9>& a, std::array<Interval, 9>& inv) noexcept;

/// Fills model for robot index r of a validated problem. Bounded: O(observations).
void build_robot_model(const Problem& problem, std::size_t r, RobotModel& model) noexcept;

/// Range d = |p - q| between the point (x, y, z) of a pose box and a box q,
/// contracting both (paper C_base, C_r1,r2). False when proved empty.
[[nodiscard]] bool ctc_range(Interval& x, Interval& y, Interval& z, Box3& q, const Interval& d) noexcept;

/// All constraints of one robot on its pose box b, propagated: the base range (base_p_w),
/// the ranges to teammates and the image points (polar, chain or both, per s.projection),
/// in rounds until no round shrinks x, y or yaw by s.stop_ratio of its width (at most
/// kMaxPropagationRounds). teammates[k] holds robot k's position for each link's other
/// end k; the teammates' boxes are not narrowed. Adds to stats.contractor_calls and
/// stats.propagation_rounds. False when b is proved empty (b is then set empty).
/// With q = s.max_outliers > 0 it is a q-relaxed contractor: it keeps every pose of b
/// that violates at most q of the robot's measurements. When C(n, q) of its n
/// measurements is at most 64, b becomes the hull of the union, over each set of q
/// measurements, of b propagated with all the others; otherwise each round contracts a
/// copy of b with each measurement alone (ctc_measurement()) and keeps, per component,
/// the hull of the points lying in all but q of the copies. False only when that proves
/// more than q measurements violated everywhere in b.
[[nodiscard]] bool ctc_robot(PoseBox& b, const RobotModel& m, const Box3& base_p_w, std::span<const Box3> teammates,
                             const SolverSettings& s, SolveStats& stats) noexcept;

/// Measurement i of m alone on b (numbered as in RobotModel::n_measurements()): the
/// image point (polar, chain or both, per s.projection), the base range or the link,
/// with teammates as in ctc_robot(). Adds to stats.contractor_calls. False when the
/// measurement is proved violated everywhere in b (b is then set empty).
[[nodiscard]] bool ctc_measurement(PoseBox& b, const RobotModel& m, std::size_t i, const Box3& base_p_w,
                                   std::span<const Box3> teammates, const SolverSettings& s,
                                   SolveStats& stats) noexcept;

/// Full chain world -> robot -> camera -> pixel for one image point, forward-backward
/// on x, y, z, roll, pitch, yaw of b and on the landmark box l (paper C_proj and
/// C_front, Z_c > 0). rc, tc are the extrinsics. False when proved empty.
[[nodiscard]] bool ctc_projection_chain(PoseBox& b, Box3& l, const ObservationModel& o,
                                        const std::array<Interval, 9>& rc, const std::array<Interval, 3>& tc) noexcept;

/// Polar form of the same constraint: the landmark seen from the camera centre lies in the
/// wedge of horizontal bearings yaw + alpha (front side only), and its height difference is
/// gamma times its horizontal distance. Contracts x, y, z, yaw and l. Keeps every
/// solution of ctc_projection_chain for roll and pitch inside the prior used by the model.
/// The yaw comes from the wedge's rays without atan2 when d is bounded (see the file comment).
/// narrow_landmark false leaves l as given (the solver discards its copy of l).
[[nodiscard]] bool ctc_projection_polar(PoseBox& b, Box3& l, const ObservationModel& o,
                                        bool narrow_landmark = true) noexcept;

/// atan2 of a box from the two corners that carry its extreme rays (the kernel's atan2
/// evaluates four); the kernel's atan2 where the box meets an axis in a way that needs it.
/// Result in [-pi, pi], widened like the kernel's elementary functions.
[[nodiscard]] Interval atan2_corners(const Interval& y, const Interval& x) noexcept;

/// Linear inequality a * p + c * q >= 0 on two intervals (a, c intervals of
/// coefficients); contracts p and q. False when proved empty.
[[nodiscard]] bool ctc_halfplane(const Interval& a, Interval& p, const Interval& c, Interval& q) noexcept;

}  // namespace boundloc
