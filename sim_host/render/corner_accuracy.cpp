// SPDX-License-Identifier: Apache-2.0
#include "boundloc/sim/corner_accuracy.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace boundloc::sim {
namespace {

// sqrt(1 - |cos theta|) at corner k of a quad (0 when degenerate).
double angle_factor(const std::array<std::array<double, 2>, 4>& c, std::size_t k) {
  const auto& p = c[k];
  const auto& q = c[(k + 1) % 4];
  const auto& r = c[(k + 3) % 4];
  const double ax = q[0] - p[0], ay = q[1] - p[1], bx = r[0] - p[0], by = r[1] - p[1];
  const double n = std::hypot(ax, ay) * std::hypot(bx, by);
  if (!(n > 0.0)) return 0.0;
  return std::sqrt(std::max(0.0, 1.0 - std::fabs(ax * bx + ay * by) / n));
}

}  // namespace

bool parse_reference_tags(const std::string& text, std::vector<ReferenceTag>& out, std::string& error) {
  out.clear();
  std::istringstream in(text);
  std::string line;
  std::size_t n = 0;
  while (std::getline(in, line)) {
    ++n;
    const std::size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    ReferenceTag r;
    r.line = n;
    long id = -1;
    int used = 0;
    const int got =
        std::sscanf(line.c_str(), " %ld , ( %lf %lf ) , ( %lf %lf ) , ( %lf %lf ) , ( %lf %lf ) %n", &id, &r.p[0][0],
                    &r.p[0][1], &r.p[1][0], &r.p[1][1], &r.p[2][0], &r.p[2][1], &r.p[3][0], &r.p[3][1], &used);
    bool finite = true;
    for (const auto& c : r.p) finite = finite && std::isfinite(c[0]) && std::isfinite(c[1]);
    if (got != 9 || static_cast<std::size_t>(used) != line.size() || id < 0 || id > 1000000 || !finite) {
      error = "line " + std::to_string(n) +
              ": expected 'ID, (u v), (u v), (u v), (u v)' with a tag id >= 0 and "
              "finite corners";
      return false;
    }
    r.id = static_cast<std::uint32_t>(id);
    out.push_back(r);
  }
  return true;
}

bool measure_image(platform::camera::TagDetector& det, const cv::Mat& gray, const std::vector<ReferenceTag>& ref,
                   ImageAccuracy& out, std::string& error) {
  std::vector<platform::camera::TagDetection> dets;
  if (!det.detect(gray, dets, error)) return false;
  out.detections = dets.size();
  out.tags.clear();
  for (const ReferenceTag& r : ref) {
    TagAccuracy a;
    a.ref = r;
    out.tags.push_back(a);
  }
  // All (reference, detection) pairs of the same id within the gate, best first.
  struct Pair {
    double err;
    std::size_t r, d;
  };
  std::vector<Pair> pairs;
  for (std::size_t j = 0; j < ref.size(); ++j) {
    double side = 1e300;
    for (std::size_t k = 0; k < 4; ++k)
      side = std::min(side,
                      std::hypot(ref[j].p[(k + 1) % 4][0] - ref[j].p[k][0], ref[j].p[(k + 1) % 4][1] - ref[j].p[k][1]));
    for (std::size_t i = 0; i < dets.size(); ++i) {
      if (dets[i].id != ref[j].id) continue;
      double e = 0.0;
      for (std::size_t k = 0; k < 4; ++k)
        for (std::size_t c = 0; c < 2; ++c) e = std::max(e, std::fabs(dets[i].corners_px[k][c] + 0.5 - ref[j].p[k][c]));
      if (e <= 0.5 * side) pairs.push_back({e, j, i});
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& x, const Pair& y) { return x.err < y.err; });
  std::vector<bool> det_used(dets.size(), false);
  for (const Pair& pr : pairs) {
    TagAccuracy& a = out.tags[pr.r];
    if (a.matched || det_used[pr.d]) continue;
    det_used[pr.d] = true;
    a.matched = true;
    const auto& d = dets[pr.d];
    for (std::size_t k = 0; k < 4; ++k) {
      const double e = std::max(std::fabs(d.corners_px[k][0] + 0.5 - a.ref.p[k][0]),
                                std::fabs(d.corners_px[k][1] + 0.5 - a.ref.p[k][1]));
      a.worst_px = std::max(a.worst_px, e);
      a.worst_normalised_px = std::max(a.worst_normalised_px, e * angle_factor(a.ref.p, k));
    }
  }
  return true;
}

}  // namespace boundloc::sim
