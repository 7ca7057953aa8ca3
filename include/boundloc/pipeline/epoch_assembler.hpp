// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// Epoch assembly: collects the latest samples per robot (own sensors through the
/// codecs, teammates through their cooperative messages), aligns them to the epoch
/// time, drops stale ones, and fills one solver Problem per epoch.
///
/// Every measurement becomes an interval that contains the true value *at the epoch
/// time* when the configured bounds hold: value ± (wire rounding + sensor bound +
/// drift), where drift = max rate × the largest possible |t_epoch − t_capture|
/// (the capture happened in [t_rx − max_latency, t_rx]); for roll and yaw the max rate
/// is the Euler rate that the body-rate bound allows (see max_angular_rate_rps).
/// Bounds are rounded outward.
/// Image points are widened by image_rate_px_per_s × their age (image_rate.hpp derives
/// that rate); without a rate they are used only at their own frame time.
///
/// Time windows. Every stored sample has a capture window [t − slack, t]: own attitude,
/// altitude and ranges [t_rx − max_latency_us, t_rx]; own image points
/// [t_frame − camera_latency_us, t_frame] (a live camera stamps a frame when it is
/// grabbed, after the exposure). The epoch itself may be uncertain too: assemble()'s
/// epoch_slack_us says the true epoch instant lies in [t_epoch − slack, t_epoch]. A
/// sample's worst age is the largest |e − c| over e in the epoch window and c in its
/// capture window. The one exception: the own image points of the frame stamped t_epoch,
/// when the epoch window is that frame's exposure window (epoch_slack_us ==
/// camera_latency_us), were taken at the true epoch instant: age 0.
///
/// Teammates. The cooperative wire format (codec/coop.hpp, version 2) carries one time
/// per sample, dt = the earliest possible capture minus the sender's t_epoch, on the
/// sender's clock. The receiver rebuilds the window on the sender's clock from the
/// team-wide bounds of its own configuration: [T + dt, T + dt + max_latency_us] for
/// attitude, altitude and ranges, [T + dt, T + dt + camera_latency_us] for image points
/// (this assumes that every robot of the team runs with the same max_latency_us and
/// camera_latency_us: a robot whose bound is larger makes the windows too short). Robots never share a clock: the window is then mapped onto this
/// robot's clock through the guaranteed interval of that teammate's clock offset
/// (clock_offset.hpp), kept per teammate from the two-way transfers that the messages
/// carry (each message echoes the last one heard from every teammate, with its receive
/// time) and widened by clock_drift_ppm over time. Until a transfer with a teammate has
/// been made, its samples are not used (counters().clock_unknown).
///
/// Shared domains (share_domain). Each robot sends its own latest domain (set_own_domain(),
/// the tracker's result for itself) in own_message(), holding its true pose at one instant of
/// a stated window on its clock. The receiver keeps each teammate's latest one, maps the
/// window onto its own clock through the offset interval (so the clock's uncertainty and any
/// transport latency only lengthen the window), and at each epoch dilates it by the motion
/// bounds over the worst age between that window and the epoch window: x, y by
/// track_max_speed_h_mps, z by track_max_speed_v_mps, yaw by track_max_yaw_rate_dps (and by
/// the Euler-rate bound of max_angular_rate_rps when tighter), roll and pitch by the Euler
/// rates as for attitude samples. Whenever the teammate's domain held its pose and it moved
/// within those bounds, the dilated set holds its pose at the epoch, whatever the latency:
/// it is intersected into the teammate's prior (the hull, then the hull of the dilated
/// boxes), and so bounds the other end of every range to that teammate. An intersection of
/// sets that each hold the truth is idempotent: a domain that was itself narrowed by this
/// robot's earlier messages adds no false confidence (unlike fusing covariances, nothing is
/// counted twice); the guarantee of an epoch then rests also on the teammate's domain. A
/// dilated domain that misses the prior is not used (counters().domain_conflicts); older than
/// domain_max_age_us it is not used either (counters().domain_stale).
/// No heap; work per call is bounded by the capacities.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>

#include "boundloc/capacities.hpp"
#include "boundloc/codec/coop.hpp"
#include "boundloc/hal/samples.hpp"
#include "boundloc/pipeline/clock_offset.hpp"
#include "boundloc/problem.hpp"
#include "boundloc/result.hpp"
#include "boundloc/static_vector.hpp"

namespace boundloc::pipeline {

/// Error bounds and identity of one robot's sensors.
struct RobotSensorConfig {
  std::int32_t robot_id = 0;   ///< robot id used in the Problem and in cooperative messages
  std::uint32_t uwb_node = 0;  ///< its UWB module's node id
  /// Prior box (x, y, yaw usually wide; z, roll, pitch are intersected with measurements).
  PoseBox prior;
  double attitude_bound_rad = 0.02;                                ///< |roll, pitch error| of the autopilot estimate
  bool use_yaw = false;                                            ///< intersect the prior yaw with the autopilot yaw
  double yaw_bound_rad = 0.2;                                      ///< |yaw error| of the autopilot estimate, rad
  hal::AltitudeKind altitude_kind = hal::AltitudeKind::RangeDown;  ///< which altitude samples are used
  double altitude_bound_m = 0.05;                                  ///< altimeter error bound
  /// Height of the altimeter above the robot origin along the robot's z axis, m (sensor
  /// below the origin: < 0). It is rotated with the tilt: z of R = altitude -
  /// offset cos(roll) cos(pitch), over the attitude interval at the sample's capture
  /// (over all tilts in (-90, 90) deg before the first attitude sample).
  double altitude_offset_m = 0.0;
  double range_bound_m = 0.10;  ///< UWB range error bound
};

/// Team, timing and rate bounds of an EpochAssembler.
struct AssemblerConfig {
  StaticVector<RobotSensorConfig, kMaxRobots> robots;  ///< the team's robots
  std::size_t self_index = 0;                          ///< which robot this assembler runs on
  std::uint32_t base_node = 0;                         ///< UWB node id of the base station
  std::uint64_t max_age_us = 200'000;                  ///< samples older (or newer) than this are dropped
  /// Transport latency bound (capture before arrival) of attitude, altitude and ranges;
  /// team-wide: also the window of teammates' samples of those kinds (see the file comment).
  std::uint64_t max_latency_us = 5'000;
  /// Camera latency bound: the exposure of an own frame stamped t lies in [t − camera_latency_us,
  /// t] (0: the stamp is the exposure time, e.g. replayed frames). Team-wide like
  /// max_latency_us: also the window of teammates' image points.
  std::uint64_t camera_latency_us = 0;
  double max_speed_mps = 2.0;           ///< horizontal + vertical speed bound of any robot
  double max_vertical_speed_mps = 1.0;  ///< vertical speed bound (widens altitude), m/s
  /// Bound W on the norm of the body angular velocity |(p, q, r)|, rad/s (the same W bounds
  /// the camera's rotation in image_rate_bound()). Attitude samples are moved over their age
  /// a by the Euler rates it allows: pitch by W a, roll and yaw by W a / cos(pitch) with the
  /// pitch interval widened by W a (|roll'|, |yaw'| <= W / cos pitch, both reached); roll
  /// and yaw are not narrowed when that pitch interval may reach +-90 deg.
  double max_angular_rate_rps = 1.0;
  double image_bound_px = 0.0;  ///< extra widening of image intervals (the camera path sizes them)
  /// Bound on |du/dt| and |dv/dt| of the undistorted pixel coordinates of any landmark in
  /// view of any robot's camera whose points this assembler uses (own and teammates'),
  /// pixels per second, valid over max_age_us (see image_rate_bound()). An image point of
  /// worst age a > 0 is widened by rate × a; with 0 (or any value that is not a finite
  /// positive number) it is used only at its own frame time (age 0), else dropped.
  double image_rate_px_per_s = 0.0;
  /// Bound on the drift between this robot's clock and any teammate's, ppm: a teammate's
  /// clock runs at (1 ± 1e-6 clock_drift_ppm) times this one's. Widens each clock offset
  /// interval by that rate times the time since its transfer (clock_offset.hpp).
  double clock_drift_ppm = 100.0;
  /// Tracking (boundloc/tracker.hpp): each epoch solved inside the previous domains
  /// carried with the bounds below (ViolationPolicy::Recover); false: every epoch alone.
  /// Read by the epoch's solver stage (the node's FramePipeline), not by the assembler.
  bool track = true;
  double track_max_speed_h_mps = 2.0;    ///< bound on every robot's horizontal speed norm, m/s
  double track_max_speed_v_mps = 1.0;    ///< bound on every robot's |dz/dt|, m/s
  double track_max_yaw_rate_dps = 60.0;  ///< bound on every robot's |d yaw/dt|, degrees/s
  /// Shared domains (file comment): own_message() carries the own domain, and teammates'
  /// domains narrow their priors; false: neither.
  bool share_domain = true;
  /// A teammate's shared domain older (or newer) than this at an epoch is not used, µs.
  std::uint64_t domain_max_age_us = 1'000'000;
};

/// Counters of what the assembler dropped (part of the interface).
struct AssemblerCounters {
  std::uint32_t stale = 0;             ///< samples older than max_age at an epoch
  std::uint32_t unknown_node = 0;      ///< UWB ranges to an unconfigured node
  std::uint32_t other_node = 0;        ///< UWB ranges measured by a node other than the own robot's
  std::uint32_t unknown_robot = 0;     ///< cooperative messages from an unconfigured robot
  std::uint32_t unknown_landmark = 0;  ///< image points of landmarks not in the scene
  std::uint32_t full = 0;              ///< items dropped because a capacity was reached
  std::uint32_t inconsistent = 0;      ///< epochs where a measurement contradicted the prior
  std::uint32_t epochs = 0;            ///< calls of assemble()
  /// Image points not used (by assemble() or own_message()) because they were away from
  /// their frame time while image_rate_px_per_s gave no bound.
  std::uint32_t image_aged = 0;
  /// Teammates' samples not used because their time could not be put on this robot's
  /// clock: no clock transfer with that teammate yet (or a window before the clock's origin).
  std::uint32_t clock_unknown = 0;
  std::uint32_t clock_transfers = 0;   ///< two-way transfers taken into a teammate's clock offset
  std::uint32_t clock_rejected = 0;    ///< transfers with impossible stamps, ignored
  std::uint32_t clock_resets = 0;      ///< transfers that contradicted the kept offset and replaced it
  std::uint32_t domains_used = 0;      ///< teammates' priors narrowed by their shared domain (per epoch and teammate)
  std::uint32_t domain_stale = 0;      ///< shared domains not used: older than domain_max_age_us at an epoch
  std::uint32_t domain_conflicts = 0;  ///< shared domains not used: the dilated domain misses the prior
  std::uint32_t domain_refused = 0;    ///< shared domains not kept: empty or not finite, or a status without enclosure
};

/// Outcome of EpochAssembler::assemble().
enum class AssembleStatus : std::uint8_t {
  Ok,            ///< problem filled
  Inconsistent,  ///< a measurement interval does not meet the prior: some bound is violated
};

/// Not polymorphic on purpose (the core has no RTTI; host code built with UBSan's vptr
/// check needs the typeinfo of polymorphic classes): feed it directly, or through
/// AssemblerSink where a hal::SampleSink / codec::CoopSink is needed.
class EpochAssembler {
 public:
  /// `scene` gives camera, base station, landmarks and solver settings (its robots are ignored).
  EpochAssembler(const AssemblerConfig& cfg, const Problem& scene) noexcept;

  /// Keeps the own attitude sample s as the latest (also for the rangefinder projection).
  void on_attitude(const hal::AttitudeSample& s) noexcept;
  /// Keeps the own altitude sample s as the latest (if of the configured kind).
  void on_altitude(const hal::AltitudeSample& s) noexcept;
  /// Keeps the UWB range s as the latest base or teammate range; ranges measured by another
  /// node than the own robot's (s.from_node != uwb_node) or to an unknown node are counted, dropped.
  void on_range(const hal::RangeSample& s) noexcept;
  /// Adds the own image point s, exposed in [s.t_sample_us − camera_latency_us, s.t_sample_us]
  /// (a newer frame time replaces older points; unknown landmarks are dropped).
  void on_image_point(const hal::ImagePointSample& s) noexcept;
  /// Takes teammate m, whose last byte had arrived by t_rx_us (own clock): keeps its seq,
  /// t_send_us and t_rx_us for the echo in own_message(), adds the clock transfer of its
  /// echo of this robot's message (if any), then takes its measurements as the latest.
  /// Each sample's capture window is rebuilt from its dt and the team-wide max_latency_us /
  /// camera_latency_us and mapped onto this clock (see the file comment); without a known
  /// clock offset the samples are dropped and counted. Unknown robots are dropped.
  void on_coop(const codec::CoopMessage& m, std::uint64_t t_rx_us) noexcept;

  /// Fills out for the epoch whose true instant lies in [t_epoch_us − epoch_slack_us,
  /// t_epoch_us] (host clock) from the current samples: every interval contains the true
  /// value at that instant, whichever it is. For a camera frame stamped t after its exposure,
  /// call assemble(t, out, camera_latency_us): the frame's own image points are then at age 0
  /// (the epoch is their exposure) and every other sample is aged against the whole window.
  /// With epoch_slack_us = 0 the epoch is exactly t_epoch_us.
  [[nodiscard]] AssembleStatus assemble(std::uint64_t t_epoch_us, Problem& out,
                                        std::uint64_t epoch_slack_us = 0) noexcept;
  /// The prior that assemble(t_epoch_us, out, epoch_slack_us) would give the own robot
  /// `robot_id` (the configured prior met with its latest attitude and altitude, aged
  /// against the epoch window), without assembling and without counting anything.
  /// nullopt: not the own robot, or a measurement contradicts the prior (assemble() would
  /// report Inconsistent). Bounded work, no heap.
  [[nodiscard]] std::optional<PoseBox> prior_of(std::int32_t robot_id, std::uint64_t t_epoch_us,
                                                std::uint64_t epoch_slack_us = 0) const noexcept;
  /// This robot's own measurements at t_epoch_us (an exact instant), as intervals, for
  /// broadcasting. Each interval is the one at its capture time and dt is the earliest
  /// possible capture (window start) minus t_epoch_us; the receiver rebuilds the window
  /// and widens for age. Image points are subject to the same age rule as in assemble().
  /// It echoes the last message heard from each teammate. t_send_us is set to t_epoch_us;
  /// a caller that sends later may set it again just before encoding (no later than the
  /// frame leaves: a later stamp gives a tighter offset).
  [[nodiscard]] codec::CoopMessage own_message(std::uint64_t t_epoch_us, std::uint16_t seq) noexcept;
  /// Keeps r, this robot's domain from a solve with status `status`, holding its true pose at
  /// one instant in [t_us − slack_us, t_us] (own clock), for own_message() (with
  /// share_domain): its hull and its boxes (yaw in one representation), neighbours merged
  /// into their hulls down to codec::kCoopMaxDomainBoxes (merge_boxes(), none dropped). An
  /// empty hull or a status without enclosure (Infeasible, InvalidProblem) clears it: nothing
  /// is sent. Bounded work: O(n log n) in n = r.boxes.size().
  void set_own_domain(const RobotResult& r, SolveStatus status, std::uint64_t t_us, std::uint64_t slack_us) noexcept;
  /// Forgets the own domain (own_message() sends none until the next set_own_domain()).
  void clear_own_domain() noexcept { own_domain_.valid = false; }
  /// Echoes of own messages sent before t_us (own clock) are rejected from now on: a node
  /// sets its start time, so that echoes of a previous run (or of a clock before a reboot)
  /// are never taken as transfers. Replays of recorded messages need not call it.
  void set_clock_start(std::uint64_t t_us) noexcept { clock_start_us_ = t_us; }
  /// The clock offset interval kept for the robot at index i of the configuration.
  [[nodiscard]] const ClockOffset& clock_offset(std::size_t i) const noexcept { return clock_[i < kMaxRobots ? i : 0]; }
  /// What was dropped so far.
  [[nodiscard]] const AssemblerCounters& counters() const noexcept { return counters_; }
  /// The configuration it runs with.
  [[nodiscard]] const AssemblerConfig& config() const noexcept { return cfg_; }

 private:
  struct Timed {
    bool valid = false;
    std::uint64_t t_us = 0;      ///< latest possible capture time (host clock)
    std::uint64_t slack_us = 0;  ///< capture in [t_us - slack_us, t_us]
  };
  struct Att : Timed {
    Interval roll, pitch, yaw;
  };
  struct Alt : Timed {
    Interval z;
  };
  struct Rng : Timed {
    Interval r;
  };
  struct Img : Timed {
    std::int32_t landmark;
    Interval u, v;
  };
  struct Shared : Timed {
    SolveStatus status = SolveStatus::Complete;
    PoseBox hull;
    StaticVector<XyYawBox, codec::kCoopMaxDomainBoxes> boxes;
  };
  struct RobotState {
    Shared domain;  ///< a teammate's latest shared domain (the own entry is unused)
    Att att;
    Alt alt;
    Rng base;
    std::array<Rng, kMaxRobots> peer{};
    StaticVector<Img, kMaxObservationsPerRobot> img;
    std::uint64_t img_frame_us = 0;
  };
  [[nodiscard]] std::optional<std::size_t> robot_of_node(std::uint32_t node) const noexcept;
  [[nodiscard]] std::optional<std::size_t> robot_of_id(std::int32_t id) const noexcept;
  /// The epoch window [t_epoch_us - slack_us, t_epoch_us].
  struct Epoch {
    std::uint64_t t_us = 0;      ///< latest possible epoch instant (host clock)
    std::uint64_t slack_us = 0;  ///< the instant lies in [t_us - slack_us, t_us]
  };
  /// Worst |e - c| over e in the epoch window and c in the sample's capture window, µs.
  [[nodiscard]] static std::uint64_t worst_age_us(const Timed& s, Epoch e) noexcept;
  /// Narrows prior by teammate i's shared domain dilated to epoch e (the file comment).
  void apply_shared(std::size_t i, Epoch e, PoseBox& prior) noexcept;
  /// Worst |e - c| of a sample (e in the epoch window, c in its capture window), or false if stale.
  [[nodiscard]] bool age(const Timed& s, Epoch e, double& age_s) noexcept;
  /// age() without counting: a stale sample adds one to `stale`.
  [[nodiscard]] bool fresh(const Timed& s, Epoch e, double& age_s, std::uint64_t& worst_us,
                           std::uint32_t& stale) const noexcept;
  /// Robot i's configured prior met with its own attitude and altitude at epoch e; false
  /// when a measurement contradicts it. Stale samples add to `stale`.
  [[nodiscard]] bool own_sensor_prior(std::size_t i, Epoch e, PoseBox& prior, std::uint32_t& stale) const noexcept;
  /// age() plus the worst age in whole microseconds.
  [[nodiscard]] bool age(const Timed& s, Epoch e, double& age_s, std::uint64_t& worst_us) noexcept;
  /// Image point im at epoch e, widened for its age (none when same_instant: taken at the
  /// true epoch instant); false if not usable (stale or aged, counted).
  [[nodiscard]] bool image_at(const Img& im, Epoch e, bool same_instant, Interval& u, Interval& v) noexcept;
  void add_image(RobotState& st, std::int32_t landmark, const Interval& u, const Interval& v, std::uint64_t t_us,
                 std::uint64_t slack_us) noexcept;

  AssemblerConfig cfg_;
  Problem scene_;
  std::array<RobotState, kMaxRobots> state_{};
  /// The last message heard from a teammate, echoed in own_message().
  struct Heard {
    bool valid = false;
    std::uint16_t seq = 0;
    std::uint64_t t_send_us = 0;  ///< its sender's clock
    std::uint64_t t_rx_us = 0;    ///< own clock
  };
  std::array<ClockOffset, kMaxRobots> clock_{};  ///< per robot index; the own entry is unused
  std::array<Heard, kMaxRobots> heard_{};
  std::uint64_t clock_start_us_ = 0;                          ///< echoed send times before it are rejected
  Shared own_domain_;                                         ///< set_own_domain(), for own_message()
  std::array<XyYawBox, kMaxSubpavingBoxes> merge_scratch_{};  ///< set_own_domain()'s boxes being merged
  hal::AttitudeSample last_att_{};                            ///< raw own attitude for the rangefinder projection
  bool has_last_att_ = false;
  AssemblerCounters counters_;
};

/// Adapts an EpochAssembler to the sink interfaces of the codecs (header-only).
class AssemblerSink final : public hal::SampleSink, public codec::CoopSink {
 public:
  /// Forwards to a (not owned; must outlive this sink).
  explicit AssemblerSink(EpochAssembler& a) noexcept : a_(a) {}
  /// Forwards to EpochAssembler::on_attitude.
  void on_attitude(const hal::AttitudeSample& s) noexcept override { a_.on_attitude(s); }
  /// Forwards to EpochAssembler::on_altitude.
  void on_altitude(const hal::AltitudeSample& s) noexcept override { a_.on_altitude(s); }
  /// Forwards to EpochAssembler::on_range.
  void on_range(const hal::RangeSample& s) noexcept override { a_.on_range(s); }
  /// Forwards to EpochAssembler::on_image_point.
  void on_image_point(const hal::ImagePointSample& s) noexcept override { a_.on_image_point(s); }
  /// Forwards to EpochAssembler::on_coop.
  void on_coop(const codec::CoopMessage& m, std::uint64_t t_rx_us) noexcept override { a_.on_coop(m, t_rx_us); }

 private:
  EpochAssembler& a_;
};

}  // namespace boundloc::pipeline
