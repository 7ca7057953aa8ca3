// SPDX-License-Identifier: Apache-2.0
#include "boundloc/platform/camera/frame_source.hpp"

#include <dirent.h>
#include <sys/stat.h>
#include <time.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <vector>

#if BOUNDLOC_CAMERA_HAVE_IMGCODECS
#include <opencv2/imgcodecs.hpp>
#endif
#if BOUNDLOC_CAMERA_HAVE_VIDEOIO
#include <opencv2/videoio.hpp>
#endif

namespace boundloc::platform::camera {

bool have_imgcodecs() noexcept { return BOUNDLOC_CAMERA_HAVE_IMGCODECS != 0; }
bool have_videoio() noexcept { return BOUNDLOC_CAMERA_HAVE_VIDEOIO != 0; }

namespace {

#if BOUNDLOC_CAMERA_HAVE_VIDEOIO
std::uint64_t monotonic_us() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000u + static_cast<std::uint64_t>(ts.tv_nsec) / 1000u;
}
#endif

bool starts_with(const std::string& s, const char* p) { return s.rfind(p, 0) == 0; }

std::string lower_ext(const std::string& name) {
  const std::size_t dot = name.rfind('.');
  if (dot == std::string::npos) return "";
  std::string e = name.substr(dot + 1);
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

// `<t_us>.<ext>` or `<prefix>_<t_us>.<ext>`: the digits after the last '_' (or the whole stem).
bool timestamp_of(const std::string& name, std::uint64_t& t_us) {
  const std::size_t dot = name.rfind('.');
  if (dot == std::string::npos || dot == 0) return false;
  const std::string stem = name.substr(0, dot);
  const std::size_t us = stem.rfind('_');
  const std::string digits = us == std::string::npos ? stem : stem.substr(us + 1);
  if (digits.empty() || digits.size() > 19) return false;
  std::uint64_t v = 0;
  for (char c : digits) {
    if (c < '0' || c > '9') return false;
    v = v * 10u + static_cast<std::uint64_t>(c - '0');
  }
  t_us = v;
  return true;
}

bool is_dir(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

bool exists(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0;
}

class FolderSource final : public FrameSource {
 public:
  struct Item {
    std::uint64_t t_us;
    std::string name;
  };
  FolderSource(std::string dir, std::vector<Item> items) : dir_(std::move(dir)), items_(std::move(items)) {}

  FrameStatus read(Frame& out, std::string& error) override {
    if (next_ >= items_.size()) {
      error = "end of folder " + dir_;
      return FrameStatus::EndOfStream;
    }
    const Item& it = items_[next_];
    const std::uint64_t index = next_++;
    const std::string path = dir_ + "/" + it.name;
    cv::Mat img;
    const std::string ext = lower_ext(it.name);
    if (ext == "pgm" || ext == "ppm") {
      img = read_pnm(path, error);
      if (img.empty()) return FrameStatus::BadFrame;
    } else {
#if BOUNDLOC_CAMERA_HAVE_IMGCODECS
      if (!exists(path)) {
        error = "image '" + path + "': no such file";
        return FrameStatus::BadFrame;
      }
      try {
        img = cv::imread(path, cv::IMREAD_UNCHANGED);
      } catch (const cv::Exception&) {
        img.release();
      }
      if (img.empty()) {
        error = "image '" + path + "': cannot decode (corrupt or not an image)";
        return FrameStatus::BadFrame;
      }
      if (img.depth() != CV_8U || (img.channels() != 1 && img.channels() != 3)) {
        if (img.channels() == 4) {
          cv::Mat bgr;
          cv::extractChannel(img, bgr, 0);  // keep one channel: alpha must not leak into grey
          img = bgr;
        } else {
          error = "image '" + path + "': must be 8-bit grey or colour";
          return FrameStatus::BadFrame;
        }
      }
#else
      error = "image '" + path + "': this build has no PNG/JPEG decoder (OpenCV imgcodecs); use PGM frames";
      return FrameStatus::BadFrame;
#endif
    }
    out.image = img;
    out.t_sample_us = it.t_us;
    out.index = index;
    out.name = it.name;
    return FrameStatus::Ok;
  }
  std::string describe() const override { return "folder:" + dir_ + " (" + std::to_string(items_.size()) + " frames)"; }

 private:
  std::string dir_;
  std::vector<Item> items_;
  std::size_t next_ = 0;
};

std::unique_ptr<FrameSource> open_folder(const std::string& dir, std::string& error) {
  if (!exists(dir)) {
    error = "image folder '" + dir + "': no such directory";
    return nullptr;
  }
  if (!is_dir(dir)) {
    error = "image folder '" + dir + "': not a directory";
    return nullptr;
  }
  DIR* d = ::opendir(dir.c_str());
  if (!d) {
    error = "image folder '" + dir + "': " + std::strerror(errno);
    return nullptr;
  }
  std::vector<FolderSource::Item> items;
  std::size_t skipped = 0;
  while (dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    if (name == "." || name == "..") continue;
    const std::string ext = lower_ext(name);
    if (ext != "png" && ext != "jpg" && ext != "jpeg" && ext != "pgm" && ext != "ppm") continue;
    std::uint64_t t = 0;
    if (!timestamp_of(name, t)) {
      ++skipped;
      continue;
    }
    items.push_back({t, name});
  }
  ::closedir(d);
  if (items.empty()) {
    error = "image folder '" + dir + "': no images named <t_us>.png|jpg|pgm" +
            (skipped ? " (" + std::to_string(skipped) + " images without a timestamp in their name)" : "");
    return nullptr;
  }
  std::sort(items.begin(), items.end(),
            [](const auto& a, const auto& b) { return a.t_us != b.t_us ? a.t_us < b.t_us : a.name < b.name; });
  for (std::size_t i = 1; i < items.size(); ++i)
    if (items[i].t_us == items[i - 1].t_us) {
      error = "image folder '" + dir + "': two images with timestamp " + std::to_string(items[i].t_us) + " (" +
              items[i - 1].name + ", " + items[i].name + ")";
      return nullptr;
    }
  return std::make_unique<FolderSource>(dir, std::move(items));
}

#if BOUNDLOC_CAMERA_HAVE_VIDEOIO
class CaptureSource final : public FrameSource {
 public:
  CaptureSource(std::string what, std::string target, bool device, int index)
      : what_(std::move(what)), target_(std::move(target)), device_(device), dev_index_(index) {}

  bool open(std::string& error) {
    try {
      if (device_) {
        if (dev_index_ >= 0) cap_.open(dev_index_, cv::CAP_V4L2);
        else cap_.open(target_, cv::CAP_V4L2);
      } else {
        // Named backends only: CAP_ANY would also probe image-sequence and camera
        // backends (gphoto2, libusb) on a file that fails to open.
        for (int api : {cv::CAP_FFMPEG, cv::CAP_OPENCV_MJPEG}) {
          if (cap_.open(target_, api)) break;
        }
      }
    } catch (const cv::Exception& e) {
      error = what_ + ": " + e.msg;
      return false;
    }
    if (!cap_.isOpened()) {
      error = what_ + (device_ ? ": cannot open the V4L2 device (unplugged, busy or not a capture device)"
                               : ": cannot open the video file (corrupt or unsupported format)");
      return false;
    }
    return true;
  }

  FrameStatus read(Frame& out, std::string& error) override {
    if (!cap_.isOpened()) {
      std::string e;
      if (!device_ || !open(e)) {
        error = what_ + ": disconnected" + (e.empty() ? "" : " (" + e + ")");
        return device_ ? FrameStatus::Disconnected : FrameStatus::EndOfStream;
      }
    }
    bool ok = false;
    try {
      ok = cap_.read(frame_);
    } catch (const cv::Exception&) {
      ok = false;
    }
    const std::uint64_t t_grab = monotonic_us();
    if (!ok || frame_.empty()) {
      if (device_) {
        cap_.release();
        error = what_ + ": no frame (device unplugged or stopped)";
        return FrameStatus::Disconnected;
      }
      error = what_ + ": end of video";
      return FrameStatus::EndOfStream;
    }
    if (frame_.depth() != CV_8U || (frame_.channels() != 1 && frame_.channels() != 3)) {
      error = what_ + ": unsupported pixel format";
      ++index_;
      return FrameStatus::BadFrame;
    }
    out.image = frame_;
    out.index = index_++;
    out.name.clear();
    if (device_) {
      out.t_sample_us = t_grab;
    } else {
      const double ms = cap_.get(cv::CAP_PROP_POS_MSEC);
      out.t_sample_us = ms > 0 ? static_cast<std::uint64_t>(ms * 1000.0) : 0;
    }
    return FrameStatus::Ok;
  }
  std::string describe() const override { return what_; }

 private:
  std::string what_, target_;
  bool device_;
  int dev_index_;
  cv::VideoCapture cap_;
  cv::Mat frame_;
  std::uint64_t index_ = 0;
};
#endif

}  // namespace

cv::Mat read_pnm(const std::string& path, std::string& error) {
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    error = "image '" + path + "': " + (exists(path) ? "cannot open" : "no such file");
    return {};
  }
  auto token = [&](std::string& t) {
    t.clear();
    int c = f.get();
    while (c != EOF) {
      if (c == '#') {
        while (c != EOF && c != '\n') c = f.get();
      } else if (std::isspace(c)) {
        if (!t.empty()) return true;
      } else {
        t.push_back(static_cast<char>(c));
        if (t.size() > 12) return false;
      }
      c = f.get();
    }
    return !t.empty();
  };
  std::string magic, ws, hs, ms;
  if (!token(magic) || (magic != "P5" && magic != "P6") || !token(ws) || !token(hs) || !token(ms)) {
    error = "image '" + path + "': not a binary PGM/PPM (P5/P6) file";
    return {};
  }
  auto to_int = [](const std::string& s, int& v) {
    if (s.empty() || s.size() > 6) return false;
    v = 0;
    for (char c : s) {
      if (c < '0' || c > '9') return false;
      v = v * 10 + (c - '0');
    }
    return true;
  };
  int w = 0, h = 0, m = 0;
  if (!to_int(ws, w) || !to_int(hs, h) || !to_int(ms, m) || w <= 0 || h <= 0 || w > 32767 || h > 32767 || m != 255) {
    error = "image '" + path + "': bad PGM/PPM header (size 1..32767, maxval 255 only)";
    return {};
  }
  const int ch = magic == "P5" ? 1 : 3;
  cv::Mat img(h, w, ch == 1 ? CV_8UC1 : CV_8UC3);
  const std::size_t row = static_cast<std::size_t>(w) * static_cast<std::size_t>(ch);
  for (int y = 0; y < h; ++y) {
    f.read(reinterpret_cast<char*>(img.ptr<std::uint8_t>(y)), static_cast<std::streamsize>(row));
    if (static_cast<std::size_t>(f.gcount()) != row) {
      error = "image '" + path + "': truncated pixel data";
      return {};
    }
  }
  if (ch == 3) {  // PPM is RGB; OpenCV images are BGR
    for (int y = 0; y < h; ++y) {
      auto* p = img.ptr<cv::Vec3b>(y);
      for (int x = 0; x < w; ++x) std::swap(p[x][0], p[x][2]);
    }
  }
  return img;
}

namespace {
/// Splits a source specification into its kind (v4l2, video, folder) and target path.
void source_kind(const std::string& spec, std::string& kind, std::string& target) {
  kind.clear();
  target = spec;
  for (const char* k : {"v4l2:", "video:", "folder:"}) {
    if (starts_with(spec, k)) {
      kind = std::string(k, std::strlen(k) - 1);
      target = spec.substr(std::strlen(k));
    }
  }
  if (kind.empty() && !target.empty()) {
    if (is_dir(target)) kind = "folder";
    else if (starts_with(target, "/dev/")) kind = "v4l2";
    else kind = "video";
  }
}
}  // namespace

bool is_live_source(const std::string& spec) {
  std::string kind, target;
  source_kind(spec, kind, target);
  return kind == "v4l2";
}

std::unique_ptr<FrameSource> open_frame_source(const std::string& spec, std::string& error) {
  std::string kind, target;
  source_kind(spec, kind, target);
  if (target.empty()) {
    error = "camera source '" + spec + "': empty path";
    return nullptr;
  }
  if (kind == "folder") return open_folder(target, error);
#if BOUNDLOC_CAMERA_HAVE_VIDEOIO
  if (kind == "v4l2") {
    int index = -1;
    if (std::all_of(target.begin(), target.end(), [](char c) { return c >= '0' && c <= '9'; }) && target.size() < 4)
      index = std::stoi(target);
    else if (!exists(target)) {
      error = "camera 'v4l2:" + target + "': no such device (unplugged?)";
      return nullptr;
    }
    auto s = std::make_unique<CaptureSource>("v4l2:" + target, target, true, index);
    if (!s->open(error)) return nullptr;
    return s;
  }
  if (!exists(target)) {
    error = "video file '" + target + "': no such file";
    return nullptr;
  }
  if (is_dir(target)) {
    error = "video file '" + target + "': is a directory (use folder:)";
    return nullptr;
  }
  auto s = std::make_unique<CaptureSource>("video:" + target, target, false, -1);
  if (!s->open(error)) return nullptr;
  return s;
#else
  error = "camera source '" + spec + "': this build has no OpenCV videoio (V4L2 and video files); use folder:";
  return nullptr;
#endif
}

}  // namespace boundloc::platform::camera
