// SPDX-License-Identifier: Apache-2.0
// boundloc-solve and the problem/result JSON: exit codes, messages, batches.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>
#include <sys/wait.h>
#include <unistd.h>

#include "boundloc/sim/problem_json.hpp"
#include "property/solver/scenario.hpp"

namespace fs = std::filesystem;
using namespace boundloc;

namespace {

const std::string kData = std::string(BOUNDLOC_TEST_DATA_DIR) + "/problems";

struct ToolRun {
  int status;
  std::string err;
};

ToolRun run(const std::string& args) {
  const fs::path errf = fs::temp_directory_path() / ("boundloc_solve_err_" + std::to_string(::getpid()) + ".txt");
  const std::string cmd = std::string(BOUNDLOC_SOLVE_EXE) + " " + args + " --quiet 2> " + errf.string();
  const int rc = std::system(cmd.c_str());
  std::ifstream in(errf);
  std::stringstream ss;
  ss << in.rdbuf();
  fs::remove(errf);
  return ToolRun{WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, ss.str()};
}

nlohmann::json load(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

fs::path tmpdir(const char* name) {
  const fs::path d =
      fs::temp_directory_path() / (std::string("boundloc_solve_") + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(SolveTool, SolvesOneFileAndTheTruthIsInside) {
  const fs::path d = tmpdir("one");
  const ToolRun r = run(kData + "/two_robots.json -o " + (d / "r.json").string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto res = load(d / "r.json");
  const auto prob = load(kData + "/two_robots.json");
  EXPECT_EQ(res["format"], "boundloc-result/1");
  EXPECT_EQ(res["status"], "ok");
  ASSERT_EQ(res["robots"].size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const auto& h = res["robots"][i]["hull"];
    const auto& t = prob["robots"][i]["truth"];
    for (const char* k : {"x", "y", "z", "roll", "pitch"}) {
      EXPECT_LE(h[k][0].get<double>(), t[k].get<double>()) << k;
      EXPECT_GE(h[k][1].get<double>(), t[k].get<double>()) << k;
    }
    EXPECT_TRUE(contains_yaw(Interval(h["yaw"][0].get<double>(), h["yaw"][1].get<double>()), t["yaw"].get<double>()));
    EXPECT_FALSE(res["robots"][i]["yaw_ambiguous"].get<bool>());
    EXPECT_GT(res["robots"][i]["boxes"].size(), 0u);
    EXPECT_TRUE(res["robots"][i].contains("refined"));
  }
  EXPECT_GT(res["stats"]["boxes_processed"].get<int>(), 0);
  EXPECT_GT(res["stats"]["solve_ms"].get<double>(), 0.0);
  fs::remove_all(d);
}

TEST(SolveTool, MaxOutliersToleratesAndNamesABiasedRange) {
  // GIVEN one_robot.json with its base range 1 m short, solved with q = 0 and q = 1
  const fs::path d = tmpdir("outliers");
  auto prob = load(kData + "/one_robot.json");
  for (auto& v : prob["robots"][0]["range_to_base"]) v = v.get<double>() - 1.0;
  for (const int q : {0, 1}) {
    prob["solver"]["max_outliers"] = q;
    const fs::path in = d / ("p" + std::to_string(q) + ".json"), out = d / ("r" + std::to_string(q) + ".json");
    std::ofstream(in) << prob.dump(1);
    const ToolRun r = run(in.string() + " -o " + out.string());
    ASSERT_EQ(r.status, 0) << r.err;
    const auto res = load(out);
    if (q == 0) {
      // THEN q = 0 finds no domain holding the truth and writes no outliers
      EXPECT_FALSE(res.contains("outliers"));
      continue;
    }
    // THEN q = 1 encloses the truth and names the range as in formats/problem-v1.md
    ASSERT_EQ(res["status"], "ok");
    const auto& h = res["robots"][0]["hull"];
    for (const char* k : {"x", "y", "z"}) {
      EXPECT_LE(h[k][0].get<double>(), prob["robots"][0]["truth"][k].get<double>()) << k;
      EXPECT_GE(h[k][1].get<double>(), prob["robots"][0]["truth"][k].get<double>()) << k;
    }
    EXPECT_EQ(res["outliers"], nlohmann::json::parse(R"([{"kind": "range_to_base", "robot": 1}])")) << res["outliers"];
  }
  // A bad q exits 2 and names the field
  prob["solver"]["max_outliers"] = -1;
  std::ofstream(d / "bad.json") << prob.dump(1);
  const ToolRun bad = run((d / "bad.json").string() + " -o " + (d / "bad.result.json").string());
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("solver.max_outliers"), std::string::npos) << bad.err;
  fs::remove_all(d);
}

TEST(SolveTool, BatchGoesOnAfterABadFileAndExitsTwo) {
  const fs::path d = tmpdir("batch");
  const ToolRun r = run(kData + "/bad/reversed_interval.json " + kData + "/one_robot.json " + kData +
                        "/bad/unknown_landmark.json --out-dir " + d.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("reversed_interval.json: robots[1].image_points[0].u: reversed interval"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("unknown_landmark.json: robots[0].image_points[1].landmark: unknown landmark id 99"),
            std::string::npos)
      << r.err;
  ASSERT_TRUE(fs::exists(d / "one_robot.result.json"));
  EXPECT_EQ(load(d / "one_robot.result.json")["status"], "ok");
  EXPECT_EQ(load(d / "reversed_interval.result.json")["status"], "error");
  fs::remove_all(d);
}

TEST(SolveTool, EveryBadFileNamesItsField) {
  const fs::path d = tmpdir("bad");
  const ToolRun r = run(kData + "/bad --out-dir " + d.string());
  EXPECT_EQ(r.status, 2);
  const char* expected[] = {"duplicate_landmark.json: landmarks[3].id: duplicate landmark id",
                            "duplicate_robot.json: robots[1].id: duplicate robot id",
                            "missing_prior_yaw.json: robots[0].prior.yaw: missing field",
                            "missing_solver.json: solver: missing field",
                            "nan_value.json: JSON syntax error",
                            "not_rotation.json: camera.R_cam_robot",
                            "syntax_error.json: JSON syntax error",
                            "too_many_landmarks.json: landmarks: 65 entries, capacity 64",
                            "unknown_robot.json: inter_ranges[0].b: unknown robot id 7"};
  for (const char* e : expected) EXPECT_NE(r.err.find(e), std::string::npos) << e << "\n" << r.err;
  fs::remove_all(d);
}

TEST(SolveTool, DirectoryBatchSolvesAll) {
  const fs::path d = tmpdir("dir");
  const ToolRun r = run(kData + " --out-dir " + d.string());
  EXPECT_EQ(r.status, 0) << r.err;
  for (const char* n :
       {"one_robot", "two_robots", "two_robots_one_landmark", "three_robots_one_blind", "minimal_defaults"})
    EXPECT_TRUE(fs::exists(d / (std::string(n) + ".result.json"))) << n;
  fs::remove_all(d);
}

TEST(SolveTool, UsageErrorsExitTwoAndNameTheOption) {
  const ToolRun none = run("");
  EXPECT_EQ(none.status, 2);
  EXPECT_NE(none.err.find("DIR_OR_FILES is required"), std::string::npos) << none.err;
  const ToolRun no_out = run(kData + "/one_robot.json");
  EXPECT_EQ(no_out.status, 2);
  EXPECT_NE(no_out.err.find("-o RESULT.json or --out-dir DIR"), std::string::npos) << no_out.err;
  const ToolRun both = run(kData + "/one_robot.json -o a.json --out-dir b");
  EXPECT_EQ(both.status, 2);
  EXPECT_NE(both.err.find("-o excludes --out-dir"), std::string::npos) << both.err;
  const ToolRun mode = run(kData + "/one_robot.json -o a.json --mode fast");
  EXPECT_EQ(mode.status, 2);
  EXPECT_NE(mode.err.find("--mode: fast"), std::string::npos) << mode.err;
  EXPECT_FALSE(fs::exists("a.json"));
}

TEST(ProblemJson, DefaultsAndUnknownFields) {
  Problem p;
  sim::ReadError err;
  ASSERT_TRUE(sim::read_problem_file(kData + "/minimal_defaults.json", p, err)) << err.text();
  EXPECT_EQ(p.solver.epsilon_yaw_rad, p.solver.epsilon_m);  // epsilon read as radians
  EXPECT_EQ(p.solver.max_boxes, 0u);
  EXPECT_EQ(p.solver.deadline_us, 0u);
  EXPECT_EQ(p.solver.max_outliers, 0u);
  EXPECT_EQ(p.inter_ranges.size(), 0u);
  EXPECT_EQ(p.robots[0].id, 5);
}

TEST(ProblemJson, TruthIsNeverRead) {
  // The same problem with a nonsensical truth parses identically.
  std::ifstream in(kData + "/one_robot.json");
  auto doc = nlohmann::json::parse(in);
  doc["robots"][0]["truth"] = "not even an object";
  Problem a, b;
  sim::ReadError err;
  ASSERT_TRUE(sim::parse_problem(doc.dump(), a, err)) << err.text();
  doc["robots"][0].erase("truth");
  ASSERT_TRUE(sim::parse_problem(doc.dump(), b, err)) << err.text();
  EXPECT_EQ(a.robots[0].prior, b.robots[0].prior);
}

TEST(ProblemJson, RejectsMeaninglessValues) {
  std::ifstream in(kData + "/one_robot.json");
  const auto base = nlohmann::json::parse(in);
  struct C {
    const char* ptr;
    nlohmann::json value;
    const char* field;
  };
  const C cases[] = {
      {"/robots/0/range_to_base", nlohmann::json::array({-2.0, -1.0}), "robots[0].range_to_base"},
      {"/camera/fx", -1.0, "camera.fx"},
      {"/solver/epsilon", 0.0, "solver.epsilon"},
      {"/robots/0/prior/x", nlohmann::json::array({1.0}), "robots[0].prior.x"},
      {"/robots/0/id", 1.5, "robots[0].id"},
      {"/base_station/position/1", nlohmann::json::array({1.0, 0.0}), "base_station.position[1]"},
      {"/solver/max_outliers", -1, "solver.max_outliers"},
      {"/solver/max_outliers", 1.5, "solver.max_outliers"},
      {"/solver/max_outliers", "1", "solver.max_outliers"},
      {"/solver/max_outliers", 4294967296LL, "solver.max_outliers"},
  };
  for (const C& c : cases) {
    auto doc = base;
    doc[nlohmann::json::json_pointer(c.ptr)] = c.value;
    Problem p;
    sim::ReadError err;
    EXPECT_FALSE(sim::parse_problem(doc.dump(), p, err)) << c.ptr;
    EXPECT_EQ(err.field, c.field) << err.text();
  }
}

TEST(SolveTool, YawPriorsCrossingPiAndTheWholeCircle) {
  // Headings near +-pi (the room turned a quarter turn); yaw priors [2.8, 3.6] (crossing
  // pi), [-3.48, -2.68] + 2 pi (beyond it) and [-pi, pi]; the third robot sees no landmark.
  const fs::path d = tmpdir("yaw");
  const Interval priors[3] = {Interval(2.8, 3.6), Interval(-3.48 + 6.283185307179586, -2.68 + 6.283185307179586),
                              Interval(-3.141592653589793, 3.141592653589793)};
  for (int k = 0; k < 3; ++k) {
    test::ScenarioGen gen(50 + static_cast<unsigned>(k));
    gen.quarter_turns = 1;
    gen.truth_yaw = k == 2 ? 3.13 : -3.0;
    gen.yaw_prior = priors[k];
    Problem p;
    test::Truth truth;
    ASSERT_TRUE(gen.make(test::Scenario::ThreeOneBlind, test::ErrorMode::Inside, 0.06, p, truth));
    const char* names[3][2] = {{"p0.json", "r0.json"}, {"p1.json", "r1.json"}, {"p2.json", "r2.json"}};
    const fs::path in = d / names[k][0], out = d / names[k][1];
    {
      std::ofstream f(in);
      f << sim::problem_to_json(p, std::span<const Pose>(truth.pose.data(), truth.n)).dump(1);
    }
    const ToolRun r = run(in.string() + " -o " + out.string());
    ASSERT_EQ(r.status, 0) << r.err;
    const auto res = load(out);
    ASSERT_EQ(res["status"], "ok");
    for (std::size_t i = 0; i < 3; ++i) {
      const auto& ro = res["robots"][i];
      const Interval yaw(ro["hull"]["yaw"][0].get<double>(), ro["hull"]["yaw"][1].get<double>());
      const double ty = truth.pose[i][pose::kYaw];
      EXPECT_TRUE(contains_yaw(yaw, ty)) << k << " " << i;
      const bool blind_circle = i == 2 && k == 2;  // no landmark, heading unknown
      EXPECT_EQ(ro["yaw_ambiguous"].get<bool>(), blind_circle) << k << " " << i;
      if (!blind_circle) {
        EXPECT_LT(yaw_distance(ro["center"]["yaw"].get<double>(), ty), 0.5 * yaw.diam() + 1e-9) << k << " " << i;
      }
    }
  }
  fs::remove_all(d);
}

}  // namespace

// ---- the problem writer (sim::problem_to_json) read back by boundloc-solve's reader ----

namespace {

// Bit-exact double comparison (-0.0 and 0.0 differ, as do all distinct doubles).
void same_bits(double a, double b, const std::string& what) {
  EXPECT_EQ(std::bit_cast<std::uint64_t>(a), std::bit_cast<std::uint64_t>(b)) << what << ": " << a << " vs " << b;
}
// Bounds are read outward (formats/problem-v1.md, decimals): a written bound whose shortest
// decimal lies inside its interval comes back one ulp outward, never inward.
void same_iv(const Interval& a, const Interval& b, const std::string& what) {
  EXPECT_TRUE(b.lb() == a.lb() || b.lb() == rnd::next_down(a.lb())) << what << ".lo: " << a.lb() << " vs " << b.lb();
  EXPECT_TRUE(b.ub() == a.ub() || b.ub() == rnd::next_up(a.ub())) << what << ".hi: " << a.ub() << " vs " << b.ub();
}

// Every field of the problem-v1 format, compared exactly.
void expect_same_problem(const Problem& a, const Problem& b) {
  same_bits(a.camera.fx, b.camera.fx, "fx");
  same_bits(a.camera.fy, b.camera.fy, "fy");
  same_bits(a.camera.cx, b.camera.cx, "cx");
  same_bits(a.camera.cy, b.camera.cy, "cy");
  EXPECT_EQ(a.camera.width, b.camera.width);
  EXPECT_EQ(a.camera.height, b.camera.height);
  for (std::size_t i = 0; i < 9; ++i) same_bits(a.camera.R_cam_robot[i], b.camera.R_cam_robot[i], "R_cam_robot");
  for (std::size_t i = 0; i < 3; ++i) same_bits(a.camera.t_cam_robot[i], b.camera.t_cam_robot[i], "t_cam_robot");
  for (std::size_t i = 0; i < 3; ++i) same_iv(a.base_p_w[i], b.base_p_w[i], "base");
  ASSERT_EQ(a.landmarks.size(), b.landmarks.size());
  for (std::size_t l = 0; l < a.landmarks.size(); ++l) {
    EXPECT_EQ(a.landmarks[l].id, b.landmarks[l].id);
    for (std::size_t i = 0; i < 3; ++i) same_iv(a.landmarks[l].p_w[i], b.landmarks[l].p_w[i], "landmark");
  }
  ASSERT_EQ(a.robots.size(), b.robots.size());
  for (std::size_t r = 0; r < a.robots.size(); ++r) {
    const RobotInput &x = a.robots[r], &y = b.robots[r];
    EXPECT_EQ(x.id, y.id);
    for (std::size_t k = 0; k < 6; ++k) same_iv(x.prior[k], y.prior[k], "prior");
    ASSERT_EQ(x.image_points.size(), y.image_points.size());
    for (std::size_t o = 0; o < x.image_points.size(); ++o) {
      EXPECT_EQ(x.image_points[o].landmark_id, y.image_points[o].landmark_id);
      same_iv(x.image_points[o].u_px, y.image_points[o].u_px, "u");
      same_iv(x.image_points[o].v_px, y.image_points[o].v_px, "v");
    }
    EXPECT_EQ(x.has_range_to_base, y.has_range_to_base);
    if (x.has_range_to_base) same_iv(x.range_to_base_m, y.range_to_base_m, "range_to_base");
  }
  ASSERT_EQ(a.inter_ranges.size(), b.inter_ranges.size());
  for (std::size_t i = 0; i < a.inter_ranges.size(); ++i) {
    EXPECT_EQ(a.inter_ranges[i].a, b.inter_ranges[i].a);
    EXPECT_EQ(a.inter_ranges[i].b, b.inter_ranges[i].b);
    same_iv(a.inter_ranges[i].range_m, b.inter_ranges[i].range_m, "inter_range");
  }
  same_bits(a.solver.epsilon_m, b.solver.epsilon_m, "epsilon");
  same_bits(a.solver.epsilon_yaw_rad, b.solver.epsilon_yaw_rad, "epsilon_yaw");
  EXPECT_EQ(a.solver.max_boxes, b.solver.max_boxes);
  EXPECT_EQ(a.solver.deadline_us, b.solver.deadline_us);
  EXPECT_EQ(a.solver.max_outliers, b.solver.max_outliers);
}

// A problem using every field, with numbers that have no short decimal form.
Problem awkward_problem() {
  Problem p;
  p.camera.fx = 426.8825036040236;
  p.camera.fy = 1.0 / 3.0 * 1000.0;
  p.camera.cx = 424.9969624435153;
  p.camera.cy = -0.0;
  p.camera.width = 848;
  p.camera.height = 481;
  const double c = std::cos(0.1), s = std::sin(0.1);  // camera tilted down 0.1 rad
  p.camera.R_cam_robot = {0, -1, 0, s, 0, -c, c, 0, s};
  p.camera.t_cam_robot = {0.01, -0.02, 1e-17};
  p.base_p_w =
      Box3{std::array<Interval, 3>{Interval(0.1, 0.30000000000000004), Interval(-5e-324, 5e-324), Interval(1.8)}};
  EXPECT_TRUE(p.add_landmark(10, Box3{std::array<Interval, 3>{Interval(-2.8289765417109995, -2.814451058309405),
                                                              Interval(3.6, 3.6157795687186436), Interval(1.1, 1.2)}}));
  EXPECT_TRUE(
      p.add_landmark(-7, Box3{std::array<Interval, 3>{Interval(1e-300, 2e-300), Interval(8.0), Interval(0.5, 0.7)}}));
  PoseBox prior;
  const Interval comp[6] = {Interval(-4, 4),       Interval(0.5, 7),
                            Interval(1.49, 1.51),  Interval(-0.01, 0.01),
                            Interval(-0.01, 0.01), Interval(-3.141592653589793, 3.141592653589793)};
  for (std::size_t k = 0; k < 6; ++k) prior[k] = comp[k];
  const std::optional<std::size_t> r0 = p.add_robot(1, prior);
  const std::optional<std::size_t> r1 = p.add_robot(2, prior);
  const std::optional<std::size_t> r2 = p.add_robot(30, prior);  // sees nothing, no base range
  EXPECT_TRUE(r0.has_value() && r1.has_value() && r2.has_value());
  RobotInput& a = p.robots[*r0];
  EXPECT_TRUE(a.add_image_point(10, Interval(64.3, 65.3), Interval(280.1, 281.1)));
  EXPECT_TRUE(a.add_image_point(-7, Interval(1e5 / 3.0, 1e5 / 3.0 + 1.0), Interval(0.0)));
  a.set_range_to_base(Interval(4.14, 4.24));
  RobotInput& b = p.robots[*r1];
  EXPECT_TRUE(b.add_image_point(10, Interval(100.0, 101.5), Interval(200.25, 201.75)));
  b.set_range_to_base(Interval(0.0, 0.1));
  EXPECT_TRUE(p.add_inter_range(1, 2, Interval(1.6692623996734617, 1.7892625427246096)));
  EXPECT_TRUE(p.add_inter_range(30, 1, Interval(2.45, 2.55)));
  p.solver.epsilon_m = 0.017;
  p.solver.epsilon_yaw_rad = 0.0123;
  p.solver.max_boxes = 123456789012ull;
  p.solver.deadline_us = 100000;
  p.solver.max_outliers = 2;
  return p;
}

}  // namespace

TEST(ProblemJson, WriterRoundTripGivesTheIdenticalProblem) {
  // GIVEN a problem that uses every field of the format
  const Problem p = awkward_problem();
  ASSERT_TRUE(p.validate().ok());
  // WHEN it is written and read back by boundloc-solve's reader
  const std::string text = sim::problem_to_json(p).dump(1);
  Problem q;
  sim::ReadError err;
  ASSERT_TRUE(sim::parse_problem(text, q, err)) << err.text() << "\n" << text;
  // THEN every field is the same to the bit, each interval bound possibly one ulp outward
  expect_same_problem(p, q);
  // and the robot without a base range or image points has none in the file
  const auto doc = nlohmann::json::parse(text);
  EXPECT_FALSE(doc["robots"][2].contains("range_to_base"));
  EXPECT_TRUE(doc["robots"][2]["image_points"].empty());
  EXPECT_EQ(doc["format"], "boundloc-problem/1");
}

TEST(ProblemJson, WriterDeadlineRoundTrips) {
  // deadline_ms is written as a floating-point number of ms; the reader takes ceil(ms * 1000) µs.
  for (const std::uint64_t us :
       {0ull, 1ull, 999ull, 1000ull, 1500ull, 33333ull, 100000ull, 1234567ull, 86400000000ull}) {
    Problem p = awkward_problem();
    p.solver.deadline_us = us;
    Problem q;
    sim::ReadError err;
    ASSERT_TRUE(sim::parse_problem(sim::problem_to_json(p).dump(), q, err)) << err.text();
    EXPECT_EQ(q.solver.deadline_us, us);
  }
}

TEST(ProblemJson, WriterTruthByRobotIndexIsWrittenButNotRead) {
  const Problem p = awkward_problem();
  const std::vector<Pose> truth = {Pose{0.3, 3.9, 1.5, 0.001, -0.002, 1.55}, Pose{-1.0 / 3.0, 2.0, 1.5, 0, 0, -0.1}};
  const auto doc = sim::problem_to_json(p, truth);
  EXPECT_FALSE(doc["robots"][2].contains("truth"));  // only two truths given
  std::array<Pose, kMaxRobots> got{};
  std::array<bool, kMaxRobots> has{};
  ASSERT_TRUE(sim::read_truth(nlohmann::json::parse(doc.dump()), got, has));
  EXPECT_TRUE(has[0] && has[1] && !has[2]);
  for (std::size_t r = 0; r < 2; ++r)
    for (std::size_t k = 0; k < 6; ++k) same_bits(got[r][k], truth[r][k], "truth");
  Problem q;
  sim::ReadError err;
  ASSERT_TRUE(sim::parse_problem(doc.dump(), q, err)) << err.text();
  expect_same_problem(p, q);
}

TEST(ProblemJson, EveryBundledProblemFileRoundTrips) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(kData)) {
    if (e.path().extension() != ".json") continue;
    Problem p;
    sim::ReadError err;
    ASSERT_TRUE(sim::read_problem_file(e.path().string(), p, err)) << e.path() << ": " << err.text();
    Problem q;
    ASSERT_TRUE(sim::parse_problem(sim::problem_to_json(p).dump(2), q, err)) << e.path() << ": " << err.text();
    expect_same_problem(p, q);
    ++n;
  }
  EXPECT_GE(n, 5u);
}

TEST(ProblemJson, DecimalBoundsAreReadOutward) {
  // GIVEN bounds that are not doubles: 0.1 (its double is above 1/10), 0.3 (below 3/10)
  auto doc = load(kData + "/minimal_defaults.json");
  doc["robots"][0]["range_to_base"] = nlohmann::json::array({0.1, 0.1});
  doc["robots"][0]["image_points"][0]["u"] = nlohmann::json::array({0.3, 0.3});
  doc["robots"][0]["image_points"][0]["v"] = nlohmann::json::array({0.5, 0.5});
  doc["base_station"]["position"][0] = nlohmann::json::array({0.1, 0.3});
  Problem p;
  sim::ReadError err;
  // WHEN read (dump() prints each as its shortest decimal, "0.1", "0.3")
  ASSERT_TRUE(sim::parse_problem(doc.dump(), p, err)) << err.text();
  // THEN each interval contains the decimal's real value and is one ulp wide; 0.5 stays a point
  const RobotInput& r = p.robots[0];
  EXPECT_EQ(r.range_to_base_m.lb(), rnd::next_down(0.1));
  EXPECT_EQ(r.range_to_base_m.ub(), 0.1);
  EXPECT_EQ(r.image_points[0].u_px.lb(), 0.3);
  EXPECT_EQ(r.image_points[0].u_px.ub(), rnd::next_up(0.3));
  EXPECT_EQ(r.image_points[0].v_px.lb(), 0.5);
  EXPECT_EQ(r.image_points[0].v_px.ub(), 0.5);
  EXPECT_EQ(p.base_p_w[0].lb(), rnd::next_down(0.1));
  EXPECT_EQ(p.base_p_w[0].ub(), rnd::next_up(0.3));
}

TEST(ProblemJson, DamagedTextGivesAPrintableErrorNeverAnException) {
  const std::string good = load(kData + "/minimal_defaults.json").dump();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"{\"format\": \"boundloc-problem/1\xff\"}", "JSON syntax error"},
      {"{\"fo\xc3rmat\": 1}", "JSON syntax error"},
      {"[1e999]", "JSON syntax error"},
      {"{\"a\": -1e999}", "JSON syntax error"},
      {std::string(100000, '['), "nested deeper than 64 levels"},
      {good.substr(0, good.size() / 2), "JSON syntax error"},
      {"", "JSON syntax error"},
      {std::string("{\"x\": 1}\0", 9), ""},
  };
  for (const auto& [text, what] : cases) {
    Problem p;
    sim::ReadError err;
    EXPECT_FALSE(sim::parse_problem(text, p, err));
    const std::string msg = err.text();
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
    for (const char c : msg) EXPECT_TRUE(c >= 0x20 && c < 0x7f) << msg;
    EXPECT_NO_THROW((void)sim::error_result_json(msg).dump());
  }
}

/// A boundloc-sequence/1 document of the two-robot problem at three times (the robots
/// at rest); robot 2 sees no landmark in the last epoch.
nlohmann::json two_robot_sequence() {
  const nlohmann::json base = load(kData + "/two_robots.json");
  nlohmann::json seq = {
      {"format", "boundloc-sequence/1"}, {"motion", nlohmann::json::array()}, {"epochs", nlohmann::json::array()}};
  for (int id : {1, 2})
    seq["motion"].push_back(
        {{"id", id}, {"max_speed_mps", 1.5}, {"max_vertical_speed_mps", 0.5}, {"max_yaw_rate_rps", 0.8}});
  for (double t : {10.0, 10.2, 10.5}) {
    nlohmann::json e = base;
    e["t_s"] = t;
    if (t == 10.2) e.erase("format");
    if (t == 10.5) e["robots"][1]["image_points"] = nlohmann::json::array();
    seq["epochs"].push_back(e);
  }
  return seq;
}

TEST(SolveTool, SequenceIsTrackedEpochByEpoch) {
  // GIVEN a sequence file
  const fs::path d = tmpdir("seq");
  const nlohmann::json seq = two_robot_sequence();
  std::ofstream(d / "seq.json") << seq.dump();
  // WHEN boundloc-solve reads it
  const ToolRun r = run((d / "seq.json").string() + " -o " + (d / "r.json").string());
  ASSERT_EQ(r.status, 0) << r.err;
  // THEN one result per epoch, with its time and path, each holding the truth
  const auto res = load(d / "r.json");
  EXPECT_EQ(res["format"], "boundloc-sequence-result/1");
  ASSERT_EQ(res["epochs"].size(), 3u);
  const char* paths[] = {"alone", "tracked", "tracked"};
  for (std::size_t k = 0; k < 3; ++k) {
    const auto& e = res["epochs"][k];
    EXPECT_EQ(e["t_s"].get<double>(), seq["epochs"][k]["t_s"].get<double>());
    EXPECT_EQ(e["track"], paths[k]);
    ASSERT_EQ(e["status"], "ok");
    for (std::size_t i = 0; i < 2; ++i) {
      const auto& truth = seq["epochs"][k]["robots"][i]["truth"];
      for (const char* c : {"x", "y"}) {
        const auto& h = e["robots"][i]["hull"][c];
        EXPECT_LE(h[0].get<double>(), truth[c].get<double>()) << k << " " << i << " " << c;
        EXPECT_GE(h[1].get<double>(), truth[c].get<double>()) << k << " " << i << " " << c;
      }
    }
  }
  // robot 2 without landmarks is still bounded by the carried set
  const auto w = [&](std::size_t k) {
    const auto& h = res["epochs"][k]["robots"][1]["hull"]["x"];
    return h[1].get<double>() - h[0].get<double>();
  };
  EXPECT_LT(w(2), w(0) + 2 * 1.5 * 0.5 + 0.1);
  fs::remove_all(d);
}

TEST(SequenceJson, BadSequencesNameTheirField) {
  struct Case {
    std::function<void(nlohmann::json&)> edit;
    const char* field;
    const char* message;
  };
  const std::vector<Case> cases = {
      {[](nlohmann::json& s) { s.erase("format"); }, "format", "missing field"},
      {[](nlohmann::json& s) { s["format"] = "boundloc-problem/1"; }, "format", "expected"},
      {[](nlohmann::json& s) { s.erase("motion"); }, "motion", "missing field"},
      {[](nlohmann::json& s) { s["epochs"][1]["t_s"] = 10.0; }, "epochs[1].t_s", "not after epochs[0].t_s"},
      {[](nlohmann::json& s) { s["epochs"][2].erase("t_s"); }, "epochs[2].t_s", "missing field"},
      {[](nlohmann::json& s) { s["motion"][0]["max_speed_mps"] = -1.0; }, "motion[0].max_speed_mps", "must be >= 0"},
      {[](nlohmann::json& s) { s["motion"][1].erase("max_yaw_rate_rps"); }, "motion[1].max_yaw_rate_rps",
       "missing field"},
      {[](nlohmann::json& s) { s["motion"][1]["id"] = 1; }, "motion[1].id", "duplicate robot id 1"},
      {[](nlohmann::json& s) { s["epochs"][1]["robots"][0]["prior"].erase("yaw"); }, "epochs[1].robots[0].prior.yaw",
       "missing field"},
      {[](nlohmann::json& s) { s["epochs"][2]["format"] = "x"; }, "epochs[2].format", "expected"},
      {[](nlohmann::json& s) {
         s["epochs"][0]["robots"][0]["prior"]["x"] = {3, 2};
       },
       "epochs[0].robots[0].prior.x", "reversed interval"},
      {[](nlohmann::json& s) { s["epochs"] = 3; }, "epochs", "expected an array"},
  };
  for (const Case& c : cases) {
    nlohmann::json s = two_robot_sequence();
    c.edit(s);
    sim::Sequence seq;
    sim::ReadError err;
    EXPECT_FALSE(sim::parse_sequence(s.dump(), seq, err)) << c.field;
    EXPECT_EQ(err.field, c.field) << err.text();
    EXPECT_NE(err.message.find(c.message), std::string::npos) << err.text();
  }
  // the tool: exit 2, the file and the field named, an error document written
  const fs::path d = tmpdir("badseq");
  nlohmann::json s = two_robot_sequence();
  s["epochs"][1]["t_s"] = 1.0;
  std::ofstream(d / "seq.json") << s.dump();
  const ToolRun r = run((d / "seq.json").string() + " -o " + (d / "r.json").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("seq.json: epochs[1].t_s: not after epochs[0].t_s"), std::string::npos) << r.err;
  EXPECT_EQ(load(d / "r.json")["status"], "error");
  fs::remove_all(d);
}

TEST(SequenceJson, EpochBoundsAreReadOutwardAndTheWriterRoundTrips) {
  nlohmann::json s = two_robot_sequence();
  s["epochs"][1]["robots"][0]["prior"]["x"] = {0.1, 0.1};
  sim::Sequence seq;
  sim::ReadError err;
  ASSERT_TRUE(sim::parse_sequence(s.dump(), seq, err)) << err.text();
  const Interval x = seq.epochs[1].robots[0].prior[pose::kX];
  EXPECT_LT(x.lb(), 0.1);
  EXPECT_GT(x.diam(), 0.0);  // the decimal 0.1 lies strictly between two doubles
  EXPECT_EQ(seq.t_us(2), 500000u);
  ASSERT_TRUE(seq.has_truth[0][0]);
  std::vector<std::vector<Pose>> truth(seq.epochs.size());
  for (std::size_t k = 0; k < truth.size(); ++k) truth[k].assign(seq.truth[k].begin(), seq.truth[k].begin() + 2);
  const nlohmann::json out = sim::sequence_to_json(seq.motion, seq.t_s, seq.epochs, truth);
  sim::Sequence back;
  ASSERT_TRUE(sim::parse_sequence(out.dump(), back, err)) << err.text();
  ASSERT_EQ(back.epochs.size(), 3u);
  EXPECT_EQ(back.t_s, seq.t_s);
  EXPECT_EQ(back.motion[1].max_yaw_rate_rps, 0.8);
  for (std::size_t k = 0; k < 3; ++k) {  // the same problem, read outward (at most one ulp wider)
    ASSERT_EQ(back.epochs[k].robots.size(), seq.epochs[k].robots.size());
    for (std::size_t r = 0; r < seq.epochs[k].robots.size(); ++r) {
      const RobotInput &a = seq.epochs[k].robots[r], &b = back.epochs[k].robots[r];
      EXPECT_TRUE(a.prior.is_subset(b.prior)) << k << " " << r;
      EXPECT_EQ(a.image_points.size(), b.image_points.size());
      EXPECT_TRUE(a.range_to_base_m.is_subset(b.range_to_base_m));
      EXPECT_LE(b.prior[pose::kX].diam() - a.prior[pose::kX].diam(), 1e-15);
    }
    EXPECT_EQ(back.truth[k][1], seq.truth[k][1]);
  }
}

TEST(SolveTool, SequenceContradictionGivesAnEmptyEpochThenStartsAgain) {
  // GIVEN epoch 1, 10 ms after epoch 0, consistent on its own but 1 m away: the whole
  // scene (base station and landmarks) moved by 1 m in x
  const fs::path d = tmpdir("seqviol");
  nlohmann::json seq = two_robot_sequence();
  seq["epochs"][1]["t_s"] = 10.01;
  auto& e1 = seq["epochs"][1];
  for (auto& b : e1["base_station"]["position"][0]) b = b.get<double>() + 1.0;
  for (auto& l : e1["landmarks"])
    for (auto& b : l["position"][0]) b = b.get<double>() + 1.0;
  std::ofstream(d / "seq.json") << seq.dump();
  // WHEN it is tracked
  const ToolRun r = run((d / "seq.json").string() + " -o " + (d / "r.json").string());
  ASSERT_EQ(r.status, 0) << r.err;
  // THEN epoch 1 is empty (the proof that a bound was violated), epoch 2 starts again
  const auto res = load(d / "r.json");
  ASSERT_EQ(res["epochs"].size(), 3u);
  EXPECT_EQ(res["epochs"][0]["track"], "alone");
  EXPECT_EQ(res["epochs"][1]["track"], "violation");
  EXPECT_EQ(res["epochs"][1]["status"], "empty");
  EXPECT_EQ(res["epochs"][2]["track"], "alone");
  EXPECT_EQ(res["epochs"][2]["status"], "ok");
  // AND epoch 1 alone is consistent: the history is what it contradicts
  std::ofstream(d / "e1.json") << e1.dump();
  ASSERT_EQ(run((d / "e1.json").string() + " -o " + (d / "r1.json").string()).status, 0);
  EXPECT_EQ(load(d / "r1.json")["status"], "ok");
  fs::remove_all(d);
}
