// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// Camera frame sources: a V4L2 device, a video file, or a folder of timestamped images.

#include <cstdint>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

namespace boundloc::platform::camera {

/// One frame and its capture time.
struct Frame {
  cv::Mat image;                  ///< CV_8UC1 grey or CV_8UC3 BGR; owned by the source until the next read
  std::uint64_t t_sample_us = 0;  ///< capture time, microseconds (see each source for the clock)
  std::uint64_t index = 0;        ///< 0-based frame number in this source
  std::string name;               ///< file name, or empty
};

/// Result of FrameSource::read().
enum class FrameStatus {
  Ok,            ///< a frame was read
  EndOfStream,   ///< no more frames (file or folder exhausted)
  BadFrame,      ///< this frame was missing or corrupt; the next read goes on with the next one
  Disconnected,  ///< the device stopped delivering; each later read tries to reopen it
};

/// A source of frames. read() never throws and never blocks longer than one frame period (devices).
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  /// Reads the next frame; on anything but Ok, `error` says why.
  virtual FrameStatus read(Frame& out, std::string& error) = 0;
  /// What this source reads ("v4l2:/dev/video0", "folder:/data/run1 (412 frames)").
  [[nodiscard]] virtual std::string describe() const = 0;
};

/// Opens a source from a specification:
///  - `v4l2:/dev/videoN` or `v4l2:N`: a V4L2 device (needs OpenCV videoio);
///    t_sample_us is CLOCK_MONOTONIC when read() got the frame, after its exposure by an
///    unknown time (OpenCV does not give the driver's V4L2_BUF_FLAG_TSTAMP_SRC_* flags
///    saying whether its buffer time is the start of exposure or the end of the frame,
///    and frames may wait in the driver's queue): a live source, see is_live_source().
///  - `video:PATH`: a video file (needs OpenCV videoio); t_sample_us from the
///    container's timestamps (CAP_PROP_POS_MSEC).
///  - `folder:PATH`: images named `<t_us>.<ext>` or `<anything>_<t_us>.<ext>`
///    (ext png, jpg, jpeg, pgm, ppm; png/jpg need OpenCV imgcodecs, pgm/ppm are
///    read without it), in increasing time order; t_sample_us is the name's number.
///  - a plain path: a folder if it is a directory, a V4L2 device under /dev/, else a video file.
/// nullptr with `error` set if the source cannot be opened (missing, unreadable, empty, unsupported).
std::unique_ptr<FrameSource> open_frame_source(const std::string& spec, std::string& error);

/// True when spec names a live V4L2 device (by the rules of open_frame_source(), without
/// opening it): its frame times come after the exposure, so a user must state a bound on
/// the delay (boundloc-node's camera_latency_ms).
[[nodiscard]] bool is_live_source(const std::string& spec);

/// Reads a binary PGM (P5) or PPM (P6) image with maxval 255, without imgcodecs.
/// Empty Mat with `error` set if the file is missing, truncated or malformed.
cv::Mat read_pnm(const std::string& path, std::string& error);

/// True when this build can decode PNG/JPEG (OpenCV imgcodecs).
[[nodiscard]] bool have_imgcodecs() noexcept;
/// True when this build can open V4L2 devices and video files (OpenCV videoio).
[[nodiscard]] bool have_videoio() noexcept;

}  // namespace boundloc::platform::camera
