// SPDX-License-Identifier: Apache-2.0
// Detection in regions of interest against the whole frame, on frames and domains dumped
// by bench_frame_to_domain (BOUNDLOC_ROI_DUMP=DIR, roi:1/threads:1): the same frames, the
// same carried domains, so that the ratio can be measured where the pipeline does not
// build (the ARM64 build has no imgcodecs and no benchmark library: run it under qemu).
//   boundloc-roi-timing DIR [REPEATS]
// DIR holds calibration.yaml, landmarks.txt, setup.txt (camera mount, detector settings,
// roi_full_frame_every) and per frame NNNN.pgm and its domain in domains.txt. Prints the
// mean CPU time per frame (this thread; AprilTag runs with one thread) of the whole-frame
// detector and of the regions (planning included), their ratio, and how many frames
// found the same tag ids. Reports only: nothing here asserts on time.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "boundloc/platform/camera/camera_files.hpp"
#include "boundloc/platform/camera/roi_detector.hpp"
#include "boundloc/platform/camera/tag_detector.hpp"

namespace pc = boundloc::platform::camera;
namespace bc = boundloc::camera;

namespace {

double cpu_ms() {
  timespec ts{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

// Binary PGM (P5, 8 bit), as tests/integration/node writes them.
bool read_pgm(const std::string& path, cv::Mat& out) {
  std::ifstream f(path, std::ios::binary);
  std::string magic;
  int w = 0, h = 0, maxv = 0;
  if (!(f >> magic >> w >> h >> maxv) || magic != "P5" || maxv != 255 || w <= 0 || h <= 0) return false;
  f.get();
  out.create(h, w, CV_8UC1);
  return static_cast<bool>(f.read(reinterpret_cast<char*>(out.data), static_cast<std::streamsize>(w) * h));
}

std::vector<std::uint32_t> ids(const std::vector<pc::TagDetection>& d) {
  std::vector<std::uint32_t> v;
  for (const pc::TagDetection& t : d) v.push_back(t.id);
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

int fail(const std::string& m) {
  std::fprintf(stderr, "boundloc-roi-timing: %s\n", m.c_str());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) return fail("usage: boundloc-roi-timing DIR [REPEATS]");
  const std::string dir = argv[1];
  const int repeats = argc == 3 ? std::atoi(argv[2]) : 1;
  if (repeats < 1 || repeats > 100) return fail("REPEATS must be 1..100");
  std::string err;
  bc::CameraModel cam;
  bc::LandmarkMap map;
  if (!pc::load_calibration(dir + "/calibration.yaml", cam, err) ||
      !pc::load_landmark_map(dir + "/landmarks.txt", map, err))
    return fail(err);
  std::ifstream setup(dir + "/setup.txt");
  boundloc::Camera mount;
  double pixel_bound = 0;
  int refine = 0, every = 0;
  for (double& r : mount.R_cam_robot) setup >> r;
  for (double& t : mount.t_cam_robot) setup >> t;
  if (!(setup >> pixel_bound >> refine >> every))
    return fail(dir + "/setup.txt: expected R (9), t (3), pixel_bound_px, refine_edges, roi_full_frame_every");
  pc::DetectorConfig dc;
  dc.family = map.family();
  dc.pixel_bound_px = pixel_bound;
  dc.refine_edges = refine != 0;
  auto det = pc::TagDetector::create(dc, err);
  if (!det) return fail(err);
  std::ifstream dom(dir + "/domains.txt");
  std::vector<std::vector<boundloc::PoseBox>> domains;
  for (std::string line; std::getline(dom, line);) {
    std::istringstream ls(line);
    std::size_t n = 0;
    if (!(ls >> n) || n > 4096) return fail("domains.txt: bad line");
    std::vector<boundloc::PoseBox> d(n);
    for (boundloc::PoseBox& b : d)
      for (std::size_t k = 0; k < 6; ++k) {
        double lo = 0, hi = 0;
        if (!(ls >> lo >> hi)) return fail("domains.txt: short line");
        b[k] = boundloc::Interval(lo, hi);
      }
    domains.push_back(d);
  }
  std::vector<cv::Mat> frames(domains.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "/%04zu.pgm", i);
    if (!read_pgm(dir + name, frames[i])) return fail(dir + name + ": not a P5 PGM");
  }
  if (frames.empty()) return fail(dir + "/domains.txt: no frames");
  pc::RoiConfig rc;
  rc.full_frame_every = every;
  double whole_ms = 0, roi_ms = 0, same = 0, region_frames = 0;
  std::vector<pc::TagDetection> a, b;
  for (int r = 0; r < repeats; ++r) {
    pc::RoiTagDetector roi(*det, cam, mount, map, rc);
    for (std::size_t i = 0; i < frames.size(); ++i) {
      double t0 = cpu_ms();
      if (!det->detect(frames[i], a, err)) return fail(err);
      whole_ms += cpu_ms() - t0;
      pc::RoiFrameStats st;
      t0 = cpu_ms();
      if (!roi.detect(frames[i], domains[i], b, st, err)) return fail(err);
      roi_ms += cpu_ms() - t0;
      // Only the map's tags count (an id outside the map is never predicted).
      std::vector<pc::TagDetection> am, bm;
      for (const pc::TagDetection& t : a)
        if (map.find(t.id) != nullptr) am.push_back(t);
      for (const pc::TagDetection& t : b)
        if (map.find(t.id) != nullptr) bm.push_back(t);
      same += ids(am) == ids(bm) ? 1 : 0;
      region_frames += st.mode == pc::RoiMode::Regions ? 1 : 0;
    }
  }
  const double n = static_cast<double>(frames.size()) * repeats;
  std::printf(
      "%zu frames x %d: whole frame %.3f ms, regions %.3f ms CPU per frame, ratio regions / whole %.3f; "
      "%.1f %% of frames in regions; same tags in %.1f %% of frames\n",
      frames.size(), repeats, whole_ms / n, roi_ms / n, roi_ms / whole_ms, 100.0 * region_frames / n, 100.0 * same / n);
  return 0;
}
