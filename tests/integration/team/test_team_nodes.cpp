// SPDX-License-Identifier: Apache-2.0
// The two-UAV team with one real boundloc-node PROCESS per UAV: each node opens its own
// pseudo-terminals (UWB LinkTrack, MAVLink autopilot, cooperative radio) and reads its own
// camera's frames (a folder, camera_time = aligned), all fed from the bundled team recording
// at its recorded pace. The harness carries each node's cooperative frames to the other
// through a radio model (latency + jitter x U[0, 1), random loss, the labelled link-loss
// window; frames kept whole and in order per link). From each node's epoch log, every frame
// epoch whose labelled faults stay within the node's q (sim_host/flight/fault_labels.hpp,
// the team replay's rule, on the problem's inputs the log lists) must hold the recorded truth
// of its own robot in all six components.
//
// Environment (besides test_node.cpp's BOUNDLOC_NODE_EXE, _EMULATOR, _FRAMES, _SLOWDOWN):
//   BOUNDLOC_TEAM_FLIGHT_S     seconds of the flight played (default 12: all of it)
//   BOUNDLOC_TEAM_LATENCY_MS   radio latency, recorded time (default 20)
//   BOUNDLOC_TEAM_JITTER_MS    radio jitter (default 10)
//   BOUNDLOC_TEAM_LOSS         radio loss probability (default 0.02)
//   BOUNDLOC_TEAM_SEED         radio draws (default 1)
//   BOUNDLOC_NODE_TEST_KEEP    keep the nodes' folders
#include <gtest/gtest.h>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "boundloc/codec/coop.hpp"
#include "boundloc/interval_angle.hpp"
#include "boundloc/pipeline/epoch_assembler.hpp"
#include "boundloc/platform/serial_port.hpp"
#include "fault_labels.hpp"
#include "mcap.hpp"
#include "integration/node/node_harness.hpp"
#include "team.hpp"

namespace team_nodes_test {
namespace {

namespace fs = std::filesystem;
namespace fl = boundloc::flight;
using Clock = std::chrono::steady_clock;

const std::string kData = std::string(BOUNDLOC_TEST_DATA_DIR) + "/flight";

using node_harness::env_or;
using node_harness::pgm_frames;
using node_harness::slowdown;
using node_harness::slurp;
double env_num(const char* name, double fallback) {
  return std::strtod(env_or(name, std::to_string(fallback)).c_str(), nullptr);
}

/// Writes a recorded JPEG frame as given, or decoded to a binary PGM (P5).
bool write_frame(const fs::path& base, const std::vector<std::uint8_t>& jpeg) {
  if (!pgm_frames()) {
    std::ofstream f(base.string() + ".jpg", std::ios::binary);
    f.write(reinterpret_cast<const char*>(jpeg.data()), static_cast<std::streamsize>(jpeg.size()));
    return static_cast<bool>(f);
  }
  const cv::Mat img = cv::imdecode(
      cv::Mat(1, static_cast<int>(jpeg.size()), CV_8U, const_cast<std::uint8_t*>(jpeg.data())), cv::IMREAD_GRAYSCALE);
  if (img.empty()) return false;
  std::ofstream f(base.string() + ".pgm", std::ios::binary);
  f << "P5\n" << img.cols << " " << img.rows << "\n255\n";
  for (int r = 0; r < img.rows; ++r) f.write(reinterpret_cast<const char*>(img.ptr(r)), img.cols);
  return static_cast<bool>(f);
}

/// The radio model of the cooperative links (recorded time; played S times slower).
struct RadioModel {
  double latency_ms = 20.0, jitter_ms = 10.0, loss = 0.02;
  std::uint32_t seed = 1;
};

/// One UAV: its streams, its node process and what it logged.
struct Uav {
  std::int32_t id = 0;
  std::string conf_file, uwb_topic, ap_topic, cam_topic;
  fs::path dir;
  boundloc::platform::PtyPair uwb, ap, coop;
  pid_t pid = -1;
  std::vector<std::uint64_t> frame_t_us;  ///< recorded times of its frames, in order
  std::uint32_t q = 0;
  double max_age_ms = 0, max_latency_ms = 0, frame_period_ms = 0;  ///< recorded time
  bool share_domain = true;                                        ///< coop_share_domain
  std::uint64_t domain_max_age_us = 0;                             ///< coop_domain_max_age_ms
  int status = -1;
  std::string log, err;
  // Radio statistics (frames this node sent, and their fate).
  std::size_t sent = 0, lost_window = 0, lost_random = 0, delivered = 0, decoded_sent = 0;
};

/// Replaces `key = ...` in a node configuration; false when the key is missing.
bool set_key(std::string& conf, const std::string& key, const std::string& value) {
  const auto p = conf.find("\n" + key + " =");
  if (p == std::string::npos) return false;
  const auto e = conf.find('\n', p + 1);
  conf.replace(p + 1, e - p - 1, key + " = " + value);
  return true;
}
double get_key(const std::string& conf, const std::string& key) {
  const auto p = conf.find("\n" + key + " =");
  return p == std::string::npos ? std::nan("") : std::strtod(conf.c_str() + p + key.size() + 3, nullptr);
}

/// Length of the cooperative frame at the start of buf (0: not whole yet), from its header
/// (magic B1 0C, body_len at 6, CRC, a 13-byte signature when flag bit 7 is set).
std::size_t coop_frame_len(const std::vector<std::uint8_t>& b) {
  if (b.size() < boundloc::codec::kCoopHeaderLen) return 0;
  const std::size_t body = static_cast<std::size_t>(b[6]) | (static_cast<std::size_t>(b[7]) << 8);
  const std::size_t n = 8 + body + 2 + ((b[16] & 0x80u) != 0 ? boundloc::codec::kCoopSignatureLen : 0);
  return b.size() >= n ? n : 0;
}

struct TeamRun {
  std::deque<Uav> uavs;  ///< (ptys do not move)
  std::vector<fl::FaultLabel> faults;
  std::map<std::uint64_t, std::map<std::int32_t, std::array<double, 6>>> truth;  ///< recorded time -> robot -> pose
  RadioModel radio;
  double slow = 1.0;
  std::uint64_t t0 = 0;  ///< recorded time of the first message
};

/// Plays `seconds` of the bundled team flight into one node process per UAV; the nodes'
/// cooperative links go through the radio model; then SIGTERM and the logs.
void run_team(TeamRun& run, double seconds) {
  run.slow = slowdown();
  const double slow = run.slow;
  boundloc::mcap::Reader rec;
  ASSERT_TRUE(rec.open(kData + "/flight.mcap")) << rec.error();
  std::map<std::string, std::map<std::string, std::string>> md;
  for (const auto& m : rec.metadata()) md[m.name] = m.entries;
  std::string err;
  ASSERT_TRUE(fl::parse_faults(
      md["boundloc.faults"].count("faults") ? md["boundloc.faults"]["faults"].c_str() : nullptr, run.faults, err))
      << err;
  std::istringstream ids(md["boundloc.flight"]["robots"]);
  for (int id; ids >> id;) {
    auto& r = md["boundloc.flight.robot" + std::to_string(id)];
    Uav& u = run.uavs.emplace_back();
    u.id = id;
    u.conf_file = kData + (id == 1 ? "/node.conf" : "/node" + std::to_string(id) + ".conf");
    u.uwb_topic = r["uwb_topic"], u.ap_topic = r["autopilot_topic"], u.cam_topic = r["camera_topic"];
  }
  ASSERT_EQ(run.uavs.size(), 2u) << "the bundled flight is a two-UAV team";
  std::map<std::uint16_t, std::string> topic;
  for (const auto& [id, c] : rec.channels()) topic[id] = c.topic;
  run.t0 = ~0ull;
  for (const auto& m : rec.messages()) run.t0 = std::min(run.t0, m.log_time_ns / 1000);
  const std::uint64_t t0 = run.t0, t_end = t0 + static_cast<std::uint64_t>(seconds * 1e6);
  auto stretched = [&](std::uint64_t t_us) {  // recorded time -> played offset from t0, µs
    return static_cast<std::uint64_t>(std::llround(static_cast<double>(t_us - t0) * slow));
  };
  const std::string tag = std::to_string(::getpid());
  for (Uav& u : run.uavs) {
    u.dir = fs::temp_directory_path() / ("boundloc-team-nodes-" + tag + "-" + std::to_string(u.id));
    fs::remove_all(u.dir);
    fs::create_directories(u.dir / "frames");
    ASSERT_TRUE(u.uwb.open() && u.ap.open() && u.coop.open());
  }
  // Frames per robot (named by their played time), and the truth.
  for (const auto& m : rec.messages()) {
    const std::uint64_t t = m.log_time_ns / 1000;
    if (t >= t_end) continue;
    const std::string& tp = topic[m.channel_id];
    if (tp == "/truth") {
      const auto j = nlohmann::json::parse(std::string(m.data.begin(), m.data.end()));
      static const char* names[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
      for (const auto& r : j.at("robots")) {
        std::array<double, 6> p{};
        for (std::size_t k = 0; k < 6; ++k) p[k] = r.at(names[k]).get<double>();
        run.truth[t][r.at("id").get<std::int32_t>()] = p;
      }
      continue;
    }
    for (Uav& u : run.uavs)
      if (tp == u.cam_topic) {
        u.frame_t_us.push_back(t);
        ASSERT_TRUE(write_frame(u.dir / "frames" / std::to_string(t0 + stretched(t)), m.data));
      }
  }
  // Each node's configuration: its ptys, frames and log; the slowdown scaling of test_node.cpp.
  auto ms = [&](double v) { return std::to_string(static_cast<long>(std::lround(v * slow))); };
  for (Uav& u : run.uavs) {
    std::string conf = slurp(u.conf_file);
    ASSERT_FALSE(conf.empty()) << u.conf_file;
    bool ok = set_key(conf, "uwb_port", u.uwb.slave_path() + " 921600") &&
              set_key(conf, "autopilot_port", u.ap.slave_path() + " 921600") &&
              set_key(conf, "coop_port", u.coop.slave_path() + " 115200") &&
              set_key(conf, "camera", "folder:" + (u.dir / "frames").string()) &&
              set_key(conf, "camera_time", "aligned") && set_key(conf, "calibration", kData + "/calibration.yaml") &&
              set_key(conf, "landmarks", kData + "/landmarks.txt") &&
              set_key(conf, "log", (u.dir / "epochs.jsonl").string());
    for (const char* k : {"max_speed_mps", "max_vertical_speed_mps", "max_angular_rate_rps"}) {
      char b[64];
      std::snprintf(b, sizeof b, "%.17g", get_key(conf, k) / slow);
      ok = ok && set_key(conf, k, b);
    }
    // Receive times are taken by the node's reader thread on a loaded machine: 100 ms
    // (played) of transport latency; the age and period are the flight's, stretched.
    ok = ok && set_key(conf, "max_latency_ms", "100") && set_key(conf, "max_age_ms", ms(400)) &&
         set_key(conf, "frame_period_ms", ms(200));
    ASSERT_TRUE(ok) << u.conf_file << ": a key to replace is missing";
    u.q = static_cast<std::uint32_t>(get_key(conf, "max_outliers"));
    u.max_age_ms = 400, u.max_latency_ms = 100, u.frame_period_ms = 200;  // recorded time (latency: at most)
    const boundloc::pipeline::AssemblerConfig defaults;
    const double share = get_key(conf, "coop_share_domain"), age = get_key(conf, "coop_domain_max_age_ms");
    u.share_domain = std::isnan(share) ? defaults.share_domain : share != 0.0;
    u.domain_max_age_us = std::isnan(age) ? defaults.domain_max_age_us : static_cast<std::uint64_t>(age * 1000.0);
    std::ofstream(u.dir / "node.conf") << conf;
  }
  // Start the nodes.
  for (Uav& u : run.uavs) {
    std::vector<std::string> args;
    std::istringstream em(env_or("BOUNDLOC_NODE_EMULATOR", ""));
    for (std::string w; em >> w;) args.push_back(w);
    args.push_back(env_or("BOUNDLOC_NODE_EXE", BOUNDLOC_NODE_EXE));
    args.push_back((u.dir / "node.conf").string());
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    u.pid = fork();
    if (u.pid == 0) {
      const int fd = ::open((u.dir / "stderr.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(fd, 2);
      execvp(argv[0], argv.data());
      _exit(127);
    }
  }
  for (Uav& u : run.uavs)
    for (int i = 0; i < static_cast<int>(300 * slow); ++i) {
      if (slurp((u.dir / "stderr.txt").string()).find("boundloc-node: running") != std::string::npos) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const auto wall0 = Clock::now();
  auto recorded_now = [&]() {  // recorded time of the play's present
    const double us =
        static_cast<double>(std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - wall0).count());
    return t0 + static_cast<std::uint64_t>(us / slow);
  };
  // The radio: reads each node's coop master, frames it, and delivers each frame to the
  // other node after the model's delay (or drops it); also drains the autopilot links.
  std::atomic<bool> radio_stop{false};
  std::thread radio([&] {
    struct Pending {
      Clock::time_point at;
      std::vector<std::uint8_t> bytes;
    };
    std::mt19937 rng(run.radio.seed);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    const std::size_t n = run.uavs.size();
    std::vector<std::vector<std::uint8_t>> rx(n);
    std::vector<std::deque<Pending>> to(n);  // per receiver, in order
    std::uint8_t b[4096];
    while (!radio_stop.load()) {
      std::vector<pollfd> fds;
      for (Uav& u : run.uavs)
        fds.push_back({u.coop.master_fd(), POLLIN, 0}), fds.push_back({u.ap.master_fd(), POLLIN, 0});
      (void)::poll(fds.data(), fds.size(), 1);
      for (std::size_t i = 0; i < n; ++i) {
        Uav& u = run.uavs[i];
        if (fds[2 * i + 1].revents & POLLIN) (void)::read(u.ap.master_fd(), b, sizeof b);
        if (!(fds[2 * i].revents & POLLIN)) continue;
        const ssize_t got = ::read(u.coop.master_fd(), b, sizeof b);
        if (got <= 0) continue;
        rx[i].insert(rx[i].end(), b, b + got);
        for (;;) {
          while (!rx[i].empty() && !(rx[i][0] == 0xB1 && (rx[i].size() < 2 || rx[i][1] == 0x0C)))
            rx[i].erase(rx[i].begin());
          const std::size_t len = coop_frame_len(rx[i]);
          if (len == 0) break;
          std::vector<std::uint8_t> frame(rx[i].begin(), rx[i].begin() + static_cast<std::ptrdiff_t>(len));
          rx[i].erase(rx[i].begin(), rx[i].begin() + static_cast<std::ptrdiff_t>(len));
          {  // a whole frame of this node's own robot?
            boundloc::codec::CoopDecoder d;
            struct Count final : boundloc::codec::CoopSink {
              std::int32_t id = 0;
              std::size_t n = 0;
              void on_coop(const boundloc::codec::CoopMessage& m, std::uint64_t) noexcept override {
                n += m.robot_id == id;
              }
            } c;
            c.id = u.id;
            d.feed(std::span<const std::uint8_t>(frame.data(), frame.size()), 0, c);
            u.decoded_sent += c.n;
          }
          const std::uint64_t t_rec = recorded_now();
          for (std::size_t j = 0; j < n; ++j) {
            if (j == i) continue;
            ++u.sent;
            bool window = false;
            for (const fl::FaultLabel& f : run.faults)
              window |= f.kind == "coop_link_loss" && (f.robot == 0 || f.robot == u.id || f.robot == run.uavs[j].id) &&
                        fl::covers(f, t_rec, 0);
            const double draw = U(rng), jit = U(rng);
            if (window) {
              ++u.lost_window;
              continue;
            }
            if (draw < run.radio.loss) {
              ++u.lost_random;
              continue;
            }
            const double delay_us = (run.radio.latency_ms + run.radio.jitter_ms * jit) * 1000.0 * slow;
            Clock::time_point at = Clock::now() + std::chrono::microseconds(static_cast<long long>(delay_us));
            if (!to[j].empty()) at = std::max(at, to[j].back().at);  // one radio UART: in order
            to[j].push_back({at, frame});
            ++u.delivered;
          }
        }
      }
      for (std::size_t j = 0; j < n; ++j)
        while (!to[j].empty() && to[j].front().at <= Clock::now()) {
          (void)run.uavs[j].coop.write_all(to[j].front().bytes.data(), to[j].front().bytes.size());
          to[j].pop_front();
        }
    }
  });
  // Feed every UAV's UWB and autopilot streams at the recorded pace.
  for (const auto& m : rec.messages()) {
    const std::uint64_t t = m.log_time_ns / 1000;
    if (t >= t_end) break;
    const std::string& tp = topic[m.channel_id];
    boundloc::platform::PtyPair* p = nullptr;
    for (Uav& u : run.uavs) {
      if (tp == u.uwb_topic) p = &u.uwb;
      else if (tp == u.ap_topic) p = &u.ap;
    }
    if (p == nullptr) continue;
    std::this_thread::sleep_until(wall0 + std::chrono::microseconds(stretched(t)));
    EXPECT_TRUE(p->write_all(m.data.data(), m.data.size()));
  }
  // Let the nodes finish their frames, then stop them.
  for (int i = 0; i < static_cast<int>(150 * slow); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    bool all = true;
    for (Uav& u : run.uavs) {
      const std::string log = slurp((u.dir / "epochs.jsonl").string());
      all = all && static_cast<std::size_t>(std::count(log.begin(), log.end(), '\n')) >= u.frame_t_us.size() + 1;
    }
    if (all) break;
  }
  for (Uav& u : run.uavs) kill(u.pid, SIGTERM);
  for (Uav& u : run.uavs) {
    int st = 0;
    waitpid(u.pid, &st, 0);
    u.status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  }
  radio_stop = true;
  radio.join();
  for (Uav& u : run.uavs) {
    u.log = slurp((u.dir / "epochs.jsonl").string());
    u.err = slurp((u.dir / "stderr.txt").string());
    if (std::getenv("BOUNDLOC_NODE_TEST_KEEP") == nullptr) fs::remove_all(u.dir);
    else std::fprintf(stderr, "kept %s\n", u.dir.c_str());
  }
}

/// The problem's inputs as the node logged them (node::epoch_json "inputs").
fl::EpochInputs logged_inputs(const nlohmann::json& in) {
  fl::EpochInputs e;
  for (const auto& b : in.at("base")) e.base_ranges.push_back(b.get<std::int32_t>());
  for (const auto& l : in.at("inter"))
    e.inter_ranges.emplace_back(l.at(0).get<std::int32_t>(), l.at(1).get<std::int32_t>());
  for (const auto& r : in.at("points"))
    for (std::size_t k = 1; k < r.size(); ++k)
      e.image_points.emplace_back(r.at(0).get<std::int32_t>(), r.at(k).get<std::int32_t>());
  return e;
}

TEST(TeamNodes, TwoNodeProcessesOverARadioHoldTheTruthInEveryEpochWithinQ) {
  TeamRun run;
  run.radio.latency_ms = env_num("BOUNDLOC_TEAM_LATENCY_MS", 20.0);
  run.radio.jitter_ms = env_num("BOUNDLOC_TEAM_JITTER_MS", 10.0);
  run.radio.loss = env_num("BOUNDLOC_TEAM_LOSS", 0.02);
  run.radio.seed = static_cast<std::uint32_t>(env_num("BOUNDLOC_TEAM_SEED", 1.0));
  const auto wall0 = Clock::now();
  run_team(run, env_num("BOUNDLOC_TEAM_FLIGHT_S", 12.0));
  if (HasFatalFailure()) return;
  const double wall_s = std::chrono::duration<double>(Clock::now() - wall0).count();
  static const char* names[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
  // Every frame epoch with the team replay's verdict (fault_labels.hpp): its labelled bounds,
  // its tracked history and, through the shared domains, its teammates' epochs beyond q,
  // taken in time order over the team.
  struct Epoch {
    std::uint64_t t_us = 0;  ///< recorded time of its frame
    std::size_t labelled = 0;
    bool over_q = false;
    nlohmann::json line;
  };
  std::vector<std::vector<Epoch>> ep(run.uavs.size());
  std::vector<std::uint64_t> hold(run.uavs.size()), window(run.uavs.size());
  for (std::size_t i = 0; i < run.uavs.size(); ++i) {
    Uav& u = run.uavs[i];
    EXPECT_EQ(u.status, 0) << "robot " << u.id << ": " << u.err;
    std::vector<nlohmann::json> ls;
    {
      std::istringstream in(u.log);
      for (std::string l; std::getline(in, l);)
        if (!l.empty()) ls.push_back(nlohmann::json::parse(l));
    }
    const std::size_t frames = u.frame_t_us.size();
    ASSERT_GE(frames, 5u);
    ASSERT_GE(ls.size(), frames) << "robot " << u.id << ": " << u.err;
    // The time a faulty sample may stay in use after its window (the team replay's rule)
    // with the sending delay at its worst: one frame period after the frame; a shared
    // domain's age limit taken as recorded time (the played one is S times shorter).
    fl::TeamOptions opt;
    opt.send_after_ms = u.frame_period_ms;
    opt.latency_ms = run.radio.latency_ms, opt.jitter_ms = run.radio.jitter_ms;
    hold[i] = fl::label_hold_us(opt, u.max_age_ms, u.max_latency_ms, u.frame_period_ms);
    window[i] = u.domain_max_age_us + hold[i];
    for (std::size_t k = 0; k < frames; ++k) {  // line k is frame k's epoch (aligned camera time)
      const nlohmann::json& l = ls[k];
      ASSERT_TRUE(l.at("image").get<bool>()) << "robot " << u.id << " epoch " << k << ": " << l.dump();
      ASSERT_EQ(l.at("self").get<std::int32_t>(), u.id);
      ASSERT_TRUE(l.contains("inputs")) << l.dump();
      ep[i].push_back({u.frame_t_us[k],
                       fl::labelled_bounds(run.faults, logged_inputs(l.at("inputs")), u.frame_t_us[k], hold[i]), false,
                       l});
    }
  }
  {
    std::vector<std::pair<std::uint64_t, std::pair<std::size_t, std::size_t>>> order;  // (t, (robot, epoch))
    for (std::size_t i = 0; i < ep.size(); ++i)
      for (std::size_t k = 0; k < ep[i].size(); ++k) order.push_back({ep[i][k].t_us, {i, k}});
    std::sort(order.begin(), order.end());
    for (const auto& [t, ik] : order) {
      const auto [i, k] = ik;
      Epoch& e = ep[i][k];
      const bool tracking = e.line.contains("track");
      boundloc::TrackPath path = boundloc::TrackPath::Alone;
      if (tracking)
        for (auto p : {boundloc::TrackPath::Tracked, boundloc::TrackPath::Relaxed, boundloc::TrackPath::Reinit,
                       boundloc::TrackPath::Violation, boundloc::TrackPath::Infeasible})
          if (e.line.at("track").get<std::string>() == boundloc::to_string(p)) path = p;
      e.over_q = fl::epoch_over_q(e.labelled, run.uavs[i].q, tracking, path, k > 0 && ep[i][k - 1].over_q);
      for (std::size_t j = 0; run.uavs[i].share_domain && !e.over_q && j < ep.size(); ++j)
        e.over_q = j != i && fl::teammate_over_q(ep[j], t, window[i]);
    }
  }
  for (std::size_t i = 0; i < run.uavs.size(); ++i) {
    Uav& u = run.uavs[i];
    const std::size_t frames = ep[i].size();
    std::size_t checked = 0, over = 0, teammate_inputs = 0, inside = 0;
    double wx = 0, wy = 0;
    for (std::size_t k = 0; k < frames; ++k) {
      const nlohmann::json& l = ep[i][k].line;
      const std::uint64_t t = ep[i][k].t_us;
      const std::size_t labelled = ep[i][k].labelled;
      for (const auto& p : logged_inputs(l.at("inputs")).image_points) teammate_inputs += p.first != u.id;
      const bool over_q = ep[i][k].over_q;
      if (over_q) {
        ++over;
        continue;
      }
      ASSERT_TRUE(run.truth.count(t) && run.truth[t].count(u.id)) << "no truth at frame " << k;
      const auto& tr = run.truth[t][u.id];
      ++checked;
      const nlohmann::json& own = l.at("robots").at(0);
      ASSERT_EQ(own.at("id").get<std::int32_t>(), u.id);
      const double ts = static_cast<double>(t - fl::kFlightStartUs) * 1e-6;
      if (own.at("hull").is_null()) {
        ADD_FAILURE() << "robot " << u.id << " at " << ts << " s: empty domain with " << labelled
                      << " labelled bounds <= q " << u.q << ": " << l.dump();
        continue;
      }
      const auto& h = own.at("hull");
      bool ok = true;
      for (std::size_t c = 0; c < 6; ++c) {
        const double lo = h.at(names[c]).at(0).get<double>(), hi = h.at(names[c]).at(1).get<double>();
        const bool in_c =
            c == 5 ? boundloc::contains_yaw(boundloc::Interval(lo, hi), tr[c]) : lo <= tr[c] && tr[c] <= hi;
        ok = ok && in_c;
        EXPECT_TRUE(in_c) << "robot " << u.id << " at " << ts << " s: " << names[c] << " truth " << tr[c]
                          << " outside [" << lo << ", " << hi << "], labelled bounds " << labelled << " <= q " << u.q
                          << ": " << l.dump();
      }
      inside += ok;
      wx += h.at("x").at(1).get<double>() - h.at("x").at(0).get<double>();
      wy += h.at("y").at(1).get<double>() - h.at("y").at(0).get<double>();
    }
    EXPECT_GE(checked, frames / 2) << "robot " << u.id << ": most frame epochs are within q by the labels";
    // The two processes really talk: frames sent, delivered, and used.
    EXPECT_GE(u.decoded_sent, frames / 2) << "robot " << u.id << " sent few cooperative frames";
    EXPECT_GT(u.delivered, 0u);
    // ... and decoded by the other node ("coop messages" of its stop line).
    const Uav& v = run.uavs[1 - i];
    const auto cm = v.err.find("coop messages ");
    ASSERT_NE(cm, std::string::npos) << v.err;
    EXPECT_GE(std::strtoul(v.err.c_str() + cm + 14, nullptr, 10), u.delivered / 2) << v.err;
    const auto dom = u.err.find("stopped");
    std::printf(
        "robot %d: %zu frame epochs, %zu within q checked (%zu truth inside), %zu beyond q; mean width x %.3f y %.3f "
        "m; "
        "radio: %zu sent, %zu lost in the labelled window, %zu lost at random, %zu delivered; teammate image points "
        "in its problems %zu\n  %s\n",
        u.id, frames, checked, inside, over, checked ? wx / static_cast<double>(checked) : 0.0,
        checked ? wy / static_cast<double>(checked) : 0.0, u.sent, u.lost_window, u.lost_random, u.delivered,
        teammate_inputs, dom == std::string::npos ? "" : u.err.substr(dom, u.err.find('\n', dom) - dom).c_str());
  }
  std::printf(
      "team of %zu node processes: %.1f s of flight at slowdown %.3g, radio latency %.1f ms jitter %.1f ms loss %.3f, "
      "%.1f s wall\n",
      run.uavs.size(), env_num("BOUNDLOC_TEAM_FLIGHT_S", 12.0), run.slow, run.radio.latency_ms, run.radio.jitter_ms,
      run.radio.loss, wall_s);
}

}  // namespace
}  // namespace team_nodes_test
