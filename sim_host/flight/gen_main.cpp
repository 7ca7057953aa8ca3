// SPDX-License-Identifier: Apache-2.0
// boundloc-flight-gen: writes the bundled two-UAV flight recording deterministically from a seed.
//   boundloc-flight-gen OUT.mcap [--data-dir DIR] [--seed S] [--seconds T] [--frame-period S]
//                       [--jpeg-quality Q] [--robots 2|3] [--no-faults] [--arena DIR]   (--help: the options)
#include <cstdio>
#include <cstdlib>
#include <string>

#include "boundloc/cli/cli.hpp"
#include "flight.hpp"

int main(int argc, char** argv) {
  namespace cli = boundloc::cli;
  boundloc::flight::FlightOptions o;
  o.arena_dir = BOUNDLOC_DEFAULT_ARENA_DIR;
  std::string out, data_dir;
  CLI::App app{"Writes the bundled two-UAV flight recording deterministically from a seed.", "boundloc-flight-gen"};
  app.add_option("OUT.mcap", out, "the recording to write")->type_name("FILE")->required();
  app.add_option("--data-dir", data_dir, "also write the recording's files (node configuration, calibration, ...) here")
      ->type_name("DIR");
  cli::checked(app, "--seed", o.seed, "random seed", "S", cli::integer<std::uint32_t>(0));
  cli::checked(app, "--seconds", o.seconds, "flight duration, s", "T", cli::positive());
  cli::checked(app, "--frame-period", o.frame_period_s,
               "camera frame period, s, a multiple of 0.01 (the 100 Hz sample tick)", "S", cli::real(0.02));
  cli::checked(app, "--jpeg-quality", o.jpeg_quality, "JPEG quality of the frames", "Q", cli::integer(1, 100));
  cli::checked(app, "--robots", o.robots, "UAVs of the team (2 or 3)", "N", cli::integer(2, 3));
  bool no_faults = false;
  app.add_flag("--no-faults", no_faults, "a clean flight: none of the scripted, labelled faults");
  app.add_option("--arena", o.arena_dir, "MILUV arena configuration folder")->type_name("DIR")->capture_default_str();
  app.footer("Exit status: 0 written; 2 bad arguments; 1 failure.");
  if (const auto rc = cli::parse(app, argc, argv)) return *rc;
  if (const std::string why = boundloc::flight::frame_period_error(o.frame_period_s); !why.empty())
    return cli::usage_error(app, "--frame-period: " + why);
  o.faults = !no_faults;
  std::string err;
  if (!boundloc::flight::write_flight(out, data_dir, o, err)) {
    std::fprintf(stderr, "boundloc-flight-gen: %s\n", err.c_str());
    return 1;
  }
  std::fprintf(stderr, "boundloc-flight-gen: wrote %s (seed %u, %d UAVs, %s, %.1f s, frame period %.3f s)\n",
               out.c_str(), o.seed, o.robots, o.faults ? "scripted faults" : "no faults", o.seconds, o.frame_period_s);
  return 0;
}
