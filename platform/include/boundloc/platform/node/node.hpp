// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// The onboard node as an object: setup (scene, epoch assembler, frame pipeline from a
/// NodeConfig, boundloc/node/node.hpp) and the run loop over its serial ports as
/// hal::ByteStream, so that boundloc-node (POSIX serial ports), the flight replay
/// (recorded samples, no ports) and tests (in-memory streams) run the same code.
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "boundloc/camera/camera_model.hpp"
#include "boundloc/camera/landmark_map.hpp"
#include "boundloc/codec/coop.hpp"
#include "boundloc/codec/mavlink.hpp"
#include "boundloc/hal/byte_stream.hpp"
#include "boundloc/hal/clock.hpp"
#include "boundloc/node/frame_pipeline.hpp"
#include "boundloc/node/node.hpp"
#include "boundloc/pipeline/epoch_assembler.hpp"
#include "boundloc/problem.hpp"

namespace boundloc::node {

/// The node's serial links (not owned; used by the run loop's reader thread only).
struct NodePorts {
  hal::ByteStream& uwb;             ///< LinkTrack (nlink) ranges in
  hal::ByteStream& autopilot;       ///< MAVLink attitude/altitude in, VISION_POSITION_ESTIMATE out
  hal::ByteStream* coop = nullptr;  ///< cooperative messages both ways (null: none)
};

/// What Node::run() did.
struct NodeStats {
  long epochs = 0;                      ///< epochs run
  long guaranteed = 0;                  ///< epochs with a domain (neither infeasible nor an invalid problem)
  long empty = 0;                       ///< epochs proved empty (some bound violated) or invalid
  long frames = 0;                      ///< camera frames read
  long bad_frames = 0;                  ///< camera frames that could not be read
  std::uint64_t uwb_samples = 0;        ///< ranges decoded from the UWB port
  std::uint64_t autopilot_samples = 0;  ///< attitude and altitude samples decoded from the autopilot port
  std::uint64_t coop_messages = 0;      ///< teammates' messages (own echoes not counted)
  std::uint64_t coop_unsigned = 0;      ///< coop frames dropped: unsigned while a signature is required
  std::uint64_t coop_forged = 0;        ///< coop frames dropped: bad signature
  std::uint64_t coop_replayed = 0;      ///< coop frames dropped: timestamp not newer (replayed) or too old
  std::uint64_t mav_bad_signature = 0;  ///< autopilot frames dropped: bad signature, or unsigned when required
  std::uint64_t mav_replayed = 0;       ///< autopilot frames dropped by the signing timestamp rule
  long integrity_flags = 0;             ///< epochs whose own integrity flag was raised (or no domain)
  std::uint64_t rx_dropped = 0;         ///< received chunks dropped: the receive ring was full
  std::uint64_t tx_dropped = 0;         ///< frames not sent: the send ring was full
};

/// The placeholder camera of a node whose calibration does not load: an undistorted VGA
/// pinhole (500 px focal length) that only lets the scene validate.
camera::CameraModel fallback_camera() noexcept;

/// Loads cfg.calibration and cfg.landmarks. On a failure it says so on diag (may be null)
/// and returns false (run without the camera): cam is then fallback_camera(), map empty.
bool load_camera_files(const NodeConfig& cfg, camera::CameraModel& cam, camera::LandmarkMap& map, std::FILE* diag);

/// Replayed frames (camera_time = aligned): the stamp of the epoch without image due at
/// now_us in a gap of the recording, or none. A gap is a pending frame more than 1.5
/// periods after the last epoch's stamp; it is filled at last_us + period_us (at least half
/// a period before the frame), due once now_us reaches the stamp + transport_us. Decided on
/// the recording's times only: a node lagging behind its frames runs no extra epoch.
[[nodiscard]] constexpr std::optional<std::uint64_t> gap_epoch_us(std::uint64_t last_us, std::uint64_t pending_us,
                                                                  std::uint64_t period_us, std::uint64_t now_us,
                                                                  std::uint64_t transport_us) noexcept {
  if (period_us == 0 || pending_us <= last_us || 2 * (pending_us - last_us) <= 3 * period_us) return std::nullopt;
  const std::uint64_t t_us = last_us + period_us;
  if (now_us < t_us + transport_us) return std::nullopt;
  return t_us;
}

/// The onboard node: one robot's scene, epoch assembler and frame pipeline, and its loop.
class Node {
 public:
  /// Receive ring: chunks of at most kRxChunkBytes (one read).
  static constexpr std::size_t kRxChunkBytes = 1024;
  /// Receive ring: number of reads that may wait for the loop to decode them (then chunks are dropped, counted).
  static constexpr std::size_t kRxChunks = 1024;
  /// Send ring: one encoded frame (VISION_POSITION_ESTIMATE, ODOMETRY or cooperative message) per chunk.
  static constexpr std::size_t kTxChunkBytes =
      codec::kCoopMaxSignedFrame > codec::kMavMaxFrame ? codec::kCoopMaxSignedFrame : codec::kMavMaxFrame;
  /// Send ring: number of frames waiting for the reader thread (three per epoch).
  static constexpr std::size_t kTxChunks = 64;
  static constexpr std::uint32_t kReadTimeoutMs = 1;   ///< per port and reader pass
  static constexpr std::uint32_t kWriteTimeoutMs = 5;  ///< per frame sent
  /// Aligned camera time: a frame is processed once the serial bytes up to its time plus this are in.
  static constexpr std::uint64_t kAlignedTransportUs = 2000;
  static constexpr std::uint64_t kCameraRetryUs = 1'000'000;  ///< reopening a missing camera

  /// Copies cfg, cam and map; nothing is built before setup().
  Node(const NodeConfig& cfg, const camera::CameraModel& cam, const camera::LandmarkMap& map);
  ~Node();
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  /// Builds the scene, the epoch assembler and the frame pipeline (build_scene()); false
  /// with error when the configuration does not make a valid scene.
  bool setup(std::string& error);
  /// Creates the tag detector (after setup()); false with error on refused settings, and
  /// the camera stays off (epochs without images).
  bool enable_camera(std::string& error);
  /// True after a successful enable_camera().
  [[nodiscard]] bool camera_enabled() const noexcept { return camera_on_; }

  /// The one entry of samples into the assembler (after setup()).
  [[nodiscard]] pipeline::AssemblerSink& sink() noexcept { return *sink_; }
  /// The configuration it was built from.
  [[nodiscard]] const NodeConfig& config() const noexcept { return cfg_; }
  /// The Problem template (after setup()).
  [[nodiscard]] const Problem& scene() const noexcept { return *scene_; }
  /// The assembler's configuration (after setup()).
  [[nodiscard]] const pipeline::AssemblerConfig& assembler_config() const noexcept { return *acfg_; }
  /// The landmark map.
  [[nodiscard]] const camera::LandmarkMap& map() const noexcept { return *map_; }

  /// One epoch at t_us (FramePipeline::epoch): image may be null; deadline_us 0 = none.
  void epoch(std::uint64_t t_us, const cv::Mat* image, const hal::Clock& clock, std::uint64_t deadline_us,
             EpochReport& out);

  /// The epoch assembler (after setup()): its counters and teammates' clock offsets.
  [[nodiscard]] const pipeline::EpochAssembler& assembler() const noexcept { return *assembler_; }
  /// This robot's cooperative message at t_us (EpochAssembler::own_message), as run() sends it.
  [[nodiscard]] codec::CoopMessage own_message(std::uint64_t t_us, std::uint16_t seq) noexcept;
  /// The onboard loop (after setup()): a reader thread moves the ports' bytes into a fixed
  /// ring (receive times within kReadTimeoutMs while the loop detects and solves) and
  /// sends the queued frames; the loop decodes the ring, and per camera frame (or per
  /// frame period without a camera) runs an epoch, writes its JSON line to log (with this
  /// robot's protection levels and integrity flag), sends VISION_POSITION_ESTIMATE and
  /// ODOMETRY (covariance and quality from integrity.hpp) to the autopilot and this robot's
  /// message on the coop link, signed when the configuration has keys.
  /// Messages go to diag (may be null). Returns when stop is non-zero or after
  /// max_epochs epochs (< 0: no limit), once the queued frames are sent.
  NodeStats run(NodePorts ports, const hal::Clock& clock, std::FILE* log, std::FILE* diag,
                const volatile std::sig_atomic_t& stop, long max_epochs = -1);

 private:
  NodeConfig cfg_;
  std::unique_ptr<camera::CameraModel> cam_;
  std::unique_ptr<camera::LandmarkMap> map_;
  std::unique_ptr<Problem> scene_;
  std::unique_ptr<pipeline::AssemblerConfig> acfg_;
  std::unique_ptr<pipeline::EpochAssembler> assembler_;
  std::unique_ptr<pipeline::AssemblerSink> sink_;
  std::unique_ptr<FramePipeline> pipe_;
  bool camera_on_ = false;
};

}  // namespace boundloc::node
