// SPDX-License-Identifier: Apache-2.0
#include "boundloc/node/frame_pipeline.hpp"

#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>

namespace boundloc::node {

FramePipeline::FramePipeline(pipeline::EpochAssembler& assembler, const camera::CameraModel& cam,
                             const camera::LandmarkMap& map)
    : asm_(assembler),
      cam_(cam),
      map_(map),
      problem_(std::make_unique<Problem>()),
      ws_(std::make_unique<SolverWorkspace<kMaxRobots>>()),
      result_(std::make_unique<Result>()) {}

bool FramePipeline::init(double pixel_bound_px, bool refine_edges, std::string& error) {
  platform::camera::DetectorConfig dc;
  dc.family = map_.family();
  dc.pixel_bound_px = pixel_bound_px;
  dc.refine_edges = refine_edges;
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
    out.detect_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }
  // An epoch with a frame is that frame's exposure, which lies in [t_us - camera latency,
  // t_us]; the assembler ages the other samples against that whole window.
  out.assemble = asm_.assemble(t_us, *problem_, image != nullptr ? asm_.config().camera_latency_us : 0);
  out.problem = problem_.get();
  problem_->solver.deadline_us = deadline_us;
  const auto t1 = std::chrono::steady_clock::now();
  if (out.assemble == pipeline::AssembleStatus::Ok) {
    out.status = solver_.solve(*problem_, ws_->view(), deadline_us > 0 ? &clock : nullptr, *result_);
  } else {
    // A measurement contradicts the prior: some bound is violated; report it as infeasible.
    *result_ = Result{};
    result_->status = SolveStatus::Infeasible;
    out.status = SolveStatus::Infeasible;
  }
  out.solve_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count();
  out.result = result_.get();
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

std::string epoch_json(const EpochReport& r, std::int32_t self_id) {
  std::string s;
  app(s, "{\"t_us\":%llu,\"self\":%d,\"status\":\"%s\",\"assembled\":\"%s\",\"image\":%s",
      static_cast<unsigned long long>(r.t_us), self_id, to_string(r.status),
      r.assemble == pipeline::AssembleStatus::Ok ? "ok" : "inconsistent", r.have_image ? "true" : "false");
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
        const Pose& p = rr.refined_valid ? rr.refined : rr.center;
        app(s, "},\"estimate\":[%.4f,%.4f,%.4f,%.4f,%.4f,%.4f]", p[0], p[1], p[2], p[3], p[4], p[5]);
      }
      app(s, "}");
    }
  }
  app(s, "]}");
  return s;
}

}  // namespace boundloc::node
