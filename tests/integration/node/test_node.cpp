// SPDX-License-Identifier: Apache-2.0
// boundloc-node end to end: the bundled flight's serial streams are written, at their
// recorded pace, into pseudo-terminals whose slave sides the node opens as its serial
// ports; its frames are a folder of timestamped JPEG files (camera_time = aligned).
// SIGTERM must stop it with exit 0, and its log must hold guaranteed domains. Bad
// inputs (a corrupt frame, a missing calibration, a map without the seen tags, a camera
// folder that does not exist) are reported and the node keeps running on the other sensors.
//
// Another build of the node can be tested through the same harness (CI runs the ARM64
// node under qemu this way, tests/ci.d/60-arm64-node.sh):
//   BOUNDLOC_NODE_EXE       the node binary (default: this build's)
//   BOUNDLOC_NODE_EMULATOR  a command prefix, e.g. "qemu-aarch64 -L /usr/aarch64-linux-gnu"
//   BOUNDLOC_NODE_FRAMES    jpg (default) or pgm (decoded here; a node without imgcodecs reads PGM)
//   BOUNDLOC_NODE_SLOWDOWN  plays the flight this many times slower (frame times and serial
//                           pace alike, so the recorded motion only gets slower and every
//                           rate bound still holds) for a node that is slower than real time
#include <gtest/gtest.h>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "boundloc/codec/coop.hpp"
#include "boundloc/codec/mavlink.hpp"
#include "boundloc/node/frame_pipeline.hpp"
#include "boundloc/node/node.hpp"
#include "boundloc/result.hpp"
#include "boundloc/platform/serial_port.hpp"
#include "mcap.hpp"
#include "node_harness.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kData = std::string(BOUNDLOC_TEST_DATA_DIR) + "/flight";

using node_harness::env_or;
using node_harness::pgm_frames;
using node_harness::slowdown;
using node_harness::slurp;

/// argv of the node under test: [emulator words...] node config.
std::vector<std::string> node_argv(const std::string& config) {
  std::vector<std::string> a;
  std::istringstream em(env_or("BOUNDLOC_NODE_EMULATOR", ""));
  for (std::string w; em >> w;) a.push_back(w);
  a.push_back(env_or("BOUNDLOC_NODE_EXE", BOUNDLOC_NODE_EXE));
  a.push_back(config);
  return a;
}

/// Writes a recorded JPEG frame as given, or decoded to a binary PGM (P5).
void write_frame(const fs::path& base, const std::vector<std::uint8_t>& jpeg) {
  if (!pgm_frames()) {
    std::ofstream f(base.string() + ".jpg", std::ios::binary);
    f.write(reinterpret_cast<const char*>(jpeg.data()), static_cast<std::streamsize>(jpeg.size()));
    return;
  }
  const cv::Mat img = cv::imdecode(
      cv::Mat(1, static_cast<int>(jpeg.size()), CV_8U, const_cast<std::uint8_t*>(jpeg.data())), cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(img.empty());
  std::ofstream f(base.string() + ".pgm", std::ios::binary);
  f << "P5\n" << img.cols << " " << img.rows << "\n255\n";
  for (int r = 0; r < img.rows; ++r) f.write(reinterpret_cast<const char*>(img.ptr(r)), img.cols);
}

struct Outcome {
  int status = -1;
  std::string log, err;
  std::vector<std::string> truth;                     ///< truth JSON at each frame written to the folder
  std::vector<std::uint64_t> truth_t_us, frame_t_us;  ///< recorded times of the truth samples and of the frames
  std::size_t vpe = 0;                          ///< VISION_POSITION_ESTIMATE frames the node sent to the autopilot
  double vpe_first_x = NAN, vpe_first_y = NAN;  ///< first narrow estimate, NED (x north = W x, y east = -W y)
  std::size_t vpe_first_index = 0;              ///< its index among the estimates sent
  std::size_t coop_out = 0;                     ///< cooperative messages the node broadcast
};

struct VpeSink final : boundloc::codec::MavlinkSink {
  Outcome* o = nullptr;
  void on_frame(const boundloc::codec::MavFrame& f) noexcept override {
    if (f.msgid != boundloc::codec::mavmsg::kVisionPositionEstimate) return;
    const auto v = boundloc::codec::unpack_vision_position_estimate(f);
    ++o->vpe;
    // The first estimate whose 3-sigma box is within 0.5 m in x (radius^2 / 3; a q-relaxed first epoch
    // stopped by its deadline may still be the whole arena, centred at 0).
    if (std::isnan(o->vpe_first_x) && v.covariance[0] < 0.25f / 3.0f)
      o->vpe_first_x = v.x, o->vpe_first_y = v.y, o->vpe_first_index = o->vpe - 1;
  }
};
struct CoopCount final : boundloc::codec::CoopSink {
  Outcome* o = nullptr;
  void on_coop(const boundloc::codec::CoopMessage& m, std::uint64_t) noexcept override {
    if (m.robot_id == 1) ++o->coop_out;
  }
};

/// Reads whatever the node wrote to the master side of a pty.
std::vector<std::uint8_t> drain(int fd) {
  std::vector<std::uint8_t> out;
  std::uint8_t b[4096];
  for (;;) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 20) <= 0) break;
    const ssize_t n = ::read(fd, b, sizeof b);
    if (n <= 0) break;
    out.insert(out.end(), b, b + n);
  }
  return out;
}

struct NodeSetup {
  bool corrupt_frame = false;
  bool bad_calibration = false;
  bool empty_map = false;
  bool missing_camera = false;
};

/// Starts the node on dir/node.conf, its stderr going to dir/stderr.txt.
pid_t spawn_node(const fs::path& dir) {
  const std::vector<std::string> args = node_argv((dir / "node.conf").string());
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = ::open((dir / "stderr.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 2);
    execvp(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

/// Runs the node on the first `seconds` of the flight, then SIGTERM.
Outcome run_node(const NodeSetup& su, double seconds) {
  Outcome o;
  const fs::path dir = fs::temp_directory_path() / ("boundloc-node-test-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "frames");
  boundloc::mcap::Reader rec;
  EXPECT_TRUE(rec.open(kData + "/flight.mcap")) << rec.error();
  std::map<std::string, std::uint16_t> ch;
  for (const auto& [id, c] : rec.channels()) ch[c.topic] = id;
  std::uint64_t t0 = ~0ull;
  for (const auto& m : rec.messages()) t0 = std::min(t0, m.log_time_ns / 1000);
  const std::uint64_t t_end = t0 + static_cast<std::uint64_t>(seconds * 1e6);
  const double slow = slowdown();
  auto stretched = [&](std::uint64_t t_us) {  // recording time -> played time offset from t0
    return static_cast<std::uint64_t>(std::llround(static_cast<double>(t_us - t0) * slow));
  };
  int k = 0;
  for (const auto& m : rec.messages()) {
    if (m.log_time_ns / 1000 >= t_end) continue;
    if (m.channel_id == ch["/truth"]) {
      o.truth.emplace_back(m.data.begin(), m.data.end());
      o.truth_t_us.push_back(m.log_time_ns / 1000);
    }
    if (m.channel_id != ch["/camera/front"]) continue;
    o.frame_t_us.push_back(m.log_time_ns / 1000);
    const fs::path base = dir / "frames" / std::to_string(t0 + stretched(m.log_time_ns / 1000));
    if (su.corrupt_frame && k == 3)
      std::ofstream(base.string() + (pgm_frames() ? ".pgm" : ".jpg")) << "this is not an image";
    else write_frame(base, m.data);
    ++k;
  }
  boundloc::platform::PtyPair uwb, ap, coop;
  EXPECT_TRUE(uwb.open() && ap.open() && coop.open());
  std::string conf = slurp(kData + "/node.conf");
  auto set = [&](const std::string& key, const std::string& value) {
    const auto p = conf.find("\n" + key + " =");
    ASSERT_NE(p, std::string::npos) << key;
    const auto e = conf.find('\n', p + 1);
    conf.replace(p + 1, e - p - 1, key + " = " + value);
  };
  set("uwb_port", uwb.slave_path() + " 921600");
  set("autopilot_port", ap.slave_path() + " 921600");
  set("coop_port", coop.slave_path() + " 115200");
  set("camera",
      su.missing_camera ? "folder:" + (dir / "no-such-folder").string() : "folder:" + (dir / "frames").string());
  set("camera_time", "aligned");
  set("calibration", su.bad_calibration ? (dir / "calibration.yaml").string() : kData + "/calibration.yaml");
  set("landmarks", su.empty_map ? (dir / "landmarks.txt").string() : kData + "/landmarks.txt");
  // Receive times are taken by the node's reader thread; allow for scheduling on a loaded test machine.
  // A play slowed down S times is the same flight at 1/S of its speeds: the rate bounds
  // shrink by S (the widening over a played age stays that of the real age), the frame
  // period (and so the solver's deadline) and the staleness limit grow by S. The transport
  // latency bound is a property of the node's reader, not of the flight: not scaled.
  auto ms = [&](double v) { return std::to_string(static_cast<long>(std::lround(v * slow))); };
  auto rate = [&](const std::string& key) {
    const auto p = conf.find("\n" + key + " =");
    ASSERT_NE(p, std::string::npos) << key;
    char b[64];
    std::snprintf(b, sizeof b, "%.17g", std::strtod(conf.c_str() + p + key.size() + 3, nullptr) / slow);
    set(key, b);
  };
  rate("max_speed_mps");
  rate("max_vertical_speed_mps");
  rate("max_angular_rate_rps");
  set("max_latency_ms", "100");
  set("max_age_ms", ms(400));
  set("frame_period_ms", ms(200));
  set("log", (dir / "epochs.jsonl").string());
  if (su.bad_calibration) std::ofstream(dir / "calibration.yaml") << "%YAML:1.0\n---\ncamera_matrix: [ not a matrix\n";
  if (su.empty_map) {  // a valid map of a tag the flight never sees: every detection is an unknown id
    std::ofstream(dir / "landmarks.txt") << "boundloc-landmarks 1\nfamily tag36h11\n"
                                            "tag 400 0.16 -3 0 1 1 0 0 0 0 1 0.005 0.02\n";
  }
  std::ofstream(dir / "node.conf") << conf;

  const pid_t pid = spawn_node(dir);
  // Wait until the node has opened its ports (opening a port flushes what was written before).
  for (int i = 0; i < static_cast<int>(300 * slow); ++i) {
    if (slurp((dir / "stderr.txt").string()).find("boundloc-node: running") != std::string::npos) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  // Feed the serial streams at the recorded pace.
  const auto wall0 = std::chrono::steady_clock::now();
  for (const auto& m : rec.messages()) {
    const std::uint64_t t = m.log_time_ns / 1000;
    if (t >= t_end) break;
    boundloc::platform::PtyPair* p = nullptr;
    if (m.channel_id == ch["/serial/uwb"]) p = &uwb;
    else if (m.channel_id == ch["/serial/autopilot"]) p = &ap;
    else if (m.channel_id == ch["/serial/coop"]) p = &coop;
    if (p == nullptr) continue;
    std::this_thread::sleep_until(wall0 + std::chrono::microseconds(stretched(t)));
    EXPECT_TRUE(p->write_all(m.data.data(), m.data.size()));
  }
  // Let the node finish the frames it has (a loaded machine makes it lag), then stop it.
  for (int i = 0; i < static_cast<int>(150 * slow); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const std::string log = slurp((dir / "epochs.jsonl").string());
    if (static_cast<int>(std::count(log.begin(), log.end(), '\n')) >= k + 1) break;
  }
  kill(pid, SIGTERM);
  int st = 0;
  waitpid(pid, &st, 0);
  o.status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  o.log = slurp((dir / "epochs.jsonl").string());
  {
    const auto bytes = drain(ap.master_fd());
    boundloc::codec::MavlinkDecoder d;
    VpeSink vs;
    vs.o = &o;
    d.feed(std::span<const std::uint8_t>(bytes.data(), bytes.size()), 0, vs);
    const auto cb = drain(coop.master_fd());
    boundloc::codec::CoopDecoder cd;
    CoopCount cc;
    cc.o = &o;
    cd.feed(std::span<const std::uint8_t>(cb.data(), cb.size()), 0, cc);
  }
  o.err = slurp((dir / "stderr.txt").string());
  if (std::getenv("BOUNDLOC_NODE_TEST_KEEP") == nullptr) fs::remove_all(dir);
  else std::fprintf(stderr, "kept %s\n", dir.c_str());
  return o;
}

std::vector<std::string> lines(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) out.push_back(l);
  return out;
}

/// Epochs whose own robot (first) has a non-empty hull.
std::size_t guaranteed(const std::vector<std::string>& ls) {
  std::size_t n = 0;
  for (const auto& l : ls)
    if (l.find("\"robots\":[{\"id\":1,") != std::string::npos && l.find("\"id\":1,\"boxes\":0") == std::string::npos &&
        l.find("\"id\":1,\"boxes\":") != std::string::npos && l.find("\"hull\":{\"x\":[") != std::string::npos)
      ++n;
  return n;
}

TEST(NodeIntegration, RunsOnPtysAndFolderCameraAndStopsOnSigterm) {
  const Outcome o = run_node({}, 2.5);
  EXPECT_EQ(o.status, 0) << o.err;
  const auto ls = lines(o.log);
  EXPECT_GE(ls.size(), 10u) << o.err;
  EXPECT_GE(guaranteed(ls), 8u) << o.log << o.err;
  std::size_t with_tags = 0;
  for (const auto& l : ls)
    if (l.find("\"image\":true") != std::string::npos && l.find("\"tags\":0") == std::string::npos) ++with_tags;
  EXPECT_GE(with_tags, 8u) << o.log;
  EXPECT_NE(o.err.find("stopped: epochs"), std::string::npos) << o.err;
  // One VISION_POSITION_ESTIMATE per guaranteed epoch; the first narrow one near robot 1's
  // truth at its epoch (W (x, y) -> NED (x, -y)).
  EXPECT_EQ(o.vpe, guaranteed(ls));
  ASSERT_FALSE(std::isnan(o.vpe_first_x)) << "no estimate narrower than 0.5 m";
  std::size_t k = 0;
  for (std::size_t n = 0; k < ls.size(); ++k)
    if (guaranteed({ls[k]}) == 1 && n++ == o.vpe_first_index) break;
  ASSERT_LT(k, o.truth.size());
  const std::string& tr = o.truth[k];
  const auto t1 = tr.find("{\"id\":1,");
  ASSERT_NE(t1, std::string::npos) << tr;
  const double tx = std::strtod(tr.c_str() + tr.find("\"x\":", t1) + 4, nullptr);
  const double ty = std::strtod(tr.c_str() + tr.find("\"y\":", t1) + 4, nullptr);
  EXPECT_NEAR(o.vpe_first_x, tx, 0.5) << "epoch " << k;
  EXPECT_NEAR(o.vpe_first_y, -ty, 0.5) << "epoch " << k;
  EXPECT_EQ(o.coop_out, ls.size());  // this robot's cooperative message each epoch
}

/// Number after `"key":` (or after `"key":[` for the lower bound, index 0/1) in s from pos.
double field(const std::string& s, const std::string& key, int index, std::size_t from = 0) {
  const std::string k = "\"" + key + "\":";
  const auto p = s.find(k, from);
  if (p == std::string::npos) return NAN;
  std::size_t q = p + k.size();
  if (s[q] == '[') {
    ++q;
    if (index == 1) q = s.find(',', q) + 1;
  }
  return std::strtod(s.c_str() + q, nullptr);
}

TEST(NodeIntegration, DomainsContainTheRecordedTruth) {
  const Outcome o = run_node({}, 2.5);
  EXPECT_EQ(o.status, 0) << o.err;
  const auto ls = lines(o.log);
  ASSERT_GE(ls.size(), 10u);
  ASSERT_GE(o.truth.size(), ls.size() > 12 ? 12u : ls.size());
  ASSERT_EQ(o.truth_t_us, o.frame_t_us);  // truth k is at frame k's time
  // One epoch per frame, in order, while frames last (frame k at truth k).
  std::size_t checked = 0;
  for (std::size_t k = 0; k < ls.size() && k < o.truth.size(); ++k) {
    const std::string& l = ls[k];
    if (l.find("\"image\":true") == std::string::npos) break;
    const auto r1 = l.find("{\"id\":1,");
    ASSERT_NE(r1, std::string::npos) << l;
    const auto t1 = o.truth[k].find("\"id\":1,");
    const double tx = field(o.truth[k], "x", 0, t1), ty = field(o.truth[k], "y", 0, t1);
    EXPECT_LE(field(l, "x", 0, r1), tx) << l;
    EXPECT_GE(field(l, "x", 1, r1), tx) << l;
    EXPECT_LE(field(l, "y", 0, r1), ty) << l;
    EXPECT_GE(field(l, "y", 1, r1), ty) << l;
    ++checked;
  }
  EXPECT_GE(checked, 10u);
  EXPECT_EQ(checked, o.truth.size()) << o.log;  // every frame epoch was checked
}

/// Position of robot `id`'s object in an epoch line or a truth line.
std::size_t robot_at(const std::string& s, int id) { return s.find("{\"id\":" + std::to_string(id) + ","); }

/// The whole bundled flight (or BOUNDLOC_NODE_FLIGHT_S seconds of it): every frame epoch of
/// both robots contains the recorded truth in all six components (yaw modulo 2 pi).
TEST(NodeIntegration, WholeFlightDomainsContainTheTruthInAllComponents) {
  const double secs = std::strtod(env_or("BOUNDLOC_NODE_FLIGHT_S", "12").c_str(), nullptr);
  const Outcome o = run_node({}, secs);
  EXPECT_EQ(o.status, 0) << o.err;
  const auto ls = lines(o.log);
  const std::size_t frames = o.truth.size();
  ASSERT_GE(frames, 5u);
  ASSERT_GE(ls.size(), frames) << o.err;
  ASSERT_EQ(o.truth_t_us, o.frame_t_us);  // truth k is at frame k's time, so line k is checked against it
  static const char* names[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
  std::size_t checked = 0, with_tags = 0, guaranteed_epochs = 0;
  double detect_ms = 0, solve_ms = 0, wx = 0, wy = 0;
  for (std::size_t k = 0; k < frames; ++k) {
    const std::string& l = ls[k];
    detect_ms += field(l, "detect_ms", 0) / static_cast<double>(frames);
    solve_ms += field(l, "solve_ms", 0) / static_cast<double>(frames);
    ASSERT_NE(l.find("\"image\":true"), std::string::npos) << "epoch " << k << ": " << l;
    if (l.find("\"tags\":0") == std::string::npos) ++with_tags;
    if (l.find("\"hull\":null") != std::string::npos) continue;  // proved empty: no claim to check
    ++guaranteed_epochs;
    wx += (field(l, "x", 1, robot_at(l, 1)) - field(l, "x", 0, robot_at(l, 1))) / static_cast<double>(frames);
    wy += (field(l, "y", 1, robot_at(l, 1)) - field(l, "y", 0, robot_at(l, 1))) / static_cast<double>(frames);
    for (int id : {1, 2}) {
      const auto r = robot_at(l, id), t = robot_at(o.truth[k], id);
      ASSERT_NE(r, std::string::npos) << l;
      ASSERT_NE(t, std::string::npos) << o.truth[k];
      for (int c = 0; c < 6; ++c) {
        const double lo = field(l, names[c], 0, r), hi = field(l, names[c], 1, r);
        double tv = field(o.truth[k], names[c], 0, t);
        if (c == 5) {  // yaw: the domain may be any 2 pi window
          while (tv < lo) tv += 2.0 * M_PI;
          while (tv - 2.0 * M_PI >= lo) tv -= 2.0 * M_PI;
        }
        EXPECT_TRUE(lo <= tv && tv <= hi) << "epoch " << k << " robot " << id << " " << names[c] << " truth " << tv
                                          << " outside [" << lo << ", " << hi << "]: " << l;
      }
      ++checked;
    }
  }
  EXPECT_EQ(guaranteed_epochs, frames) << o.log;  // the bounds hold in the recording: no epoch is empty
  EXPECT_EQ(checked, 2 * frames);                 // both robots of every frame epoch
  EXPECT_GE(with_tags, frames - frames / 10) << o.log;
  std::printf(
      "whole flight: %zu frame epochs, %zu with tags, %zu robot domains checked in 6 components; "
      "robot 1 mean width x %.3f m, y %.3f m; mean detection %.1f ms, solving %.1f ms\n",
      frames, with_tags, checked, wx, wy, detect_ms, solve_ms);
}

TEST(NodeEpochLog, BoundsAreWrittenOutward) {
  auto res = std::make_unique<boundloc::Result>();
  (void)res->robots.resize(1);
  res->robots[0].id = 1;
  (void)res->robots[0].boxes.resize(1);
  // Values whose 6-digit forms round inward (up for a lower bound, down for an upper one).
  const double lo[6] = {1.0000006, -2.0000004, 0.1234567, -0.30000049, 1e-7 + 3e-13, -3.14159265358979};
  const double hi[6] = {1.0000096, -1.9999996, 0.1234571, 0.30000049, 2e-7 - 3e-13, 3.14159265358979};
  for (int c = 0; c < 6; ++c) res->robots[0].hull[static_cast<std::size_t>(c)] = boundloc::Interval(lo[c], hi[c]);
  boundloc::node::EpochReport rep;
  rep.result = res.get();
  const std::string l = boundloc::node::epoch_json(rep, 1);
  static const char* names[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
  for (int c = 0; c < 6; ++c) {
    EXPECT_LE(field(l, names[c], 0), lo[c]) << names[c] << ": " << l;
    EXPECT_GE(field(l, names[c], 1), hi[c]) << names[c] << ": " << l;
  }
  EXPECT_NE(l.find("\"x\":[1,1.00001]"), std::string::npos) << l;  // short when 6 digits are outward
}

TEST(NodeIntegration, CorruptFrameIsReportedAndTheNodeGoesOn) {
  NodeSetup s;
  s.corrupt_frame = true;
  const Outcome o = run_node(s, 2.0);
  EXPECT_EQ(o.status, 0) << o.err;
  EXPECT_NE(o.err.find("camera:"), std::string::npos) << o.err;
  EXPECT_GE(guaranteed(lines(o.log)), 5u) << o.log << o.err;
}

TEST(NodeIntegration, BadCalibrationDisablesTheCameraOnly) {
  NodeSetup s;
  s.bad_calibration = true;
  const Outcome o = run_node(s, 1.5);
  EXPECT_EQ(o.status, 0) << o.err;
  EXPECT_NE(o.err.find("calibration:"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("camera disabled"), std::string::npos) << o.err;
  const auto ls = lines(o.log);
  EXPECT_GE(ls.size(), 4u) << o.err;  // epochs on the UWB and autopilot alone
  for (const auto& l : ls) EXPECT_NE(l.find("\"image\":false"), std::string::npos) << l;
  EXPECT_GE(guaranteed(ls), 4u) << o.log;
}

TEST(NodeIntegration, UnknownTagsAreCountedNotFatal) {
  NodeSetup s;
  s.empty_map = true;
  const Outcome o = run_node(s, 1.5);
  EXPECT_EQ(o.status, 0) << o.err;
  const auto ls = lines(o.log);
  ASSERT_GE(ls.size(), 3u) << o.err;
  std::size_t unknown = 0;
  for (const auto& l : ls)
    if (l.find("\"unknown_tags\":0") == std::string::npos) ++unknown;
  EXPECT_GE(unknown, 3u) << o.log;
  EXPECT_GE(guaranteed(ls), 3u) << o.log;
}

TEST(NodeIntegration, MissingCameraKeepsRetryingOnOtherSensors) {
  NodeSetup s;
  s.missing_camera = true;
  const Outcome o = run_node(s, 1.5);
  EXPECT_EQ(o.status, 0) << o.err;
  EXPECT_NE(o.err.find("retrying"), std::string::npos) << o.err;
  EXPECT_GE(guaranteed(lines(o.log)), 4u) << o.log << o.err;
}

/// The bundled configuration with the camera line replaced by `camera_lines`, its files
/// absolute and its ports on ptys; the node's exit status (-1: it started running, then
/// was stopped) and its stderr.
std::pair<int, std::string> run_node_config(const std::string& camera_lines) {
  const fs::path dir = fs::temp_directory_path() / ("boundloc-node-cam-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  boundloc::platform::PtyPair uwb, ap;
  EXPECT_TRUE(uwb.open() && ap.open());
  std::istringstream in(slurp(kData + "/node.conf"));
  std::ostringstream conf;
  for (std::string l; std::getline(in, l);) {
    if (l.rfind("camera =", 0) == 0) l = camera_lines;
    else if (l.rfind("calibration =", 0) == 0) l = "calibration = " + kData + "/calibration.yaml";
    else if (l.rfind("landmarks =", 0) == 0) l = "landmarks = " + kData + "/landmarks.txt";
    else if (l.rfind("uwb_port =", 0) == 0) l = "uwb_port = " + uwb.slave_path() + " 921600";
    else if (l.rfind("autopilot_port =", 0) == 0) l = "autopilot_port = " + ap.slave_path() + " 921600";
    else if (l.rfind("coop_port =", 0) == 0 || l.rfind("log =", 0) == 0) continue;
    conf << l << "\n";
  }
  conf << "log = " << (dir / "epochs.jsonl").string() << "\n";
  std::ofstream(dir / "node.conf") << conf.str();
  const pid_t pid = spawn_node(dir);
  int st = 0, status = -1;
  for (int i = 0; i < 600; ++i) {
    if (waitpid(pid, &st, WNOHANG) == pid) {
      status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
      break;
    }
    if (slurp((dir / "stderr.txt").string()).find("boundloc-node: running") != std::string::npos) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  if (status == -1) {
    kill(pid, SIGTERM);
    waitpid(pid, &st, 0);
  }
  std::string err = slurp((dir / "stderr.txt").string());
  fs::remove_all(dir);
  return {status, err};
}

TEST(NodeIntegration, LiveCameraWithoutLatencyRefusesToStart) {
  // GIVEN a V4L2 camera (the check comes before the device is opened: none is needed)
  // WHEN camera_latency_ms is not given, THEN the node refuses to start (exit 2) and says why
  const auto [status, err] = run_node_config("camera = v4l2:/dev/video_boundloc_none");
  EXPECT_EQ(status, 2) << err;
  EXPECT_NE(err.find("camera_latency_ms"), std::string::npos) << err;
  EXPECT_NE(err.find("live camera"), std::string::npos) << err;
  // AND with a latency given it starts (and retries the missing device)
  const auto [st2, err2] = run_node_config("camera = v4l2:/dev/video_boundloc_none\ncamera_latency_ms = 40");
  EXPECT_EQ(st2, -1) << err2;
  EXPECT_NE(err2.find("boundloc-node: running"), std::string::npos) << err2;
}

TEST(NodeConfig, LiveCameraNeedsAnExplicitPositiveLatency) {
  const std::string base = slurp(kData + "/node.conf");
  auto parse = [&](const std::string& camera_lines, std::string& err) {
    std::string t = base;
    const auto p = t.find("\ncamera = ");
    t.replace(p + 1, t.find('\n', p + 1) - p - 1, camera_lines);
    boundloc::node::NodeConfig c;
    return boundloc::node::parse_node_config(t, kData, c, err);
  };
  std::string err;
  for (const char* live : {"camera = v4l2:/dev/video0", "camera = v4l2:0", "camera = /dev/video2",
                           "camera = v4l2:/dev/video0\ncamera_latency_ms = 0"}) {
    EXPECT_FALSE(parse(live, err)) << live;
    EXPECT_NE(err.find("camera_latency_ms"), std::string::npos) << live << ": " << err;
  }
  EXPECT_TRUE(parse("camera = v4l2:/dev/video0\ncamera_latency_ms = 45", err)) << err;
  // File-based sources keep their default (frame times are exposure times)
  for (const char* file : {"camera = folder:frames", "camera = video:flight.mp4", "camera = frames"})
    EXPECT_TRUE(parse(file, err)) << file << ": " << err;
}

TEST(NodeConfig, ErrorsNameTheLine) {
  boundloc::node::NodeConfig c;
  std::string err;
  EXPECT_FALSE(boundloc::node::parse_node_config("boundloc-node 1\nrobot_id = x\n", "", c, err));
  EXPECT_NE(err.find("line 2"), std::string::npos) << err;
  EXPECT_FALSE(boundloc::node::parse_node_config("boundloc-node 1\nfoo = 1\n", "", c, err));
  EXPECT_NE(err.find("unknown key 'foo'"), std::string::npos) << err;
  EXPECT_FALSE(boundloc::node::parse_node_config("robot_id = 1\n", "", c, err));
  EXPECT_NE(err.find("header"), std::string::npos) << err;
  EXPECT_FALSE(boundloc::node::parse_node_config("boundloc-node 1\nrobot_id = 1\n", "", c, err));
  EXPECT_NE(err.find("missing key 'base_position'"), std::string::npos) << err;
  EXPECT_TRUE(boundloc::node::load_node_config(kData + "/node.conf", c, err)) << err;
  EXPECT_EQ(c.robot_id, 1);
  ASSERT_EQ(c.teammates.size(), 1u);
  EXPECT_EQ(c.teammates[0].id, 2);
  EXPECT_EQ(c.deadline_us(), 100'000u);
  EXPECT_EQ(c.calibration, kData + "/calibration.yaml");  // relative to the file's folder
  EXPECT_EQ(c.camera, "folder:" + kData + "/frames");
}

}  // namespace
