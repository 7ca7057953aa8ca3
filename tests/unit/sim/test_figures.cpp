// SPDX-License-Identifier: Apache-2.0
// Layout of the study's figures (docs/report/*.svg): a figure title, legends below the
// axes (never inside the plot area, where they would hide data), axis labels with
// units, tick labels without "-0". Runs the campaigns on three positions and a 6 s
// trajectory, then reads the SVG text back.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "boundloc/sim/study.hpp"

namespace {

namespace fs = std::filesystem;
using namespace boundloc::sim;

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

struct Text {
  std::string attrs, body;
  double y = -1;  // -1: no y attribute (the rotated y-axis label)
};

/// Every <text ATTRS>BODY</text> of an SVG (no std::regex: GCC 12's <regex> trips
/// -Wmaybe-uninitialized under the ASan build's -O2).
std::vector<Text> texts(const std::string& s) {
  std::vector<Text> out;
  for (std::size_t p = s.find("<text"); p != std::string::npos; p = s.find("<text", p + 1)) {
    const std::size_t gt = s.find('>', p);
    const std::size_t end = gt == std::string::npos ? gt : s.find("</text>", gt);
    if (end == std::string::npos) break;
    Text t{s.substr(p + 5, gt - p - 5), s.substr(gt + 1, end - gt - 1)};
    if (t.body.find('<') != std::string::npos) continue;  // not a plain text element
    const std::size_t y = t.attrs.find(" y='");
    if (y != std::string::npos) t.y = std::stod(t.attrs.substr(y + 4));
    out.push_back(t);
  }
  return out;
}

double attr(const std::string& s, std::size_t from, const std::string& name) {
  const auto at = s.find(" " + name + "='", from);
  return at == std::string::npos ? -1 : std::stod(s.substr(at + name.size() + 3));
}

/// One panel: the plot frame and the SVG text of its group.
struct Panel {
  double frame_bottom;
  std::string plot, after;  // inside the clipped plot area / after it (legend below)
  std::string axes;         // before the plot area (title, ticks, axis labels)
};

std::vector<Panel> panels(const std::string& s) {
  std::vector<Panel> out;
  const std::string start = "<g>\n<rect x='";
  for (auto at = s.find(start); at != std::string::npos;) {
    const auto next = s.find(start, at + 1);
    const std::string seg = s.substr(at, next == std::string::npos ? std::string::npos : next - at);
    const double y = attr(seg, 0, "y"), h = attr(seg, 0, "height");
    const auto plot0 = seg.find("overflow='hidden'>"), plot1 = seg.find("</g></svg>");
    if (plot0 != std::string::npos && plot1 != std::string::npos)
      out.push_back({y + h, seg.substr(plot0, plot1 - plot0), seg.substr(plot1), seg.substr(0, plot0)});
    at = next;
  }
  return out;
}

class StudyFigures : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("boundloc_sim_figs_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    CampaignOptions o;
    o.n_positions = 3;
    o.trajectory_epochs = 61;  // 6 s: includes the tracking failure at t = 2.0-2.2 s
    o.threads = 2;
    o.progress = false;
    std::FILE* sink = std::tmpfile();
    ASSERT_NE(sink, nullptr);
    {
      Study study(o, dir_.string(), sink);
      study.single();
      study.coop();
      study.reduced();
      study.estimates();
      study.trajectory();
      EXPECT_EQ(study.violations(), 0u);
    }
    std::fclose(sink);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static inline fs::path dir_;
};

const char* const kFigures[] = {"fig3_single.svg", "fig4_coop.svg", "fig5_reduced.svg", "fig6_cdf.svg",
                                "fig8_trajectory.svg"};

TEST_F(StudyFigures, EveryFigureHasATitleAndSubtitle) {
  for (const char* f : kFigures) {
    const std::string s = slurp(dir_ / f);
    ASSERT_FALSE(s.empty()) << f;
    const auto t = texts(s);
    ASSERT_GE(t.size(), 2u) << f;
    EXPECT_NE(t[0].attrs.find("font-size='15'"), std::string::npos) << f;
    EXPECT_EQ(t[0].body.rfind("Fig. ", 0), 0u) << f << ": " << t[0].body;
    EXPECT_NE(t[1].attrs.find("fill='#444'"), std::string::npos) << f << ": no subtitle";
    // A title longer than the figure is cut: about 7 px a character at 15 px, 6 at 11 px.
    const double width = attr(s, 0, "width");
    EXPECT_LT(7.0 * static_cast<double>(t[0].body.size()), width) << f;
    EXPECT_LT(6.0 * static_cast<double>(t[1].body.size()), width) << f;
  }
}

TEST_F(StudyFigures, LegendsAreBelowTheAxesNeverOverTheData) {
  for (const char* f : kFigures) {
    const std::string s = slurp(dir_ / f);
    EXPECT_EQ(s.find("fill-opacity='0.85' stroke='#ccc'"), std::string::npos) << f << ": legend box in the plot";
    const auto ps = panels(s);
    ASSERT_FALSE(ps.empty()) << f;
    std::size_t with_legend = 0;
    for (const Panel& p : ps) {
      const auto legend = texts(p.after);
      if (!legend.empty()) ++with_legend;
      for (const Text& t : legend) EXPECT_GT(t.y, p.frame_bottom + 20) << f << ": " << t.body;
    }
    EXPECT_GT(with_legend, 0u) << f;
  }
}

TEST_F(StudyFigures, AxesHaveLabelsWithUnitsAndTickLabels) {
  for (const char* f : kFigures) {
    const auto ps = panels(slurp(dir_ / f));
    for (const Panel& p : ps) {
      std::size_t labels = 0, ticks = 0;
      for (const Text& t : texts(p.axes)) {
        if (t.attrs.find("font-size='11'") != std::string::npos) {
          ++labels;
          const bool dimensionless = t.body.rfind("fraction", 0) == 0;
          EXPECT_TRUE(dimensionless || t.body.find(" (") != std::string::npos)
              << f << ": axis label without unit: " << t.body;
        }
        if (t.attrs.find("font-size='10'") != std::string::npos) {
          ++ticks;
          EXPECT_NE(t.body, "-0") << f;
          EXPECT_NE(t.body, "-0.00") << f;
          EXPECT_EQ(t.body.find("0.00"), std::string::npos) << f << ": two-decimal tick " << t.body;
        }
      }
      EXPECT_EQ(labels, 2u) << f;
      EXPECT_GE(ticks, 8u) << f;
    }
  }
}

TEST_F(StudyFigures, CurveKeysShowTheCurvesDashPatterns) {
  // Figure 6 draws the five methods with different dash patterns: the legend must too.
  const auto ps = panels(slurp(dir_ / "fig6_cdf.svg"));
  ASSERT_EQ(ps.size(), 4u);
  const std::string& legend = ps[2].after;
  for (const char* dash : {"2,3", "6,3", "1,2", "4,4"})
    EXPECT_NE(legend.find("stroke-dasharray='" + std::string(dash) + "'"), std::string::npos) << dash;
}

}  // namespace
