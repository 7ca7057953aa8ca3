// SPDX-License-Identifier: Apache-2.0
// Every executable's command line (issue 17): `--help` prints the options on stdout and
// exits 0; an unknown option, a missing value or a bad number exits 2 with a message that
// names the option, and the tool does nothing else (writes no file). Then the stream
// handling of the replays (`> log 2>&1` keeps every JSON line whole) and boundloc-sim's
// report folder (not docs/report by default; an unwritable --out found before computing).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {

struct ToolRun {
  int status = -1;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A fresh, empty working folder.
fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("boundloc_tools_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

/// Runs `exe args` in cwd; stdout and stderr to files (or both into one with merged).
ToolRun run(const std::string& exe, const std::string& args, const fs::path& cwd, bool merged = false) {
  const fs::path o = cwd / "stdout.txt", e = cwd / "stderr.txt";
  const std::string cmd = "cd '" + cwd.string() + "' && '" + exe + "' " + args + " > '" + o.string() + "' " +
                          (merged ? std::string("2>&1") : "2> '" + e.string() + "'") + " < /dev/null";
  const int rc = std::system(cmd.c_str());
  ToolRun r;
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  r.out = slurp(o);
  r.err = merged ? std::string() : slurp(e);
  fs::remove(o);
  fs::remove(e);
  return r;
}

struct BadArgs {
  std::string args;    // command line with one bad value
  std::string option;  // the option the message must name
};

struct Tool {
  std::string name, exe;
  std::vector<std::string> options;  // each must appear in --help
  std::string prefix;                // arguments that make the rest of a command line valid
  std::vector<BadArgs> bad;          // bad numbers (or a bad choice where the tool takes no number)
};

void PrintTo(const Tool& t, std::ostream* os) { *os << t.name; }  // test names without a byte dump

std::vector<Tool> tools() {
  std::vector<Tool> t;
#ifdef BOUNDLOC_NODE_EXE
  t.push_back({"boundloc-node",
               BOUNDLOC_NODE_EXE,
               {"CONFIG", "--max-epochs"},
               "node.conf",
               {{"node.conf --max-epochs abc", "--max-epochs"},
                {"node.conf --max-epochs 0", "--max-epochs"},
                {"node.conf --max-epochs -3", "--max-epochs"},
                {"node.conf --max-epochs 2.5", "--max-epochs"},
                {"node.conf --max-epochs", "--max-epochs"}}});
#endif
#ifdef BOUNDLOC_DEMO_EXE
  t.push_back({"boundloc-demo", BOUNDLOC_DEMO_EXE, {"--help"}, "", {}});
#endif
#ifdef BOUNDLOC_SOLVE_EXE
  t.push_back({"boundloc-solve",
               BOUNDLOC_SOLVE_EXE,
               {"-o", "--out-dir", "--mode", "--projection", "--quiet"},
               "p.json -o r.json",
               {{"p.json -o r.json --mode fast", "--mode"}, {"p.json -o r.json --projection 3", "--projection"}}});
#endif
#ifdef BOUNDLOC_SIM_EXE
  t.push_back({"boundloc-sim",
               BOUNDLOC_SIM_EXE,
               {"--positions", "--threads", "--seed", "--epochs", "--out", "--dir", "--joint", "--no-progress",
                "single", "coop", "reduced", "estimates", "timing", "trajectory", "joint", "all", "export"},
               "single",
               {{"single --positions 0", "--positions"},
                {"single --positions 51", "--positions"},
                {"single --threads x", "--threads"},
                {"single --seed -1", "--seed"},
                {"trajectory --epochs 1", "--epochs"},
                {"single --seed", "--seed"}}});
#endif
#ifdef BOUNDLOC_REPLAY_EXE
  t.push_back({"boundloc-replay",
               BOUNDLOC_REPLAY_EXE,
               {"REC.mcap", "--realtime", "--speed", "--samples", "--problems"},
               "r.mcap",
               {{"r.mcap --speed 0", "--speed"}, {"r.mcap --speed fast", "--speed"}}});
#endif
#ifdef BOUNDLOC_SYNTH_RECORDING_EXE
  t.push_back({"boundloc-synth-recording",
               BOUNDLOC_SYNTH_RECORDING_EXE,
               {"OUT.mcap", "--seconds", "--seed"},
               "o.mcap",
               {{"o.mcap --seconds 0", "--seconds"},
                {"o.mcap --seconds 3600", "--seconds"},
                {"o.mcap --seconds nan", "--seconds"},
                {"o.mcap --seed -1", "--seed"}}});
#endif
#ifdef BOUNDLOC_RECORD_EXE
  t.push_back({"boundloc-record",
               BOUNDLOC_RECORD_EXE,
               {"-o", "--device", "--duration", "--scene", "--assembler"},
               "-o o.mcap --device uwb=/dev/null:921600:nlink",
               {{"-o o.mcap --device uwb=/dev/null:fast:nlink", "--device"},
                {"-o o.mcap --device uwb=/dev/null:921600:nlink --duration -1", "--duration"},
                {"-o o.mcap --device uwb=/dev/null:921600:nlink --duration x", "--duration"}}});
#endif
#ifdef BOUNDLOC_FLIGHT_GEN_EXE
  t.push_back({"boundloc-flight-gen",
               BOUNDLOC_FLIGHT_GEN_EXE,
               {"OUT.mcap", "--data-dir", "--seed", "--seconds", "--frame-period", "--jpeg-quality", "--robots",
                "--no-faults", "--arena"},
               "o.mcap",
               {{"o.mcap --seconds 0", "--seconds"},
                {"o.mcap --robots 4", "--robots"},
                {"o.mcap --frame-period 0.01", "--frame-period"},
                {"o.mcap --frame-period 0.033", "--frame-period"},
                {"o.mcap --jpeg-quality 101", "--jpeg-quality"},
                {"o.mcap --seed 1x", "--seed"}}});
#endif
#ifdef BOUNDLOC_FLIGHT_REPLAY_EXE
  t.push_back({"boundloc-flight-replay",
               BOUNDLOC_FLIGHT_REPLAY_EXE,
               {"REC.mcap", "--svg", "--epochs", "--quiet", "--no-deadline"},
               "r.mcap",
               {{"r.mcap --svg", "--svg"}}});
#endif
#ifdef BOUNDLOC_TEAM_REPLAY_EXE
  t.push_back({"boundloc-team-replay",
               BOUNDLOC_TEAM_REPLAY_EXE,
               {"REC.mcap", "--svg", "--epochs", "--node", "--slowdown", "--in-process", "--no-deadline", "--no-alone",
                "--latency-ms", "--jitter-ms", "--loss", "--link-seed"},
               "r.mcap",
               {{"r.mcap --loss 2", "--loss"},
                {"r.mcap --latency-ms -1", "--latency-ms"},
                {"r.mcap --slowdown 0", "--slowdown"}}});
#endif
#ifdef BOUNDLOC_CAMERA_EVAL_EXE
  t.push_back({"boundloc-camera-eval",
               BOUNDLOC_CAMERA_EVAL_EXE,
               {"--arena", "--frames", "--seed", "--refine", "--bound", "--lens", "--blur", "--noise", "--min-side",
                "--d-max", "--dump", "--write-map", "--write-calibration", "--write-frames"},
               "",
               {{"--frames 0", "--frames"},
                {"--frames 1e3", "--frames"},
                {"--bound -1", "--bound"},
                {"--refine 2", "--refine"},
                {"--lens fisheye", "--lens"}}});
#endif
#ifdef BOUNDLOC_CORNER_ACCURACY_EXE
  t.push_back({"boundloc-corner-accuracy",
               BOUNDLOC_CORNER_ACCURACY_EXE,
               {"IMAGE", "--refine", "--max-hamming", "--min-margin", "--min-side", "--border", "--family",
                "--reference-settings", "--safety", "--max-error", "--require-all", "--quiet"},
               "x.jpg",
               {{"x.jpg --refine 2", "--refine"},
                {"x.jpg --max-hamming 3", "--max-hamming"},
                {"x.jpg --min-margin -1", "--min-margin"},
                {"x.jpg --min-side abc", "--min-side"},
                {"x.jpg --safety 0.5", "--safety"},
                {"x.jpg --max-error nan", "--max-error"},
                {"x.jpg --family nope", "--family"},
                {"x.jpg --border", "--border"}}});
#endif
  return t;
}

class ToolConvention : public ::testing::TestWithParam<Tool> {};

TEST_P(ToolConvention, HelpPrintsTheOptionsAndExitsZero) {
  const Tool& t = GetParam();
  const fs::path d = fresh_dir("help");
  for (const char* h : {"--help", "-h"}) {
    const ToolRun r = run(t.exe, h, d);
    EXPECT_EQ(r.status, 0) << t.name << " " << h << "\n" << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;
    EXPECT_NE(r.out.find("Usage: " + t.name), std::string::npos) << r.out;
    for (const std::string& o : t.options)
      EXPECT_NE(r.out.find(o), std::string::npos) << t.name << ": " << o << "\n" << r.out;
  }
  EXPECT_TRUE(fs::is_empty(d));
  fs::remove_all(d);
}

TEST_P(ToolConvention, UnknownOptionExitsTwoNamingIt) {
  const Tool& t = GetParam();
  const fs::path d = fresh_dir("unknown");
  const ToolRun r = run(t.exe, t.prefix + " --no-such-option", d);
  EXPECT_EQ(r.status, 2) << t.name << "\n" << r.err;
  EXPECT_NE(r.err.find(t.name + ": "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--no-such-option"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--help"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_empty(d)) << t.name << " wrote a file after a usage error";
  fs::remove_all(d);
}

TEST_P(ToolConvention, BadNumberExitsTwoNamingTheOption) {
  const Tool& t = GetParam();
  const fs::path d = fresh_dir("bad");
  for (const BadArgs& b : t.bad) {
    const ToolRun r = run(t.exe, b.args, d);
    EXPECT_EQ(r.status, 2) << t.name << " " << b.args << "\n" << r.err;
    EXPECT_NE(r.err.find(t.name + ": " + b.option), std::string::npos) << t.name << " " << b.args << "\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
  EXPECT_TRUE(fs::is_empty(d)) << t.name << " wrote a file after a usage error";
  fs::remove_all(d);
}

INSTANTIATE_TEST_SUITE_P(EveryTool, ToolConvention, ::testing::ValuesIn(tools()),
                         [](const ::testing::TestParamInfo<Tool>& i) {
                           std::string n = i.param.name.substr(std::string("boundloc-").size());
                           for (char& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });

/// Every line of a merged log that starts as JSON parses, and the given summary words are
/// on a line of their own.
void expect_whole_lines(const std::string& log, const std::vector<std::string>& summary_starts, std::size_t min_json) {
  std::istringstream in(log);
  std::size_t json = 0;
  std::vector<bool> seen(summary_starts.size(), false);
  for (std::string l; std::getline(in, l);) {
    if (!l.empty() && l[0] == '{') {
      ++json;
      EXPECT_TRUE(nlohmann::json::accept(l)) << "split JSON line: " << l.substr(0, 200);
    }
    for (std::size_t k = 0; k < summary_starts.size(); ++k) seen[k] = seen[k] || l.rfind(summary_starts[k], 0) == 0;
  }
  EXPECT_GE(json, min_json);
  for (std::size_t k = 0; k < summary_starts.size(); ++k)
    EXPECT_TRUE(seen[k]) << "no line starting " << summary_starts[k];
}

#ifdef BOUNDLOC_REPLAY_EXE
TEST(ToolStreams, ReplaySamplesAndSummaryInOneFileKeepWholeLines) {
  const fs::path d = fresh_dir("replay_log");
  const ToolRun r =
      run(BOUNDLOC_REPLAY_EXE, std::string("'") + BOUNDLOC_TEST_DATA_DIR + "/flight/flight.mcap' --samples -", d, true);
  ASSERT_EQ(r.status, 0) << r.out.substr(0, 2000);
  expect_whole_lines(r.out, {"samples ", "uwb "}, 1000);
  fs::remove_all(d);
}
#endif

#if defined(BOUNDLOC_FLIGHT_GEN_EXE) && defined(BOUNDLOC_FLIGHT_REPLAY_EXE)
TEST(ToolStreams, FlightReplayEpochsAndSummaryInOneFileKeepWholeLines) {
  // A one-second flight (5 frames) keeps this short; the lines are the bundled flight's.
  const fs::path d = fresh_dir("flight_log");
  ASSERT_EQ(run(BOUNDLOC_FLIGHT_GEN_EXE, "short.mcap --seconds 1", d).status, 0);
  const ToolRun r = run(BOUNDLOC_FLIGHT_REPLAY_EXE, "short.mcap", d, true);
  ASSERT_EQ(r.status, 0) << r.out.substr(0, 2000);
  expect_whole_lines(r.out, {"epochs ", "robot 1: ", "latency per frame", "truth inside the domain: all "}, 5);
  // With every truth inside, the summary is a result, not an alarm.
  EXPECT_EQ(r.out.find("TRUTH OUTSIDE"), std::string::npos) << r.out;
  fs::remove_all(d);
}
#endif

#ifdef BOUNDLOC_SIM_EXE
/// The "report: FILE" of boundloc-sim's last stdout line.
std::string report_path(const std::string& out) {
  const std::size_t p = out.rfind("report: ");
  if (p == std::string::npos) return {};
  std::string f = out.substr(p + 8);
  while (!f.empty() && (f.back() == '\n' || f.back() == ' ')) f.pop_back();
  return f;
}

TEST(SimReportFolder, DefaultIsNotTheCommittedReport) {
  // Run where the committed report would be: a folder with docs/report/ (the repository root).
  const fs::path d = fresh_dir("sim_default");
  fs::create_directories(d / "docs" / "report");
  const ToolRun r = run(BOUNDLOC_SIM_EXE, "single --positions 1 --threads 1 --no-progress", d);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::is_empty(d / "docs" / "report")) << "the default run wrote into ./docs/report";
  const std::string file = report_path(r.out);
  ASSERT_FALSE(file.empty()) << r.out;
  EXPECT_TRUE(fs::path(file).is_absolute()) << file;
  EXPECT_TRUE(fs::exists(file)) << file;
  EXPECT_NE(file.find("/report/single.md"), std::string::npos) << file;
  // --help names the default folder.
  const ToolRun h = run(BOUNDLOC_SIM_EXE, "--help", d);
  EXPECT_NE(h.out.find("default " + fs::path(file).parent_path().string()), std::string::npos) << h.out;
  fs::remove_all(d);
}

TEST(SimReportFolder, UnwritableOutIsAUsageErrorBeforeAnyComputation) {
  const fs::path d = fresh_dir("sim_unwritable");
  std::ofstream(d / "a-file") << "x";
  for (const std::string& out : {(d / "a-file" / "report").string(), std::string("/proc")}) {
    const ToolRun r = run(BOUNDLOC_SIM_EXE, "single --positions 50 --no-progress --out " + out, d);
    EXPECT_EQ(r.status, 2) << out << "\n" << r.err;
    EXPECT_NE(r.err.find("boundloc-sim: --out " + out), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << "the campaign ran before the folder was checked:\n" << r.out.substr(0, 400);
  }
  const ToolRun e = run(BOUNDLOC_SIM_EXE, "export coop --positions 1 --dir " + (d / "a-file" / "x").string(), d);
  EXPECT_EQ(e.status, 2) << e.err;
  EXPECT_NE(e.err.find("boundloc-sim: --dir "), std::string::npos) << e.err;
  fs::remove_all(d);
}
#endif

}  // namespace
