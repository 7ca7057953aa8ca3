// SPDX-License-Identifier: Apache-2.0
// boundloc-replay: plays a recording back through pseudo-terminals into the real
// serial drivers and prints the decoded samples and/or writes one problem file per epoch.
//   boundloc-replay REC.mcap [--realtime] [--speed X] [--samples FILE|-] [--problems DIR]
// (--help: the options). stdout is line-buffered, so `> log 2>&1` keeps lines whole.
// Exit status: 0 ok, 2 bad input (unreadable recording, bad configuration), 1 failure.
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

#include "boundloc/cli/cli.hpp"
#include "boundloc/sim/problem_json.hpp"
#include "mcap.hpp"
#include "recording.hpp"
#include "recording_check.hpp"
#include "replay.hpp"
#include "replay_pipeline.hpp"

int main(int argc, char** argv) {
  using namespace boundloc;
  std::string path, samples_path, problem_dir;
  replay::ReplayOptions opt;
  CLI::App app{
      "Plays a recording back through pseudo-terminals into the real serial drivers; prints the decoded "
      "samples (JSON lines) and/or writes one problem file per epoch. Summary on stderr.",
      "boundloc-replay"};
  app.add_option("REC.mcap", path, "the recording")->type_name("FILE")->required();
  app.add_flag("--realtime", opt.realtime, "feed the bytes at their recorded pace");
  app.add_option("--speed", opt.speed, "pace factor (implies --realtime)")->type_name("X")->check(cli::positive());
  app.add_option("--samples", samples_path, "write the samples here, - for stdout (the default without --problems)")
      ->type_name("FILE|-");
  app.add_option("--problems", problem_dir,
                 "write one problem file per epoch into DIR (needs the recording's "
                 "boundloc.config metadata)")
      ->type_name("DIR");
  app.footer("Exit status: 0 ok; 2 bad arguments or input (unreadable recording, bad configuration); 1 failure.");
  if (const auto rc = cli::parse(app, argc, argv)) return *rc;
  if (app.count("--speed") > 0) opt.realtime = true;
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // whole JSON lines, also with 2>&1 into one file
  mcap::Reader rec;
  if (!rec.open(path)) {
    std::fprintf(stderr, "boundloc-replay: %s: %s\n", path.c_str(), rec.error().c_str());
    return 2;
  }
  Problem scene;
  pipeline::AssemblerConfig cfg;
  bool have_cfg = false;
  for (const auto& md : rec.metadata()) {
    if (md.name != replay::kConfigMetadata) continue;
    const auto s = md.entries.find("scene"), a = md.entries.find("assembler");
    if (s == md.entries.end() || a == md.entries.end()) continue;
    sim::ReadError re;
    if (!sim::parse_problem(s->second, scene, re)) {
      std::fprintf(stderr, "boundloc-replay: scene: %s\n", re.text().c_str());
      return 2;
    }
    std::string err;
    if (!replay::parse_assembler_config(a->second, scene, cfg, opt.epoch_period_us, err)) {
      std::fprintf(stderr, "boundloc-replay: %s\n", err.c_str());
      return 2;
    }
    have_cfg = true;
  }
  const replay::RecordingCheck check = replay::check_recording(rec, have_cfg ? opt.epoch_period_us : 0,
                                                               have_cfg ? cfg.robots[cfg.self_index].robot_id : -1);
  if (!check.error.empty()) {
    std::fprintf(stderr, "boundloc-replay: %s: %s\n", path.c_str(), check.error.c_str());
    return 2;
  }
  for (const std::string& w : check.warnings) std::fprintf(stderr, "boundloc-replay: warning: %s\n", w.c_str());
  if (!problem_dir.empty()) {
    if (!have_cfg) {
      std::fprintf(stderr, "boundloc-replay: --problems needs the boundloc.config metadata in the recording\n");
      return 2;
    }
    std::filesystem::create_directories(problem_dir);
  }
  std::FILE* out = nullptr;
  if (samples_path == "-") out = stdout;
  else if (!samples_path.empty() && (out = std::fopen(samples_path.c_str(), "w")) == nullptr) {
    std::fprintf(stderr, "boundloc-replay: cannot write %s\n", samples_path.c_str());
    return 2;
  }
  if (samples_path.empty() && problem_dir.empty()) out = stdout;
  replay::PipelineObserver obs(out, problem_dir, have_cfg ? &scene : nullptr, have_cfg ? &cfg : nullptr);
  replay::Replayer r;
  std::string err;
  if (!r.load(rec, err)) {
    std::fprintf(stderr, "boundloc-replay: %s\n", err.c_str());
    return 2;
  }
  if (!r.run(opt, obs, err)) {
    std::fprintf(stderr, "boundloc-replay: %s\n", err.c_str());
    return 1;
  }
  if (out != nullptr && out != stdout) std::fclose(out);
  for (const auto& d : r.devices())
    std::fprintf(stderr, "%-10s %-8s messages %llu bytes %llu frames_ok %u skipped %llu bad_crc %u samples %u\n",
                 d.name.c_str(), d.protocol.c_str(), static_cast<unsigned long long>(d.messages),
                 static_cast<unsigned long long>(d.bytes_read), d.counters.frames_ok,
                 static_cast<unsigned long long>(d.counters.bytes_skipped), d.counters.bad_checksum,
                 d.counters.samples);
  std::fprintf(stderr, "samples %llu epochs %llu problem files %llu\n", static_cast<unsigned long long>(obs.samples()),
               static_cast<unsigned long long>(obs.epochs()), static_cast<unsigned long long>(obs.problems_written()));
  return 0;
}
