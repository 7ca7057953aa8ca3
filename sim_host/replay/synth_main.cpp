// SPDX-License-Identifier: Apache-2.0
// boundloc-synth-recording: writes a synthetic multi-device recording (see synth.hpp).
//   boundloc-synth-recording OUT.mcap [--seconds S] [--seed N]
#include <cstdio>
#include <cstdlib>
#include <string>

#include "boundloc/cli/cli.hpp"
#include "synth.hpp"

int main(int argc, char** argv) {
  std::string out;
  double seconds = 3.0;
  unsigned seed = 1;
  namespace cli = boundloc::cli;
  CLI::App app{"Writes a synthetic multi-device recording (sim_host/replay/synth.hpp).", "boundloc-synth-recording"};
  app.add_option("OUT.mcap", out, "the recording to write")->type_name("FILE")->required();
  cli::checked(app, "--seconds", seconds, "duration, s", "S", cli::real(0, 3600, true, true));
  cli::checked(app, "--seed", seed, "random seed", "N", cli::integer(0u));
  app.footer("Exit status: 0 written; 2 bad arguments; 1 failure.");
  if (const auto rc = cli::parse(app, argc, argv)) return *rc;
  std::string err;
  if (!boundloc::replay::write_synthetic_recording(out, seconds, seed, err)) {
    std::fprintf(stderr, "boundloc-synth-recording: %s\n", err.c_str());
    return 1;
  }
  return 0;
}
