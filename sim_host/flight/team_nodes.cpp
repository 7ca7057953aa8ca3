// SPDX-License-Identifier: Apache-2.0
#include "team_nodes.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "boundloc/codec/coop.hpp"
#include "boundloc/interval_angle.hpp"
#include "boundloc/pipeline/epoch_assembler.hpp"
#include "fault_labels.hpp"
#include "mcap.hpp"

namespace boundloc::flight {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string slurp(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}

/// Writes a recorded JPEG frame as given, or decoded to a binary PGM (P5).
bool write_frame(const fs::path& base, const std::vector<std::uint8_t>& jpeg, bool pgm) {
  if (!pgm) {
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

/// Sets `key = value` in a node configuration (replaced, or appended when missing).
void set_key(std::string& conf, const std::string& key, const std::string& value) {
  const auto p = conf.find("\n" + key + " =");
  if (p == std::string::npos) {
    if (!conf.empty() && conf.back() != '\n') conf += '\n';
    conf += key + " = " + value + "\n";
    return;
  }
  const auto e = conf.find('\n', p + 1);
  conf.replace(p + 1, e - p - 1, key + " = " + value);
}
double get_key(const std::string& conf, const std::string& key) {
  const auto p = conf.find("\n" + key + " =");
  return p == std::string::npos ? std::nan("") : std::strtod(conf.c_str() + p + key.size() + 3, nullptr);
}

/// Length of the cooperative frame at the start of buf (0: not whole yet), from its header
/// (magic B1 0C, body_len at 6, CRC, a 13-byte signature when flag bit 7 is set).
std::size_t coop_frame_len(const std::vector<std::uint8_t>& b) {
  if (b.size() < codec::kCoopHeaderLen) return 0;
  const std::size_t body = static_cast<std::size_t>(b[6]) | (static_cast<std::size_t>(b[7]) << 8);
  const std::size_t n = 8 + body + 2 + ((b[16] & 0x80u) != 0 ? codec::kCoopSignatureLen : 0);
  return b.size() >= n ? n : 0;
}

const std::string* entry(const std::map<std::string, std::map<std::string, std::string>>& md, const std::string& name,
                         const std::string& key) {
  const auto it = md.find(name);
  if (it == md.end()) return nullptr;
  const auto jt = it->second.find(key);
  return jt == it->second.end() ? nullptr : &jt->second;
}

/// The problem's inputs as the node logged them (node::epoch_json "inputs").
EpochInputs logged_inputs(const nlohmann::json& in) {
  EpochInputs e;
  for (const auto& b : in.at("base")) e.base_ranges.push_back(b.get<std::int32_t>());
  for (const auto& l : in.at("inter"))
    e.inter_ranges.emplace_back(l.at(0).get<std::int32_t>(), l.at(1).get<std::int32_t>());
  for (const auto& r : in.at("points"))
    for (std::size_t k = 1; k < r.size(); ++k)
      e.image_points.emplace_back(r.at(0).get<std::int32_t>(), r.at(k).get<std::int32_t>());
  return e;
}

/// The outliers a node logged (node::epoch_json "outliers").
std::vector<MeasurementId> logged_outliers(const nlohmann::json& l) {
  std::vector<MeasurementId> v;
  if (!l.contains("outliers")) return v;
  for (const auto& o : l.at("outliers")) {
    MeasurementId m;
    if (o.contains("point")) {
      m.kind = MeasurementId::Kind::ImagePoint;
      m.robot = o.at("point").at(0).get<std::int32_t>();
      m.landmark = o.at("point").at(1).get<std::int32_t>();
    } else if (o.contains("base")) {
      m.kind = MeasurementId::Kind::RangeToBase;
      m.robot = o.at("base").get<std::int32_t>();
    } else {
      m.kind = MeasurementId::Kind::InterRange;
      m.a = o.at("inter").at(0).get<std::int32_t>();
      m.b = o.at("inter").at(1).get<std::int32_t>();
    }
    v.push_back(m);
  }
  return v;
}

/// An epoch without image is given the recorded truth sample this close to its time (the
/// rounding of the played-to-recorded mapping; at 3 m/s, 0.15 mm), else no truth.
constexpr std::uint64_t kGapTruthToleranceUs = 50;

std::vector<nlohmann::json> log_lines(const std::string& log) {
  std::vector<nlohmann::json> ls;
  std::istringstream in(log);
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) ls.push_back(nlohmann::json::parse(l, nullptr, false));
  return ls;
}

}  // namespace

bool run_team_nodes(const std::string& mcap_path, const TeamNodesOptions& opt, TeamNodesRun& run, std::string& err) {
  const double slow = std::max(1.0, opt.slowdown);
  mcap::Reader rec;
  if (!rec.open(mcap_path)) {
    err = mcap_path + ": " + rec.error();
    return false;
  }
  std::map<std::string, std::map<std::string, std::string>> md;
  for (const auto& m : rec.metadata()) md[m.name] = m.entries;
  const std::string* faults = entry(md, "boundloc.faults", "faults");
  if (!parse_faults(faults != nullptr ? faults->c_str() : nullptr, run.faults, err)) return false;
  const std::string *robots = entry(md, "boundloc.flight", "robots"),
                    *calib = entry(md, "boundloc.flight", "calibration"),
                    *lm = entry(md, "boundloc.flight", "landmarks");
  if (robots == nullptr || calib == nullptr || lm == nullptr) {
    err = mcap_path + ": no team flight metadata (boundloc.flight: robots, calibration, landmarks)";
    return false;
  }
  std::vector<std::string> confs;
  std::istringstream ids(*robots);
  for (int id; ids >> id;) {
    const std::string name = "boundloc.flight.robot" + std::to_string(id);
    const std::string *conf = entry(md, name, "node_config"), *uwb = entry(md, name, "uwb_topic"),
                      *ap = entry(md, name, "autopilot_topic"), *cam = entry(md, name, "camera_topic"),
                      *off = entry(md, name, "clock_offset_us");
    if (conf == nullptr || uwb == nullptr || ap == nullptr || cam == nullptr || off == nullptr) {
      err = mcap_path + ": " + name + ": needs node_config, uwb_topic, autopilot_topic, camera_topic, clock_offset_us";
      return false;
    }
    NodeProcess& u = run.nodes.emplace_back();
    u.id = id;
    u.uwb_topic = *uwb, u.ap_topic = *ap, u.cam_topic = *cam;
    u.clock_offset_us = opt.own_clocks ? std::strtoll(off->c_str(), nullptr, 10) : 0;
    confs.push_back(*conf);
  }
  if (run.nodes.size() < 2) {
    err = mcap_path + ": boundloc.flight: robots: a team needs two robots or more";
    return false;
  }
  std::map<std::uint16_t, std::string> topic;
  for (const auto& [id, c] : rec.channels()) topic[id] = c.topic;
  run.t0 = ~0ull;
  std::uint64_t t_last = 0;
  for (const auto& m : rec.messages()) {
    run.t0 = std::min(run.t0, m.log_time_ns / 1000);
    t_last = std::max(t_last, m.log_time_ns / 1000);
  }
  if (run.t0 == ~0ull) {
    err = mcap_path + ": no messages";
    return false;
  }
  const std::uint64_t t0 = run.t0;
  run.played_s = opt.seconds > 0 ? std::min(opt.seconds, static_cast<double>(t_last + 1 - t0) * 1e-6)
                                 : static_cast<double>(t_last + 1 - t0) * 1e-6;
  const std::uint64_t t_end = t0 + static_cast<std::uint64_t>(std::llround(run.played_s * 1e6));
  auto stretched = [&](std::uint64_t t_us) {  // recorded time -> played offset from t0, µs
    return static_cast<std::uint64_t>(std::llround(static_cast<double>(t_us - t0) * slow));
  };
  const fs::path base = opt.work_dir.empty() ? fs::temp_directory_path() : fs::path(opt.work_dir);
  const std::string tag = std::to_string(::getpid());
  for (NodeProcess& u : run.nodes) {
    u.dir = (base / ("boundloc-team-nodes-" + tag + "-" + std::to_string(u.id))).string();
    std::error_code ec;
    fs::remove_all(u.dir, ec);
    fs::create_directories(fs::path(u.dir) / "frames", ec);
    if (ec) {
      err = "cannot create " + u.dir + ": " + ec.message();
      return false;
    }
    if (!u.uwb.open() || !u.ap.open() || !u.coop.open()) {
      err = "openpty failed";
      return false;
    }
    std::ofstream(fs::path(u.dir) / "calibration.yaml") << *calib;
    std::ofstream(fs::path(u.dir) / "landmarks.txt") << *lm;
  }
  // Frames per robot (named by their played time), and the truth.
  for (const auto& m : rec.messages()) {
    const std::uint64_t t = m.log_time_ns / 1000;
    if (t >= t_end) continue;
    const std::string& tp = topic[m.channel_id];
    if (tp == "/truth") {
      const auto j = nlohmann::json::parse(std::string(m.data.begin(), m.data.end()), nullptr, false);
      static const char* names[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
      if (!j.is_object() || !j.contains("robots")) {
        err = mcap_path + ": /truth: not a truth sample at " + std::to_string(t) + " us";
        return false;
      }
      for (const auto& r : j.at("robots")) {
        std::array<double, 6> p{};
        for (std::size_t k = 0; k < 6; ++k) p[k] = r.value(names[k], std::nan(""));
        run.truth[t][r.value("id", -1)] = p;
      }
      continue;
    }
    for (NodeProcess& u : run.nodes)
      if (tp == u.cam_topic) {
        u.frame_t_us.push_back(t);
        if (!write_frame(fs::path(u.dir) / "frames" / std::to_string(t0 + stretched(t)), m.data, opt.pgm_frames)) {
          err = mcap_path + ": " + tp + ": a frame that is not a JPEG image at " + std::to_string(t) + " us";
          return false;
        }
      }
  }
  // Each node's configuration: its ptys, frames, clock and log; speeds and times scaled
  // to the played pace.
  auto ms = [&](double v) { return std::to_string(static_cast<long>(std::lround(v * slow))); };
  for (std::size_t i = 0; i < run.nodes.size(); ++i) {
    NodeProcess& u = run.nodes[i];
    std::string conf;
    {
      std::istringstream in(confs[i]);
      for (std::string l; std::getline(in, l);)
        if (!opt.alone || (l.rfind("teammate", 0) != 0 && l.rfind("coop_port", 0) != 0)) conf += l + "\n";
    }
    set_key(conf, "uwb_port", u.uwb.slave_path() + " 921600");
    set_key(conf, "autopilot_port", u.ap.slave_path() + " 921600");
    if (!opt.alone) set_key(conf, "coop_port", u.coop.slave_path() + " 115200");
    set_key(conf, "camera", "folder:" + (fs::path(u.dir) / "frames").string());
    set_key(conf, "camera_time", "aligned");
    set_key(conf, "calibration", (fs::path(u.dir) / "calibration.yaml").string());
    set_key(conf, "landmarks", (fs::path(u.dir) / "landmarks.txt").string());
    set_key(conf, "log", (fs::path(u.dir) / "epochs.jsonl").string());
    set_key(conf, "clock_offset_ms", std::to_string(static_cast<double>(u.clock_offset_us) / 1000.0));
    for (const char* k : {"max_speed_mps", "max_vertical_speed_mps", "max_angular_rate_rps"}) {
      const double v = get_key(conf, k);
      if (std::isnan(v)) {
        err = "robot " + std::to_string(u.id) + " node_config: " + k + " missing";
        return false;
      }
      char b[64];
      std::snprintf(b, sizeof b, "%.17g", v / slow);
      set_key(conf, k, b);
    }
    // Receive times are taken by the node's reader thread on a loaded machine: 100 ms
    // (played) of transport latency; the age and period are the flight's, stretched.
    set_key(conf, "max_latency_ms", "100");
    set_key(conf, "max_age_ms", ms(400));
    set_key(conf, "frame_period_ms", ms(200));
    const double q = get_key(conf, "max_outliers");
    u.q = std::isnan(q) ? 0u : static_cast<std::uint32_t>(q);
    u.max_age_ms = 400, u.max_latency_ms = 100, u.frame_period_ms = 200;  // recorded time (latency: at most)
    const double hal = get_key(conf, "horizontal_alert_limit_m"), val = get_key(conf, "vertical_alert_limit_m");
    u.hal_m = std::isnan(hal) ? 0.0 : hal, u.val_m = std::isnan(val) ? 0.0 : val;
    const pipeline::AssemblerConfig defaults;
    const double share = get_key(conf, "coop_share_domain"), age = get_key(conf, "coop_domain_max_age_ms");
    u.share_domain = std::isnan(share) ? defaults.share_domain : share != 0.0;
    u.domain_max_age_us = std::isnan(age) ? defaults.domain_max_age_us : static_cast<std::uint64_t>(age * 1000.0);
    std::ofstream(fs::path(u.dir) / "node.conf") << conf;
  }
  // Start the nodes.
  for (NodeProcess& u : run.nodes) {
    std::vector<std::string> args = opt.emulator;
    args.push_back(opt.node_exe);
    args.push_back((fs::path(u.dir) / "node.conf").string());
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    const std::string errf = (fs::path(u.dir) / "stderr.txt").string();
    u.pid = fork();
    if (u.pid == 0) {
      const int fd = ::open(errf.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(fd, 2);
      execvp(argv[0], argv.data());
      const std::string m = std::string("cannot run ") + argv[0] + ": " + std::strerror(errno) + "\n";
      (void)!::write(2, m.data(), m.size());
      _exit(127);
    }
    if (u.pid < 0) {
      err = "fork failed";
      return false;
    }
  }
  auto stop_all = [&]() {
    for (NodeProcess& u : run.nodes)
      if (u.pid > 0) kill(u.pid, SIGTERM);
    for (NodeProcess& u : run.nodes) {
      if (u.pid <= 0) continue;
      int st = 0;
      waitpid(u.pid, &st, 0);
      u.status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
      u.pid = -1;
    }
  };
  for (NodeProcess& u : run.nodes) {
    bool up = false;
    for (int i = 0; !up && i < static_cast<int>(300 * slow); ++i) {
      up = slurp((fs::path(u.dir) / "stderr.txt").string()).find("boundloc-node: running") != std::string::npos;
      int st = 0;
      if (!up && ::waitpid(u.pid, &st, WNOHANG) == u.pid) {  // it exited before running
        u.pid = -1;
        break;
      }
      if (!up) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    if (!up) {
      stop_all();
      err = "robot " + std::to_string(u.id) +
            "'s node did not start: " + slurp((fs::path(u.dir) / "stderr.txt").string());
      return false;
    }
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const auto wall0 = Clock::now();
  auto recorded_now = [&]() {  // recorded time of the play's present
    const double us =
        static_cast<double>(std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - wall0).count());
    return t0 + static_cast<std::uint64_t>(us / slow);
  };
  // The radio: reads each node's coop master, frames it, and delivers each frame to the
  // other nodes after the model's delay (or drops it); also drains the autopilot links.
  std::atomic<bool> radio_stop{false};
  std::thread radio([&] {
    struct Pending {
      Clock::time_point at;
      std::vector<std::uint8_t> bytes;
    };
    std::mt19937 rng(opt.radio.seed);
    const std::size_t n = run.nodes.size();
    std::vector<std::vector<std::uint8_t>> rx(n);
    std::vector<std::deque<Pending>> to(n);  // per receiver, in order
    std::uint8_t b[4096];
    while (!radio_stop.load()) {
      std::vector<pollfd> fds;
      for (NodeProcess& u : run.nodes)
        fds.push_back({u.coop.master_fd(), POLLIN, 0}), fds.push_back({u.ap.master_fd(), POLLIN, 0});
      (void)::poll(fds.data(), fds.size(), 1);
      for (std::size_t i = 0; i < n; ++i) {
        NodeProcess& u = run.nodes[i];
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
            codec::CoopDecoder d;
            struct Count final : codec::CoopSink {
              std::int32_t id = 0;
              std::size_t n = 0;
              void on_coop(const codec::CoopMessage& m, std::uint64_t) noexcept override { n += m.robot_id == id; }
            } c;
            c.id = u.id;
            d.feed(std::span<const std::uint8_t>(frame.data(), frame.size()), 0, c);
            u.decoded_sent += c.n;
          }
          const std::uint64_t t_rec = recorded_now();
          for (std::size_t j = 0; j < n; ++j) {
            if (j == i) continue;
            ++u.sent;
            double delay_ms = 0.0;
            const LinkFate fate = radio_fate(run.faults, u.id, run.nodes[j].id, t_rec, opt.radio.latency_ms,
                                             opt.radio.jitter_ms, opt.radio.loss, rng, delay_ms);
            if (fate == LinkFate::LostInWindow) {
              ++u.lost_window;
              continue;
            }
            if (fate == LinkFate::LostAtRandom) {
              ++u.lost_random;
              continue;
            }
            const double delay_us = delay_ms * 1000.0 * slow;
            Clock::time_point at = Clock::now() + std::chrono::microseconds(static_cast<long long>(delay_us));
            if (!to[j].empty()) at = std::max(at, to[j].back().at);  // one radio UART: in order
            to[j].push_back({at, frame});
            ++u.delivered;
          }
        }
      }
      for (std::size_t j = 0; j < n; ++j)
        while (!to[j].empty() && to[j].front().at <= Clock::now()) {
          (void)run.nodes[j].coop.write_all(to[j].front().bytes.data(), to[j].front().bytes.size());
          to[j].pop_front();
        }
    }
  });
  // Feed every UAV's UWB and autopilot streams at the recorded pace.
  bool write_ok = true;
  std::uint64_t next_report = t0 + 2'000'000;
  for (const auto& m : rec.messages()) {
    const std::uint64_t t = m.log_time_ns / 1000;
    if (t >= t_end) break;
    const std::string& tp = topic[m.channel_id];
    platform::PtyPair* p = nullptr;
    for (NodeProcess& u : run.nodes) {
      if (tp == u.uwb_topic) p = &u.uwb;
      else if (tp == u.ap_topic) p = &u.ap;
    }
    if (p == nullptr) continue;
    std::this_thread::sleep_until(wall0 + std::chrono::microseconds(stretched(t)));
    write_ok = p->write_all(m.data.data(), m.data.size()) && write_ok;
    if (opt.progress && t >= next_report) {
      char b[96];
      std::snprintf(b, sizeof b, "played %.1f of %.1f s of the flight", static_cast<double>(t - t0) * 1e-6,
                    run.played_s);
      opt.progress(b);
      next_report += 2'000'000;
    }
  }
  // Let the nodes finish their frames, then stop them.
  for (int i = 0; i < static_cast<int>(150 * slow); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    bool all = true;
    for (NodeProcess& u : run.nodes) {
      const std::string log = slurp((fs::path(u.dir) / "epochs.jsonl").string());
      std::size_t frames = 0;  // frame epochs (gaps add epochs without image)
      for (auto p = log.find("\"image\":true"); p != std::string::npos; p = log.find("\"image\":true", p + 1)) ++frames;
      all = all && frames >= u.frame_t_us.size() &&
            static_cast<std::size_t>(std::count(log.begin(), log.end(), '\n')) >= u.frame_t_us.size() + 1;
    }
    if (all) break;
  }
  stop_all();
  radio_stop = true;
  radio.join();
  run.wall_s = std::chrono::duration<double>(Clock::now() - wall0).count();
  for (NodeProcess& u : run.nodes) {
    u.log = slurp((fs::path(u.dir) / "epochs.jsonl").string());
    u.err = slurp((fs::path(u.dir) / "stderr.txt").string());
    std::error_code ec;
    if (!opt.keep) fs::remove_all(u.dir, ec);
  }
  if (!write_ok) {
    err = "a node's pty did not take the recorded bytes";
    return false;
  }
  return true;
}

bool last_clock_bound(const NodeProcess& n, std::int32_t teammate, double& lo_s, double& hi_s) {
  const std::vector<nlohmann::json> ls = log_lines(n.log);
  for (auto it = ls.rbegin(); it != ls.rend(); ++it) {
    if (!it->is_object() || !it->contains("clocks")) continue;
    for (const auto& c : it->at("clocks"))
      if (c.at(0).get<std::int32_t>() == teammate && !c.at(1).is_null()) {
        lo_s = c.at(1).get<double>(), hi_s = c.at(2).get<double>();
        return true;
      }
  }
  return false;
}

bool team_nodes_summary(const TeamNodesRun& run, const TeamNodesOptions& opt, TeamSummary& out, std::string& err) {
  out = TeamSummary{};
  out.faults = run.faults;
  static const char* names[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
  const std::size_t n = run.nodes.size();
  std::vector<std::vector<nlohmann::json>> lines(n);
  std::vector<std::uint64_t> hold(n), window(n);
  try {
    for (std::size_t i = 0; i < n; ++i) {
      const NodeProcess& u = run.nodes[i];
      out.link_sent += u.sent, out.link_lost_window += u.lost_window, out.link_lost_random += u.lost_random;
      out.link_delivered += u.delivered;
      const auto cm = u.err.find("coop messages ");
      if (cm != std::string::npos) out.link_decoded += std::strtoul(u.err.c_str() + cm + 14, nullptr, 10);
      TeamRobot& r = out.robots.emplace_back();
      r.id = u.id, r.q = u.q, r.hal_m = u.hal_m, r.val_m = u.val_m;
      const auto stop = u.err.find("stopped:");
      r.assembler_line = stop == std::string::npos ? "node: no stop line (exit " + std::to_string(u.status) + ")"
                                                   : "node " + u.err.substr(stop, u.err.find('\n', stop) - stop);
      lines[i] = log_lines(u.log);
      if (lines[i].size() < u.frame_t_us.size()) {
        err = "robot " + std::to_string(u.id) + ": " + std::to_string(lines[i].size()) + " epochs logged for " +
              std::to_string(u.frame_t_us.size()) + " frames: " + u.err;
        return false;
      }
      // The time a faulty sample may stay in use after its window (the team replay's rule)
      // with the sending delay at its worst: one frame period after the frame; a shared
      // domain's age limit taken as recorded time (the played one is S times shorter).
      TeamOptions to;
      to.send_after_ms = u.frame_period_ms;
      to.latency_ms = opt.radio.latency_ms, to.jitter_ms = opt.radio.jitter_ms;
      hold[i] = label_hold_us(to, u.max_age_ms, u.max_latency_ms, u.frame_period_ms);
      window[i] = u.domain_max_age_us + hold[i];
      // The lines up to the last frame's epoch: each frame's epoch in order, and epochs
      // without image (gaps in the recording) put back on recorded time from the frame
      // epoch before them (the node's stamps differ by S x the recorded ones); the lines
      // after the last frame (end of stream, the node's own pace) are not read.
      std::size_t k = 0;  // frames seen
      std::uint64_t frame_log_us = 0;
      std::vector<nlohmann::json> kept;
      for (std::size_t j = 0; j < lines[i].size() && k < u.frame_t_us.size(); ++j) {
        const nlohmann::json& l = lines[i][j];
        const std::string where = "robot " + std::to_string(u.id) + " epoch " + std::to_string(j) + ": ";
        if (!l.is_object() || l.at("self").get<std::int32_t>() != u.id || !l.contains("inputs")) {
          err = where + "not its epoch: " + l.dump();
          return false;
        }
        TeamEpoch e;
        e.have_image = l.at("image").get<bool>();
        const std::uint64_t t_log = l.at("t_us").get<std::uint64_t>();
        if (e.have_image) {
          e.t_us = u.frame_t_us[k++];
          frame_log_us = t_log;
        } else {
          if (k == 0 || t_log <= frame_log_us) {
            err = where + "an epoch without image before a frame's or out of order: " + l.dump();
            return false;
          }
          const auto rec = static_cast<std::uint64_t>(
              std::llround(static_cast<double>(t_log - frame_log_us) / std::max(1.0, opt.slowdown)));
          e.t_us = u.frame_t_us[k - 1] + rec;
          if (e.t_us >= u.frame_t_us[k]) {
            err = where + "an epoch without image at or after the next frame: " + l.dump();
            return false;
          }
          // The node stamps gaps on the frames' ticks, where the recording has the truth;
          // only the mapping's rounding is forgiven (kGapTruthToleranceUs).
          const auto tt = run.truth.lower_bound(e.t_us > kGapTruthToleranceUs ? e.t_us - kGapTruthToleranceUs : 0);
          if (tt != run.truth.end() && tt->first <= e.t_us + kGapTruthToleranceUs) e.t_us = tt->first;
        }
        kept.push_back(l);
        e.tags = l.at("tags").get<std::size_t>();
        e.labelled = labelled_bounds(run.faults, logged_inputs(l.at("inputs")), e.t_us, hold[i]);
        for (const MeasurementId& m : logged_outliers(l)) {
          ++e.named;
          e.named_labelled += label_covers(run.faults, m, e.t_us, hold[i]);
        }
        const nlohmann::json& own = l.at("robots").empty() ? nlohmann::json() : l.at("robots").at(0);
        e.empty = own.is_null() || own.at("hull").is_null();
        if (!e.empty) {
          for (std::size_t c = 0; c < 6; ++c) {
            e.h[c][0] = own.at("hull").at(names[c]).at(0).get<double>();
            e.h[c][1] = own.at("hull").at(names[c]).at(1).get<double>();
            e.est[c] = own.at("estimate").at(c).get<double>();
          }
        }
        if (l.contains("integrity")) {
          const auto& in = l.at("integrity");
          e.hpl = in.at("hpl_m").is_null() ? 0.0 : in.at("hpl_m").get<double>();
          e.vpl = in.at("vpl_m").is_null() ? 0.0 : in.at("vpl_m").get<double>();
          e.flag = in.at("flag").get<bool>();
        }
        const auto tt = run.truth.find(e.t_us);
        if (tt != run.truth.end() && tt->second.count(u.id)) {
          e.have_truth = true;
          const auto& tr = tt->second.at(u.id);
          for (std::size_t c = 0; c < 6; ++c) e.truth[c] = tr[c];
          e.inside = !e.empty;
          for (std::size_t c = 0; c < 5 && e.inside; ++c) e.inside = e.h[c][0] <= tr[c] && tr[c] <= e.h[c][1];
          if (e.inside) e.inside = contains_yaw(Interval(e.h[5][0], e.h[5][1]), tr[5]);
        }
        r.epochs.push_back(e);
      }
      if (k < u.frame_t_us.size()) {
        err = "robot " + std::to_string(u.id) + ": " + std::to_string(k) + " frame epochs logged for " +
              std::to_string(u.frame_t_us.size()) + " frames: " + u.err;
        return false;
      }
      lines[i] = std::move(kept);  // line k is epoch k from here on
      double lo = 0, hi = 0;
      for (const NodeProcess& v : run.nodes) {
        if (v.id == u.id) continue;
        char b[128];
        if (last_clock_bound(u, v.id, lo, hi))
          std::snprintf(b, sizeof b, "; clock of robot %d - own in [%.4f, %.4f] s (true %.4f s)", v.id, lo, hi,
                        static_cast<double>(v.clock_offset_us - u.clock_offset_us) * 1e-6);
        else std::snprintf(b, sizeof b, "; clock of robot %d unknown", v.id);
        r.assembler_line += b;
      }
    }
  } catch (const std::exception& e) {
    err = std::string("a node's epoch log: ") + e.what();
    return false;
  }
  // The verdicts beyond q, in time order over the team (a teammate's epoch beyond q counts
  // for the epochs that may use its shared domain).
  std::vector<std::pair<std::uint64_t, std::pair<std::size_t, std::size_t>>> order;  // (t, (robot, epoch))
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = 0; k < out.robots[i].epochs.size(); ++k)
      order.push_back({out.robots[i].epochs[k].t_us, {i, k}});
  std::sort(order.begin(), order.end());
  for (const auto& [t, ik] : order) {
    const auto [i, k] = ik;
    TeamEpoch& e = out.robots[i].epochs[k];
    const nlohmann::json& l = lines[i][k];
    const bool tracking = l.contains("track");
    TrackPath path = TrackPath::Alone;
    if (tracking)
      for (auto p :
           {TrackPath::Tracked, TrackPath::Relaxed, TrackPath::Reinit, TrackPath::Violation, TrackPath::Infeasible})
        if (l.at("track").get<std::string>() == to_string(p)) path = p;
    e.over_q = epoch_over_q(e.labelled, run.nodes[i].q, tracking, path, k > 0 && out.robots[i].epochs[k - 1].over_q);
    for (std::size_t j = 0; run.nodes[i].share_domain && !e.over_q && j < n; ++j)
      e.over_q = j != i && teammate_over_q(out.robots[j].epochs, t, window[i]);
  }
  return true;
}

}  // namespace boundloc::flight
