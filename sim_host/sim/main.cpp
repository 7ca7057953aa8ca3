// SPDX-License-Identifier: Apache-2.0
// boundloc-sim: the simulation study of the paper (section V), one command per campaign.
// Run: build/<dir>/sim_host/sim/boundloc-sim all --threads 2 --out docs/report
//      (writes docs/report/README.md and the SVG figures; without --out: the build
//      folder's report/, so a run does not overwrite the committed report; see --help)
// On a cluster: CAMPAIGN --shard K/N --out D for K = 1..N, then merge --out D D/*.part-*
//      (docs/campaigns.md; sim_host/slurm/submit_campaign.sh does both as a Slurm job array)
#include <chrono>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>
#include <unistd.h>

#include "boundloc/cli/cli.hpp"
#include "boundloc/sim/export.hpp"
#include "boundloc/sim/shard.hpp"
#include "boundloc/sim/study.hpp"

namespace {

/// Empty when dir exists (or is created) and a file can be created in it, else why not.
std::string check_writable(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir)) return dir + ": cannot create the folder" + (ec ? " (" + ec.message() + ")" : "");
  const fs::path probe = fs::path(dir) / (".boundloc-sim-write-test-" + std::to_string(::getpid()));
  std::FILE* f = std::fopen(probe.c_str(), "w");
  if (f == nullptr) return dir + ": not writable (" + std::strerror(errno) + ")";
  std::fclose(f);
  fs::remove(probe, ec);
  return {};
}

/// Runs campaign command `cmd` of the study (every one but export and merge).
void run_campaign(boundloc::sim::Study& study, const std::string& cmd) {
  if (cmd == "single") study.single();
  else if (cmd == "coop") study.coop();
  else if (cmd == "reduced") study.reduced();
  else if (cmd == "estimates") study.estimates();
  else if (cmd == "timing") study.timing();
  else if (cmd == "trajectory") study.trajectory();
  else if (cmd == "joint") study.joint();
  else if (cmd == "tracking") study.tracking();
  else if (cmd == "outliers") study.outliers();
  else if (cmd == "validation") study.validation();
  else {  // all
    study.single();
    study.coop();
    study.reduced();
    study.estimates();
    study.timing();
    study.trajectory();
    study.joint();
    study.tracking();
    study.outliers();
  }
}

}  // namespace

int main(int argc, char** argv) {
  using namespace boundloc::sim;
  namespace cli = boundloc::cli;
  std::string what, out_dir = BOUNDLOC_SIM_DEFAULT_OUT, dir, shard_text;
  std::vector<std::string> partials;
  CampaignOptions opt;
  bool joint = false, no_progress = false, no_wallclock = false;
  CLI::App app{"The simulation study of the paper (section V), one command per campaign.", "boundloc-sim"};
  const std::pair<const char*, const char*> commands[] = {
      {"single", "campaign 1: one robot, three landmarks (table I left, fig. 3)"},
      {"coop", "campaign 2: two robots, full visibility (table I right, fig. 4)"},
      {"reduced", "campaign 3: robot 2 sees one landmark (table II, fig. 5)"},
      {"estimates", "campaign 4: point estimates (tables III, IV, fig. 6; runs 2 and 3)"},
      {"timing", "campaign 5: solver time at epsilon 30 mm and 60 mm"},
      {"trajectory", "campaign 6: two robots along x, EKF comparison (table V, fig. 8)"},
      {"joint", "campaigns 2 and 3 with the paper's joint SIVIA, beside the decoupled search"},
      {"tracking", "campaign 7: campaign 6 tracked over time, and with camera dropouts (issue 13)"},
      {"outliers", "campaign 8: q-relaxed solving, clean and with one corrupted measurement (issue 13)"},
      {"validation", "--flights flights under fault models: q-relaxed and tracked (issue 16, docs/campaigns.md)"},
      {"all", "every campaign (and joint) but validation; writes <out>/README.md"}};
  app.fallthrough();  // the commands (set up next) pass the options below to the tool
  for (const auto& [name, help] : commands) app.add_subcommand(name, help)->footer("Options: see boundloc-sim --help.");
  app.add_subcommand("export",
                     "CAMPAIGN (single, coop, reduced or trajectory) as problem files with truth, into "
                     "--dir; trajectory-sequence or trajectory-dropouts-sequence as one sequence file")
      ->footer("Options: see boundloc-sim --help.")
      ->add_option("CAMPAIGN", what, "the campaign to export")
      ->check(CLI::IsMember(
          {"single", "coop", "reduced", "trajectory", "trajectory-sequence", "trajectory-dropouts-sequence"}))
      ->required();
  app.add_subcommand("merge",
                     "PARTIAL... (the files of --shard K/N, K = 1..N) into the report of the unsharded run, "
                     "in --out")
      ->footer("Options: see boundloc-sim --help.")
      ->add_option("PARTIAL", partials, "partial result files")
      ->required();
  app.require_subcommand(1);
  cli::checked(app, "--positions", opt.n_positions, "test positions used, evenly picked from the 50", "N",
               cli::integer<std::size_t>(1, 50));
  cli::checked(app, "--threads", opt.threads, "worker threads, 0 = all cores", "T", cli::integer(0u, 1024u));
  cli::checked(app, "--seed", opt.seed, "campaign seed", "S", cli::integer<std::uint64_t>(0));
  cli::checked(app, "--epochs", opt.trajectory_epochs, "trajectory epochs at 10 Hz", "N",
               cli::integer<std::size_t>(2, 100000));
  cli::checked(app, "--epsilon-rel", opt.epsilon_rel,
               "solver.epsilon_rel of every problem: no bisection below this fraction of the robot's enclosure "
               "(decoupled search; 0: epsilon alone)",
               "R", cli::real(0.0, 1.0, false, true));
  cli::checked(app, "--flights", opt.flights, "flights of the validation campaign", "N",
               cli::integer<std::size_t>(1, 100000000));
  app.add_option("--shard", shard_text,
                 "compute shard K of N of the campaign and write <out>/<campaign>.part-K-of-N.txt (no report; "
                 "see merge)")
      ->type_name("K/N");
  app.add_flag("--no-wallclock", no_wallclock,
               "write '-' for every wall-clock time (reports comparable byte for byte)");
  app.add_option("--out", out_dir, "report folder; the committed report is --out docs/report")
      ->type_name("D")
      ->capture_default_str();
  app.add_option("--dir", dir, "export folder (export only)")->type_name("D");
  app.add_flag("--joint", joint, "the paper's joint SIVIA instead of the default decoupled search");
  app.add_flag("--no-progress", no_progress, "no progress bar");
  app.footer("Exit status: 0 no guarantee violation; 1 a violation; 2 bad usage or I/O error.");
  if (argc > 1 && argv[1][0] != '-') {  // CLI11 would only say that a command is required
    bool known = std::string(argv[1]) == "export" || std::string(argv[1]) == "merge";
    for (const auto& c : commands) known |= std::string(argv[1]) == c.first;
    if (!known) return cli::usage_error(app, std::string("unknown command '") + argv[1] + "'");
  }
  if (const auto rc = cli::parse(app, argc, argv)) return *rc;
  const std::string cmd = app.get_subcommands().front()->get_name();
  if (joint) opt.mode = boundloc::SearchMode::Joint;
  if (no_progress) opt.progress = false;
  if (no_wallclock) opt.wallclock = false;
  ShardSpec shard;
  if (!shard_text.empty()) {
    if (cmd == "export" || cmd == "merge") return cli::usage_error(app, "--shard is for a campaign, not " + cmd);
    if (const std::string e = parse_shard(shard_text, shard); !e.empty()) return cli::usage_error(app, "--shard " + e);
  }

  if (cmd == "export") {
    if (dir.empty()) return cli::usage_error(app, "export needs --dir");
    if (const std::string e = check_writable(dir); !e.empty()) return cli::usage_error(app, "--dir " + e);
    std::string err;
    std::size_t n = 0;
    if (!export_campaign(what, opt, dir, n, err)) {
      std::fprintf(stderr, "boundloc-sim: export: %s\n", err.c_str());
      return 2;
    }
    std::printf("wrote %zu %s to %s\n", n, what.ends_with("-sequence") ? "sequence files" : "problem files",
                dir.c_str());
    return 0;
  }

  // Before the computation: an unwritable report folder is found now, not minutes later.
  if (const std::string e = check_writable(out_dir); !e.empty()) return cli::usage_error(app, "--out " + e);
  const auto t0 = std::chrono::steady_clock::now();
  RunLedger ledger;
  std::string campaign = cmd;
  if (cmd == "merge") {
    PartialHeader h;
    if (std::string e = RunLedger::read(partials, ledger, h); !e.empty()) {
      std::fprintf(stderr, "boundloc-sim: merge: %s\n", e.c_str());
      return 2;
    }
    if (h.version != build_version() || h.build != build_id()) {
      std::fprintf(stderr,
                   "boundloc-sim: merge: the partials were computed by %s, build %s; this is %s, build %s: merge "
                   "them with the tool that computed them, or run the shards again\n",
                   h.version.c_str(), h.build.c_str(), build_version().c_str(), build_id().c_str());
      return 2;
    }
    campaign = h.campaign;
    opt.seed = h.seed;
    if (std::string e = parse_result_options(h.options, opt); !e.empty()) {
      std::fprintf(stderr, "boundloc-sim: merge: %s\n", e.c_str());
      return 2;
    }
    if (no_wallclock) opt.wallclock = false;  // the other options are the partials'
  } else if (!shard_text.empty()) {
    ledger = RunLedger(shard);
  }
  Study study(opt, out_dir);
  study.use(ledger);
  run_campaign(study, campaign);
  if (!ledger.errors().empty()) {
    for (const std::string& e : ledger.errors()) std::fprintf(stderr, "boundloc-sim: merge: %s\n", e.c_str());
    return 2;
  }
  if (ledger.mode() == RunLedger::Mode::Shard) {
    const std::string file = (std::filesystem::path(out_dir) /
                              (cmd + ".part-" + std::to_string(shard.k) + "-of-" + std::to_string(shard.n) + ".txt"))
                                 .string();
    const PartialHeader h{cmd, opt.seed, result_options(opt), build_version(), build_id(), shard};
    if (const std::string e = ledger.write(file, h); !e.empty()) {
      std::fprintf(stderr, "boundloc-sim: %s\n", e.c_str());
      return 2;
    }
    std::printf("shard %zu/%zu of %s: %zu runs, wrote %s\n", shard.k, shard.n, cmd.c_str(), ledger.records(),
                file.c_str());
    return 0;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::string line = "boundloc-sim";
  for (int k = 1; k < argc; ++k) line += std::string(" ") + argv[k];
  const std::string file =
      (std::filesystem::path(out_dir) / (campaign == "all" ? "README.md" : campaign + ".md")).string();
  if (!study.report(line, wall).write(file)) {
    std::fprintf(stderr, "boundloc-sim: cannot write %s\n", file.c_str());
    return 2;
  }
  std::printf("\n%zu configurations, guarantee violations: %zu, wall time %.1f s; report: %s\n", study.configurations(),
              study.violations(), wall, file.c_str());
  return study.violations() == 0 ? 0 : 1;
}
