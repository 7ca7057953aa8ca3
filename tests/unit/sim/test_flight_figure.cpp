// SPDX-License-Identifier: Apache-2.0
// Layout of the flight replay's figure (docs/flight/domains.svg), on synthetic epochs in
// the bundled flight's arena: every text on the canvas (and inside its plot when drawn in
// one), no point where an epoch has no estimate, a domain covering the whole arena as a
// legend note rather than a background, the UWB base marker not hiding tag 47, "1 epoch".
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "boundloc/platform/camera/camera_files.hpp"
#include "flight_figure.hpp"
#include "svg_text.hpp"

namespace {

using boundloc::flight::EpochRecord;
using boundloc::flight::FigureScene;
using namespace boundloc::test::svg;

FigureScene bundled_scene(bool deadline) {
  FigureScene s;
  boundloc::camera::LandmarkMap map;
  std::string err;
  EXPECT_TRUE(boundloc::platform::camera::load_landmark_map(
      std::string(BOUNDLOC_TEST_DATA_DIR) + "/flight/landmarks.txt", map, err))
      << err;
  for (const auto& t : map.tags()) s.tags.push_back({t.id, t.p_w[0], t.p_w[1]});
  s.base_x = 3.27382739, s.base_y = 3.46404736;  // tests/data/flight/node.conf
  s.arena[0][0] = -3.6, s.arena[0][1] = 3.6, s.arena[1][0] = -4.0, s.arena[1][1] = 4.0;
  s.use_deadline = deadline;
  return s;
}

EpochRecord::R box(std::int32_t id, double x, double y, double half) {
  EpochRecord::R r;
  r.id = id;
  r.empty = false;
  r.have_truth = true;
  const double c[6] = {x, y, 1.0, 0.0, 0.0, 0.1};
  for (int k = 0; k < 6; ++k) {
    r.h[k][0] = c[k] - half, r.h[k][1] = c[k] + half;
    r.truth[k] = c[k];
    r.est[k] = c[k] + 0.01;
  }
  return r;
}

/// Not narrowed at all: the prior, whose centre (0, 0) is no estimate.
EpochRecord::R whole_arena(std::int32_t id, const FigureScene& s) {
  EpochRecord::R r = box(id, 0.0, 0.0, 0.0);
  for (int k = 0; k < 2; ++k) r.h[k][0] = s.arena[k][0], r.h[k][1] = s.arena[k][1];
  r.est[0] = r.est[1] = 0.0;
  return r;
}

EpochRecord::R empty(std::int32_t id) {
  EpochRecord::R r;
  r.id = id;
  r.have_truth = true;
  r.inside = false;
  r.truth[0] = 1.0;
  return r;  // est stays (0, 0, ...)
}

/// Ten epochs: the first with both robots' domains the whole arena, one with robot 1's
/// domain empty, the rest small boxes (robot 1) and wide ones (robot 2).
std::vector<EpochRecord> flight(const FigureScene& s) {
  std::vector<EpochRecord> ep;
  for (int i = 0; i < 10; ++i) {
    EpochRecord e;
    e.t_us = 10'000'000u + 200'000u * static_cast<std::uint64_t>(i);
    const double t = 0.2 * i;
    if (i == 0) {
      e.robots = {whole_arena(1, s), whole_arena(2, s)};
    } else {
      e.robots = {i == 5 ? empty(1) : box(1, 1.0 + 0.02 * t, -0.5 + 0.1 * t, 0.15), box(2, -1.0, 0.5 + 0.05 * t, 1.2)};
    }
    ep.push_back(e);
  }
  return ep;
}

/// Circles of the estimates' size in `plot` drawn in `color`.
std::vector<std::pair<double, double>> dots(const std::string& plot, const std::string& color) {
  std::vector<std::pair<double, double>> out;
  const std::string key = "' r='1.80' fill='" + color + "'";
  for (auto at = plot.find(key); at != std::string::npos; at = plot.find(key, at + 1)) {
    const auto c = plot.rfind("<circle", at);
    out.emplace_back(attr(plot, c, "cx"), attr(plot, c, "cy"));
  }
  return out;
}

TEST(FlightFigure, EveryTextOnTheCanvasAndInsideItsPlot) {
  for (const bool deadline : {true, false}) {
    const FigureScene s = bundled_scene(deadline);
    const std::string svg = boundloc::flight::flight_figure_svg(flight(s), s);
    const double width = attr(svg, 0, "width"), height = attr(svg, 0, "height");
    for (const Text& t : texts(svg)) {
      if (t.x < 0) continue;  // the rotated y-axis label
      EXPECT_GE(t.left(), 0.0) << t.body;
      EXPECT_LE(t.right(), width) << t.body;
      EXPECT_GT(t.y, 0.0) << t.body;
      EXPECT_LE(t.y, height) << t.body;
    }
    for (const Panel& p : panels(svg))
      for (const Text& t : texts(p.plot)) {  // clipped at the frame: tag and base labels
        EXPECT_GE(t.left(), p.frame_x) << t.body;
        EXPECT_LE(t.right(), p.frame_x + p.frame_w) << t.body;
        EXPECT_GE(t.y - t.size, p.frame_y) << t.body;
        EXPECT_LE(t.y, p.frame_y + p.frame_h) << t.body;
      }
  }
}

TEST(FlightFigure, NoPointAtAnEpochWithoutEstimate) {
  const FigureScene s = bundled_scene(true);
  const std::string svg = boundloc::flight::flight_figure_svg(flight(s), s);
  const auto ps = panels(svg);
  ASSERT_EQ(ps.size(), 3u);
  // Robot 1: 10 epochs, one whole arena, one empty; robot 2: one whole arena.
  const auto r1 = dots(ps[0].plot, "#1f5fbf"), r2 = dots(ps[0].plot, "#d46a00");
  EXPECT_EQ(r1.size(), 8u);
  EXPECT_EQ(r2.size(), 9u);
  // None at the pixel of (0, 0), where the whole arena's centre and an empty domain's
  // unset estimate would land (the ticks labelled "0" give the pixel).
  double x0 = -1, y0 = -1;
  for (const Text& t : texts(ps[0].axes))
    if (t.body == "0") (t.anchor == "middle" ? x0 : y0) = t.anchor == "middle" ? t.x : t.y - 3;
  ASSERT_GT(x0, 0);
  ASSERT_GT(y0, 0);
  for (const auto& d : r1) EXPECT_FALSE(std::hypot(d.first - x0, d.second - y0) < 1.0) << "robot 1 dot at (0, 0)";
  for (const auto& d : r2) EXPECT_FALSE(std::hypot(d.first - x0, d.second - y0) < 1.0) << "robot 2 dot at (0, 0)";
  // x(t) and y(t): the dashed estimate has a vertex only at the 8 epochs with an estimate.
  for (std::size_t k = 1; k < 3; ++k) {
    const auto at = ps[k].plot.find("stroke-dasharray='3,2'");
    ASSERT_NE(at, std::string::npos);
    const auto d = ps[k].plot.rfind("<path d='", at);
    const std::string path = ps[k].plot.substr(d, at - d);
    std::size_t vertices = 0;
    for (char c : path) vertices += c == 'M' || c == 'L' ? 1 : 0;
    EXPECT_EQ(vertices, 8u) << path;
  }
}

TEST(FlightFigure, WholeArenaDomainIsALegendNoteNotABackground) {
  const FigureScene s = bundled_scene(false);
  const std::string svg = boundloc::flight::flight_figure_svg(flight(s), s);
  const auto ps = panels(svg);
  ASSERT_EQ(ps.size(), 3u);
  std::size_t rects = 0;
  for (auto at = ps[0].plot.find("<rect"); at != std::string::npos; at = ps[0].plot.find("<rect", at + 1)) {
    const double w = attr(ps[0].plot, at, "width"), h = attr(ps[0].plot, at, "height");
    EXPECT_LT(w * h, 0.5 * ps[0].frame_w * ps[0].frame_h) << "a domain fills the arena";
    ++rects;
  }
  // Domains drawn: robot 1 in 8 epochs (one empty), robot 2 in 9; one square per tag.
  EXPECT_EQ(rects, 17u + s.tags.size());
  std::size_t notes = 0;
  for (const Text& t : texts(ps[0].after))
    if (t.body.find("whole arena") != std::string::npos) {
      ++notes;
      EXPECT_NE(t.body.find("at t = 0.0 s"), std::string::npos) << t.body;
      EXPECT_NE(t.body.find("no estimate"), std::string::npos) << t.body;
    }
  EXPECT_EQ(notes, 2u);  // robot 1 and robot 2
}

TEST(FlightFigure, BaseMarkerLeavesTag47Visible) {
  const FigureScene s = bundled_scene(true);
  const std::string plot = panels(boundloc::flight::flight_figure_svg(flight(s), s))[0].plot;
  const auto base = plot.find("stroke='#1a8a1a'");
  ASSERT_NE(base, std::string::npos);
  const auto base_el = plot.rfind('<', base);
  EXPECT_NE(plot.substr(base_el, base - base_el).find("fill='none'"), std::string::npos) << "a filled base marker";
  // Drawn before the tags' squares, which therefore sit on top of it.
  const auto first_tag = plot.find("fill='#000'/>");
  ASSERT_NE(first_tag, std::string::npos);
  EXPECT_LT(base, first_tag);
}

TEST(FlightFigure, OneEpochIsSingular) {
  FigureScene s = bundled_scene(false);
  EpochRecord e;
  e.t_us = 10'000'000;
  e.robots = {box(1, 1.0, -0.5, 2.0)};  // wider than the x(t) panel: clipped in 1 epoch
  const std::string svg = boundloc::flight::flight_figure_svg({e}, s);
  EXPECT_NE(svg.find(">1 epoch over"), std::string::npos);
  EXPECT_NE(svg.find("of 1 robot-epoch<"), std::string::npos);
  EXPECT_NE(svg.find("in 1 epoch)"), std::string::npos);
  EXPECT_EQ(svg.find("1 epochs"), std::string::npos);
  EXPECT_EQ(svg.find("1 robot-epochs"), std::string::npos);
}

}  // namespace
