// SPDX-License-Identifier: Apache-2.0
// boundloc-corner-accuracy: the AprilTag detector's corner error on your own
// images, against reference corners, and a suggested pixel_bound_px.
// Usage: boundloc-corner-accuracy [options] IMAGE...   (see --help)
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "boundloc/sim/corner_accuracy.hpp"

namespace bs = boundloc::sim;
namespace pc = boundloc::platform::camera;

namespace {

constexpr const char* kUsage =
    "usage: boundloc-corner-accuracy [options] IMAGE...\n"
    "Detects AprilTags in each IMAGE and compares their corners with the reference\n"
    "corners in IMAGE's name with the extension replaced by .txt, one tag per line:\n"
    "    ID, (u0 v0), (u1 v1), (u2 v2), (u3 v3)\n"
    "corners in the AprilTag library's order and pixel convention (top-left pixel\n"
    "centre at (0.5, 0.5)), as in the library's test data; '#' lines are skipped.\n"
    "Prints per tag and overall the worst corner coordinate error max(|du|, |dv|)\n"
    "and the angle-normalised error (times sqrt(1 - |cos corner angle|), what\n"
    "pixel_bound_px bounds), and a suggested pixel_bound_px. A detection matches a\n"
    "reference tag of the same id when no corner is off by more than half its side.\n"
    "Detector settings (defaults: the flight defaults of DetectorConfig):\n"
    "  --refine 0|1          edge refinement (node key refine_edges) [0]\n"
    "  --max-hamming N       accepted corrected bits, 0..2 [0]\n"
    "  --min-margin X        minimum decision margin [30]\n"
    "  --min-side PX         minimum tag side [20]\n"
    "  --border PX           minimum white-border distance to the image edge [2]\n"
    "  --family NAME         tag family [tag36h11]\n"
    "  --reference-settings  the settings of the library's reference files:\n"
    "                        hamming 2, margin 0, side 0, border 0, refine 0\n"
    "Output and checks:\n"
    "  --safety F            suggested bound = F x worst angle-normalised error,\n"
    "                        at least the validated minimum [2]\n"
    "  --max-error PX        exit 1 if the worst corner coordinate error exceeds PX\n"
    "  --require-all         exit 1 if a reference tag is not detected\n"
    "  --quiet               summary only\n"
    "  --help                this text\n"
    "Exit status: 0 done, 1 a check failed, 2 bad arguments or files.\n";

int usage_error(const std::string& msg) {
  std::fprintf(stderr, "boundloc-corner-accuracy: %s\n(--help for usage)\n", msg.c_str());
  return 2;
}

bool to_double(const char* s, double& v) {
  char* end = nullptr;
  v = std::strtod(s, &end);
  return end != s && *end == '\0' && std::isfinite(v);
}

std::string reference_path(const std::string& image) {
  const std::size_t slash = image.find_last_of('/');
  const std::size_t dot = image.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return image + ".txt";
  return image.substr(0, dot) + ".txt";
}

}  // namespace

int main(int argc, char** argv) {
  pc::DetectorConfig cfg;
  double safety = 2.0, max_error = -1.0;
  bool require_all = false, quiet = false;
  std::vector<std::string> images;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](double& v) {
      if (i + 1 >= argc) return false;
      return to_double(argv[++i], v);
    };
    double v = 0;
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (a == "--refine") {
      if (!value(v) || (v != 0 && v != 1)) return usage_error("--refine needs 0 or 1");
      cfg.refine_edges = v == 1;
    } else if (a == "--max-hamming") {
      if (!value(v) || !(v == 0 || v == 1 || v == 2)) return usage_error("--max-hamming needs 0, 1 or 2");
      cfg.max_hamming = static_cast<int>(v);
    } else if (a == "--min-margin") {
      if (!value(v) || v < 0) return usage_error("--min-margin needs a number >= 0");
      cfg.min_decision_margin = static_cast<float>(v);
    } else if (a == "--min-side") {
      if (!value(v) || v < 0) return usage_error("--min-side needs pixels >= 0");
      cfg.min_side_px = v;
    } else if (a == "--border") {
      if (!value(v) || v < 0) return usage_error("--border needs pixels >= 0");
      cfg.border_margin_px = v;
    } else if (a == "--family") {
      if (i + 1 >= argc || !boundloc::camera::family_from_name(argv[++i], cfg.family))
        return usage_error("--family needs a tag family name (tag36h11, tag25h9, tag16h5, tagStandard41h12)");
    } else if (a == "--reference-settings") {
      cfg.refine_edges = false;
      cfg.max_hamming = 2;
      cfg.min_decision_margin = 0;
      cfg.min_side_px = 0;
      cfg.border_margin_px = 0;
    } else if (a == "--safety") {
      if (!value(v) || !(v >= 1)) return usage_error("--safety needs a number >= 1");
      safety = v;
    } else if (a == "--max-error") {
      if (!value(v) || v < 0) return usage_error("--max-error needs pixels >= 0");
      max_error = v;
    } else if (a == "--require-all") {
      require_all = true;
    } else if (a == "--quiet") {
      quiet = true;
    } else if (!a.empty() && a[0] == '-') {
      return usage_error("unknown option " + a);
    } else {
      images.push_back(a);
    }
  }
  if (images.empty()) return usage_error("no image given");
  std::string err;
  auto det = pc::TagDetector::create(cfg, err);
  if (!det) return usage_error("detector settings: " + err);
  std::size_t n_ref = 0, n_matched = 0, n_det = 0;
  double worst = 0, worst_norm = 0, sum = 0;
  std::string worst_where;
  for (const std::string& path : images) {
    const std::string ref_path = reference_path(path);
    std::ifstream rf(ref_path);
    if (!rf) return usage_error(ref_path + ": cannot read the reference corners");
    std::stringstream ss;
    ss << rf.rdbuf();
    std::vector<bs::ReferenceTag> ref;
    if (!bs::parse_reference_tags(ss.str(), ref, err)) return usage_error(ref_path + ": " + err);
    const cv::Mat gray = cv::imread(path, cv::IMREAD_GRAYSCALE);
    if (gray.empty()) return usage_error(path + ": cannot read the image");
    bs::ImageAccuracy acc;
    if (!bs::measure_image(*det, gray, ref, acc, err)) return usage_error(path + ": " + err);
    std::size_t matched = 0;
    double img_worst = 0;
    for (const bs::TagAccuracy& t : acc.tags) {
      if (!quiet) {
        if (t.matched)
          std::printf("%s line %zu: tag %u: worst corner error %.3f px, angle-normalised %.3f px\n", path.c_str(),
                      t.ref.line, t.ref.id, t.worst_px, t.worst_normalised_px);
        else
          std::printf("%s line %zu: tag %u: not detected with these settings\n", path.c_str(), t.ref.line, t.ref.id);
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
  std::printf("summary: %zu images, %zu/%zu reference tags matched (%zu not detected), %zu detections\n",
              images.size(), n_matched, n_ref, n_ref - n_matched, n_det);
  std::printf("worst corner coordinate error %.3f px (%s), mean per-tag worst %.3f px, worst angle-normalised %.3f px\n",
              worst, worst_where.empty() ? "-" : worst_where.c_str(), n_matched ? sum / n_matched : 0.0, worst_norm);
  std::printf("suggested pixel_bound_px = %.2f (%.1f x %.3f px = %.2f px; the validated minimum for refine_edges = %d "
              "is %.1f px)\n",
              std::max(raw, floor), safety, worst_norm, raw, cfg.refine_edges ? 1 : 0, floor);
  std::printf("note: the references are what you compare against; this measures agreement with them, and a bound\n"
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
