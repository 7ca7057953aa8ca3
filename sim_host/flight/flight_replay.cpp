// SPDX-License-Identifier: Apache-2.0
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <unistd.h>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "boundloc/node/frame_pipeline.hpp"
#include "boundloc/node/node.hpp"
#include "boundloc/report/svg.hpp"
#include "boundloc/platform/camera/camera_files.hpp"
#include "boundloc/platform/posix_clock.hpp"
#include "flight.hpp"
#include "mcap.hpp"
#include "recording.hpp"
#include "replay.hpp"

namespace boundloc::flight {
namespace {

struct EpochRecord {
  std::uint64_t t_us = 0;
  struct R {
    std::int32_t id = 0;
    bool empty = true, have_truth = false, inside = true;
    double h[6][2]{};
    double est[6]{};
    double truth[6]{};
  };
  std::vector<R> robots;
};

class FlightObserver final : public replay::ReplayObserver {
 public:
  FlightObserver(pipeline::EpochAssembler& a, node::FramePipeline& p, const node::NodeConfig& c, bool deadline,
                 std::FILE* out)
      : asm_(a), pipe_(p), cfg_(c), deadline_(deadline), out_(out) {}
  void on_attitude(const hal::AttitudeSample& s) noexcept override { asm_.on_attitude(s); }
  void on_altitude(const hal::AltitudeSample& s) noexcept override { asm_.on_altitude(s); }
  void on_range(const hal::RangeSample& s) noexcept override { asm_.on_range(s); }
  void on_coop(const codec::CoopMessage& m, std::uint64_t t) noexcept override { asm_.on_coop(m, t); }
  void on_truth(std::uint64_t t_us, const std::string& json) override {
    ++sum.truth_samples;
    truth_t_ = t_us;
    try {
      truth_ = nlohmann::json::parse(json);
    } catch (...) {
      truth_ = nlohmann::json();
    }
  }
  void on_camera_frame(const std::string&, std::uint64_t t_us, const std::vector<std::uint8_t>& data) override {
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
    pipe_.epoch(t_us, img.empty() ? nullptr : &img, clock_, deadline_ ? cfg_.deadline_us() : 0, rep);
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
    bool all_checked = r.n_robots > 0;
    std::string truth_note;
    for (std::size_t i = 0; i < r.n_robots; ++i) {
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
      std::string line = node::epoch_json(rep, cfg_.robot_id);
      line.pop_back();  // closing brace: add the truth check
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
  pipeline::EpochAssembler& asm_;
  node::FramePipeline& pipe_;
  const node::NodeConfig& cfg_;
  bool deadline_;
  std::FILE* out_;
  platform::PosixClock clock_;
  nlohmann::json truth_;
  std::uint64_t truth_t_ = ~0ull;
};

std::string fmt(const char* f, double a, double b = 0.0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, a, b);
  return buf;
}

// The figure: top view of the arena (tags, UWB base, per-epoch (x, y) hulls of both
// robots, truth, estimates), then robot 1's x(t) and y(t) (domain band, truth, estimate).
// Legends sit below the axes, so nothing hides the data.
bool write_svg(const std::string& path, const std::vector<EpochRecord>& ep, const camera::LandmarkMap& map,
               const Problem& scene, bool use_deadline) {
  const char* col[2] = {"#1f5fbf", "#d46a00"};
  const double fig_w = 720;
  std::size_t outside = 0;
  for (const auto& e : ep)
    for (const auto& r : e.robots) outside += r.have_truth && !r.inside ? 1 : 0;
  const double t0 = ep.empty() ? 0.0 : static_cast<double>(ep.front().t_us) * 1e-6;
  const double t1 = ep.empty() ? 1.0 : static_cast<double>(ep.back().t_us) * 1e-6;
  report::SvgFigure fig(1, 3, fig_w, 300);
  fig.row_heights({800, 300, 300});
  fig.title("Bundled flight: guaranteed pose domains of two UAVs along the trajectory",
            std::to_string(ep.size()) + " epochs over " + fmt("%.1f", t1 - t0) + " s (one per camera frame), " +
                (use_deadline ? "solver deadline from the node configuration" : "no solver deadline (deterministic)") +
                "; truth outside its domain: " + std::to_string(outside) + " robot-epochs");

  report::SvgPanel& top = fig.add(report::SvgPanel(-3.7, 3.9, -4.1, 4.6, "Top view of the arena: (x, y) domains per epoch",
                                                   "x (m)", "y (m)", /*equal_aspect=*/true));
  top.compact_ticks(true);
  top.tick_steps(1.0, 1.0);
  top.legend_below(true);
  for (int ri = 1; ri >= 0; --ri)  // robot 2's wide hulls underneath
    for (const auto& e : ep) {
      if (static_cast<std::size_t>(ri) >= e.robots.size()) continue;
      const auto& r = e.robots[static_cast<std::size_t>(ri)];
      if (!r.empty)
        top.rect(r.h[0][0], r.h[0][1], r.h[1][0], r.h[1][1], col[ri], col[ri], ri == 0 ? 0.08 : 0.02,
                 ri == 0 ? 0.6 : 0.2);
    }
  for (const auto& t : map.tags()) {
    top.marker(t.p_w[0], t.p_w[1], "s", "#000", 3.5);
    const bool right = t.p_w[0] > 0;  // label towards the room's centre
    top.text(t.p_w[0] + (right ? -0.12 : 0.12), t.p_w[1] - 0.05, "tag " + std::to_string(t.id), "#000", 10,
             right ? "end" : "start");
  }
  const double bx = scene.base_p_w[0].mid(), by = scene.base_p_w[1].mid();
  top.marker(bx, by, "^", "#1a8a1a", 6);
  top.text(bx - 0.12, by - 0.32, "UWB base", "#1a8a1a", 10, bx > 0 ? "end" : "start");
  for (int ri = 1; ri >= 0; --ri) {
    std::vector<double> xs, ys;
    for (const auto& e : ep)
      if (static_cast<std::size_t>(ri) < e.robots.size() && e.robots[static_cast<std::size_t>(ri)].have_truth) {
        xs.push_back(e.robots[static_cast<std::size_t>(ri)].truth[0]);
        ys.push_back(e.robots[static_cast<std::size_t>(ri)].truth[1]);
      }
    top.line(xs, ys, "#000", 1.2);
    for (const auto& e : ep) {
      if (static_cast<std::size_t>(ri) >= e.robots.size()) continue;
      const auto& r = e.robots[static_cast<std::size_t>(ri)];
      if (!r.empty) top.marker(r.est[0], r.est[1], ".", col[ri], 1.8);
      if (r.have_truth && !r.inside) top.marker(r.truth[0], r.truth[1], "o", "#e00", 5);
    }
  }
  top.legend("robot 1 domain, (x, y) hull per epoch (camera + UWB + autopilot)", col[0], "rect");
  top.legend("robot 2 domain (UWB + autopilot via coop, no camera)", col[1], "rect");
  top.legend("truth", "#000");
  top.legend("robot 1 estimate", col[0], ".");
  top.legend("robot 2 estimate", col[1], ".");
  top.legend("truth outside its domain (circled)", "#e00", "o");
  top.legend("AprilTag on a wall", "#000", "s");
  top.legend("UWB base anchor", "#1a8a1a", "^");

  static const char* names[2] = {"x", "y"};
  for (int comp = 0; comp < 2; ++comp) {
    double lo = 1e9, hi = -1e9;
    for (const auto& e : ep)
      if (!e.robots.empty() && e.robots[0].have_truth) {
        lo = std::min(lo, e.robots[0].truth[comp]);
        hi = std::max(hi, e.robots[0].truth[comp]);
      }
    if (lo > hi) lo = -1.0, hi = 1.0;
    lo -= 0.5, hi += 0.5;
    std::vector<double> ts, blo, bhi, tt, tv, et, ev;
    std::size_t clipped = 0;
    for (const auto& e : ep) {
      if (e.robots.empty()) continue;
      const auto& r = e.robots[0];
      const double t = static_cast<double>(e.t_us) * 1e-6 - t0;
      if (r.have_truth) tt.push_back(t), tv.push_back(r.truth[comp]);
      if (r.empty) {  // a gap in the band and the estimate
        ts.push_back(t), blo.push_back(NAN), bhi.push_back(NAN), et.push_back(t), ev.push_back(NAN);
        continue;
      }
      ts.push_back(t), blo.push_back(r.h[comp][0]), bhi.push_back(r.h[comp][1]);
      et.push_back(t), ev.push_back(r.est[comp]);
      clipped += r.h[comp][0] < lo || r.h[comp][1] > hi ? 1 : 0;
    }
    std::string title = std::string("Robot 1 ") + names[comp] + "(t): domain, truth and estimate";
    if (clipped > 0) title += " (band clipped at the panel edge in " + std::to_string(clipped) + " epochs)";
    report::SvgPanel& p = fig.add(report::SvgPanel(0.0, std::max(t1 - t0, 1e-3), lo, hi, title,
                                                   "time since the first frame (s)", std::string(names[comp]) + " (m)"));
    p.compact_ticks(true);
    p.legend_below(true);
    p.band(ts, blo, bhi, col[0], 0.3);
    p.line(tt, tv, "#000", 1.2);
    p.line(et, ev, col[0], 1.2, "3,2");
    p.legend("domain (hull of " + std::string(names[comp]) + " per epoch)", col[0], "rect");
    p.legend("truth", "#000");
    p.legend("estimate", col[0], "dash");
  }
  return fig.write(path);
}

}  // namespace

bool replay_flight(const std::string& mcap_path, const ReplayOptions& opt, ReplaySummary& out, std::string& err) {
  mcap::Reader rec;
  if (!rec.open(mcap_path)) {
    err = mcap_path + ": " + rec.error();
    return false;
  }
  const mcap::Metadata* md = nullptr;
  for (const auto& m : rec.metadata())
    if (m.name == "boundloc.flight") md = &m;
  if (md == nullptr || !md->entries.count("node_config") || !md->entries.count("calibration") ||
      !md->entries.count("landmarks")) {
    err = mcap_path + ": no boundloc.flight metadata (node_config, calibration, landmarks)";
    return false;
  }
  // The node's own loaders read files: put the recorded texts in a private folder.
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("boundloc-flight-replay-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "calibration.yaml") << md->entries.at("calibration");
  std::ofstream(dir / "landmarks.txt") << (opt.landmarks_text.empty() ? md->entries.at("landmarks") : opt.landmarks_text);
  node::NodeConfig cfg;
  auto cam = std::make_unique<camera::CameraModel>();
  auto map = std::make_unique<camera::LandmarkMap>();
  const bool ok = node::parse_node_config(md->entries.at("node_config"), dir.string(), cfg, err) &&
                  platform::camera::load_calibration(cfg.calibration, *cam, err) &&
                  platform::camera::load_landmark_map(cfg.landmarks, *map, err);
  std::filesystem::remove_all(dir);
  if (!ok) return false;
  auto scene = std::make_unique<Problem>();
  auto acfg = std::make_unique<pipeline::AssemblerConfig>();
  if (!node::build_scene(cfg, *cam, *map, *scene, *acfg, err)) return false;
  auto assembler = std::make_unique<pipeline::EpochAssembler>(*acfg, *scene);
  node::FramePipeline pipe(*assembler, *cam, *map);
  if (!pipe.init(cfg.pixel_bound_px, cfg.refine_edges, err)) return false;
  std::FILE* f = nullptr;
  if (!opt.quiet) {
    f = opt.epochs_path.empty() ? stdout : std::fopen(opt.epochs_path.c_str(), "w");
    if (f == nullptr) {
      err = "cannot write " + opt.epochs_path;
      return false;
    }
  }
  FlightObserver obs(*assembler, pipe, cfg, opt.use_deadline, f);
  replay::Replayer r;
  if (!r.load(rec, err)) return false;
  replay::ReplayOptions ro;
  const bool ran = r.run(ro, obs, err);
  if (f != nullptr && f != stdout) std::fclose(f);
  if (!ran) return false;
  out = std::move(obs.sum);
  for (const auto& d : r.devices()) {
    char b[256];
    std::snprintf(b, sizeof b, "%-10s %-8s messages %llu bytes %llu frames_ok %u bad_crc %u samples %u", d.name.c_str(),
                  d.protocol.c_str(), static_cast<unsigned long long>(d.messages),
                  static_cast<unsigned long long>(d.bytes_read), d.counters.frames_ok, d.counters.bad_checksum,
                  d.counters.samples);
    out.device_lines.push_back(b);
  }
  // Per-robot figures.
  for (std::size_t i = 0; i < acfg->n_robots; ++i) {
    RobotSummary rs;
    rs.id = acfg->robots[i].robot_id;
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
  if (!opt.svg_path.empty() && !write_svg(opt.svg_path, obs.epochs, *map, *scene, opt.use_deadline)) {
    err = "cannot write " + opt.svg_path;
    return false;
  }
  return true;
}

}  // namespace boundloc::flight
