// SPDX-License-Identifier: Apache-2.0
#include "boundloc/platform/camera/camera_files.hpp"

#include <cmath>
#include <exception>
#include <fstream>
#include <iterator>
#include <sstream>
#include <sys/stat.h>

namespace boundloc::platform::camera {

namespace bc = boundloc::camera;

namespace {

bool is_regular_file(const std::string& path, std::string& error, const char* what) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    error = std::string(what) + " '" + path + "': no such file";
    return false;
  }
  if (!S_ISREG(st.st_mode)) {
    error = std::string(what) + " '" + path + "': not a regular file";
    return false;
  }
  return true;
}

// The whole file when it has at most max_bytes.
bool read_bounded(const std::string& path, std::size_t max_bytes, std::string& text) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return false;
  text.resize(max_bytes + 1);
  f.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(f.gcount()));
  return text.size() <= max_bytes;
}

}  // namespace

bool load_calibration(const std::string& path, bc::CameraModel& out, std::string& error) {
  if (!is_regular_file(path, error, "calibration file")) return false;
  std::string text;
  if (!read_bounded(path, kMaxCalibrationBytes, text)) {
    error = "calibration file '" + path + "': cannot read, or larger than 64 KiB";
    return false;
  }
  return parse_calibration(text, path, out, error);
}

bool save_calibration(const std::string& path, const bc::CameraModel& cam, std::string& error) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << format_calibration(cam);
  f.close();
  if (!f) {
    error = "cannot write calibration file '" + path + "'";
    return false;
  }
  return true;
}

bool load_landmark_map(const std::string& path, bc::LandmarkMap& out, std::string& error) {
  if (!is_regular_file(path, error, "landmark map")) return false;
  constexpr std::size_t kMaxBytes = 1u << 20;
  std::string text;
  if (!read_bounded(path, kMaxBytes, text)) {
    error = "landmark map '" + path + "': cannot read, or larger than 1 MiB";
    return false;
  }
  bc::MapParseError pe;
  if (!bc::parse_landmark_map(text, out, pe)) {
    std::ostringstream m;
    m << "landmark map '" << path << "'";
    if (pe.line) m << " line " << pe.line;
    m << ": " << bc::map_error_text(pe.error);
    error = m.str();
    return false;
  }
  return true;
}

}  // namespace boundloc::platform::camera
