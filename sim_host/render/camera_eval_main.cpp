// SPDX-License-Identifier: Apache-2.0
// boundloc-camera-eval: detection and bound coverage on rendered frames of the MILUV arena.
// Usage: boundloc-camera-eval [--arena DIR] [--frames N] [--seed S] [--refine 0|1] [--bound PX]
//                             [--lens miluv|barrel] [--blur PX] [--noise SIGMA] [--min-side PX] [--d-max M] [--dump DIR]
//        boundloc-camera-eval [--lens ...] --write-map FILE --write-calibration FILE   (scenario files only)
//        boundloc-camera-eval [--lens ...] [--frames N] [--seed S] --write-frames DIR      (frames + truth.txt)
// Prints detection rate, corner error percentiles, coverage of the bounded image
// points and per-frame detection time. Exit status 2 on bad arguments or files.
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <random>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "boundloc/cli/cli.hpp"
#include "boundloc/platform/camera/camera_files.hpp"
#include "boundloc/sim/arena.hpp"
#include "boundloc/sim/camera_eval.hpp"

namespace bs = boundloc::sim;
namespace bc = boundloc::camera;

int main(int argc, char** argv) {
  std::string arena_dir = BOUNDLOC_DEFAULT_ARENA_DIR, lens = "miluv";
  bs::EvalSettings s;
  boundloc::platform::camera::DetectorConfig cfg;
  bool bound_set = false;
  std::string map_out, calib_out, frames_out;
  namespace cli = boundloc::cli;
  int refine = cfg.refine_edges ? 1 : 0;
  CLI::App app{
      "Detection and bound coverage on rendered frames of the MILUV arena: detection rate, corner error "
      "percentiles, coverage of the bounded image points, detection time per frame. With --write-map / "
      "--write-calibration: the scenario files only; with --write-frames: frames and truth.txt only.",
      "boundloc-camera-eval"};
  app.add_option("--arena", arena_dir, "MILUV arena configuration folder")->type_name("DIR")->capture_default_str();
  cli::checked(app, "--frames", s.frames, "rendered frames", "N", cli::integer(1, 1000000));
  cli::checked(app, "--seed", s.seed, "random seed", "S", cli::integer<std::uint64_t>(0));
  cli::checked(app, "--refine", refine, "edge refinement of the detector", "0|1", cli::integer(0, 1));
  app.add_option("--bound", cfg.pixel_bound_px, "image-point bound, px; default: the validated minimum for --refine")
      ->type_name("PX")
      ->check(cli::positive());
  cli::checked(app, "--lens", lens, "lens model", "miluv|barrel", CLI::IsMember({"miluv", "barrel"}));
  cli::checked(app, "--blur", s.blur_max_px, "largest blur sigma, px", "PX", cli::real(0));
  cli::checked(app, "--noise", s.noise_max, "largest noise sigma, grey levels", "SIGMA", cli::real(0));
  cli::checked(app, "--min-side", cfg.min_side_px, "detector's shortest accepted tag side, px", "PX", cli::real(0));
  cli::checked(app, "--d-max", s.d_max_m, "largest camera-to-tag distance, m", "M",
               cli::real(s.d_min_m, std::numeric_limits<double>::infinity(), true));
  app.add_option("--dump", s.dump_dir, "write the failing frames here")->type_name("DIR");
  app.add_option("--write-map", map_out, "write the landmark map (scenario files only)")->type_name("FILE");
  app.add_option("--write-calibration", calib_out, "write the camera calibration (scenario files only)")
      ->type_name("FILE");
  app.add_option("--write-frames", frames_out, "write timestamped frames and truth.txt into DIR")->type_name("DIR");
  app.footer("Exit status: 0 ok; 2 bad arguments or files.");
  if (const auto rc = cli::parse(app, argc, argv)) return *rc;
  cfg.refine_edges = refine != 0;
  bound_set = app.count("--bound") > 0;
  if (!bound_set) cfg.pixel_bound_px = cfg.refine_edges ? cfg.kMinBoundRefinePx : cfg.kMinBoundNoRefinePx;
  bs::ArenaConfig arena;
  std::string err;
  if (!bs::load_miluv_arena(arena_dir, arena, err)) {
    std::fprintf(stderr, "boundloc-camera-eval: %s\n", err.c_str());
    return 2;
  }
  bc::CameraModel cam = arena.camera;
  if (lens == "barrel") {
    cam.dist = {-0.28, 0.07, 0.0012, -0.0009, 0.0};
    if (cam.check_injective() != bc::CameraError::Ok) return 2;
  }
  bc::LandmarkMap map;
  if (!bs::arena_landmark_map(arena, "0", 0.16, 0.0, 0.0, map, err)) {
    std::fprintf(stderr, "boundloc-camera-eval: %s\n", err.c_str());
    return 2;
  }
  if (!map_out.empty() || !calib_out.empty()) {
    // Scenario files only: the landmark map (constellation 0, 0.16 m tags, 5 mm and
    // 0.02 rad survey bounds) and the camera calibration in OpenCV's format.
    if (!map_out.empty()) {
      bc::LandmarkMap surveyed;
      if (!bs::arena_landmark_map(arena, "0", 0.16, 0.005, 0.02, surveyed, err)) return 2;
      std::FILE* f = std::fopen(map_out.c_str(), "w");
      if (!f) return 2;
      const std::string text =
          "# MILUV arena, tag constellation 0 (../shared/data/miluv-config, MIT licence);\n"
          "# orientations and tag size assumed, see sim_host/arena/include/boundloc/sim/arena.hpp\n" +
          bs::format_landmark_map(surveyed);
      std::fputs(text.c_str(), f);
      std::fclose(f);
    }
    if (!calib_out.empty() && !boundloc::platform::camera::save_calibration(calib_out, cam, err)) {
      std::fprintf(stderr, "boundloc-camera-eval: %s\n", err.c_str());
      return 2;
    }
    return 0;
  }
  if (!frames_out.empty()) {
    // A folder of timestamped frames (<t_us>.png, 10 Hz) and truth.txt:
    // "t_us id in_view(1) u0 v0 ... u3 v3 (distorted) u0 v0 ... u3 v3 uc vc (undistorted)" per tag in view.
    bs::FrameRenderer renderer(cam, map.family());
    if (!renderer.ok()) return 2;
    std::mt19937_64 rng(s.seed);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    std::FILE* tf = std::fopen((frames_out + "/truth.txt").c_str(), "w");
    if (!tf) {
      std::fprintf(stderr, "boundloc-camera-eval: cannot write %s/truth.txt\n", frames_out.c_str());
      return 2;
    }
    std::fprintf(tf,
                 "# t_us id in_view u0 v0 u1 v1 u2 v2 u3 v3 (distorted) u0 v0 u1 v1 u2 v2 u3 v3 uc vc (undistorted) "
                 "view_angle_rad\n");
    for (int i = 0; i < s.frames; ++i) {
      const auto tags = map.tags();
      const bc::TagSurvey& target = tags[static_cast<std::size_t>(rng() % tags.size())];
      const bs::CameraPose pose = bs::random_view_of(target, cam, s.d_min_m, s.d_max_m, s.max_angle_rad, rng);
      bs::RenderSettings rs;
      rs.blur_sigma_px = s.blur_max_px * U(rng);
      rs.noise_sigma = s.noise_max * U(rng);
      rs.gain = 0.7 + 0.5 * U(rng);
      rs.gradient = 0.3 * U(rng);
      rs.seed = rng();
      cv::Mat img;
      std::vector<bs::TagTruth> truth;
      renderer.render(pose, tags, rs, img, truth);
      const std::uint64_t t_us = 1000000u + 100000u * static_cast<std::uint64_t>(i);
      if (!cv::imwrite(frames_out + "/" + std::to_string(t_us) + ".png", img)) return 2;
      for (const auto& t : truth) {
        if (!t.in_view) continue;
        std::fprintf(tf, "%llu %u %d", static_cast<unsigned long long>(t_us), t.id, t.in_view ? 1 : 0);
        for (const auto& c : t.corners_px) std::fprintf(tf, " %.6f %.6f", c[0], c[1]);
        for (const auto& c : t.corners_und_px) std::fprintf(tf, " %.6f %.6f", c[0], c[1]);
        std::fprintf(tf, " %.6f %.6f %.4f\n", t.centre_und_px[0], t.centre_und_px[1], t.view_angle_rad);
      }
    }
    std::fclose(tf);
    return 0;
  }
  const bs::EvalResult r = bs::evaluate_rendered(cam, map, cfg, s);
  std::printf("lens %s refine %d bound %.2f px frames %d blur<=%.1f noise<=%.1f\n", lens.c_str(), cfg.refine_edges,
              cfg.pixel_bound_px, r.frames, s.blur_max_px, s.noise_max);
  std::printf("must-detect %d found %d (%.2f %%), detections %d, wrong id %d\n", r.must_detect, r.must_detected,
              r.must_detect ? 100.0 * r.must_detected / r.must_detect : 0.0, r.detected, r.wrong_id);
  std::printf("corner error px: mean %.3f p50 %.3f p95 %.3f p99 %.3f max %.3f (n=%zu)\n",
              r.corner_err_px.empty() ? 0.0 : [&] { double m = 0; for (double e : r.corner_err_px) m += e; return m / r.corner_err_px.size(); }(),
              bs::percentile(r.corner_err_px, 50), bs::percentile(r.corner_err_px, 95),
              bs::percentile(r.corner_err_px, 99), bs::percentile(r.corner_err_px, 100), r.corner_err_px.size());
  std::printf("coverage: corners %d/%d, centres %d/%d, worst excess %.3f px\n", r.corner_covered, r.corner_points,
              r.centre_covered, r.centre_points, bs::percentile(r.worst_excess_px, 100));
  std::printf("mean undistorted interval width: corner %.3f px, centre %.3f px\n",
              r.corner_points ? r.corner_width_sum / r.corner_points : 0.0,
              r.centre_points ? r.centre_width_sum / r.centre_points : 0.0);
  std::printf("time per frame: detect+observe %.2f ms, render %.2f ms\n", r.frames ? r.detect_ms_total / r.frames : 0.0,
              r.frames ? r.render_ms_total / r.frames : 0.0);
  for (const auto& f : r.failures) std::printf("  %s\n", f.c_str());
  return 0;
}
