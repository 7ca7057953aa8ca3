// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: the calibration reader (OpenCV FileStorage YAML, XML or JSON; the
// first byte picks the file name's extension). No crash, no exception; an accepted
// calibration is a usable camera model; a refusal names the file.
#include <cstdio>
#include <string>
#include <unistd.h>

#include "boundloc/platform/camera/camera_files.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* kExt[] = {".yaml", ".xml", ".json"};
  const std::string path = "/tmp/boundloc_fuzz_calibration_" + std::to_string(::getpid()) + kExt[data[0] % 3];
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return 0;
  std::fwrite(data + 1, 1, size - 1, f);
  std::fclose(f);
  boundloc::camera::CameraModel cam;
  std::string err;
  if (boundloc::platform::camera::load_calibration(path, cam, err)) {
    FUZZ_CHECK(cam.fx > 0 && cam.fy > 0 && cam.width > 0 && cam.height > 0);
  } else {
    FUZZ_CHECK(err.find(path) != std::string::npos);
  }
  std::remove(path.c_str());
  return 0;
}
