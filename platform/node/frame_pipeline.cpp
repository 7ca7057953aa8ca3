// SPDX-License-Identifier: Apache-2.0
#include "boundloc/node/frame_pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <optional>

#include "boundloc/camera/tag_roi.hpp"

namespace boundloc::node {
namespace {
double thread_cpu_ms() noexcept {
  timespec ts{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}
}  // namespace

FramePipeline::FramePipeline(pipeline::EpochAssembler& assembler, const camera::CameraModel& cam,
                             const camera::LandmarkMap& map)
    : asm_(assembler),
      cam_(cam),
      map_(map),
      problem_(std::make_unique<Problem>()),
      ws_(std::make_unique<SolverWorkspace<kMaxRobots>>()),
      result_(std::make_unique<Result>()),
      tracker_(std::make_unique<Tracker>()) {
  tracker_->set_policy(ViolationPolicy::Recover);
  const pipeline::AssemblerConfig& c = asm_.config();
  // Degrees to radians rounded up: the bound only grows.
  const double yaw_rps = (Interval(c.track_max_yaw_rate_dps) * kPi / Interval(180.0)).ub();
  for (std::size_t r = 0; r < c.robots.size() && r < kMaxRobots; ++r) {
    MotionBounds& m = motion_[n_motion_++];
    m.id = c.robots[r].robot_id;
    m.max_speed_mps = c.track_max_speed_h_mps;
    m.max_vertical_speed_mps = c.track_max_speed_v_mps;
    m.max_yaw_rate_rps = yaw_rps;
  }
}

bool FramePipeline::init(double pixel_bound_px, bool refine_edges, std::string& error,
                         const platform::camera::RoiConfig& roi, int nthreads) {
  const std::string bad = roi.validate();
  if (!bad.empty()) {
    error = bad;
    return false;
  }
  roi_cfg_ = roi;
  roi_.reset();
  domain_.clear();
  platform::camera::DetectorConfig dc;
  dc.family = map_.family();
  dc.pixel_bound_px = pixel_bound_px;
  dc.refine_edges = refine_edges;
  dc.nthreads = nthreads;
  const std::string why = dc.validate_bound();
  if (!why.empty()) {
    error = "detector: " + why;
    return false;
  }
  det_ = platform::camera::TagDetector::create(dc, error);
  if (!det_) return false;
  obs_ = std::make_unique<platform::camera::LandmarkObserver>(*det_, cam_, map_, /*with_centre=*/false);
  return true;
}

void FramePipeline::epoch(std::uint64_t t_us, const cv::Mat* image, const hal::Clock& clock, std::uint64_t deadline_us,
                          EpochReport& out) {
  out = EpochReport{};
  out.t_us = t_us;
  if (image != nullptr && obs_) {
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = thread_cpu_ms();
    carry_domain(t_us);
    std::string err;
    if (obs_->observe(*image, {}, pts_, out.observe, err)) {
      out.have_image = true;
      for (const camera::ImagePoint& p : pts_) {
        hal::ImagePointSample s;
        s.t_sample_us = t_us;
        s.t_rx_us = t_us;
        s.source = {hal::SourceKind::Camera, 0};
        s.landmark_id = static_cast<std::uint16_t>(p.landmark_id);
        s.u_px = p.u_px;
        s.v_px = p.v_px;
        asm_.on_image_point(s);
      }
      out.image_points = pts_.size();
    } else {
      out.image_error = err;
    }
    out.roi = obs_->roi_stats();
    out.detect_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    out.detect_cpu_ms = thread_cpu_ms() - c0;
  }
  // An epoch with a frame is that frame's exposure, which lies in [t_us - camera latency,
  // t_us]; the assembler ages the other samples against that whole window.
  out.assemble = asm_.assemble(t_us, *problem_, image != nullptr ? asm_.config().camera_latency_us : 0);
  out.problem = problem_.get();
  problem_->solver.deadline_us = deadline_us;
  const auto t1 = std::chrono::steady_clock::now();
  const hal::Clock* deadline_clock = deadline_us > 0 ? &clock : nullptr;
  if (out.assemble == pipeline::AssembleStatus::Ok && asm_.config().track) {
    out.tracking = true;
    // With an image the epoch is the frame's exposure, somewhere in its latency window.
    out.path = tracker_->solve(t_us, *problem_, std::span<const MotionBounds>(motion_.data(), n_motion_), ws_->view(),
                               deadline_clock, *result_, image != nullptr ? asm_.config().camera_latency_us : 0);
    out.status = result_->status;
  } else if (out.assemble == pipeline::AssembleStatus::Ok) {
    out.status = solver_.solve(*problem_, ws_->view(), deadline_clock, *result_);
  } else {
    // A measurement contradicts the prior: some bound is violated; report it as infeasible.
    *result_ = Result{};
    result_->status = SolveStatus::Infeasible;
    out.status = SolveStatus::Infeasible;
  }
  out.solve_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count();
  out.result = result_.get();
  out.n_clocks = 0;
  for (std::size_t k = 0; k < asm_.config().robots.size() && out.n_clocks < out.clocks.size(); ++k) {
    if (k == asm_.config().self_index) continue;
    EpochReport::TeammateClock& c = out.clocks[out.n_clocks++];
    c.id = asm_.config().robots[k].robot_id;
    c.known = asm_.clock_offset(k).offset_at(t_us, c.lo_us, c.hi_us);
  }
  share_domain(t_us, image != nullptr ? asm_.config().camera_latency_us : 0);
  keep_domain(t_us);
}

void FramePipeline::share_domain(std::uint64_t t_us, std::uint64_t slack_us) noexcept {
  // The own robot's domain goes into the next cooperative messages (own_message()); it
  // holds at the epoch's true instant, in [t_us - slack_us, t_us]. None: nothing is sent.
  const std::int32_t self = asm_.config().robots[asm_.config().self_index].robot_id;
  for (std::size_t i = 0; i < result_->robots.size(); ++i)
    if (result_->robots[i].id == self) {
      asm_.set_own_domain(result_->robots[i], result_->status, t_us, slack_us);
      return;
    }
  asm_.clear_own_domain();
}

void FramePipeline::keep_domain(std::uint64_t t_us) {
  domain_.clear();
  if (!roi_cfg_.enabled || !obs_) return;
  const SolveStatus st = result_->status;
  if (st == SolveStatus::Infeasible || st == SolveStatus::InvalidProblem || st == SolveStatus::Running) return;
  const std::int32_t self = asm_.config().robots[asm_.config().self_index].robot_id;
  for (std::size_t i = 0; i < result_->robots.size(); ++i) {
    const RobotResult& r = result_->robots[i];
    if (r.id != self || r.hull.is_empty()) continue;
    // The subpaving's boxes (x, y, yaw) with the hull's z, roll, pitch, neighbours merged
    // into their hulls down to kRoiMaxBoxes (the union only grows; each box costs a
    // projection per tag in view).
    const std::size_t n = std::min(r.boxes.size(), roi_boxes_.size());
    std::copy_n(r.boxes.data(), n, roi_boxes_.data());
    const std::size_t m = n > 1 ? merge_boxes(std::span<XyYawBox>(roi_boxes_), n, kRoiMaxBoxes) : n;
    for (std::size_t b = 0; b < m && n == r.boxes.size(); ++b) {
      PoseBox p = r.hull;
      p[pose::kX] = roi_boxes_[b][0];
      p[pose::kY] = roi_boxes_[b][1];
      p[pose::kYaw] = roi_boxes_[b][2];
      domain_.push_back(p);
    }
    if (domain_.empty()) domain_.push_back(r.hull);
  }
  domain_t_us_ = t_us;
  if (!roi_ && !domain_.empty()) {
    roi_ = std::make_unique<platform::camera::RoiTagDetector>(*det_, cam_, problem_->camera, map_, roi_cfg_);
    obs_->use_regions(roi_.get());
  }
}

void FramePipeline::carry_domain(std::uint64_t t_us) {
  carried_.clear();
  if (roi_ && !domain_.empty() && t_us >= domain_t_us_) {
    // Both epochs are exposure windows ending at their stamps (camera_latency_us long).
    const double dt_s = 1e-6 * static_cast<double>(t_us - domain_t_us_ + asm_.config().camera_latency_us);
    const pipeline::AssemblerConfig& a = asm_.config();
    const camera::RoiMotion m{a.max_speed_mps, a.max_vertical_speed_mps, a.max_angular_rate_rps};
    for (const PoseBox& b : domain_) {
      PoseBox d;
      if (!camera::dilate_pose_box(b, m, dt_s, d)) {
        carried_.clear();  // no bound on the motion: no domain
        break;
      }
      carried_.push_back(d);
    }
    // This frame's own prior (z, roll, pitch, and yaw when used, from the latest samples) is
    // a bound too: meet it (a const query: the assembler counts nothing).
    if (!carried_.empty()) {
      const std::optional<PoseBox> prior = asm_.prior_of(a.robots[a.self_index].robot_id, t_us, a.camera_latency_us);
      std::size_t kept = 0;
      for (std::size_t i = 0; prior && i < carried_.size(); ++i) {
        PoseBox c = carried_[i];
        bool ok = true;
        for (std::size_t k = 0; k < pose::kYaw; ++k) ok = ok && c[k].narrow((*prior)[k]);
        ok = ok && narrow_yaw(c[pose::kYaw], (*prior)[pose::kYaw]);
        if (ok) carried_[kept++] = c;  // a box outside the prior holds no pose of this frame
      }
      if (prior) carried_.resize(kept);
    }
  }
  obs_->set_domain(carried_);
}

namespace {
void app(std::string& s, const char* fmt, ...) __attribute__((format(printf, 2, 3)));
void app(std::string& s, const char* fmt, ...) {
  char b[256];
  va_list ap;
  va_start(ap, fmt);
  const int n = std::vsnprintf(b, sizeof b, fmt, ap);
  va_end(ap);
  if (n > 0) s.append(b, static_cast<std::size_t>(n < 255 ? n : 255));
}
/// v in 6 significant digits when that rounds outward (down for a lower bound, up for an
/// upper one), else in 17, which is exact: a logged domain still contains the solver's.
void bound(std::string& s, double v, bool lower) {
  char b[40];
  std::snprintf(b, sizeof b, "%.6g", v);
  const double back = std::strtod(b, nullptr);
  if (lower ? back > v : back < v) std::snprintf(b, sizeof b, "%.17g", v);
  s += b;
}
void iv(std::string& s, const Interval& i) {
  if (i.is_empty()) {
    app(s, "null");
    return;
  }
  s += '[';
  bound(s, i.lb(), true);
  s += ',';
  bound(s, i.ub(), false);
  s += ']';
}
}  // namespace

Pose published_estimate(const EpochReport& r, std::size_t i) noexcept {
  if (r.result == nullptr || i >= r.result->robots.size()) return Pose{};
  const RobotResult& rr = r.result->robots[i];
  return rr.refined_valid ? rr.refined : rr.center;
}

Integrity own_integrity(const EpochReport& r, const AlertLimits& limits, Pose& est) noexcept {
  est = published_estimate(r, 0);
  const bool has = r.result != nullptr && r.result->robots.size() > 0 && r.status != SolveStatus::Infeasible &&
                   r.status != SolveStatus::InvalidProblem;
  return integrity_of(has ? r.result->robots[0] : RobotResult{}, est, limits, has);
}

std::string epoch_json(const EpochReport& r, std::int32_t self_id, const AlertLimits* limits) {
  std::string s;
  app(s, "{\"t_us\":%llu,\"self\":%d,\"status\":\"%s\",\"assembled\":\"%s\",\"image\":%s",
      static_cast<unsigned long long>(r.t_us), self_id, to_string(r.status),
      r.assemble == pipeline::AssembleStatus::Ok ? "ok" : "inconsistent", r.have_image ? "true" : "false");
  if (r.tracking) app(s, ",\"track\":\"%s\"", to_string(r.path));
  if (!r.image_error.empty()) {
    std::string e;
    for (char ch : r.image_error) e.push_back((ch == '"' || ch == '\\' || ch < 32) ? '\'' : ch);
    app(s, ",\"image_error\":\"%.200s\"", e.c_str());
  }
  app(s, ",\"tags\":%zu,\"unknown_tags\":%zu,\"image_points\":%zu,\"detect_ms\":%.3f,\"solve_ms\":%.3f,\"robots\":[",
      r.observe.used, r.observe.unknown_id, r.image_points, r.detect_ms, r.solve_ms);
  if (r.result != nullptr) {
    static const char* names[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
    for (std::size_t i = 0; i < r.result->robots.size(); ++i) {
      const RobotResult& rr = r.result->robots[i];
      app(s, "%s{\"id\":%d,\"boxes\":%zu,\"hull\":", i ? "," : "", rr.id, rr.boxes.size());
      if (rr.hull[0].is_empty()) {
        app(s, "null");
      } else {
        app(s, "{");
        for (std::size_t k = 0; k < 6; ++k) {
          app(s, "%s\"%s\":", k ? "," : "", names[k]);
          iv(s, rr.hull[k]);
        }
        const Pose p = published_estimate(r, i);
        app(s, "},\"estimate\":[%.4f,%.4f,%.4f,%.4f,%.4f,%.4f]", p[0], p[1], p[2], p[3], p[4], p[5]);
      }
      app(s, "}");
    }
  }
  app(s, "]");
  if (r.problem != nullptr) {  // the measurements in the problem (each point list starts with its robot's id)
    const Problem& p = *r.problem;
    app(s, ",\"inputs\":{\"base\":[");
    const char* sep = "";
    for (const RobotInput& ri : p.robots)
      if (ri.has_range_to_base) app(s, "%s%d", sep, ri.id), sep = ",";
    app(s, "],\"inter\":[");
    sep = "";
    for (const InterRange& l : p.inter_ranges) app(s, "%s[%d,%d]", sep, l.a, l.b), sep = ",";
    app(s, "],\"points\":[");
    sep = "";
    for (const RobotInput& ri : p.robots) {
      if (ri.image_points.size() == 0) continue;
      app(s, "%s[%d", sep, ri.id), sep = ",";
      for (const ImagePoint& ip : ri.image_points) app(s, ",%d", ip.landmark_id);
      app(s, "]");
    }
    app(s, "]}");
  }
  if (r.result != nullptr && r.result->outliers.size() > 0) {  // named by the q-relaxed solver
    app(s, ",\"outliers\":[");
    const char* sep = "";
    for (const MeasurementId& m : r.result->outliers) {
      if (m.kind == MeasurementId::Kind::ImagePoint) app(s, "%s{\"point\":[%d,%d]}", sep, m.robot, m.landmark);
      else if (m.kind == MeasurementId::Kind::RangeToBase) app(s, "%s{\"base\":%d}", sep, m.robot);
      else app(s, "%s{\"inter\":[%d,%d]}", sep, m.a, m.b);
      sep = ",";
    }
    app(s, "]");
  }
  if (r.n_clocks > 0) {  // teammates' clock offsets, teammate - own, seconds (null: unknown)
    app(s, ",\"clocks\":[");
    for (std::size_t i = 0; i < r.n_clocks; ++i) {
      const EpochReport::TeammateClock& c = r.clocks[i];
      if (c.known)
        app(s, "%s[%d,%.6f,%.6f]", i ? "," : "", c.id, static_cast<double>(c.lo_us) * 1e-6,
            static_cast<double>(c.hi_us) * 1e-6);
      else app(s, "%s[%d,null,null]", i ? "," : "", c.id);
    }
    app(s, "]");
  }
  if (limits != nullptr) {
    Pose est{};
    const Integrity in = own_integrity(r, *limits, est);
    auto up = [&](const char* sep, const char* name, double v) {
      app(s, "%s\"%s\":", sep, name);
      if (in.empty || !std::isfinite(v)) app(s, "null");
      else bound(s, v, false);
    };
    app(s, ",\"integrity\":{");
    up("", "hpl_m", in.hpl_m);
    up(",", "vpl_m", in.vpl_m);
    up(",", "yaw_bound_rad", in.yaw_bound_rad);
    app(s, ",\"flag\":%s,\"quality\":%d}", in.flag ? "true" : "false", static_cast<int>(in.quality));
  }
  app(s, "}");
  return s;
}

}  // namespace boundloc::node
