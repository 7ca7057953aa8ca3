// SPDX-License-Identifier: Apache-2.0
#include "boundloc/platform/camera/roi_detector.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace boundloc::platform::camera {

namespace bc = boundloc::camera;

namespace {
constexpr int kTilePx = 4;  // the library's threshold tile (apriltag_quad_thresh.c, tilesz)

int floor_to_tile(double v) { return static_cast<int>(std::floor(v / kTilePx)) * kTilePx; }
int ceil_to_tile(double v) { return static_cast<int>(std::ceil(v / kTilePx)) * kTilePx; }
}  // namespace

const char* to_string(RoiMode m) noexcept {
  switch (m) {
    case RoiMode::Disabled: return "disabled";
    case RoiMode::NoDomain: return "no_domain";
    case RoiMode::Periodic: return "periodic";
    case RoiMode::Unbounded: return "unbounded";
    case RoiMode::Large: return "large";
    case RoiMode::Regions: return "regions";
    case RoiMode::Missing: return "missing";
  }
  return "?";
}

std::string RoiConfig::validate() const {
  std::ostringstream e;
  if (full_frame_every < 0) e << "roi_full_frame_every " << full_frame_every << " must be >= 0";
  else if (margin_px < 2 * kTilePx || margin_px > 256)
    e << "roi_margin_px " << margin_px << " not in 8..256 (two 4-pixel threshold tiles at least)";
  else if (!(max_area_fraction > 0.0 && max_area_fraction <= 1.0))
    e << "roi_max_area_fraction " << max_area_fraction << " not in (0, 1]";
  else if (projection.tag_splits < 1 || projection.tag_splits > 8)
    e << "roi tag_splits " << projection.tag_splits << " not in 1..8";
  else if (projection.yaw_splits < 1 || projection.yaw_splits > 16)
    e << "roi yaw_splits " << projection.yaw_splits << " not in 1..16";
  return e.str();
}

RoiTagDetector::RoiTagDetector(TagDetector& detector, const bc::CameraModel& cam, const Camera& mount,
                               const bc::LandmarkMap& map, const RoiConfig& config)
    : det_(detector), cam_(cam), mount_(mount), map_(map), config_(config) {
  config_.projection.border_scale = detector.border_scale();
}

void RoiTagDetector::plan(std::span<const PoseBox> domain, RoiPlan& out) const {
  out.crops.clear();
  out.tags.clear();
  out.area_fraction = 0.0;
  if (!config_.enabled) {
    out.mode = RoiMode::Disabled;
    return;
  }
  if (domain.empty()) {
    out.mode = RoiMode::NoDomain;
    return;
  }
  const double W = cam_.width, H = cam_.height;
  const double bm = det_.config().border_margin_px;
  // The subpaving's boxes are small: one patch and no pieces each (on the 25 Hz flight half
  // the planning time of 2 x 2 patches for 1 % more area).
  bc::TagRoiSettings per_box = config_.projection;
  per_box.tag_splits = 1;
  per_box.yaw_splits = 1;
  per_box.xy_splits = 1;
  std::vector<cv::Rect>& own = tag_crops_;
  own.clear();
  for (const bc::TagSurvey& tag : map_.tags()) {
    bc::PixelRect rect;
    const bc::RoiStatus st = bc::tag_pixel_rect(cam_, mount_, tag, domain, config_.projection, per_box, rect);
    if (st == bc::RoiStatus::Outside) continue;
    if (st == bc::RoiStatus::Unbounded) {
      out.mode = RoiMode::Unbounded;
      out.crops.clear();
      out.tags.clear();
      return;
    }
    // The detector keeps a tag whose white border is within [bm, size - bm] in its own
    // convention (pixel corners at integers): ours + 0.5.
    const bool expected =
        rect.u_lo + 0.5 >= bm && rect.u_hi + 0.5 <= W - bm && rect.v_lo + 0.5 >= bm && rect.v_hi + 0.5 <= H - bm;
    // Pixel index i covers [i - 0.5, i + 0.5]: the crop holds the pixels the rectangle meets, plus the margin.
    const int x0 = std::max(0, floor_to_tile(std::floor(rect.u_lo + 0.5) - config_.margin_px));
    const int y0 = std::max(0, floor_to_tile(std::floor(rect.v_lo + 0.5) - config_.margin_px));
    const int x1 = std::min(static_cast<int>(W), ceil_to_tile(std::floor(rect.u_hi + 0.5) + 1 + config_.margin_px));
    const int y1 = std::min(static_cast<int>(H), ceil_to_tile(std::floor(rect.v_hi + 0.5) + 1 + config_.margin_px));
    out.tags.push_back({tag.id, rect, expected, -1});
    own.emplace_back(x0, y0, std::max(0, x1 - x0), std::max(0, y1 - y0));
    if (x1 - x0 >= 16 && y1 - y0 >= 16) out.crops.push_back(own.back());
  }
  // Overlapping crops are merged into their bounding box when that searches no more pixels
  // than the two apart (at most n - 1 merges); the others are searched apart.
  for (bool merged = true; merged;) {
    merged = false;
    for (std::size_t i = 0; i < out.crops.size() && !merged; ++i)
      for (std::size_t j = i + 1; j < out.crops.size() && !merged; ++j)
        if ((out.crops[i] & out.crops[j]).area() > 0 &&
            (out.crops[i] | out.crops[j]).area() <= out.crops[i].area() + out.crops[j].area()) {
          out.crops[i] |= out.crops[j];
          out.crops.erase(out.crops.begin() + static_cast<std::ptrdiff_t>(j));
          merged = true;
        }
  }
  // Each tag is searched in the crop holding its own crop (its margin all around).
  for (std::size_t t = 0; t < out.tags.size(); ++t)
    for (std::size_t c = 0; c < out.crops.size() && out.tags[t].crop < 0; ++c)
      if (own[t].area() > 0 && (out.crops[c] & own[t]) == own[t]) out.tags[t].crop = static_cast<int>(c);
  double area = 0;
  for (const cv::Rect& r : out.crops) area += static_cast<double>(r.area());
  out.area_fraction = area / (W * H);
  out.mode = out.area_fraction > config_.max_area_fraction ? RoiMode::Large : RoiMode::Regions;
  if (out.mode != RoiMode::Regions) out.crops.clear();
}

bool RoiTagDetector::detect(const cv::Mat& gray, std::span<const PoseBox> domain, std::vector<TagDetection>& out,
                            RoiFrameStats& stats, std::string& error) {
  stats = {};
  out.clear();
  if (gray.cols != static_cast<int>(cam_.width) || gray.rows != static_cast<int>(cam_.height)) {
    error = "image is " + std::to_string(gray.cols) + "x" + std::to_string(gray.rows) + ", calibration is " +
            std::to_string(cam_.width) + "x" + std::to_string(cam_.height);
    return false;
  }
  ++counters_.frames;
  ++frame_;
  const bool periodic = config_.full_frame_every > 0 && frame_ >= static_cast<std::uint64_t>(config_.full_frame_every);
  plan(domain, plan_);
  stats.predicted = plan_.tags.size();
  stats.mode = plan_.mode == RoiMode::Regions && periodic ? RoiMode::Periodic : plan_.mode;
  if (stats.mode != RoiMode::Regions) {
    ++counters_.full_frames;
    frame_ = 0;
    return det_.detect(gray, out, error);
  }
  stats.regions = plan_.crops.size();
  stats.area_fraction = plan_.area_fraction;
  for (std::size_t ci = 0; ci < plan_.crops.size(); ++ci) {
    const cv::Rect& r = plan_.crops[ci];
    if (!det_.detect(gray(r), crop_dets_, error)) return false;
    for (TagDetection d : crop_dets_) {
      // A predicted tag is taken from its own crop only (another crop may cut it); any
      // other id once.
      const auto t =
          std::find_if(plan_.tags.begin(), plan_.tags.end(), [&d](const RoiPlan::Tag& p) { return p.id == d.id; });
      if (t != plan_.tags.end()
              ? t->crop != static_cast<int>(ci)
              : std::any_of(out.begin(), out.end(), [&d](const TagDetection& o) { return o.id == d.id; }))
        continue;
      for (auto& c : d.corners_px) {
        c[0] += r.x;
        c[1] += r.y;
      }
      d.centre_px[0] += r.x;
      d.centre_px[1] += r.y;
      out.push_back(d);
    }
  }
  // Found: a detection of the tag's id centred in its rectangle.
  const auto found = [](const std::vector<TagDetection>& v, const RoiPlan::Tag& t) {
    return std::any_of(v.begin(), v.end(), [&t](const TagDetection& d) {
      return d.id == t.id && t.rect.contains(d.centre_px[0], d.centre_px[1]);
    });
  };
  const auto found_anywhere = [](const std::vector<TagDetection>& v, std::uint32_t id) {
    return std::any_of(v.begin(), v.end(), [id](const TagDetection& d) { return d.id == id; });
  };
  for (const RoiPlan::Tag& t : plan_.tags)
    if (t.expected && !found(out, t)) ++stats.missing;
  if (stats.missing == 0) {
    ++counters_.region_frames;
    return true;
  }
  // A tag that should be in view was not found in its region: search the whole frame now.
  std::vector<TagDetection> regions;
  regions.swap(out);
  stats.mode = RoiMode::Missing;
  ++counters_.missing_frames;
  ++counters_.full_frames;
  frame_ = 0;
  if (!det_.detect(gray, out, error)) return false;
  for (const RoiPlan::Tag& t : plan_.tags)
    if (t.expected && !found(regions, t) && found_anywhere(out, t.id)) ++stats.recovered;
  counters_.recovered += stats.recovered;
  return true;
}

}  // namespace boundloc::platform::camera
