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
#include "svg_text.hpp"

namespace {

namespace fs = std::filesystem;
using namespace boundloc::sim;
using namespace boundloc::test::svg;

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
