// SPDX-License-Identifier: Apache-2.0
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <set>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "boundloc/node/frame_pipeline.hpp"
#include "boundloc/node/node.hpp"
#include "boundloc/platform/node/node.hpp"
#include "boundloc/platform/camera/camera_files.hpp"
#include "boundloc/platform/posix_clock.hpp"
#include "flight.hpp"
#include "flight_figure.hpp"
#include "mcap.hpp"
#include "recording.hpp"
#include "recording_check.hpp"
#include "replay.hpp"

namespace boundloc::flight {
namespace {

class FlightObserver final : public replay::ReplayObserver {
 public:
  /// `others`: topics of the other robots' devices in a team recording (not this node's).
  FlightObserver(node::Node& n, bool deadline, std::FILE* out, std::set<std::string> others)
      : node_(n), cfg_(n.config()), deadline_(deadline), out_(out), others_(std::move(others)) {}
  void on_serial_message(const std::string& topic, std::uint64_t) override { mine_ = !others_.count(topic); }
  void on_attitude(const hal::AttitudeSample& s) noexcept override {
    if (mine_) node_.sink().on_attitude(s);
  }
  void on_altitude(const hal::AltitudeSample& s) noexcept override {
    if (mine_) node_.sink().on_altitude(s);
  }
  void on_range(const hal::RangeSample& s) noexcept override {
    if (mine_) node_.sink().on_range(s);
  }
  void on_coop(const codec::CoopMessage& m, std::uint64_t t) noexcept override {
    if (mine_) node_.sink().on_coop(m, t);
  }
  void on_truth(std::uint64_t t_us, const std::string& json) override {
    ++sum.truth_samples;
    truth_t_ = t_us;
    try {
      truth_ = nlohmann::json::parse(json);
    } catch (...) {
      truth_ = nlohmann::json();
    }
  }
  void on_camera_frame(const std::string& topic, std::uint64_t t_us, const std::vector<std::uint8_t>& data) override {
    if (others_.count(topic)) return;
    ++sum.frames;
    cv::Mat img;
    std::string img_err;
    try {
      img = cv::imdecode(data, cv::IMREAD_GRAYSCALE);
    } catch (const cv::Exception& e) {
      img_err = e.what();
    }
    if (img.empty()) {
      ++sum.bad_frames;
      if (img_err.empty()) img_err = "frame does not decode";
    }
    node::EpochReport rep;
    node_.epoch(t_us, img.empty() ? nullptr : &img, clock_, deadline_ ? cfg_.deadline_us() : 0, rep);
    if (!img_err.empty()) rep.image_error = img_err;
    ++sum.epochs;
    if (rep.have_image) ++sum.with_image;
    if (rep.status == SolveStatus::Infeasible) ++sum.infeasible;
    if (rep.status == SolveStatus::DeadlineReached) ++sum.deadline;
    sum.detect_ms.push_back(rep.detect_ms);
    sum.solve_ms.push_back(rep.solve_ms);
    sum.total_ms.push_back(rep.detect_ms + rep.solve_ms);
    EpochRecord er;
    er.t_us = t_us;
    bool any_out = false, any_out_nonempty = false;
    const Result& r = *rep.result;
    bool all_checked = r.robots.size() > 0;
    std::string truth_note;
    for (std::size_t i = 0; i < r.robots.size(); ++i) {
      const RobotResult& rr = r.robots[i];
      EpochRecord::R x;
      x.id = rr.id;
      x.empty = rr.hull[0].is_empty();
      if (!x.empty)
        for (int k = 0; k < 6; ++k) {
          x.h[k][0] = rr.hull[static_cast<std::size_t>(k)].lb();
          x.h[k][1] = rr.hull[static_cast<std::size_t>(k)].ub();
          x.est[k] = (rr.refined_valid ? rr.refined : rr.center)[static_cast<std::size_t>(k)];
        }
      if (truth_t_ == t_us && truth_.contains("robots")) {
        for (const auto& tj : truth_["robots"])
          if (tj.value("id", -1) == rr.id) {
            static const char* names[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
            x.have_truth = true;
            for (int k = 0; k < 6; ++k) x.truth[k] = tj.value(names[k], 0.0);
          }
      }
      all_checked &= x.have_truth;
      if (x.have_truth) {
        if (x.empty) {
          x.inside = false;
        } else {
          for (int k = 0; k < 5; ++k) x.inside &= x.h[k][0] <= x.truth[k] && x.truth[k] <= x.h[k][1];
          x.inside &= contains_yaw(Interval(x.h[5][0], x.h[5][1]), x.truth[5]);
        }
        if (!x.inside) any_out = true;
        if (!x.inside && !x.empty) any_out_nonempty = true;
      }
      er.robots.push_back(x);
    }
    if (any_out) ++sum.truth_outside;
    if (any_out_nonempty) ++sum.outside_nonempty;
    if (all_checked) ++sum.epochs_checked;
    if (out_ != nullptr) {
      std::string line = node::epoch_json(rep, cfg_.robot_id, &cfg_.alert_limits);
      line.pop_back();               // closing brace: add the truth check
      line += ",\"truth_inside\":";  // null: no truth at this epoch's time, nothing checked
      line += any_out ? "false" : all_checked ? "true" : "null";
      line += "}";
      std::fprintf(out_, "%s\n", line.c_str());
    }
    epochs.push_back(std::move(er));
  }

  ReplaySummary sum;
  std::vector<EpochRecord> epochs;

 private:
  node::Node& node_;
  const node::NodeConfig& cfg_;
  bool deadline_;
  std::FILE* out_;
  platform::PosixClock clock_;
  std::set<std::string> others_;
  bool mine_ = true;
  nlohmann::json truth_;
  std::uint64_t truth_t_ = ~0ull;
};

}  // namespace

std::string device_line(const replay::DeviceReport& d) {
  char b[256];
  std::snprintf(b, sizeof b, "%-12s %-8s messages %llu bytes %llu frames_ok %u bad_crc %u samples %u", d.name.c_str(),
                d.protocol.c_str(), static_cast<unsigned long long>(d.messages),
                static_cast<unsigned long long>(d.bytes_read), d.counters.frames_ok, d.counters.bad_checksum,
                d.counters.samples);
  return b;
}

bool open_recording(const std::string& mcap_path, mcap::Reader& rec, std::string& err) {
  if (rec.open(mcap_path)) return true;
  err = mcap_path + ": " + rec.error();
  return false;
}

bool replay_flight(const std::string& mcap_path, const ReplayOptions& opt, ReplaySummary& out, std::string& err) {
  mcap::Reader rec;
  if (!open_recording(mcap_path, rec, err)) return false;
  const mcap::Metadata* md = nullptr;
  for (const auto& m : rec.metadata())
    if (m.name == "boundloc.flight") md = &m;
  if (md == nullptr || !md->entries.count("node_config") || !md->entries.count("calibration") ||
      !md->entries.count("landmarks")) {
    err = mcap_path + ": no boundloc.flight metadata (node_config, calibration, landmarks)";
    return false;
  }
  // The recorded texts, read in memory (the config's file paths are not used).
  node::NodeConfig cfg;
  auto cam = std::make_unique<camera::CameraModel>();
  auto map = std::make_unique<camera::LandmarkMap>();
  if (!node::parse_node_config(md->entries.at("node_config"), "", cfg, err) ||
      !platform::camera::parse_calibration(md->entries.at("calibration"), mcap_path + " calibration", *cam, err))
    return false;
  if (opt.roi >= 0) cfg.roi_enabled = opt.roi == 1;
  camera::MapParseError pe;
  if (!camera::parse_landmark_map(opt.landmarks_text.empty() ? md->entries.at("landmarks") : opt.landmarks_text, *map,
                                  pe)) {
    err = mcap_path + " landmarks" + (pe.line != 0 ? " line " + std::to_string(pe.line) : std::string()) + ": " +
          std::string(camera::map_error_text(pe.error));
    return false;
  }
  auto nd = std::make_unique<node::Node>(cfg, *cam, *map);
  if (!nd->setup(err) || !nd->enable_camera(err)) return false;
  const Problem& scene = nd->scene();
  const pipeline::AssemblerConfig& acfg = nd->assembler_config();
  std::FILE* f = nullptr;
  if (!opt.quiet) {
    f = opt.epochs_path.empty() ? stdout : std::fopen(opt.epochs_path.c_str(), "w");
    if (f == nullptr) {
      err = "cannot write " + opt.epochs_path;
      return false;
    }
  }
  // Robot 1's node: in a team recording the channels of the other robots are not its own.
  std::set<std::string> others;
  for (const auto& [id, ch] : rec.channels()) {
    const auto it = ch.metadata.find("robot");
    if (it != ch.metadata.end() && it->second != std::to_string(cfg.robot_id)) others.insert(ch.topic);
  }
  FlightObserver obs(*nd, opt.use_deadline, f, others);
  const replay::RecordingCheck check = replay::check_recording(rec, 0, acfg.robots[acfg.self_index].robot_id);
  replay::Replayer r;
  if (!r.load(rec, err)) return false;
  replay::ReplayOptions ro;
  const bool ran = r.run(ro, obs, err);
  if (f != nullptr && f != stdout) std::fclose(f);
  if (!ran) return false;
  out = std::move(obs.sum);
  out.warnings = check.warnings;
  for (const auto& d : r.devices())
    if (!others.count(d.topic)) out.device_lines.push_back(device_line(d));
  // Per-robot figures.
  for (std::size_t i = 0; i < acfg.robots.size(); ++i) {
    RobotSummary rs;
    rs.id = acfg.robots[i].robot_id;
    std::size_t n_nonempty = 0;
    for (const auto& e : obs.epochs) {
      for (const auto& x : e.robots) {
        if (x.id != rs.id) continue;
        ++rs.epochs;
        if (x.have_truth) ++rs.checked;
        if (x.empty) {
          ++rs.empty;
          if (x.have_truth) ++rs.truth_outside;
          continue;
        }
        if (x.have_truth && !x.inside) ++rs.truth_outside;
        ++n_nonempty;
        rs.mean_wx += x.h[0][1] - x.h[0][0];
        rs.mean_wy += x.h[1][1] - x.h[1][0];
        rs.mean_wyaw += x.h[5][1] - x.h[5][0];
        if (x.have_truth) {
          const double exy = std::hypot(x.est[0] - x.truth[0], x.est[1] - x.truth[1]);
          rs.mean_err_xy += exy;
          rs.max_err_xy = std::max(rs.max_err_xy, exy);
        }
      }
    }
    if (n_nonempty > 0) {
      const double n = static_cast<double>(n_nonempty);
      rs.mean_wx /= n, rs.mean_wy /= n, rs.mean_wyaw /= n, rs.mean_err_xy /= n;
    }
    out.robots.push_back(rs);
  }
  if (!opt.svg_path.empty()) {
    FigureScene fs;
    for (const auto& t : nd->map().tags()) fs.tags.push_back({t.id, t.p_w[0], t.p_w[1]});
    fs.base_x = scene.base_p_w[0].mid(), fs.base_y = scene.base_p_w[1].mid();
    for (std::size_t i = 0; i < scene.robots.size(); ++i)
      for (std::size_t k = 0; k < 2; ++k) {
        const Interval& p = scene.robots[i].prior[k];
        fs.arena[k][0] = i == 0 ? p.lb() : std::min(fs.arena[k][0], p.lb());
        fs.arena[k][1] = i == 0 ? p.ub() : std::max(fs.arena[k][1], p.ub());
      }
    fs.use_deadline = opt.use_deadline;
    std::ofstream svg(opt.svg_path);
    svg << flight_figure_svg(obs.epochs, fs);
    if (!svg) {
      err = "cannot write " + opt.svg_path;
      return false;
    }
  }
  return true;
}

}  // namespace boundloc::flight
