// SPDX-License-Identifier: Apache-2.0
// The camera path on committed frames (tests/data/camera/frames_*): folder source ->
// calibration and landmark files -> detection -> bounded image points, against the stored truth.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "boundloc/platform/camera/camera_files.hpp"
#include "boundloc/platform/camera/frame_source.hpp"
#include "boundloc/platform/camera/landmark_observer.hpp"

namespace bc = boundloc::camera;
namespace pc = boundloc::platform::camera;

namespace {

struct Truth {
  double dist[4][2];
  double und[5][2];
  double view_angle_rad;
};

void check_folder(const std::string& name, const std::string& calibration, bool refine) {
  const std::string dir = std::string(BOUNDLOC_TEST_DATA_DIR "/camera/") + name;
  std::map<std::pair<std::uint64_t, std::uint32_t>, Truth> truth;
  std::ifstream tf(dir + "/truth.txt");
  ASSERT_TRUE(tf) << dir;
  std::string line;
  while (std::getline(tf, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    std::uint64_t t = 0;
    std::uint32_t id = 0;
    int in_view = 0;
    Truth tr{};
    s >> t >> id >> in_view;
    for (auto& c : tr.dist) s >> c[0] >> c[1];
    for (auto& c : tr.und) s >> c[0] >> c[1];
    s >> tr.view_angle_rad;
    ASSERT_TRUE(s) << line;
    truth[{t, id}] = tr;
  }
  ASSERT_GT(truth.size(), 3u);
  std::string err;
  bc::CameraModel cam;
  ASSERT_TRUE(pc::load_calibration(std::string(BOUNDLOC_TEST_DATA_DIR "/camera/") + calibration, cam, err)) << err;
  static bc::LandmarkMap map;
  ASSERT_TRUE(pc::load_landmark_map(BOUNDLOC_TEST_DATA_DIR "/camera/miluv_landmarks.txt", map, err)) << err;
  pc::DetectorConfig cfg;
  cfg.refine_edges = refine;
  cfg.pixel_bound_px = refine ? cfg.kMinBoundRefinePx : cfg.kMinBoundNoRefinePx;
  auto det = pc::TagDetector::create(cfg, err);
  ASSERT_TRUE(det) << err;
  pc::LandmarkObserver obs(*det, cam, map);
  auto src = pc::open_frame_source("folder:" + dir, err);
  ASSERT_TRUE(src) << err;
  pc::Frame f;
  int frames = 0, must = 0, found = 0, points = 0;
  while (src->read(f, err) == pc::FrameStatus::Ok) {
    ++frames;
    std::vector<bc::ImagePoint> pts;
    std::vector<pc::TagDetection> dets;
    pc::ObserveStats st;
    ASSERT_TRUE(obs.observe(f.image, {}, pts, st, err, &dets)) << err;
    EXPECT_EQ(st.unknown_id, 0u);
    // Every tag in view, large enough and away from the edges is found.
    for (const auto& [key, tr] : truth) {
      if (key.first != f.t_sample_us) continue;
      double side = 1e9, edge = 1e9;
      for (int k = 0; k < 4; ++k) {
        side = std::min(side,
                        std::hypot(tr.dist[k][0] - tr.dist[(k + 1) % 4][0], tr.dist[k][1] - tr.dist[(k + 1) % 4][1]));
        edge = std::min(
            {edge, tr.dist[k][0], tr.dist[k][1], cam.width - 1.0 - tr.dist[k][0], cam.height - 1.0 - tr.dist[k][1]});
      }
      // The criterion of the rendered campaigns (EvalSettings): side >= 24 px, within 60 degrees of frontal.
      if (side < 24 || edge < 0.4 * side || tr.view_angle_rad > 1.05) continue;
      ++must;
      found += std::any_of(dets.begin(), dets.end(), [&](const auto& d) { return d.id == key.second; });
    }
    for (const auto& p : pts) {
      const auto it = truth.find({f.t_sample_us, bc::tag_of_landmark(p.landmark_id)});
      ASSERT_NE(it, truth.end()) << "detected tag " << bc::tag_of_landmark(p.landmark_id) << " was not in view";
      const double* u = it->second.und[bc::point_of_landmark(p.landmark_id)];
      EXPECT_TRUE(p.u_px.contains(u[0]) && p.v_px.contains(u[1]))
          << name << " t " << f.t_sample_us << " landmark " << p.landmark_id << " truth (" << u[0] << ", " << u[1]
          << ") u [" << p.u_px.lb() << ", " << p.u_px.ub() << "] v [" << p.v_px.lb() << ", " << p.v_px.ub() << "]";
      ++points;
    }
  }
  EXPECT_EQ(frames, 3);
  EXPECT_GT(must, 2);
  EXPECT_EQ(found, must);
  EXPECT_GT(points, 10);
}

}  // namespace

TEST(DataFrames, MiluvLens) { check_folder("frames_miluv", "miluv_calibration.yaml", false); }
TEST(DataFrames, MiluvLensRefined) { check_folder("frames_miluv", "miluv_calibration.yaml", true); }
TEST(DataFrames, BarrelLens) { check_folder("frames_barrel", "barrel_calibration.yaml", false); }
