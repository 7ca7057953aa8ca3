// SPDX-License-Identifier: Apache-2.0
// boundloc-corner-accuracy: the AprilTag detector's corner error on your own
// images, against reference corners, and a suggested pixel_bound_px.
// Usage: boundloc-corner-accuracy [options] IMAGE...   (see --help)
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "boundloc/cli/cli.hpp"
#include "boundloc/sim/corner_accuracy.hpp"

namespace bs = boundloc::sim;
namespace pc = boundloc::platform::camera;

namespace {

int input_error(const std::string& msg) {
  std::fprintf(stderr, "boundloc-corner-accuracy: %s\n", msg.c_str());
  return 2;
}

std::string reference_path(const std::string& image) {
  const std::size_t slash = image.find_last_of('/');
  const std::size_t dot = image.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return image + ".txt";
  return image.substr(0, dot) + ".txt";
}

}  // namespace

int main(int argc, char** argv) {
  namespace cli = boundloc::cli;
  pc::DetectorConfig cfg;
  double safety = 2.0, max_error = -1.0;
  bool require_all = false, quiet = false, reference_settings = false;
  int refine = cfg.refine_edges ? 1 : 0;
  double min_margin = cfg.min_decision_margin;
  std::string family = "tag36h11";
  std::vector<std::string> images;
  CLI::App app{
      "Detects AprilTags in each IMAGE and compares their corners with the reference corners in IMAGE's "
      "name with the extension replaced by .txt, one tag per line: ID, (u0 v0), (u1 v1), (u2 v2), (u3 v3), "
      "corners in the AprilTag library's order and pixel convention (top-left pixel centre at (0.5, 0.5)), "
      "as in the library's test data; '#' lines are skipped. Prints per tag and overall the worst corner "
      "coordinate error max(|du|, |dv|) and the angle-normalised error (times sqrt(1 - |cos corner angle|), "
      "what pixel_bound_px bounds), and a suggested pixel_bound_px. A detection matches a reference tag of "
      "the same id when no corner is off by more than half its side. Detector settings default to the "
      "flight defaults of DetectorConfig.",
      "boundloc-corner-accuracy"};
  app.add_option("IMAGE", images, "images with reference corners beside them")->required()->type_name("IMAGE");
  cli::checked(app, "--refine", refine, "edge refinement (node key refine_edges)", "0|1", cli::integer(0, 1));
  cli::checked(app, "--max-hamming", cfg.max_hamming, "accepted corrected bits", "N", cli::integer(0, 2));
  cli::checked(app, "--min-margin", min_margin, "minimum decision margin", "X", cli::real(0));
  cli::checked(app, "--min-side", cfg.min_side_px, "minimum tag side, px", "PX", cli::real(0));
  cli::checked(app, "--border", cfg.border_margin_px, "minimum white-border distance to the image edge, px", "PX",
               cli::real(0));
  cli::checked(app, "--family", family, "tag family", "NAME",
               CLI::IsMember({"tag36h11", "tag25h9", "tag16h5", "tagStandard41h12"}));
  app.add_flag("--reference-settings", reference_settings,
               "the settings of the library's reference files: hamming 2, margin 0, side 0, border 0, refine 0 "
               "(for the detector options not given)");
  cli::checked(app, "--safety", safety,
               "suggested bound = F x worst angle-normalised error, at least the validated "
               "minimum",
               "F", cli::real(1));
  app.add_option("--max-error", max_error, "exit 1 if the worst corner coordinate error exceeds PX")
      ->type_name("PX")
      ->check(cli::real(0));
  app.add_flag("--require-all", require_all, "exit 1 if a reference tag is not detected");
  app.add_flag("--quiet", quiet, "summary only");
  app.footer("Exit status: 0 done, 1 a check failed, 2 bad arguments or files.");
  if (const auto rc = cli::parse(app, argc, argv)) return *rc;
  if (reference_settings) {  // the reference values, for the detector options not given
    if (app.count("--refine") == 0) refine = 0;
    if (app.count("--max-hamming") == 0) cfg.max_hamming = 2;
    if (app.count("--min-margin") == 0) min_margin = 0;
    if (app.count("--min-side") == 0) cfg.min_side_px = 0;
    if (app.count("--border") == 0) cfg.border_margin_px = 0;
  }
  cfg.refine_edges = refine != 0;
  cfg.min_decision_margin = static_cast<float>(min_margin);
  if (!boundloc::camera::family_from_name(family, cfg.family))
    return cli::usage_error(app, "--family: unknown tag family " + family);
  std::string err;
  auto det = pc::TagDetector::create(cfg, err);
  if (!det) return input_error("detector settings: " + err);
  std::size_t n_ref = 0, n_matched = 0, n_det = 0;
  double worst = 0, worst_norm = 0, sum = 0;
  std::string worst_where;
  for (const std::string& path : images) {
    const std::string ref_path = reference_path(path);
    std::ifstream rf(ref_path);
    if (!rf) return input_error(ref_path + ": cannot read the reference corners");
    std::stringstream ss;
    ss << rf.rdbuf();
    std::vector<bs::ReferenceTag> ref;
    if (!bs::parse_reference_tags(ss.str(), ref, err)) return input_error(ref_path + ": " + err);
    const cv::Mat gray = cv::imread(path, cv::IMREAD_GRAYSCALE);
    if (gray.empty()) return input_error(path + ": cannot read the image");
    bs::ImageAccuracy acc;
    if (!bs::measure_image(*det, gray, ref, acc, err)) return input_error(path + ": " + err);
    std::size_t matched = 0;
    double img_worst = 0;
    for (const bs::TagAccuracy& t : acc.tags) {
      if (!quiet) {
        if (t.matched)
          std::printf("%s line %zu: tag %u: worst corner error %.3f px, angle-normalised %.3f px\n", path.c_str(),
                      t.ref.line, t.ref.id, t.worst_px, t.worst_normalised_px);
        else std::printf("%s line %zu: tag %u: not detected with these settings\n", path.c_str(), t.ref.line, t.ref.id);
      }
      if (!t.matched) continue;
      ++matched;
      sum += t.worst_px;
      img_worst = std::max(img_worst, t.worst_px);
      worst_norm = std::max(worst_norm, t.worst_normalised_px);
      if (t.worst_px > worst) {
        worst = t.worst_px;
        worst_where = path + " line " + std::to_string(t.ref.line);
      }
    }
    std::printf("%s: %zu reference tags, %zu detected, %zu matched, worst corner error %.3f px\n", path.c_str(),
                acc.tags.size(), acc.detections, matched, img_worst);
    n_ref += acc.tags.size();
    n_matched += matched;
    n_det += acc.detections;
  }
  const double floor = cfg.refine_edges ? cfg.kMinBoundRefinePx : cfg.kMinBoundNoRefinePx;
  const double raw = std::ceil(safety * worst_norm * 100.0) / 100.0;
  std::printf("summary: %zu images, %zu/%zu reference tags matched (%zu not detected), %zu detections\n", images.size(),
              n_matched, n_ref, n_ref - n_matched, n_det);
  std::printf(
      "worst corner coordinate error %.3f px (%s), mean per-tag worst %.3f px, worst angle-normalised %.3f px\n", worst,
      worst_where.empty() ? "-" : worst_where.c_str(), n_matched ? sum / n_matched : 0.0, worst_norm);
  std::printf(
      "suggested pixel_bound_px = %.2f (%.1f x %.3f px = %.2f px; the validated minimum for refine_edges = %d "
      "is %.1f px)\n",
      std::max(raw, floor), safety, worst_norm, raw, cfg.refine_edges ? 1 : 0, floor);
  std::printf(
      "note: the references are what you compare against; this measures agreement with them, and a bound\n"
      "      holds only for images like these (same camera, settings, tag sizes, blur, lighting).\n");
  int rc = 0;
  if (max_error >= 0 && worst > max_error) {
    std::fprintf(stderr, "boundloc-corner-accuracy: worst corner error %.3f px exceeds --max-error %.3f px\n", worst,
                 max_error);
    rc = 1;
  }
  if (require_all && n_matched < n_ref) {
    std::fprintf(stderr, "boundloc-corner-accuracy: %zu reference tags not detected (--require-all)\n",
                 n_ref - n_matched);
    rc = 1;
  }
  return rc;
}
