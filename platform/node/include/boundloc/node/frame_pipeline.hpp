// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// One camera frame to one epoch: AprilTag detection (boundloc::camera), image-point
/// intervals fed to the epoch assembler at the frame time, assembly, solve with a
/// deadline, domain and point estimate. Used by boundloc-node and the flight replay.
#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "boundloc/camera/camera_model.hpp"
#include "boundloc/camera/landmark_map.hpp"
#include "boundloc/hal/clock.hpp"
#include "boundloc/integrity.hpp"
#include "boundloc/pipeline/epoch_assembler.hpp"
#include "boundloc/platform/camera/landmark_observer.hpp"
#include "boundloc/platform/camera/roi_detector.hpp"
#include "boundloc/platform/camera/tag_detector.hpp"
#include "boundloc/problem.hpp"
#include "boundloc/result.hpp"
#include "boundloc/solver.hpp"
#include "boundloc/tracker.hpp"

namespace boundloc::node {

/// What one epoch produced.
struct EpochReport {
  std::uint64_t t_us = 0;
  bool have_image = false;  ///< a frame was processed (else: other sensors only)
  std::string image_error;  ///< why the frame gave no points (bad frame, bad image)
  platform::camera::ObserveStats observe{};
  platform::camera::RoiFrameStats roi{};  ///< how the frame was searched (regions or whole)
  std::size_t image_points = 0;
  pipeline::AssembleStatus assemble = pipeline::AssembleStatus::Ok;
  SolveStatus status = SolveStatus::Running;
  bool tracking = false;              ///< solved by the tracker (AssemblerConfig::track)
  TrackPath path = TrackPath::Alone;  ///< the tracker's path (when tracking)
  double detect_ms = 0.0, solve_ms = 0.0;
  /// CPU time of the calling thread in detection + observation (AprilTag's own worker
  /// threads, nthreads > 1, are not counted), ms.
  double detect_cpu_ms = 0.0;
  const Result* result = nullptr;    ///< valid until the next epoch
  const Problem* problem = nullptr;  ///< the assembled problem
  /// The assembler's bound on each teammate's clock offset (teammate - own, µs) at t_us.
  struct TeammateClock {
    std::int32_t id = 0;
    bool known = false;
    std::int64_t lo_us = 0, hi_us = 0;
  };
  std::array<TeammateClock, kMaxRobots> clocks{};
  std::size_t n_clocks = 0;
};

class FramePipeline {
 public:
  /// The assembler (fed with the other sensors by the caller) and scene must outlive it.
  FramePipeline(pipeline::EpochAssembler& assembler, const camera::CameraModel& cam, const camera::LandmarkMap& map);
  /// Creates the detector; false with error on refused settings. With roi.enabled, a
  /// frame is searched only in the regions where the last epoch's domain of this robot,
  /// carried over the time since by the assembler's motion bounds, puts the tags
  /// (platform/camera/roi_detector.hpp, with its whole-frame fallbacks).
  /// `nthreads`: AprilTag's worker threads (DetectorConfig::nthreads, 1..8).
  bool init(double pixel_bound_px, bool refine_edges, std::string& error,
            const platform::camera::RoiConfig& roi = platform::camera::RoiConfig{}, int nthreads = 1);

  /// Processes one epoch at t_us: if `image` is non-null, detects and feeds its image
  /// points (frame time t_us), then assembles and solves with `deadline_us` on `clock`.
  /// With AssemblerConfig::track the epoch is solved by a Tracker (ViolationPolicy::Recover,
  /// tracker.hpp) with the configuration's motion bounds for every robot of the team.
  /// With an image the epoch is the frame's exposure, in [t_us - camera_latency_us, t_us]
  /// of the assembler's configuration; without one it is exactly t_us.
  void epoch(std::uint64_t t_us, const cv::Mat* image, const hal::Clock& clock, std::uint64_t deadline_us,
             EpochReport& out);
  /// The domain that drove the last frame's regions (this robot's last domain carried to
  /// the frame and met with its prior); empty: none. Valid until the next epoch.
  [[nodiscard]] std::span<const PoseBox> carried_domain() const noexcept { return carried_; }

 private:
  /// Boxes of the domain that drives a frame's regions (the subpaving merged down to it).
  static constexpr std::size_t kRoiMaxBoxes = 16;
  void keep_domain(std::uint64_t t_us);
  void carry_domain(std::uint64_t t_us);
  /// Gives the assembler this robot's domain of the epoch for its cooperative messages.
  void share_domain(std::uint64_t t_us, std::uint64_t slack_us) noexcept;

  pipeline::EpochAssembler& asm_;
  const camera::CameraModel& cam_;
  const camera::LandmarkMap& map_;
  std::unique_ptr<platform::camera::TagDetector> det_;
  std::unique_ptr<platform::camera::LandmarkObserver> obs_;
  std::vector<camera::ImagePoint> pts_;
  platform::camera::RoiConfig roi_cfg_;
  std::unique_ptr<platform::camera::RoiTagDetector> roi_;  // made at the first domain (needs the mount)
  std::vector<PoseBox> domain_, carried_;                  // this robot's last domain, and carried to a frame
  std::uint64_t domain_t_us_ = 0;
  std::vector<XyYawBox> roi_boxes_ = std::vector<XyYawBox>(kMaxSubpavingBoxes);  // keep_domain()'s scratch
  std::unique_ptr<Problem> problem_;
  std::unique_ptr<SolverWorkspace<kMaxRobots>> ws_;
  std::unique_ptr<Result> result_;
  std::unique_ptr<Tracker> tracker_;  // Recover policy; allocated once
  std::array<MotionBounds, kMaxRobots> motion_{};
  std::size_t n_motion_ = 0;
  Solver solver_;
};

/// The point estimate published for robot index i of r's result (the refinement when valid,
/// else the hull's centre; zeros without a result).
Pose published_estimate(const EpochReport& r, std::size_t i) noexcept;
/// This robot's (index 0) integrity at epoch r against limits (integrity.hpp): empty and
/// flagged without a domain; est is set to the published estimate.
Integrity own_integrity(const EpochReport& r, const AlertLimits& limits, Pose& est) noexcept;

/// One epoch as a JSON line (no trailing newline): time, status, per robot hull
/// (x y z roll pitch yaw intervals), number of subpaving boxes, centre and
/// refined point, timing. With limits, this robot's "integrity": hpl_m, vpl_m and
/// yaw_bound_rad (printed rounded up; null when there is no domain), flag and quality.
/// With a problem, its "inputs": robots with a base range ("base"), inter-robot range
/// pairs ("inter"), and per robot with image points [id, landmark ids...] ("points").
std::string epoch_json(const EpochReport& r, std::int32_t self_id, const AlertLimits* limits = nullptr);

}  // namespace boundloc::node
