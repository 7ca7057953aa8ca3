// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: the calibration text reader (YAML, JSON, XML). The first byte
// is not part of the text (it picked the file format when OpenCV's reader was used;
// the corpus keeps that layout). No crash, no exception, bounded time; an accepted
// calibration is a usable camera model; a refusal names the source.
#include <string>
#include <string_view>

#include "boundloc/platform/camera/camera_files.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  boundloc::camera::CameraModel cam;
  std::string err;
  if (boundloc::platform::camera::parse_calibration(text, "fuzz-input", cam, err)) {
    FUZZ_CHECK(cam.fx > 0 && cam.fy > 0 && cam.width > 0 && cam.height > 0);
    // What is accepted is written and read back to the same model.
    boundloc::camera::CameraModel back;
    FUZZ_CHECK(boundloc::platform::camera::parse_calibration(boundloc::platform::camera::format_calibration(cam),
                                                             "fuzz-output", back, err));
    FUZZ_CHECK(back.fx == cam.fx && back.fy == cam.fy && back.cx == cam.cx && back.cy == cam.cy &&
               back.dist == cam.dist && back.width == cam.width && back.height == cam.height);
  } else {
    FUZZ_CHECK(err.find("fuzz-input") != std::string::npos);
  }
  return 0;
}
