// SPDX-License-Identifier: Apache-2.0
// A small simulation study end to end: every campaign on 5 positions and a short
// trajectory, the guarantee on every configuration, the report and figures, the
// command line, and exported problem files read back by the problem-file reader.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "boundloc/sim/export.hpp"
#include "boundloc/sim/study.hpp"
#if BOUNDLOC_SIM_HAVE_COMMON
#include "boundloc/sim/problem_json.hpp"
#endif

namespace {

namespace fs = std::filesystem;
using namespace boundloc;
using namespace boundloc::sim;

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("boundloc_sim_it_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

CampaignOptions small() {
  CampaignOptions o;
  o.n_positions = 5;
  o.trajectory_epochs = 61;
  o.threads = 2;
  o.progress = false;
  return o;
}

TEST(SimCampaign, AllCampaignsOnFivePositionsKeepTheGuaranteeAndWriteTheReport) {
  // GIVEN five test positions and a 6 s trajectory
  const fs::path dir = fresh_dir("all");
  std::FILE* sink = std::tmpfile();
  ASSERT_NE(sink, nullptr);
  Study study(small(), dir.string(), sink);
  // WHEN every campaign runs
  study.single();
  study.coop();
  study.reduced();
  study.estimates();
  study.timing();
  study.trajectory();
  study.joint();
  ASSERT_TRUE(study.report("boundloc-sim all --positions 5", 1.0).write((dir / "README.md").string()));
  std::fclose(sink);
  // THEN no configuration whose bounds hold lost its truth
  EXPECT_EQ(study.violations(), 0u);
  EXPECT_EQ(study.configurations(), 5u + 20u + 20u + 20u + 61u + 40u);
  for (const char* name : {"single", "coop", "reduced", "coop60", "coop_joint", "reduced_joint"}) {
    const auto* out = study.outcomes(name);
    ASSERT_NE(out, nullptr) << name;
    for (const Outcome& o : *out) {
      EXPECT_EQ(o.bound_violations, 0) << name;
      EXPECT_NE(o.status, SolveStatus::InvalidProblem) << name;
      EXPECT_NE(o.status, SolveStatus::Infeasible) << name;
      for (const auto& r : o.robots) EXPECT_TRUE(r.contained) << name;
    }
  }
  // AND the report holds every table and figure, with the paper's numbers beside ours
  const std::string md = slurp(dir / "README.md");
  for (const char* s : {"Campaign 1", "Campaign 2", "Campaign 3", "Campaign 4", "Campaign 5", "Campaign 6", "(15.80)",
                        "(357.30)", "Table III", "Table IV", "(3.03)", "total guarantee violations: 0",
                        "fig3_single.svg", "fig8_trajectory.svg", "Two-part domains", "joint SIVIA"})
    EXPECT_NE(md.find(s), std::string::npos) << s;
  for (const char* f :
       {"fig3_single.svg", "fig4_coop.svg", "fig5_reduced.svg", "fig6_cdf.svg", "fig8_trajectory.svg"}) {
    const std::string svg = slurp(dir / f);
    EXPECT_EQ(svg.rfind("<svg", 0), 0u) << f;
    EXPECT_NE(svg.find("</svg>"), std::string::npos) << f;
    EXPECT_GT(svg.size(), 2000u) << f;
  }
  fs::remove_all(dir);
}

TEST(SimCampaign, TrajectoryProvesTheFailureEpochsInconsistentOrFlagsThem) {
  CampaignOptions o = small();
  const auto ep = run_trajectory(o);
  ASSERT_EQ(ep.size(), 61u);
  int failures = 0;
  for (const auto& e : ep) {
    if (e.bound_violations == 0) {
      // bounds hold: the interval method must hold the truth
      EXPECT_FALSE(e.interval.guarantee_violated()) << e.t_s;
      EXPECT_NE(e.interval.status, SolveStatus::Infeasible) << e.t_s;
    } else {
      ++failures;
    }
    for (std::size_t k = 0; k < 2; ++k) EXPECT_LT(horizontal_error(e.ekf[k], e.truth[k]), 1.0);
  }
  EXPECT_GT(failures, 0);
}

int run(const std::string& cmd) {
  const int st = std::system((cmd + " > /dev/null 2>&1").c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

TEST(SimCampaign, CommandLine) {
  const std::string exe = BOUNDLOC_SIM_EXE;
  const fs::path dir = fresh_dir("cli");
  EXPECT_EQ(run(exe + " single --positions 4 --threads 1 --no-progress --out " + dir.string()), 0);
  EXPECT_TRUE(fs::exists(dir / "single.md"));
  EXPECT_TRUE(fs::exists(dir / "fig3_single.svg"));
  EXPECT_EQ(run(exe + " --help"), 0);
  EXPECT_EQ(run(exe), 2);
  EXPECT_EQ(run(exe + " bogus"), 2);
  EXPECT_EQ(run(exe + " single --positions 0"), 2);
  EXPECT_EQ(run(exe + " single --positions 51"), 2);
  EXPECT_EQ(run(exe + " single --threads x"), 2);
  EXPECT_EQ(run(exe + " single --seed"), 2);
  EXPECT_EQ(run(exe + " export nothing --dir " + dir.string()), 2);
  EXPECT_EQ(run(exe + " export coop"), 2);  // no --dir
  fs::remove_all(dir);
}

#if BOUNDLOC_SIM_HAVE_COMMON
// a read back, b written: the reader takes decimal bounds outward (problem-v1.md, decimals),
// so a bound comes back identical or one ulp outward, never inward.
void expect_same(const Interval& a, const Interval& b, const std::string& what) {
  EXPECT_TRUE(a.lb() == b.lb() || a.lb() == rnd::next_down(b.lb())) << what << ": " << a.lb() << " vs " << b.lb();
  EXPECT_TRUE(a.ub() == b.ub() || a.ub() == rnd::next_up(b.ub())) << what << ": " << a.ub() << " vs " << b.ub();
}

TEST(SimCampaign, ExportedProblemsReadBackExactlyWithTheirTruth) {
  const std::string exe = BOUNDLOC_SIM_EXE;
  const fs::path dir = fresh_dir("export");
  for (const std::string what : {"single", "coop", "reduced", "trajectory"}) {
    CampaignOptions o = small();
    o.n_positions = 3;
    o.trajectory_epochs = 12;
    std::vector<Problem> problems;
    std::vector<std::vector<Pose>> tr;
    std::string err;
    ASSERT_TRUE(campaign_problems(what, o, problems, tr, err)) << err;
    std::size_t n = 0;
    ASSERT_TRUE(export_campaign(what, o, (dir / what).string(), n, err)) << err;
    ASSERT_EQ(n, problems.size());
    for (std::size_t i = 0; i < n; ++i) {
      char name[64];
      std::snprintf(name, sizeof name, "%s-%05zu.json", what.c_str(), i);
      Problem p;
      ReadError re;
      ASSERT_TRUE(read_problem_file((dir / what / name).string(), p, re)) << re.text();
      const Problem& q = problems[i];
      ASSERT_EQ(p.robots.size(), q.robots.size());
      ASSERT_EQ(p.landmarks.size(), q.landmarks.size());
      ASSERT_EQ(p.inter_ranges.size(), q.inter_ranges.size());
      EXPECT_EQ(p.solver.epsilon_m, q.solver.epsilon_m);
      EXPECT_EQ(p.solver.epsilon_yaw_rad, q.solver.epsilon_yaw_rad);
      for (std::size_t k = 0; k < p.robots.size(); ++k) {
        for (std::size_t c = 0; c < 6; ++c) expect_same(p.robots[k].prior[c], q.robots[k].prior[c], "prior");
        ASSERT_EQ(p.robots[k].image_points.size(), q.robots[k].image_points.size());
        for (std::size_t j = 0; j < p.robots[k].image_points.size(); ++j) {
          EXPECT_EQ(p.robots[k].image_points[j].landmark_id, q.robots[k].image_points[j].landmark_id);
          expect_same(p.robots[k].image_points[j].u_px, q.robots[k].image_points[j].u_px, "u");
          expect_same(p.robots[k].image_points[j].v_px, q.robots[k].image_points[j].v_px, "v");
        }
        EXPECT_EQ(p.robots[k].has_range_to_base, q.robots[k].has_range_to_base);
        expect_same(p.robots[k].range_to_base_m, q.robots[k].range_to_base_m, "range_to_base");
      }
      for (std::size_t j = 0; j < p.inter_ranges.size(); ++j)
        expect_same(p.inter_ranges[j].range_m, q.inter_ranges[j].range_m, "inter");
      // the truth in the file satisfies the file's constraints
      const auto doc = nlohmann::json::parse(slurp(dir / what / name));
      std::array<Pose, kMaxRobots> truth{};
      std::array<bool, kMaxRobots> has{};
      read_truth(doc, truth, has);
      std::vector<Pose> t;
      for (std::size_t k = 0; k < p.robots.size(); ++k) {
        EXPECT_TRUE(has[k]);
        for (std::size_t c = 0; c < 6; ++c) EXPECT_EQ(truth[k][c], tr[i][k][c]);
        t.push_back(truth[k]);
      }
      if (what != "trajectory") {
        EXPECT_EQ(count_bound_violations(p, t), 0);
      }
    }
  }
  // and through the command line
  EXPECT_EQ(run(exe + " export reduced --positions 3 --dir " + (dir / "cli").string()), 0);
  EXPECT_TRUE(fs::exists(dir / "cli" / "reduced-00005.json"));
  EXPECT_FALSE(fs::exists(dir / "cli" / "reduced-00006.json"));
  fs::remove_all(dir);
}
#endif

}  // namespace
