// SPDX-License-Identifier: Apache-2.0
// boundloc-solve: solves problem files (formats/problem-v1.md) and writes result files.
//   boundloc-solve PROBLEM.json -o RESULT.json
//   boundloc-solve DIR_OR_FILES... --out-dir DIR     (DIR/<name>.result.json each)
// Options: --mode decoupled|joint, --projection polar|chain|both, --quiet.
// Exit status: 0 all solved, 2 some input malformed (message names file and field;
// the other files are still solved), 1 usage or I/O error.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "boundloc/sim/problem_json.hpp"
#include "boundloc/solver.hpp"

namespace fs = std::filesystem;
using namespace boundloc;

namespace {

int usage() {
  std::fprintf(stderr,
               "usage: boundloc-solve PROBLEM.json -o RESULT.json [options]\n"
               "       boundloc-solve DIR_OR_FILES... --out-dir DIR [options]\n"
               "options: --mode decoupled|joint  --projection polar|chain|both  --quiet\n");
  return 1;
}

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

/// 0 solved, 2 malformed, 1 output not written.
int solve_one(const std::string& in, const std::string& out, const Options& opt, SolverWorkspace<kMaxRobots>& ws,
              Result& res) {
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
  sim::SteadyClock clock;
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
  std::string out_file, out_dir;
  Options opt;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](std::string& v) {
      if (i + 1 >= argc) return false;
      v = argv[++i];
      return true;
    };
    std::string v;
    if (a == "-o") {
      if (!value(out_file)) return usage();
    } else if (a == "--out-dir") {
      if (!value(out_dir)) return usage();
    } else if (a == "--mode") {
      if (!value(v) || (v != "joint" && v != "decoupled")) return usage();
      opt.joint = v == "joint";
    } else if (a == "--projection") {
      if (!value(v)) return usage();
      if (v == "polar") opt.projection = ProjectionContractor::Polar;
      else if (v == "chain") opt.projection = ProjectionContractor::Chain;
      else if (v == "both") opt.projection = ProjectionContractor::Both;
      else return usage();
    } else if (a == "--quiet") {
      opt.quiet = true;
    } else if (a == "-h" || a == "--help") {
      usage();
      return 0;
    } else if (!a.empty() && a[0] == '-') {
      return usage();
    } else {
      inputs.push_back(a);
    }
  }
  if (inputs.empty() || (out_file.empty() == out_dir.empty())) return usage();
  auto ws = std::make_unique<SolverWorkspace<kMaxRobots>>();
  auto res = std::make_unique<Result>();
  if (!out_file.empty()) {
    if (inputs.size() != 1 || fs::is_directory(inputs[0])) return usage();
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
