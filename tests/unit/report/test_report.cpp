// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "boundloc/report/parallel.hpp"
#include "boundloc/report/stats.hpp"
#include "boundloc/report/svg.hpp"

using namespace boundloc::report;

TEST(Stats, SummaryOfKnownValues) {
  std::vector<double> v;
  for (int i = 1; i <= 100; ++i) v.push_back(i);
  v.push_back(NAN);
  const Summary s = summarize(v);
  EXPECT_EQ(s.n, 100u);
  EXPECT_DOUBLE_EQ(s.min, 1);
  EXPECT_DOUBLE_EQ(s.max, 100);
  EXPECT_DOUBLE_EQ(s.mean, 50.5);
  EXPECT_DOUBLE_EQ(s.p95, 95);
}

TEST(Parallel, ResultsDoNotDependOnThreadCount) {
  auto run = [](unsigned threads) {
    std::vector<double> out(1000);
    parallel_for(
        out.size(), [&](std::size_t i) { out[i] = std::sin(static_cast<double>(i)); }, threads);
    return out;
  };
  EXPECT_EQ(run(1), run(3));
}

TEST(Svg, FigureHasPanelsAndEscapes) {
  SvgFigure fig(2, 1);
  SvgPanel& p = fig.add(SvgPanel(0, 1, 0, 1, "a<b", "x (m)", "y (m)", true));
  p.rect(0.1, 0.2, 0.1, 0.3, "#36c", "#000");
  p.line({0, 1}, {0, 1}, "#c00");
  p.marker(0.5, 0.5, "o", "#000");
  fig.add(SvgPanel(0, 10, -1, 1, "second", "t", "v"));
  const std::string s = fig.str();
  EXPECT_NE(s.find("a&lt;b"), std::string::npos);
  EXPECT_NE(s.find("<circle"), std::string::npos);
  EXPECT_NE(s.find("second"), std::string::npos);
}

TEST(Svg, LegendBelowStaysOutsideThePlotArea) {
  SvgPanel p(0, 10, 0, 1, "t", "x (s)", "y (m)");
  p.legend("entry one", "#000");
  p.legend("entry two", "#f00", "dash");
  p.legend_below(true);
  const std::string s = p.render(0, 0, 400, 300);
  // The plot frame is the first rect; its bottom edge must be above every legend label.
  const auto r = s.find("<rect");
  const double frame_y = std::stod(s.substr(s.find("y='", r) + 3));
  const double frame_h = std::stod(s.substr(s.find("height='", r) + 8));
  for (const char* label : {">entry one<", ">entry two<"}) {
    const auto at = s.rfind("<text", s.find(label));
    const double y = std::stod(s.substr(s.find("y='", at) + 3));
    EXPECT_GT(y, frame_y + frame_h + 20) << label;
    EXPECT_LT(y, 300.0) << label;
  }
  EXPECT_NE(s.find("stroke-dasharray='3,2'"), std::string::npos);
}

TEST(Svg, CompactTicksTitleRowHeightsAndBand) {
  SvgFigure fig(1, 2, 500, 300);
  fig.title("A full title", "and its subtitle");
  fig.row_heights({400, 200});
  SvgPanel& p = fig.add(SvgPanel(0, 12, -1, 1, "p", "t (s)", "v (m)"));
  p.compact_ticks(true);
  p.band({0, 1, 2}, {-0.5, -0.4, -0.3}, {0.5, 0.4, 0.3}, "#36c");
  SvgPanel& q = fig.add(SvgPanel(0, 1, 0, 1, "q", "x", "y"));
  q.tick_steps(0.25, 0.5);
  const std::string s = fig.str();
  EXPECT_NE(s.find("height='648.00'"), std::string::npos);  // 48 header + 400 + 200
  EXPECT_NE(s.find(">A full title<"), std::string::npos);
  EXPECT_NE(s.find(">and its subtitle<"), std::string::npos);
  EXPECT_NE(s.find(">10</text>"), std::string::npos);    // compact: step 2 shows no decimals
  EXPECT_NE(s.find(">-0.5</text>"), std::string::npos);  // step 0.5 on y: one decimal
  EXPECT_EQ(s.find(">-0.50</text>"), std::string::npos);
  EXPECT_NE(s.find(">0.25</text>"), std::string::npos);    // second panel: legacy two decimals, step 0.25
  EXPECT_NE(s.find("Z' fill='#36c'"), std::string::npos);  // the band is a closed filled path
}

TEST(Svg, LegendKeyCarriesTheCurvesDashPattern) {
  SvgPanel p(0, 1, 0, 1, "t", "x (m)", "y (m)");
  p.line({0, 1}, {0, 1}, "#c00", 1.5, "6,3");
  p.legend("dashed curve", "#c00", "line:6,3");
  p.legend("plain curve", "#000", "line");
  p.legend("bare prefix", "#00f", "line:");
  p.legend_below(true);
  const std::string s = p.render(0, 0, 400, 300);
  // the curve and its key: two dash arrays 6,3; the plain and bare keys have none
  std::size_t n = 0;
  for (auto at = s.find("stroke-dasharray='6,3'"); at != std::string::npos;
       at = s.find("stroke-dasharray='6,3'", at + 1))
    ++n;
  EXPECT_EQ(n, 2u);
  EXPECT_EQ(s.find("stroke-dasharray=''"), std::string::npos);
  const auto key = s.rfind("<line", s.find(">dashed curve<"));
  EXPECT_NE(s.substr(key, s.find("/>", key) - key).find("stroke-dasharray='6,3'"), std::string::npos);
}
