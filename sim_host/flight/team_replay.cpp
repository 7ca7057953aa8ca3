// SPDX-License-Identifier: Apache-2.0
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <queue>
#include <random>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "boundloc/camera/image_point.hpp"
#include "boundloc/codec/coop.hpp"
#include "boundloc/interval_angle.hpp"
#include "boundloc/node/frame_pipeline.hpp"
#include "boundloc/node/node.hpp"
#include "boundloc/platform/camera/camera_files.hpp"
#include "boundloc/platform/node/node.hpp"
#include "boundloc/platform/posix_clock.hpp"
#include "boundloc/platform/serial_port.hpp"
#include "mcap.hpp"
#include "recording_check.hpp"
#include "replay.hpp"
#include "fault_labels.hpp"
#include "team.hpp"

namespace boundloc::flight {

std::uint64_t label_hold_us(const TeamOptions& opt, double max_age_ms, double max_latency_ms, double frame_period_ms) {
  const double ms = max_age_ms + max_latency_ms + opt.send_after_ms + opt.latency_ms + opt.jitter_ms + frame_period_ms;
  return static_cast<std::uint64_t>(std::ceil(ms * 1000.0));
}

namespace {

const char* meta(const mcap::Metadata* m, const char* key) {
  if (m == nullptr) return nullptr;
  const auto it = m->entries.find(key);
  return it == m->entries.end() ? nullptr : it->second.c_str();
}

/// Removes the teammate lines of a node configuration (the robot alone).
std::string without_teammates(const std::string& conf) {
  std::istringstream in(conf);
  std::string out;
  for (std::string l; std::getline(in, l);)
    if (l.rfind("teammate", 0) != 0) out += l + "\n";
  return out;
}

/// A node's radio: its UART is a pty pair, read by the real serial driver on the slave side.
struct Radio {
  platform::PtyPair pty;
  platform::PosixClock clock;
  std::unique_ptr<platform::PosixSerialPort> port;
};

struct Member {
  std::int32_t id = 0;
  std::int64_t clock_off_us = 0;
  std::string uwb_topic, ap_topic, cam_topic;
  node::NodeConfig cfg, alone_cfg;
  std::unique_ptr<node::Node> node, alone;
  std::unique_ptr<Radio> radio;  ///< teammates' frames in, through a pty
  codec::CoopDecoder rx;         ///< and the coop codec
  std::uint16_t seq = 0;
  std::set<std::uint64_t> frame_times;  ///< log times of this robot's camera frames
  std::uint64_t hold_us = 0;
};

struct Delivery {
  std::uint64_t t_us;  ///< log clock
  std::size_t to;
  std::vector<std::uint8_t> bytes;
  bool operator>(const Delivery& o) const { return t_us > o.t_us; }
};

class TeamObserver final : public replay::ReplayObserver {
 public:
  TeamObserver(std::vector<Member>& team, const TeamOptions& opt, TeamSummary& sum, std::FILE* log)
      : team_(team), opt_(opt), sum_(sum), log_(log), rng_(opt.link_seed) {
    for (std::size_t i = 0; i < team_.size(); ++i) {
      topic_robot_[team_[i].uwb_topic] = static_cast<int>(i);
      topic_robot_[team_[i].ap_topic] = static_cast<int>(i);
      cam_robot_[team_[i].cam_topic] = static_cast<int>(i);
    }
  }
  void on_serial_message(const std::string& topic, std::uint64_t t_us) override {
    flush(t_us);
    const auto it = topic_robot_.find(topic);
    cur_ = it == topic_robot_.end() ? -1 : it->second;  // the recorded coop channel is robot 1's alone
  }
  void on_attitude(const hal::AttitudeSample& s) noexcept override {
    if (cur_ < 0) return;
    hal::AttitudeSample x = s;
    shift(x);
    feed([&](node::Node& n) { n.sink().on_attitude(x); });
  }
  void on_altitude(const hal::AltitudeSample& s) noexcept override {
    if (cur_ < 0) return;
    hal::AltitudeSample x = s;
    shift(x);
    feed([&](node::Node& n) { n.sink().on_altitude(x); });
  }
  void on_range(const hal::RangeSample& s) noexcept override {
    if (cur_ < 0) return;
    hal::RangeSample x = s;
    shift(x);
    feed([&](node::Node& n) { n.sink().on_range(x); });
  }
  void on_truth(std::uint64_t t_us, const std::string& json) override {
    try {
      const auto j = nlohmann::json::parse(json);
      auto& row = truth_[t_us];
      for (const auto& r : j.at("robots")) {
        std::array<double, 6> p{};
        static const char* names[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
        for (int k = 0; k < 6; ++k) p[static_cast<std::size_t>(k)] = r.value(names[k], 0.0);
        row[r.value("id", -1)] = p;
      }
    } catch (...) {}
  }
  void on_camera_frame(const std::string& topic, std::uint64_t t_us, const std::vector<std::uint8_t>& data) override {
    flush(t_us);
    const auto it = cam_robot_.find(topic);
    if (it == cam_robot_.end()) return;
    cv::Mat img;
    try {
      img = cv::imdecode(data, cv::IMREAD_GRAYSCALE);
    } catch (const cv::Exception&) {}
    run_epoch(static_cast<std::size_t>(it->second), t_us, img.empty() ? nullptr : &img);
  }
  void on_epoch(std::uint64_t t_us) override {
    flush(t_us);
    for (std::size_t i = 0; i < team_.size(); ++i)  // no frame at this period: an epoch on the other sensors
      if (!team_[i].frame_times.count(t_us)) run_epoch(i, t_us, nullptr);
  }
  void on_end() override { flush(~0ull); }

  /// Truth of robot id at log time t (nullptr: none).
  const std::array<double, 6>* truth(std::uint64_t t, std::int32_t id) const {
    const auto it = truth_.find(t);
    if (it == truth_.end()) return nullptr;
    const auto jt = it->second.find(id);
    return jt == it->second.end() ? nullptr : &jt->second;
  }

 private:
  template <class S>
  void shift(S& s) const {
    const std::int64_t o = team_[static_cast<std::size_t>(cur_)].clock_off_us;
    s.t_rx_us = static_cast<std::uint64_t>(static_cast<std::int64_t>(s.t_rx_us) + o);
    s.t_sample_us = static_cast<std::uint64_t>(static_cast<std::int64_t>(s.t_sample_us) + o);
  }
  template <class F>
  void feed(F f) {
    Member& m = team_[static_cast<std::size_t>(cur_)];
    f(*m.node);
    if (m.alone) f(*m.alone);
  }
  /// Delivers the link's frames due by t_us (log clock) to their receivers' decoders.
  void flush(std::uint64_t t_us) {
    while (!queue_.empty() && queue_.top().t_us <= t_us) {
      const Delivery d = queue_.top();
      queue_.pop();
      Member& r = team_[d.to];
      struct Sink final : codec::CoopSink {
        node::Node* n = nullptr;
        std::size_t* decoded = nullptr;
        void on_coop(const codec::CoopMessage& m, std::uint64_t t) noexcept override {
          ++*decoded;
          n->sink().on_coop(m, t);
        }
      } sink;
      sink.n = r.node.get();
      sink.decoded = &sum_.link_decoded;
      const auto t_rx = static_cast<std::uint64_t>(static_cast<std::int64_t>(d.t_us) + r.clock_off_us);
      // Through the receiver's radio UART: the pty, then the serial driver, then the codec.
      if (!r.radio->pty.write_all(d.bytes.data(), d.bytes.size())) {
        ++sum_.link_pty_errors;
        continue;
      }
      std::uint8_t buf[1024];
      std::size_t got = 0;
      for (int tries = 0; got < d.bytes.size() && tries < 400; ++tries) {
        std::size_t n = 0;
        std::uint64_t t_wall = 0;
        const hal::IoStatus st =
            r.radio->port->read(std::span<std::uint8_t>(buf, std::min(sizeof buf, d.bytes.size() - got)), n, t_wall, 5);
        if (st == hal::IoStatus::Ok) {
          got += n;
          r.rx.feed(std::span<const std::uint8_t>(buf, n), t_rx, sink);
        } else if (st != hal::IoStatus::Timeout) {
          break;
        }
      }
      if (got < d.bytes.size()) ++sum_.link_pty_errors;
      ++sum_.link_delivered;
    }
  }
  void run_epoch(std::size_t i, std::uint64_t t_us, const cv::Mat* img) {
    Member& m = team_[i];
    const std::uint64_t t_own = static_cast<std::uint64_t>(static_cast<std::int64_t>(t_us) + m.clock_off_us);
    node::EpochReport rep;
    m.node->epoch(t_own, img, clock_, opt_.use_deadline ? m.cfg.deadline_us() : 0, rep);
    TeamEpoch e;
    e.t_us = t_us;
    e.have_image = rep.have_image;
    e.tags = rep.observe.used;
    const Result& r = *rep.result;
    const bool feasible = r.status != SolveStatus::Infeasible && r.status != SolveStatus::InvalidProblem;
    e.empty = !feasible || r.robots.size() == 0 || r.robots[0].hull[0].is_empty();
    if (!e.empty)
      for (std::size_t k = 0; k < 6; ++k) {
        e.h[k][0] = r.robots[0].hull[k].lb();
        e.h[k][1] = r.robots[0].hull[k].ub();
      }
    Pose est{};
    const Integrity in = node::own_integrity(rep, m.cfg.alert_limits, est);
    for (std::size_t k = 0; k < 6; ++k) e.est[k] = est[k];
    e.hpl = in.hpl_m, e.vpl = in.vpl_m, e.flag = in.flag;
    if (rep.problem != nullptr) e.labelled = labelled_bounds(sum_.faults, *rep.problem, t_us, m.hold_us);
    {
      const auto& past = sum_.robots[i].epochs;
      e.over_q =
          epoch_over_q(e.labelled, m.cfg.max_outliers, rep.tracking, rep.path, !past.empty() && past.back().over_q);
      // A teammate's shared domain narrows this problem: its guarantee is this epoch's too.
      const pipeline::AssemblerConfig& ac = m.node->assembler_config();
      const std::uint64_t win = ac.domain_max_age_us + m.hold_us;
      for (std::size_t j = 0; ac.share_domain && !e.over_q && j < team_.size(); ++j)
        e.over_q = j != i && teammate_over_q(sum_.robots[j].epochs, t_us, win);
    }
    std::string named = "[";
    for (const MeasurementId& o : r.outliers) {
      ++e.named;
      const bool lab = label_covers(sum_.faults, o, t_us, m.hold_us);
      if (lab) ++e.named_labelled;
      char b[96];
      if (o.kind == MeasurementId::Kind::ImagePoint)
        std::snprintf(b, sizeof b, "{\"image_point\":[%d,%d],\"labelled\":%s}", o.robot, o.landmark,
                      lab ? "true" : "false");
      else if (o.kind == MeasurementId::Kind::RangeToBase)
        std::snprintf(b, sizeof b, "{\"base_range\":%d,\"labelled\":%s}", o.robot, lab ? "true" : "false");
      else std::snprintf(b, sizeof b, "{\"inter_range\":[%d,%d],\"labelled\":%s}", o.a, o.b, lab ? "true" : "false");
      if (named.size() > 1) named += ',';
      named += b;
    }
    named += "]";
    if (log_ != nullptr) {
      std::string line = node::epoch_json(rep, m.id, &m.cfg.alert_limits);
      line.pop_back();
      char b[160];
      std::snprintf(b, sizeof b,
                    ",\"node\":%d,\"t_log_us\":%llu,\"labelled_bounds\":%zu,\"over_q\":%s,\"named\":", m.id,
                    static_cast<unsigned long long>(t_us), e.labelled, e.over_q ? "true" : "false");
      std::fprintf(log_, "%s%s%s}\n", line.c_str(), b, named.c_str());
    }
    if (m.alone) {
      node::EpochReport ra;
      m.alone->epoch(t_own, img, clock_, opt_.use_deadline ? m.alone_cfg.deadline_us() : 0, ra);
      const Result& a = *ra.result;
      e.alone_empty = a.status == SolveStatus::Infeasible || a.status == SolveStatus::InvalidProblem ||
                      a.robots.size() == 0 || a.robots[0].hull[0].is_empty();
      if (!e.alone_empty)
        for (std::size_t k = 0; k < 2; ++k) {
          e.alone_h[k][0] = a.robots[0].hull[k].lb();
          e.alone_h[k][1] = a.robots[0].hull[k].ub();
        }
    }
    sum_.robots[i].epochs.push_back(e);
    // This robot's message, on the radio to every teammate.
    codec::CoopMessage msg = m.node->own_message(t_own, m.seq++);
    const double send_after_us = opt_.send_after_ms * 1000.0;
    msg.t_send_us = t_own + static_cast<std::uint64_t>(send_after_us);
    std::vector<std::uint8_t> bytes(codec::kCoopMaxFrame);
    const std::size_t n = codec::encode_coop(msg, bytes);
    if (n == 0) return;
    bytes.resize(n);
    const std::uint64_t t_send = t_us + static_cast<std::uint64_t>(send_after_us);
    for (std::size_t j = 0; j < team_.size(); ++j) {
      if (j == i) continue;
      ++sum_.link_sent;
      double delay_ms = 0.0;
      const LinkFate fate = radio_fate(sum_.faults, m.id, team_[j].id, t_send, opt_.latency_ms, opt_.jitter_ms,
                                       opt_.loss, rng_, delay_ms);
      if (fate == LinkFate::LostInWindow) {
        ++sum_.link_lost_window;
        continue;
      }
      if (fate == LinkFate::LostAtRandom) {
        ++sum_.link_lost_random;
        continue;
      }
      queue_.push({t_send + static_cast<std::uint64_t>(delay_ms * 1000.0), j, bytes});
    }
  }

  std::vector<Member>& team_;
  const TeamOptions& opt_;
  TeamSummary& sum_;
  std::FILE* log_;
  std::mt19937 rng_;
  platform::PosixClock clock_;
  std::map<std::string, int> topic_robot_, cam_robot_;
  int cur_ = -1;
  std::priority_queue<Delivery, std::vector<Delivery>, std::greater<Delivery>> queue_;
  std::map<std::uint64_t, std::map<std::int32_t, std::array<double, 6>>> truth_;
};

}  // namespace

bool replay_team(const std::string& mcap_path, const TeamOptions& opt, TeamSummary& out, std::string& err) {
  mcap::Reader rec;
  if (!open_recording(mcap_path, rec, err)) return false;
  std::map<std::string, const mcap::Metadata*> md;
  for (const auto& m : rec.metadata()) md[m.name] = &m;
  const mcap::Metadata* fl = md.count("boundloc.flight") ? md["boundloc.flight"] : nullptr;
  const char* robots = meta(fl, "robots");
  if (robots == nullptr || meta(fl, "calibration") == nullptr || meta(fl, "landmarks") == nullptr) {
    err = mcap_path + ": no team flight metadata (boundloc.flight: robots, calibration, landmarks)";
    return false;
  }
  camera::CameraModel cam;
  auto map = std::make_unique<camera::LandmarkMap>();
  if (!platform::camera::parse_calibration(meta(fl, "calibration"), mcap_path + " calibration", cam, err)) return false;
  camera::MapParseError pe;
  if (!camera::parse_landmark_map(meta(fl, "landmarks"), *map, pe)) {
    err = mcap_path + " landmarks: " + std::string(camera::map_error_text(pe.error));
    return false;
  }
  out = TeamSummary{};
  if (!parse_faults(meta(md.count("boundloc.faults") ? md["boundloc.faults"] : nullptr, "faults"), out.faults, err))
    return false;
  std::vector<Member> team;
  std::istringstream ids(robots);
  for (int id; ids >> id;) {
    const std::string name = "boundloc.flight.robot" + std::to_string(id);
    const mcap::Metadata* r = md.count(name) ? md[name] : nullptr;
    const char *conf = meta(r, "node_config"), *uwb = meta(r, "uwb_topic"), *ap = meta(r, "autopilot_topic"),
               *camt = meta(r, "camera_topic"), *off = meta(r, "clock_offset_us");
    if (conf == nullptr || uwb == nullptr || ap == nullptr || camt == nullptr || off == nullptr) {
      err = mcap_path + ": " + name + ": needs node_config, uwb_topic, autopilot_topic, camera_topic, clock_offset_us";
      return false;
    }
    Member& m = team.emplace_back();
    m.id = id;
    m.uwb_topic = uwb, m.ap_topic = ap, m.cam_topic = camt;
    m.clock_off_us = std::strtoll(off, nullptr, 10);
    if (!node::parse_node_config(conf, "", m.cfg, err) ||
        (opt.alone && !node::parse_node_config(without_teammates(conf), "", m.alone_cfg, err))) {
      err = name + " node_config: " + err;
      return false;
    }
    m.radio = std::make_unique<Radio>();
    if (!m.radio->pty.open()) {
      err = "openpty failed";
      return false;
    }
    m.radio->port = std::make_unique<platform::PosixSerialPort>(
        m.radio->pty.slave_path(), m.cfg.coop_port.baud > 0 ? m.cfg.coop_port.baud : 115200, m.radio->clock);
    if (!m.radio->port->open()) {
      err = "cannot open " + m.radio->pty.slave_path();
      return false;
    }
    m.node = std::make_unique<node::Node>(m.cfg, cam, *map);
    if (!m.node->setup(err) || !m.node->enable_camera(err)) return false;
    if (opt.alone) {
      m.alone = std::make_unique<node::Node>(m.alone_cfg, cam, *map);
      if (!m.alone->setup(err) || !m.alone->enable_camera(err)) return false;
    }
    const auto& a = m.node->assembler_config();
    m.hold_us = label_hold_us(opt, static_cast<double>(a.max_age_us) / 1000.0,
                              static_cast<double>(a.max_latency_us) / 1000.0, m.cfg.frame_period_ms);
    TeamRobot tr;
    tr.id = id;
    tr.q = m.cfg.max_outliers;
    tr.hal_m = m.cfg.alert_limits.horizontal_m;
    tr.val_m = m.cfg.alert_limits.vertical_m;
    out.robots.push_back(tr);
  }
  if (team.empty()) {
    err = mcap_path + ": boundloc.flight: robots: no robot";
    return false;
  }
  std::map<std::string, std::size_t> cam_of;
  for (std::size_t i = 0; i < team.size(); ++i) cam_of[team[i].cam_topic] = i;
  for (const auto& msg : rec.messages()) {
    const auto c = rec.channels().find(msg.channel_id);
    if (c == rec.channels().end()) continue;
    const auto it = cam_of.find(c->second.topic);
    if (it != cam_of.end()) team[it->second].frame_times.insert(msg.log_time_ns / 1000u);
  }
  std::FILE* log = nullptr;
  if (!opt.epochs_path.empty() && (log = std::fopen(opt.epochs_path.c_str(), "w")) == nullptr) {
    err = "cannot write " + opt.epochs_path;
    return false;
  }
  TeamObserver obs(team, opt, out, log);
  out.warnings = replay::check_recording(rec, 0, team[0].id).warnings;
  replay::Replayer r;
  if (!r.load(rec, err)) return false;
  replay::ReplayOptions ro;
  ro.epoch_period_us = static_cast<std::uint64_t>(team[0].cfg.frame_period_ms * 1000.0);
  const bool ran = r.run(ro, obs, err);
  if (log != nullptr) std::fclose(log);
  if (!ran) return false;
  for (const auto& d : r.devices()) out.device_lines.push_back(device_line(d));
  for (std::size_t i = 0; i < team.size(); ++i) {
    const pipeline::EpochAssembler& a = team[i].node->assembler();
    const pipeline::AssemblerCounters& c = a.counters();
    char b[512];
    std::snprintf(b, sizeof b,
                  "assembler: stale %u, clock unknown %u, clock transfers %u (rejected %u, resets %u), image points "
                  "aged %u, other node %u, unknown node %u; teammates' shared domains used %u (stale %u, conflicts %u, "
                  "refused %u)",
                  c.stale, c.clock_unknown, c.clock_transfers, c.clock_rejected, c.clock_resets, c.image_aged,
                  c.other_node, c.unknown_node, c.domains_used, c.domain_stale, c.domain_conflicts, c.domain_refused);
    std::string line = b;
    const std::uint64_t t_end = team[i].frame_times.empty() ? 0 : *team[i].frame_times.rbegin();
    for (std::size_t k = 0; k < a.config().robots.size(); ++k) {
      if (k == a.config().self_index) continue;
      std::int64_t lo = 0, hi = 0;
      const auto t_own = static_cast<std::uint64_t>(static_cast<std::int64_t>(t_end) + team[i].clock_off_us);
      if (a.clock_offset(k).offset_at(t_own, lo, hi))
        std::snprintf(b, sizeof b, "; clock of robot %d - own in [%.4f, %.4f] s", a.config().robots[k].robot_id,
                      static_cast<double>(lo) * 1e-6, static_cast<double>(hi) * 1e-6);
      else std::snprintf(b, sizeof b, "; clock of robot %d unknown", a.config().robots[k].robot_id);
      line += b;
    }
    out.robots[i].assembler_line = line;
  }
  // The truth check, once every truth sample is in.
  for (TeamRobot& tr : out.robots)
    for (TeamEpoch& e : tr.epochs) {
      const std::array<double, 6>* t = obs.truth(e.t_us, tr.id);
      if (t == nullptr) continue;
      e.have_truth = true;
      for (std::size_t k = 0; k < 6; ++k) e.truth[k] = (*t)[k];
      e.inside = !e.empty;
      for (std::size_t k = 0; k < 5 && e.inside; ++k) e.inside = e.h[k][0] <= e.truth[k] && e.truth[k] <= e.h[k][1];
      if (e.inside) e.inside = contains_yaw(Interval(e.h[5][0], e.h[5][1]), e.truth[5]);
    }
  return true;
}

}  // namespace boundloc::flight
