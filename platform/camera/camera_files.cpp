// SPDX-License-Identifier: Apache-2.0
#include "boundloc/platform/camera/camera_files.hpp"

#include <cmath>
#include <exception>
#include <fstream>
#include <iterator>
#include <sstream>
#include <sys/stat.h>

#include <opencv2/core.hpp>
#include <opencv2/core/persistence.hpp>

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

bool read_matrix(const cv::FileNode& n, cv::Mat& m) {
  if (n.empty() || n.isNone()) return false;
  if (n.isSeq()) {  // plain list of numbers, as some tools write
    std::vector<double> v;
    for (const auto& e : n) {
      if (!e.isReal() && !e.isInt()) return false;
      v.push_back(static_cast<double>(e));
    }
    m = cv::Mat(v, true).reshape(1, 1);
    return true;
  }
  // An !!opencv-matrix map: a calibration matrix is small. OpenCV would allocate
  // rows x cols from a damaged file without asking, so the sizes are checked first.
  if (!n.isMap()) return false;
  const cv::FileNode rows = n["rows"], cols = n["cols"], data = n["data"];
  if (!rows.isInt() || !cols.isInt() || !data.isSeq()) return false;
  const int r = static_cast<int>(rows), c = static_cast<int>(cols);
  if (r < 1 || r > 16 || c < 1 || c > 16 || data.size() != static_cast<std::size_t>(r) * static_cast<std::size_t>(c))
    return false;
  n >> m;
  return !m.empty();
}

}  // namespace

bool load_calibration(const std::string& path, bc::CameraModel& out, std::string& error) {
  if (!is_regular_file(path, error, "calibration file")) return false;
  const std::string where = "calibration file '" + path + "': ";
  try {
    cv::FileStorage fs(path, cv::FileStorage::READ);
    if (!fs.isOpened()) {
      error = where + "not an OpenCV FileStorage file (YAML/XML/JSON)";
      return false;
    }
    cv::Mat K, D;
    if (!read_matrix(fs["camera_matrix"], K)) {
      error = where + "missing or malformed 'camera_matrix'";
      return false;
    }
    K.convertTo(K, CV_64F);
    if (K.total() != 9) {
      error = where + "'camera_matrix' must be 3x3";
      return false;
    }
    K = K.reshape(1, 3);
    if (!read_matrix(fs["distortion_coefficients"], D)) {
      error = where + "missing or malformed 'distortion_coefficients'";
      return false;
    }
    D.convertTo(D, CV_64F);
    const std::size_t nd = D.total();
    if (nd != 4 && nd != 5 && nd != 8 && nd != 12 && nd != 14) {
      error = where + "'distortion_coefficients' must have 4, 5, 8, 12 or 14 values (has " + std::to_string(nd) + ")";
      return false;
    }
    const double* d = D.ptr<double>(0);
    for (std::size_t i = 5; i < nd; ++i)
      if (d[i] != 0.0) {
        error = where + "rational, thin-prism and tilt distortion terms (coefficient " + std::to_string(i) +
                ") are not supported; only k1 k2 p1 p2 k3";
        return false;
      }
    const cv::FileNode w = fs["image_width"], h = fs["image_height"];
    if (!w.isInt() || !h.isInt() || static_cast<int>(w) <= 0 || static_cast<int>(h) <= 0) {
      error = where + "missing or non-positive 'image_width' / 'image_height'";
      return false;
    }
    const double skew = K.at<double>(0, 1);
    if (skew != 0.0 || K.at<double>(1, 0) != 0.0 || K.at<double>(2, 0) != 0.0 || K.at<double>(2, 1) != 0.0 ||
        K.at<double>(2, 2) != 1.0) {
      error = where + "'camera_matrix' must be [fx 0 cx; 0 fy cy; 0 0 1] (zero skew)";
      return false;
    }
    bc::CameraModel cam;
    cam.fx = K.at<double>(0, 0);
    cam.fy = K.at<double>(1, 1);
    cam.cx = K.at<double>(0, 2);
    cam.cy = K.at<double>(1, 2);
    for (std::size_t i = 0; i < 5; ++i) cam.dist[i] = i < nd ? d[i] : 0.0;
    cam.width = static_cast<std::uint32_t>(static_cast<int>(w));
    cam.height = static_cast<std::uint32_t>(static_cast<int>(h));
    const bc::CameraError e = cam.check_injective();
    if (e != bc::CameraError::Ok) {
      error = where + std::string(bc::camera_error_text(e));
      return false;
    }
    out = cam;
    return true;
  } catch (const cv::Exception& ex) {
    error = where + "does not parse (" + ex.msg + ")";
    return false;
  } catch (const std::exception& ex) {  // OpenCV's parsers also throw std::length_error and the like
    error = where + "does not parse (" + ex.what() + ")";
    return false;
  }
}

bool save_calibration(const std::string& path, const bc::CameraModel& cam, std::string& error) {
  try {
    cv::FileStorage fs(path, cv::FileStorage::WRITE);
    if (!fs.isOpened()) {
      error = "cannot write calibration file '" + path + "'";
      return false;
    }
    const cv::Mat K = (cv::Mat_<double>(3, 3) << cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1);
    const cv::Mat D = (cv::Mat_<double>(1, 5) << cam.dist[0], cam.dist[1], cam.dist[2], cam.dist[3], cam.dist[4]);
    fs << "image_width" << static_cast<int>(cam.width) << "image_height" << static_cast<int>(cam.height);
    fs << "camera_matrix" << K << "distortion_coefficients" << D;
    return true;
  } catch (const cv::Exception& ex) {
    error = "cannot write calibration file '" + path + "': " + ex.msg;
    return false;
  } catch (const std::exception& ex) {
    error = "cannot write calibration file '" + path + "': " + ex.what();
    return false;
  }
}

bool load_landmark_map(const std::string& path, bc::LandmarkMap& out, std::string& error) {
  if (!is_regular_file(path, error, "landmark map")) return false;
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    error = "landmark map '" + path + "': cannot open";
    return false;
  }
  constexpr std::size_t kMaxBytes = 1u << 20;
  std::string text;
  text.resize(kMaxBytes + 1);
  f.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(f.gcount()));
  if (text.size() > kMaxBytes) {
    error = "landmark map '" + path + "': larger than 1 MiB";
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
