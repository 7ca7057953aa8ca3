// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// One localisation epoch as a fixed-capacity value: camera, landmarks, base
/// station, robots with prior boxes and measurements, ranges, solver settings.
/// Units: metres, radians, pixels.
///
/// Frames (the conventions of the problem-file format and of the paper, section II):
/// - World W: right-handed, z up. The codecs that talk to an autopilot take W as
///   x North, y West, z Up (NWU): a PX4/ArduPilot local NED position (n, e, d) is
///   (x, y, z) = (n, -e, -d) in W, and a NED attitude (roll, pitch, yaw) is
///   (roll, -pitch, -yaw) here.
/// - Robot (body) R: x forward, y left, z up (FLU), origin at the UWB antenna / centre
///   of gravity. PX4's body frame FRD is (x, -y, -z) of R.
/// - Pose: x, y, z of R's origin in W and roll, pitch, yaw with the rotation
///   R->W = Rz(yaw) * Ry(pitch) * Rx(roll). Yaw is periodic (an interval may cross
///   +-pi); roll and pitch stay within (-pi/2, pi/2).
/// - Camera C: optical axis z forward, x right, y down (computer-vision convention).
///   A point X_r in R is X_c = R_cam_robot * X_r + t_cam_robot in C; the pinhole is
///   u = fx * X_c / Z_c + cx, v = fy * Y_c / Z_c + cy with Z_c > 0, on undistorted
///   pixels. t_cam_robot is the robot origin seen from the camera, in C; from the
///   camera's position in R (the lever arm) it is -R_cam_robot * lever_arm: use
///   Camera::mount().
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <type_traits>

#include "boundloc/box.hpp"
#include "boundloc/capacities.hpp"
#include "boundloc/interval.hpp"
#include "boundloc/interval_angle.hpp"
#include "boundloc/static_vector.hpp"

namespace boundloc {

/// Index of a pose component in a PoseBox (paper eq. 3 variables of one robot).
namespace pose {
inline constexpr std::size_t kX = 0;      ///< x in W, metres
inline constexpr std::size_t kY = 1;      ///< y in W, metres
inline constexpr std::size_t kZ = 2;      ///< z in W (up), metres
inline constexpr std::size_t kRoll = 3;   ///< roll, radians (Rx)
inline constexpr std::size_t kPitch = 4;  ///< pitch, radians (Ry)
inline constexpr std::size_t kYaw = 5;    ///< yaw, radians (Rz)
}  // namespace pose

/// x, y, z (m) and roll, pitch, yaw (rad) of one robot in W, indexed by pose::k*.
/// The yaw interval is an arc of the circle: it may lie anywhere on the real line and
/// cross +-pi (interval_angle.hpp); compare poses with contains_pose(), not Box::contains().
using PoseBox = Box<6>;
/// A point pose, same indices as PoseBox.
using Pose = std::array<double, 6>;

/// True when p lies in b, its yaw modulo 2 pi (contains_yaw()), the other components as they are.
[[nodiscard]] inline bool contains_pose(const PoseBox& b, const Pose& p) noexcept {
  for (std::size_t k = 0; k < pose::kYaw; ++k)
    if (!b[k].contains(p[k])) return false;
  return contains_yaw(b[pose::kYaw], p[pose::kYaw]);
}
/// A box of R^3 (a surveyed position in W, metres).
using Box3 = Box<3>;

/// Pinhole camera, undistorted image points, extrinsics camera-from-robot.
struct Camera {
  double fx = 550.0;          ///< focal length in pixels along u
  double fy = 550.0;          ///< focal length in pixels along v
  double cx = 320.0;          ///< principal point u, pixels
  double cy = 240.0;          ///< principal point v, pixels
  std::int32_t width = 640;   ///< image width, pixels (informative)
  std::int32_t height = 480;  ///< image height, pixels (informative)
  /// R_cam_robot, row-major: X_c = R_cam_robot * X_r + t_cam_robot. Default: forward-looking.
  std::array<double, 9> R_cam_robot{0, -1, 0, 0, 0, -1, 1, 0, 0};
  /// t_cam_robot in C, metres (the robot origin in camera coordinates).
  std::array<double, 3> t_cam_robot{0, 0, 0};

  /// Sets the extrinsics from the camera's orientation and its position in R: the
  /// optical centre at lever_arm_r_m (metres, robot frame: x forward, y left, z up),
  /// so t_cam_robot = -R_cam_robot * lever_arm_r_m.
  constexpr void mount(const std::array<double, 9>& r_cam_robot, const std::array<double, 3>& lever_arm_r_m) noexcept {
    R_cam_robot = r_cam_robot;
    for (std::size_t i = 0; i < 3; ++i) {
      t_cam_robot[i] = -(r_cam_robot[3 * i] * lever_arm_r_m[0] + r_cam_robot[3 * i + 1] * lever_arm_r_m[1] +
                         r_cam_robot[3 * i + 2] * lever_arm_r_m[2]);
    }
  }
};

/// A surveyed landmark: identifier and a box for its position in W.
struct Landmark {
  std::int32_t id = 0;  ///< identifier named by image points
  Box3 p_w;             ///< surveyed position in W, metres
};

/// One image point: which landmark, and the bounded-error pixel coordinates.
struct ImagePoint {
  std::int32_t landmark_id = 0;  ///< id of the landmark seen
  Interval u_px;                 ///< undistorted column, pixels (bounded error)
  Interval v_px;                 ///< undistorted row, pixels (bounded error)
};

/// One robot of the epoch: prior box and its own measurements.
struct RobotInput {
  std::int32_t id = 0;  ///< identifier named by inter-robot ranges
  /// Prior on all six components (z, roll, pitch from altimeter and IMU; x, y, yaw wide).
  /// Its yaw may be stated anywhere on the real line (see PoseBox); the solver works on the
  /// same arc shifted by whole turns (canonical_yaw()).
  PoseBox prior;
  StaticVector<ImagePoint, kMaxObservationsPerRobot> image_points;  ///< image points in use
  /// Range to the base station antenna, metres; meaningful when has_range_to_base.
  bool has_range_to_base = false;
  Interval range_to_base_m;  ///< range to the base station antenna, metres

  /// Appends an image point; false (nothing changed) when full.
  [[nodiscard]] bool add_image_point(std::int32_t landmark_id, Interval u_px, Interval v_px) noexcept {
    return image_points.push_back(ImagePoint{landmark_id, u_px, v_px});
  }
  /// Sets the range to the base station.
  void set_range_to_base(Interval range_m) noexcept {
    has_range_to_base = true;
    range_to_base_m = range_m;
  }
  /// A plain number is not a measurement: say its bound, with
  /// Interval::measurement(value, bound) or Interval(lo, hi).
  template <class T>
  requires std::is_arithmetic_v<T>
  void set_range_to_base(T) = delete;
  /// A plain number is not a measurement (see set_range_to_base).
  template <class U, class V>
  requires(std::is_arithmetic_v<U> || std::is_arithmetic_v<V>) bool add_image_point(std::int32_t, U, V) = delete;
};

/// Range between the antennas of robots with ids a and b, metres.
struct InterRange {
  std::int32_t a = 0;  ///< id of one robot
  std::int32_t b = 0;  ///< id of the other robot
  Interval range_m;    ///< measured range, metres
};

/// How the solver explores the robots' joint pose space.
enum class SearchMode : std::uint8_t {
  /// Each robot its own 3-D SIVIA over (x, y, yaw); robots coupled by contracting
  /// with inter-robot ranges against the others' current enclosures, to a fixpoint.
  Decoupled,
  /// The paper's joint SIVIA over the product of all robots' boxes (reference mode).
  Joint,
};

/// Which projection contractor is applied per box.
enum class ProjectionContractor : std::uint8_t {
  Polar,  ///< bearing/elevation form (fast, default)
  Chain,  ///< full forward-backward chain world -> robot -> camera -> pixel (paper's HC4)
  Both,   ///< polar then chain
};

/// Solver settings of formats/problem-v1.md `solver`, plus tuning knobs.
struct SolverSettings {
  /// SIVIA precision on x, y, metres: a box narrower than this is not bisected further.
  double epsilon_m = 0.03;
  /// SIVIA precision on yaw, radians (the file default: epsilon read as radians).
  double epsilon_yaw_rad = 0.03;
  /// Relative precision (library setting; not in formats/problem-v1.md): a box is also not
  /// bisected when its x, y widths are below epsilon_rel times the larger of the x, y widths
  /// of the robot's current enclosure (its yaw width below epsilon_rel times the enclosure's).
  /// Stops paving a wide domain (a ring around the base when no landmark is in view) finer
  /// than any user reads it. In [0, 1); 0: epsilon_m and epsilon_yaw_rad alone. Decoupled
  /// search only. The default leaves bench_solver's four scenarios' hulls as they were (issue 15).
  double epsilon_rel = 0.01;
  /// Maximum boxes processed (0 = no limit).
  std::uint64_t max_boxes = 0;
  /// Wall-time budget in microseconds of the injected clock (0 = none).
  std::uint64_t deadline_us = 0;
  SearchMode mode = SearchMode::Decoupled;                        ///< decoupled (default) or joint reference
  ProjectionContractor projection = ProjectionContractor::Polar;  ///< contractor applied per box
  /// Propagation stops when a round shrinks no bisected width by more than this fraction.
  double stop_ratio = 0.1;
  /// Run the chain contractor on each accepted box (tightens roll, pitch, z in the hull;
  /// measured: +35 % time, no gain on x, y, yaw, so off by default).
  bool polish_accepted = false;
  /// Compute the Levenberg-Marquardt refinement in the result.
  bool refine = true;
  /// q of formats/problem-v1.md `solver.max_outliers`: the domain encloses every team pose
  /// violating at most q measurements (image points, base ranges, inter-robot ranges);
  /// priors, landmark and base boxes are never relaxed. 0: every measurement holds.
  std::uint32_t max_outliers = 0;
};

/// What is wrong with a Problem (validate()).
enum class ProblemError : std::uint8_t {
  Ok,
  BadCamera,             ///< fx, fy not finite and > 0, or cx, cy, t_cam_robot not finite
  NonRotationExtrinsic,  ///< R_cam_robot not orthonormal with determinant +1 (tolerance 1e-6)
  BadInterval,           ///< an interval is empty (reversed or NaN) or not finite
  UnboundedPrior,        ///< a prior component is empty or not finite
  DuplicateLandmark,     ///< two landmarks share an id
  DuplicateRobot,        ///< two robots share an id
  UnknownLandmark,       ///< an image point names a landmark id that is not in the problem
  UnknownRobot,          ///< an inter-robot range names a robot id that is not in the problem
  SelfRange,             ///< an inter-robot range from a robot to itself
  DuplicateRange,        ///< two inter-robot ranges for the same pair
  TooMany,               ///< a count exceeds its capacity
  NoRobot,               ///< the problem has no robot
  BadSettings,           ///< epsilon not finite and > 0, or stop_ratio or epsilon_rel outside [0, 1)
};

/// Which field an error is about.
enum class ProblemField : std::uint8_t {
  None,
  Camera,
  CameraRotation,
  BaseStation,
  LandmarkPosition,
  LandmarkCount,
  RobotPrior,
  RobotCount,
  ImagePoint,
  ImagePointCount,
  RangeToBase,
  InterRange,
  InterRangeCount,
  Solver,
};

/// Outcome of validate(): the error, the field, and which items (when the error has one).
struct ProblemCheck {
  ProblemError error = ProblemError::Ok;    ///< what is wrong (Ok when valid)
  ProblemField field = ProblemField::None;  ///< which field
  std::optional<std::size_t> index;         ///< landmark, robot or inter-range index in the arrays
  std::optional<std::size_t> sub_index;     ///< image point index inside the robot, or pose component
  /// True when the problem is valid.
  [[nodiscard]] bool ok() const noexcept { return error == ProblemError::Ok; }
};

/// Short English name of an error ("unknown landmark id").
[[nodiscard]] const char* to_string(ProblemError e) noexcept;
/// Short name of a field ("robots[].image_points").
[[nodiscard]] const char* to_string(ProblemField f) noexcept;
/// Writes "what at where" with both indices, e.g. "unknown landmark id at
/// robots[1].image_points[3]" or "prior component empty or not finite at
/// robots[0].prior.yaw", NUL-terminated and truncated to out.size() - 1 characters.
/// Returns the characters written (without the NUL); no heap.
std::size_t describe(const ProblemCheck& check, std::span<char> out) noexcept;

/// One localisation epoch (paper eq. 3). A plain value: fill it, validate(), solve.
struct Problem {
  /// The defaults below, set by the library (not constexpr): a static Problem is then
  /// zero-filled storage (.bss) set at start-up, not an image of the defaults in .data.
  Problem() noexcept;

  Camera camera;  ///< the camera, the same for every robot
  /// Base station position in W (a box; degenerate when exactly known).
  Box3 base_p_w{std::array<Interval, 3>{Interval(0.0), Interval(0.0), Interval(0.0)}};
  StaticVector<Landmark, kMaxLandmarks> landmarks;         ///< landmarks in use
  StaticVector<RobotInput, kMaxRobots> robots;             ///< robots in use
  StaticVector<InterRange, kMaxInterRanges> inter_ranges;  ///< inter-robot ranges in use
  SolverSettings solver;                                   ///< precision, budgets, modes

  /// Appends a landmark; false when full.
  [[nodiscard]] bool add_landmark(std::int32_t id, const Box3& p_w) noexcept;
  /// Appends a robot with its prior and returns its index; nullopt when full.
  [[nodiscard]] std::optional<std::size_t> add_robot(std::int32_t id, const PoseBox& prior) noexcept;
  /// Appends an inter-robot range; false when full.
  [[nodiscard]] bool add_inter_range(std::int32_t a, std::int32_t b, Interval range_m) noexcept;
  /// A plain number is not a measurement (see RobotInput::set_range_to_base).
  template <class T>
  requires std::is_arithmetic_v<T>
  bool add_inter_range(std::int32_t, std::int32_t, T) = delete;

  /// Index of the landmark with this id; nullopt when none has it.
  [[nodiscard]] std::optional<std::size_t> find_landmark(std::int32_t id) const noexcept;
  /// Index of the robot with this id; nullopt when none has it.
  [[nodiscard]] std::optional<std::size_t> find_robot(std::int32_t id) const noexcept;

  /// Checks everything the solver relies on; the first problem found is returned.
  /// Bounded work: O(landmarks^2 + robots * observations * landmarks + ranges^2).
  [[nodiscard]] ProblemCheck validate() const noexcept;
};

/// Rotation R->W of the paper's convention, Rz(yaw) * Ry(pitch) * Rx(roll), row-major.
[[nodiscard]] std::array<double, 9> rotation_w_r(double roll, double pitch, double yaw) noexcept;

/// Exact (double) projection of a world point for a pose; false when Z_c <= 0.
[[nodiscard]] bool project_point(const Camera& cam, const Pose& pose, const std::array<double, 3>& p_w, double& u_px,
                                 double& v_px) noexcept;

}  // namespace boundloc
