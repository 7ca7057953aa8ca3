// SPDX-License-Identifier: Apache-2.0
// Frame-to-domain latency on the bundled flight (tests/data/flight/flight.mcap), by stage:
//   JpegDecode       cv::imdecode of the /camera/front JPEG to grey
//   DetectObserve    LandmarkObserver::observe (AprilTag detection, corner boxes, undistortion)
//   AssembleSolve    image points into the epoch assembler, assemble, solve (no deadline);
//                    at the node's epsilon and at the paper's 0.03 / 0.06 m
//   FrameToDomain    all of it, through the node's FramePipeline (decode + FramePipeline::epoch);
//                    roi:0 whole-frame AprilTag (before issue 15), roi:1 regions of interest
//                    from the last domain (the node's default), roi:2 regions without the
//                    periodic whole frame (roi_full_frame_every = 0), threads: AprilTag's nthreads
//                    (4 on a 2-core machine oversubscribes it: a 4-core board's setting)
//   FrameToDomain counters also give detect_ms (detection + observation per frame, the
//   regions' planning included; detect_cpu_ms the same in CPU time of the calling thread,
//   the figure to read on a loaded machine with threads:1), roi_frames (fraction searched in regions only),
//   roi_area (mean fraction of the frame searched in those), same_tags (fraction of frames
//   whose tags are the whole frame's) and max_lost (longest run of frames a tag of the
//   whole frame was not found).
// One iteration runs all 60 frames of the flight in order; only the stage is timed
// (manual time), the serial samples recorded between frames (decoded once, at start-up,
// by the real drivers through ptys, as boundloc-flight-replay does) are fed untimed.
// Counters: frames (per iteration), ms_per_frame (mean wall time), ms_max_frame,
// cpu_ms_per_frame (mean CPU time of this thread), and per stage what it produced.
// Reports only; nothing here asserts on time.
//   build/<dir>/tests/bench/node/bench_frame_to_domain [--benchmark_filter=Solve] [REC.mcap]
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <string>
#include <variant>
#include <vector>

#include <unistd.h>

#include <opencv2/imgcodecs.hpp>

#include "boundloc/node/frame_pipeline.hpp"
#include "boundloc/node/node.hpp"
#include "boundloc/platform/camera/camera_files.hpp"
#include "boundloc/platform/camera/landmark_observer.hpp"
#include "boundloc/platform/camera/tag_detector.hpp"
#include "boundloc/platform/posix_clock.hpp"
#include "mcap.hpp"
#include "replay.hpp"

namespace boundloc {
namespace {

using Clock = std::chrono::steady_clock;

struct Frame {
  std::uint64_t t_us = 0;
  std::vector<std::uint8_t> jpeg;
};
// One recorded input, in replay order: a decoded serial sample or a camera frame (index).
using Event = std::variant<hal::AttitudeSample, hal::AltitudeSample, hal::RangeSample,
                           std::pair<codec::CoopMessage, std::uint64_t>, std::size_t>;

// Robot 1's inputs only: a team recording's channels of other robots (metadata "robot") are skipped.
class Recorder final : public replay::ReplayObserver {
 public:
  void on_serial_message(const std::string& topic, std::uint64_t) override { mine_ = !others.count(topic); }
  void on_attitude(const hal::AttitudeSample& s) noexcept override {
    if (mine_) events.emplace_back(s);
  }
  void on_altitude(const hal::AltitudeSample& s) noexcept override {
    if (mine_) events.emplace_back(s);
  }
  void on_range(const hal::RangeSample& s) noexcept override {
    if (mine_) events.emplace_back(s);
  }
  void on_coop(const codec::CoopMessage& m, std::uint64_t t) noexcept override {
    if (mine_) events.emplace_back(std::make_pair(m, t));
  }
  void on_camera_frame(const std::string& topic, std::uint64_t t_us, const std::vector<std::uint8_t>& data) override {
    if (others.count(topic)) return;
    events.emplace_back(frames.size());
    frames.push_back({t_us, data});
  }
  std::set<std::string> others;
  std::vector<Event> events;
  std::vector<Frame> frames;

 private:
  bool mine_ = true;
};

// The flight, loaded once: node configuration, camera, map, scene, the recorded inputs,
// and per frame the decoded image and its image points (inputs of the later stages).
struct Flight {
  node::NodeConfig cfg;
  camera::CameraModel cam;
  camera::LandmarkMap map;
  Problem scene;
  pipeline::AssemblerConfig acfg;
  std::vector<Event> events;
  std::vector<Frame> frames;
  std::vector<cv::Mat> grey;
  std::vector<std::vector<camera::ImagePoint>> points;
  std::vector<std::vector<std::uint32_t>> tags;  // per frame, the whole frame's tags (sorted)
  std::string calibration_text, landmarks_text;  // the recording's files
  std::string error;
};

std::string g_path = BOUNDLOC_FLIGHT_MCAP;

std::unique_ptr<platform::camera::TagDetector> make_detector(const Flight& f, std::string& err) {
  platform::camera::DetectorConfig dc;  // as FramePipeline::init
  dc.family = f.map.family();
  dc.pixel_bound_px = f.cfg.pixel_bound_px;
  dc.refine_edges = f.cfg.refine_edges;
  return platform::camera::TagDetector::create(dc, err);
}

std::vector<std::uint32_t> tags_of(const std::vector<camera::ImagePoint>& pts) {
  std::vector<std::uint32_t> t;
  for (const camera::ImagePoint& p : pts) t.push_back(camera::tag_of_landmark(p.landmark_id));
  std::sort(t.begin(), t.end());
  t.erase(std::unique(t.begin(), t.end()), t.end());
  return t;
}

bool load(Flight& f) {
  mcap::Reader rec;
  if (!rec.open(g_path)) return f.error = g_path + ": " + rec.error(), false;
  const mcap::Metadata* md = nullptr;
  for (const auto& m : rec.metadata())
    if (m.name == "boundloc.flight") md = &m;
  if (md == nullptr || !md->entries.count("node_config") || !md->entries.count("calibration") ||
      !md->entries.count("landmarks"))
    return f.error = g_path + ": no boundloc.flight metadata", false;
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("boundloc-bench-f2d-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "calibration.yaml") << md->entries.at("calibration");
  std::ofstream(dir / "landmarks.txt") << md->entries.at("landmarks");
  f.calibration_text = md->entries.at("calibration");
  f.landmarks_text = md->entries.at("landmarks");
  const bool ok = node::parse_node_config(md->entries.at("node_config"), dir.string(), f.cfg, f.error) &&
                  platform::camera::load_calibration(f.cfg.calibration, f.cam, f.error) &&
                  platform::camera::load_landmark_map(f.cfg.landmarks, f.map, f.error) &&
                  node::build_scene(f.cfg, f.cam, f.map, f.scene, f.acfg, f.error);
  std::filesystem::remove_all(dir);
  if (!ok) return false;
  Recorder r;
  for (const auto& [id, ch] : rec.channels())
    if (const auto it = ch.metadata.find("robot"); it != ch.metadata.end() && it->second != "1")
      r.others.insert(ch.topic);
  replay::Replayer rp;
  if (!rp.load(rec, f.error) || !rp.run(replay::ReplayOptions{}, r, f.error)) return false;
  f.events = std::move(r.events);
  f.frames = std::move(r.frames);
  if (f.frames.empty()) return f.error = g_path + ": no camera frames", false;
  auto det = make_detector(f, f.error);
  if (!det) return false;
  platform::camera::LandmarkObserver obs(*det, f.cam, f.map, /*with_centre=*/false);
  for (const Frame& fr : f.frames) {
    f.grey.push_back(cv::imdecode(fr.jpeg, cv::IMREAD_GRAYSCALE));
    if (f.grey.back().empty()) return f.error = "a frame does not decode", false;
    f.points.emplace_back();
    platform::camera::ObserveStats st;
    if (!obs.observe(f.grey.back(), {}, f.points.back(), st, f.error)) return false;
    f.tags.push_back(tags_of(f.points.back()));
  }
  return true;
}

const Flight& flight() {
  static const std::unique_ptr<Flight> f = [] {
    auto p = std::make_unique<Flight>();
    if (!load(*p)) std::fprintf(stderr, "bench_frame_to_domain: %s\n", p->error.c_str());
    return p;
  }();
  return *f;
}

// A stage's start: wall clock and this thread's CPU time (the detector runs with one
// thread, in this one), so that a loaded machine shows in wall time only.
struct Stamp {
  Clock::time_point wall;
  double cpu_s;
};
double thread_cpu_s() {
  timespec ts{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
Stamp stamp() { return {Clock::now(), thread_cpu_s()}; }

// Per-frame stage times of one benchmark run, reported as counters.
struct StageTimes {
  double total_s = 0, max_s = 0, cpu_s = 0;
  std::size_t frames = 0;
  /// Ends one frame's stage started at t0; returns its wall seconds.
  double add(const Stamp& t0) {
    const double s = std::chrono::duration<double>(Clock::now() - t0.wall).count();
    cpu_s += thread_cpu_s() - t0.cpu_s;
    total_s += s, max_s = std::max(max_s, s), ++frames;
    return s;
  }
  void finish(benchmark::State& state, std::size_t frames_per_iter) const {
    state.counters["frames"] = static_cast<double>(frames_per_iter);
    state.counters["ms_per_frame"] = frames > 0 ? 1e3 * total_s / static_cast<double>(frames) : 0.0;
    state.counters["ms_max_frame"] = 1e3 * max_s;
    state.counters["cpu_ms_per_frame"] = frames > 0 ? 1e3 * cpu_s / static_cast<double>(frames) : 0.0;
    state.SetItemsProcessed(static_cast<std::int64_t>(frames));
  }
};

bool usable(benchmark::State& state, const Flight& f) {
  if (!f.error.empty() || f.frames.empty()) {
    state.SkipWithError(f.error.empty() ? "no frames" : f.error.c_str());
    return false;
  }
  return true;
}

void feed(pipeline::EpochAssembler& a, const Event& e) {
  if (const auto* s = std::get_if<hal::AttitudeSample>(&e)) a.on_attitude(*s);
  else if (const auto* s2 = std::get_if<hal::AltitudeSample>(&e)) a.on_altitude(*s2);
  else if (const auto* s3 = std::get_if<hal::RangeSample>(&e)) a.on_range(*s3);
  else if (const auto* c = std::get_if<std::pair<codec::CoopMessage, std::uint64_t>>(&e))
    a.on_coop(c->first, c->second);
}

/// Plays the flight into a: the sensor samples untimed, `on_frame(frame)` at each frame.
template <class OnFrame>
void play(const Flight& f, pipeline::EpochAssembler& a, OnFrame&& on_frame) {
  for (const Event& e : f.events) {
    if (const auto* fi = std::get_if<std::size_t>(&e)) on_frame(f.frames[*fi], *fi);
    else feed(a, e);
  }
}

std::vector<std::uint32_t> pts_none() { return {}; }

// Tags of this robot's image points in an assembled problem (this frame's points).
std::vector<std::uint32_t> tags_in(const Problem& p, const pipeline::AssemblerConfig& a) {
  std::vector<std::uint32_t> t;
  const std::int32_t self = a.robots[a.self_index].robot_id;
  for (std::size_t i = 0; i < p.robots.size(); ++i)
    if (p.robots[i].id == self)
      for (std::size_t k = 0; k < p.robots[i].image_points.size(); ++k)
        t.push_back(camera::tag_of_landmark(p.robots[i].image_points[k].landmark_id));
  std::sort(t.begin(), t.end());
  t.erase(std::unique(t.begin(), t.end()), t.end());
  return t;
}

void add_robot_widths(const Result& r, double& wx_sum, double& n) {
  if (r.robots.size() == 0 || r.robots[0].hull.is_empty()) return;
  wx_sum += r.robots[0].hull[pose::kX].diam();
  n += 1;
}

void BM_JpegDecode(benchmark::State& state) {
  const Flight& f = flight();
  if (!usable(state, f)) return;
  StageTimes st;
  double bytes = 0;
  for (auto _ : state) {
    double iter_s = 0;
    for (const Frame& fr : f.frames) {
      const Stamp t0 = stamp();
      cv::Mat img = cv::imdecode(fr.jpeg, cv::IMREAD_GRAYSCALE);
      benchmark::DoNotOptimize(img.data);
      iter_s += st.add(t0);
      bytes += static_cast<double>(fr.jpeg.size());
    }
    state.SetIterationTime(iter_s);
  }
  st.finish(state, f.frames.size());
  state.counters["jpeg_kib"] = bytes / 1024.0 / static_cast<double>(std::max<std::size_t>(st.frames, 1));
}

void BM_DetectObserve(benchmark::State& state) {
  const Flight& f = flight();
  if (!usable(state, f)) return;
  std::string err;
  auto det = make_detector(f, err);
  if (!det) return state.SkipWithError(err.c_str());
  platform::camera::LandmarkObserver obs(*det, f.cam, f.map, /*with_centre=*/false);
  std::vector<camera::ImagePoint> pts;
  StageTimes st;
  double tags = 0, n_pts = 0;
  for (auto _ : state) {
    double iter_s = 0;
    for (const cv::Mat& img : f.grey) {
      platform::camera::ObserveStats os;
      const Stamp t0 = stamp();
      const bool ok = obs.observe(img, {}, pts, os, err);
      iter_s += st.add(t0);
      if (!ok) return state.SkipWithError(err.c_str());
      tags += static_cast<double>(os.used);
      n_pts += static_cast<double>(pts.size());
    }
    state.SetIterationTime(iter_s);
  }
  st.finish(state, f.grey.size());
  state.counters["tags"] = tags / static_cast<double>(std::max<std::size_t>(st.frames, 1));
  state.counters["image_points"] = n_pts / static_cast<double>(std::max<std::size_t>(st.frames, 1));
}

// epsilon_mm = 0: the node's configuration (epsilon_m, epsilon_yaw_rad); else epsilon_m =
// epsilon_mm / 1000 and epsilon_yaw = epsilon / 2 rad (as tests/bench/solver).
void BM_AssembleSolve(benchmark::State& state) {
  const Flight& f = flight();
  if (!usable(state, f)) return;
  const double eps_m = static_cast<double>(state.range(0)) * 1e-3;
  auto problem = std::make_unique<Problem>();
  auto ws = std::make_unique<SolverWorkspace<kMaxRobots>>();
  auto result = std::make_unique<Result>();
  Solver solver;
  StageTimes st;
  double wx = 0, n_wx = 0, boxes = 0, infeasible = 0;
  for (auto _ : state) {
    auto a = std::make_unique<pipeline::EpochAssembler>(f.acfg, f.scene);  // fresh state, untimed
    double iter_s = 0;
    play(f, *a, [&](const Frame& fr, std::size_t fi) {
      const Stamp t0 = stamp();
      for (const camera::ImagePoint& p : f.points[fi]) {  // as FramePipeline::epoch
        hal::ImagePointSample s;
        s.t_sample_us = fr.t_us;
        s.t_rx_us = fr.t_us;
        s.source = {hal::SourceKind::Camera, 0};
        s.landmark_id = static_cast<std::uint16_t>(p.landmark_id);
        s.u_px = p.u_px;
        s.v_px = p.v_px;
        a->on_image_point(s);
      }
      SolveStatus status = SolveStatus::Infeasible;
      if (a->assemble(fr.t_us, *problem) == pipeline::AssembleStatus::Ok) {
        problem->solver.deadline_us = 0;
        if (eps_m > 0) {
          problem->solver.epsilon_m = eps_m;
          problem->solver.epsilon_yaw_rad = eps_m / 2.0;
        }
        status = solver.solve(*problem, ws->view(), nullptr, *result);
      }
      iter_s += st.add(t0);
      if (status == SolveStatus::Infeasible) {
        infeasible += 1;
      } else {
        add_robot_widths(*result, wx, n_wx);
        boxes += static_cast<double>(result->stats.boxes_processed);
      }
    });
    state.SetIterationTime(iter_s);
  }
  st.finish(state, f.frames.size());
  const double n = static_cast<double>(std::max<std::size_t>(st.frames, 1));
  state.counters["boxes"] = boxes / n;
  state.counters["infeasible"] = infeasible / static_cast<double>(std::max<std::int64_t>(state.iterations(), 1));
  state.counters["r1_wx_cm"] = n_wx > 0 ? 100.0 * wx / n_wx : 0.0;
}

void BM_FrameToDomain(benchmark::State& state) {
  const Flight& f = flight();
  if (!usable(state, f)) return;
  platform::PosixClock clock;
  StageTimes st;
  platform::camera::RoiConfig roi;
  roi.enabled = state.range(0) != 0;
  roi.full_frame_every = state.range(0) == 2 ? 0 : f.cfg.roi_full_frame_every;
  const int threads = static_cast<int>(state.range(1));
  double wx = 0, n_wx = 0, infeasible = 0, bad = 0, detect_s = 0, roi_frames = 0, roi_area = 0, same = 0,
         detect_cpu_s = 0;
  std::size_t max_lost = 0;
  std::array<double, 7> modes{};
  for (auto _ : state) {
    // Fresh assembler and pipeline (detector creation included): untimed.
    auto a = std::make_unique<pipeline::EpochAssembler>(f.acfg, f.scene);
    auto pipe = std::make_unique<node::FramePipeline>(*a, f.cam, f.map);
    std::string err;
    if (!pipe->init(f.cfg.pixel_bound_px, f.cfg.refine_edges, err, roi, threads))
      return state.SkipWithError(err.c_str());
    node::EpochReport rep;
    double iter_s = 0;
    std::vector<std::size_t> lost;  // per tag id: frames in a row not found
    // BOUNDLOC_ROI_DUMP=DIR (roi:1, threads:1, first iteration): the frames and their
    // carried domains for boundloc-roi-timing (tests/bench/roi_timing).
    const char* dump_dir = std::getenv("BOUNDLOC_ROI_DUMP");
    std::ofstream dump;
    if (dump_dir != nullptr && state.range(0) == 1 && threads == 1 && state.iterations() == 0) {
      std::filesystem::create_directories(dump_dir);
      std::ofstream(std::string(dump_dir) + "/calibration.yaml") << f.calibration_text;
      std::ofstream(std::string(dump_dir) + "/landmarks.txt") << f.landmarks_text;
      std::ofstream setup(std::string(dump_dir) + "/setup.txt");
      setup.precision(17);
      for (double r : f.scene.camera.R_cam_robot) setup << r << ' ';
      for (double t : f.scene.camera.t_cam_robot) setup << t << ' ';
      setup << f.cfg.pixel_bound_px << ' ' << (f.cfg.refine_edges ? 1 : 0) << ' ' << f.cfg.roi_full_frame_every << '\n';
      dump.open(std::string(dump_dir) + "/domains.txt");
      dump.precision(17);
    }
    play(f, *a, [&](const Frame& fr, std::size_t fi) {
      const Stamp t0 = stamp();
      const cv::Mat img = cv::imdecode(fr.jpeg, cv::IMREAD_GRAYSCALE);
      pipe->epoch(fr.t_us, img.empty() ? nullptr : &img, clock, /*deadline_us=*/0, rep);
      iter_s += st.add(t0);
      if (dump.is_open() && !img.empty()) {
        char name[32];
        std::snprintf(name, sizeof name, "/%04zu.pgm", fi);
        cv::imwrite(std::string(dump_dir) + name, img);
        dump << pipe->carried_domain().size();
        for (const PoseBox& b : pipe->carried_domain())
          for (std::size_t k = 0; k < 6; ++k) dump << ' ' << b[k].lb() << ' ' << b[k].ub();
        dump << '\n';
      }
      detect_s += 1e-3 * rep.detect_ms;
      detect_cpu_s += 1e-3 * rep.detect_cpu_ms;
      bad += img.empty() || !rep.have_image ? 1 : 0;
      if (rep.status == SolveStatus::Infeasible) infeasible += 1;
      else add_robot_widths(*rep.result, wx, n_wx);
      if (rep.roi.mode == platform::camera::RoiMode::Regions) roi_frames += 1, roi_area += rep.roi.area_fraction;
      modes[static_cast<std::size_t>(rep.roi.mode)] += 1;
      const std::vector<std::uint32_t> got = rep.problem != nullptr ? tags_in(*rep.problem, a->config()) : pts_none();
      same += got == f.tags[fi] ? 1 : 0;
      for (std::uint32_t id : f.tags[fi]) {
        if (lost.size() <= id) lost.resize(id + 1, 0);
        lost[id] = std::binary_search(got.begin(), got.end(), id) ? 0 : lost[id] + 1;
        max_lost = std::max(max_lost, lost[id]);
      }
    });
    state.SetIterationTime(iter_s);
  }
  st.finish(state, f.frames.size());
  const double it = static_cast<double>(std::max<std::int64_t>(state.iterations(), 1));
  const double n = static_cast<double>(std::max<std::size_t>(st.frames, 1));
  state.counters["frames_without_points"] = bad / it;
  state.counters["infeasible"] = infeasible / it;
  state.counters["r1_wx_cm"] = n_wx > 0 ? 100.0 * wx / n_wx : 0.0;
  state.counters["detect_ms"] = 1e3 * detect_s / n;
  state.counters["detect_cpu_ms"] = 1e3 * detect_cpu_s / n;
  state.counters["roi_frames"] = roi_frames / n;
  state.counters["roi_area"] = roi_frames > 0 ? roi_area / roi_frames : 0.0;
  state.counters["same_tags"] = same / n;
  state.counters["max_lost"] = static_cast<double>(max_lost);
  // Why frames were searched whole, per frame (RoiMode).
  const char* names[7] = {"disabled", "no_domain", "periodic", "unbounded", "large", "regions", "missing"};
  for (std::size_t k = 1; k < 7 && roi.enabled; ++k)
    if (k != 5) state.counters[std::string("whole_") + names[k]] = modes[k] / n;
}

BENCHMARK(BM_JpegDecode)->UseManualTime()->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_DetectObserve)->UseManualTime()->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_AssembleSolve)
    ->ArgName("eps_mm")
    ->Arg(0)
    ->Arg(30)
    ->Arg(60)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);
BENCHMARK(BM_FrameToDomain)
    ->ArgNames({"roi", "threads"})
    ->Args({0, 1})
    ->Args({1, 1})
    ->Args({2, 1})
    ->Args({0, 2})
    ->Args({1, 2})
    ->Args({0, 4})
    ->Args({1, 4})
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);

}  // namespace
}  // namespace boundloc

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (argc > 1) boundloc::g_path = argv[1];  // a recording in place of the bundled flight
  benchmark::AddCustomContext("recording", boundloc::g_path);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
