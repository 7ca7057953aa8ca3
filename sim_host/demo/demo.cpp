// SPDX-License-Identifier: Apache-2.0
// A first look at the kernel: contracts a robot's position box with one UWB
// range to the base station by forward-backward propagation.
// Run: build/host-release/sim_host/boundloc-demo
#include <cstdio>

#include "boundloc/box.hpp"
#include "boundloc/cli/cli.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "A first look at the kernel: contracts a robot's position box with one UWB range to the base "
      "station by forward-backward propagation. No options.",
      "boundloc-demo"};
  app.footer("Exit status: 0 contracted; 1 the range is inconsistent with the prior; 2 bad arguments.");
  if (const auto rc = boundloc::cli::parse(app, argc, argv)) return *rc;
  using boundloc::Interval;
  boundloc::Box<3> p;  // x, y, z of the robot, metres
  p[0] = Interval(-4.0, 4.0);
  p[1] = Interval(0.5, 7.0);
  p[2] = Interval(1.49, 1.51);
  const Interval range(4.14, 4.24);  // measured range to the base at the origin
  std::printf("prior  x=[%.4f, %.4f] y=[%.4f, %.4f]\n", p[0].lb(), p[0].ub(), p[1].lb(), p[1].ub());
  for (int round = 0; round < 10; ++round) {
    Interval s[3] = {sqr(p[0]), sqr(p[1]), sqr(p[2])};
    Interval sum = s[0] + s[1] + s[2];
    bool ok = narrow(sum, sqr(range));
    for (int i = 0; ok && i < 3; ++i)
      ok = narrow(s[i], sum - s[(i + 1) % 3] - s[(i + 2) % 3]) && boundloc::bwd_sqr(s[i], p[i]);
    if (!ok) {
      std::printf("empty: the range is inconsistent with the prior\n");
      return 1;
    }
  }
  std::printf("after  x=[%.4f, %.4f] y=[%.4f, %.4f]\n", p[0].lb(), p[0].ub(), p[1].lb(), p[1].ub());
  return 0;
}
