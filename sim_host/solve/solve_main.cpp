// SPDX-License-Identifier: Apache-2.0
// boundloc-solve: solves problem files (formats/problem-v1.md) and writes result files;
// a boundloc-sequence/1 file is tracked epoch by epoch (boundloc/tracker.hpp) into a
// boundloc-sequence-result/1 file.
//   boundloc-solve PROBLEM.json -o RESULT.json
//   boundloc-solve DIR_OR_FILES... --out-dir DIR     (DIR/<name>.result.json each)
// Options: --mode decoupled|joint, --projection polar|chain|both, --quiet (--help: all).
// Exit status: 0 all solved, 2 bad arguments or some input malformed (message names
// file and field; the other files are still solved), 1 I/O error.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "boundloc/cli/cli.hpp"
#include "boundloc/platform/posix_clock.hpp"
#include "boundloc/sim/problem_json.hpp"
#include "boundloc/solver.hpp"
#include "boundloc/tracker.hpp"

namespace fs = std::filesystem;
using namespace boundloc;
namespace cli = boundloc::cli;

namespace {

bool write_json(const std::string& path, const nlohmann::json& doc) {
  std::string text;
  try {  // invalid UTF-8 in a string becomes U+FFFD instead of an exception
    text = doc.dump(1, ' ', false, nlohmann::json::error_handler_t::replace);
  } catch (const std::exception&) {
    return false;
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return false;
  out << text << '\n';
  return static_cast<bool>(out);
}

struct Options {
  bool joint = false;
  ProjectionContractor projection = ProjectionContractor::Polar;
  bool quiet = false;
};

/// The tracked sequence: 0 solved, 2 malformed, 1 output not written.
int solve_sequence(const std::string& in, const std::string& text, const std::string& out, const Options& opt,
                   SolverWorkspace<kMaxRobots>& ws, Result& res) {
  sim::Sequence seq;
  sim::ReadError err;
  if (!sim::parse_sequence(text, seq, err)) {
    std::fprintf(stderr, "boundloc-solve: %s: %s\n", in.c_str(), err.text().c_str());
    nlohmann::json doc = sim::sequence_result_json(nlohmann::json::array());
    doc["status"] = "error";
    doc["message"] = err.text();
    if (!write_json(out, doc)) std::fprintf(stderr, "boundloc-solve: %s: cannot write\n", out.c_str());
    return 2;
  }
  auto tracker = std::make_unique<Tracker>();
  platform::PosixClock clock;
  nlohmann::json epochs = nlohmann::json::array();
  std::size_t tracked = 0, violations = 0;
  for (std::size_t k = 0; k < seq.epochs.size(); ++k) {
    Problem& p = seq.epochs[k];
    if (opt.joint) p.solver.mode = SearchMode::Joint;
    p.solver.projection = opt.projection;
    const std::uint64_t t0 = clock.now_us();
    const TrackPath path = tracker->solve(seq.t_us(k), p, seq.motion, ws.view(), &clock, res);
    const double solve_ms = static_cast<double>(clock.now_us() - t0) / 1000.0;
    tracked += path == TrackPath::Tracked;
    violations += path == TrackPath::Violation;
    epochs.push_back(sim::sequence_epoch_json(p, res, solve_ms, seq.t_s[k], path));
  }
  if (!write_json(out, sim::sequence_result_json(std::move(epochs)))) {
    std::fprintf(stderr, "boundloc-solve: %s: cannot write\n", out.c_str());
    return 1;
  }
  if (!opt.quiet)
    std::printf("%s: %zu epochs, %zu tracked, %zu violations -> %s\n", in.c_str(), seq.epochs.size(), tracked,
                violations, out.c_str());
  return 0;
}

/// 0 solved, 2 malformed, 1 output not written.
int solve_one(const std::string& in, const std::string& out, const Options& opt, SolverWorkspace<kMaxRobots>& ws,
              Result& res) {
  std::string text;
  {
    std::ifstream f(in, std::ios::binary);
    if (f) text.assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  }
  if (sim::is_sequence_text(text)) return solve_sequence(in, text, out, opt, ws, res);
  auto problem = std::make_unique<Problem>();
  sim::ReadError err;
  if (!sim::read_problem_file(in, *problem, err)) {
    std::fprintf(stderr, "boundloc-solve: %s: %s\n", in.c_str(), err.text().c_str());
    if (!write_json(out, sim::error_result_json(err.text())))
      std::fprintf(stderr, "boundloc-solve: %s: cannot write\n", out.c_str());
    return 2;
  }
  if (opt.joint) problem->solver.mode = SearchMode::Joint;
  problem->solver.projection = opt.projection;
  platform::PosixClock clock;
  Solver solver;
  const std::uint64_t t0 = clock.now_us();
  const SolveStatus st = solver.solve(*problem, ws.view(), &clock, res);
  const double solve_ms = static_cast<double>(clock.now_us() - t0) / 1000.0;
  if (!write_json(out, sim::result_to_json(*problem, res, solve_ms))) {
    std::fprintf(stderr, "boundloc-solve: %s: cannot write\n", out.c_str());
    return 1;
  }
  if (!opt.quiet)
    std::printf("%s: %s, %llu boxes, %.3f ms -> %s\n", in.c_str(), to_string(st),
                static_cast<unsigned long long>(res.stats.boxes_processed), solve_ms, out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> inputs;
  std::string out_file, out_dir, mode = "decoupled", projection = "polar";
  Options opt;
  CLI::App app{
      "Solves problem files (formats/problem-v1.md) and writes result files: PROBLEM.json -o RESULT.json, "
      "or DIR_OR_FILES... --out-dir DIR (DIR/<name>.result.json each).",
      "boundloc-solve"};
  app.add_option("DIR_OR_FILES", inputs, "problem files, or folders of them (their *.json)")
      ->type_name("PATH")
      ->required();
  auto* o = app.add_option("-o", out_file, "the result file of the one problem file")->type_name("RESULT.json");
  auto* d = app.add_option("--out-dir", out_dir, "the folder of the result files")->type_name("DIR");
  o->excludes(d);
  cli::checked(app, "--mode", mode, "search mode", "decoupled|joint", CLI::IsMember({"decoupled", "joint"}));
  cli::checked(app, "--projection", projection, "projection contractor", "polar|chain|both",
               CLI::IsMember({"polar", "chain", "both"}));
  app.add_flag("--quiet", opt.quiet, "no line per solved file");
  app.footer(
      "Exit status: 0 all solved; 2 bad arguments, or some input malformed (message names file and field; "
      "the other files are still solved); 1 I/O error.");
  if (const auto rc = cli::parse(app, argc, argv)) return *rc;
  if (out_file.empty() && out_dir.empty()) return cli::usage_error(app, "give -o RESULT.json or --out-dir DIR");
  opt.joint = mode == "joint";
  opt.projection = projection == "chain"  ? ProjectionContractor::Chain
                   : projection == "both" ? ProjectionContractor::Both
                                          : ProjectionContractor::Polar;
  auto ws = std::make_unique<SolverWorkspace<kMaxRobots>>();
  auto res = std::make_unique<Result>();
  if (!out_file.empty()) {
    if (inputs.size() != 1 || fs::is_directory(inputs[0])) return cli::usage_error(app, "-o takes one problem file");
    return solve_one(inputs[0], out_file, opt, *ws, *res);
  }
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (!fs::is_directory(out_dir)) {
    std::fprintf(stderr, "boundloc-solve: %s: cannot create the output directory\n", out_dir.c_str());
    return 1;
  }
  std::vector<std::string> files;
  for (const std::string& in : inputs) {
    if (fs::is_directory(in)) {
      std::vector<std::string> here;
      for (const auto& e : fs::directory_iterator(in, ec))
        if (e.is_regular_file() && e.path().extension() == ".json") here.push_back(e.path().string());
      std::sort(here.begin(), here.end());
      files.insert(files.end(), here.begin(), here.end());
    } else {
      files.push_back(in);
    }
  }
  int status = 0;
  for (const std::string& f : files) {
    const std::string out = (fs::path(out_dir) / (fs::path(f).stem().string() + ".result.json")).string();
    const int s = solve_one(f, out, opt, *ws, *res);
    if (s == 2) status = 2;
    else if (s == 1 && status == 0) status = 1;
  }
  return status;
}
