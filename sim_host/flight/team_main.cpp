// SPDX-License-Identifier: Apache-2.0
// boundloc-team-replay: the main job on a team flight recording: one boundloc-node PROCESS
// per UAV (team_nodes.hpp: its own ptys, camera frames and clock), cooperative messages over
// a radio link model, and per robot: the truth inside every epoch whose labelled faults stay
// within q, availability, widths, faults named against the labels, protection levels,
// teammates' clock offsets, and the cooperation gain (each robot without teammates: a
// second run of the node processes with no teammate and no radio, matched by frame time).
// --in-process runs the whole team in-process instead (team.hpp; deterministic with
// --no-deadline).
//   boundloc-team-replay REC.mcap [--svg OUT.svg] [--epochs FILE] [--node EXE] [--slowdown S]
//                        [--in-process [--no-deadline]] [--no-alone]
//                        [--latency-ms L] [--jitter-ms J] [--loss P] [--link-seed S]
// Exit: 0 the truth inside every epoch the labels put within q; 3 not; 2 bad input; 1 failure.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "boundloc/cli/cli.hpp"
#include "team.hpp"
#include "team_nodes.hpp"

namespace {
double pct(std::vector<double> v, double p) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t i =
      std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(p / 100.0 * static_cast<double>(v.size())) - 1));
  return v[i];
}
double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? std::nan("") : s / static_cast<double>(v.size());
}
}  // namespace

int main(int argc, char** argv) {
  namespace cli = boundloc::cli;
  namespace fl = boundloc::flight;
  fl::TeamOptions o;
  std::string path;
  CLI::App app{
      "The main job on a team flight recording: one boundloc-node process per UAV, cooperative messages over a "
      "radio link model, and the per-robot report.",
      "boundloc-team-replay"};
  app.add_option("REC.mcap", path, "the team flight recording (e.g. tests/data/flight/flight.mcap)")
      ->type_name("FILE")
      ->required();
  app.add_option("--svg", o.svg_path, "write the figure here")->type_name("OUT.svg");
  app.add_option("--epochs", o.epochs_path, "write one JSON line per robot and epoch here")->type_name("FILE");
  bool no_deadline = false, in_process = false, no_alone = false, keep = false;
  fl::TeamNodesOptions np;
#ifdef BOUNDLOC_NODE_EXE
  np.node_exe = BOUNDLOC_NODE_EXE;
#endif
  app.add_option("--node", np.node_exe, "the boundloc-node executable run per UAV")->type_name("EXE");
  cli::checked(app, "--slowdown", np.slowdown, "play the recording this many times slower (loaded machines)", "S",
               cli::real(1.0, 1000.0));
  app.add_flag("--keep", keep, "keep the nodes' folders (configuration, frames, logs) in the temp folder");
  app.add_flag("--in-process", in_process, "run the team's nodes in this process (team.hpp) instead");
  app.add_flag("--no-deadline", no_deadline, "with --in-process: solve without the per-frame deadline (deterministic)");
  app.add_flag("--no-alone", no_alone, "skip the cooperation baseline (each robot without teammates)");
  cli::checked(app, "--latency-ms", o.latency_ms, "radio link latency, ms", "L", cli::real(0.0));
  cli::checked(app, "--jitter-ms", o.jitter_ms, "radio link jitter (uniform, added), ms", "J", cli::real(0.0));
  cli::checked(app, "--loss", o.loss, "radio link loss probability per message", "P", cli::real(0.0, 1.0));
  cli::checked(app, "--link-seed", o.link_seed, "seed of the link model", "S", cli::integer<std::uint32_t>(0));
  app.footer(
      "Exit status: 0 the truth inside every epoch whose labelled faults stay within q; 3 not; 2 bad input; 1 "
      "failure.");
  if (const auto rc = cli::parse(app, argc, argv)) return *rc;
  o.use_deadline = !no_deadline;
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  fl::TeamSummary s;
  std::string err;
  if (in_process) {
    o.alone = !no_alone;
    if (!fl::replay_team(path, o, s, err)) {
      std::fprintf(stderr, "boundloc-team-replay: %s\n", err.c_str());
      return 2;
    }
    std::printf("the team in this process (one node::Node per UAV)\n");
  } else {
    if (np.node_exe.empty()) {
      std::fprintf(stderr, "boundloc-team-replay: --node: no boundloc-node executable given\n");
      return 2;
    }
    np.radio = {o.latency_ms, o.jitter_ms, o.loss, o.link_seed};
    np.keep = keep;
    np.progress = [](const std::string& l) { std::printf("  %s\n", l.c_str()); };
    fl::TeamNodesRun run;
    std::printf("the team as node processes (%s), played at 1/%.3g of real time\n", np.node_exe.c_str(), np.slowdown);
    if (!fl::run_team_nodes(path, np, run, err)) {
      std::fprintf(stderr, "boundloc-team-replay: %s\n", err.c_str());
      return 2;
    }
    for (const auto& u : run.nodes)
      if (u.status != 0) {
        std::fprintf(stderr, "boundloc-team-replay: robot %d's node exited with %d: %s\n", u.id, u.status,
                     u.err.c_str());
        return 1;
      }
    if (!fl::team_nodes_summary(run, np, s, err)) {
      std::fprintf(stderr, "boundloc-team-replay: %s\n", err.c_str());
      return 1;
    }
    std::printf("%zu node processes: %.1f s of flight in %.1f s wall\n", run.nodes.size(), run.played_s, run.wall_s);
    if (!o.epochs_path.empty()) {
      std::ofstream f(o.epochs_path);
      for (const auto& u : run.nodes) f << u.log;
      if (!f) {
        std::fprintf(stderr, "boundloc-team-replay: cannot write %s\n", o.epochs_path.c_str());
        return 1;
      }
    }
    if (!no_alone) {  // the baseline: every robot's node without teammates, as processes again
      std::printf("cooperation baseline: each robot's node process again, without teammates\n");
      fl::TeamNodesOptions a = np;
      a.alone = true;
      fl::TeamNodesRun arun;
      fl::TeamSummary as;
      if (!fl::run_team_nodes(path, a, arun, err) || !fl::team_nodes_summary(arun, a, as, err)) {
        std::fprintf(stderr, "boundloc-team-replay: baseline: %s\n", err.c_str());
        return 1;
      }
      for (std::size_t i = 0; i < s.robots.size() && i < as.robots.size(); ++i)
        for (auto& e : s.robots[i].epochs)
          for (const auto& b : as.robots[i].epochs)
            if (b.t_us == e.t_us) {
              e.alone_empty = b.empty;
              for (int k = 0; k < 2; ++k) e.alone_h[k][0] = b.h[k][0], e.alone_h[k][1] = b.h[k][1];
            }
    }
  }
  for (const std::string& w : s.warnings) std::printf("warning: %s\n", w.c_str());
  for (const auto& l : s.device_lines) std::printf("%s\n", l.c_str());
  std::printf("faults labelled in the recording: %zu\n", s.faults.size());
  for (const auto& f : s.faults)
    std::printf("  %-15s robot %d %-11s %d  %5.2f-%5.2f s  %.3g %s\n", f.kind.c_str(), f.robot, f.measurement.c_str(),
                f.other, f.start_s, f.end_s, f.magnitude, f.unit.c_str());
  std::printf(
      "radio link (latency %.0f ms + jitter %.0f ms, loss %.2f): %zu sent, %zu lost in labelled windows, %zu lost at "
      "random, %zu delivered through the receivers' radio ptys (%zu not whole), %zu decoded\n",
      o.latency_ms, o.jitter_ms, o.loss, s.link_sent, s.link_lost_window, s.link_lost_random, s.link_delivered,
      s.link_pty_errors, s.link_decoded);
  bool ok = true;
  for (const auto& r : s.robots) {
    std::size_t n = r.epochs.size(), avail = 0, within = 0, within_checked = 0, within_out = 0, over = 0, over_out = 0,
                flags = 0, named = 0, named_lab = 0, named_over = 0, alone_avail = 0;
    std::vector<double> wx, wy, hpl, awx, awy, cwx, cwy;
    std::string over_list;
    for (const auto& e : r.epochs) {
      if (!e.empty) {
        ++avail;
        wx.push_back(e.h[0][1] - e.h[0][0]);
        wy.push_back(e.h[1][1] - e.h[1][0]);
        hpl.push_back(e.hpl);
      }
      if (e.flag) ++flags;
      named += e.named, named_lab += e.named_labelled;
      if (e.over_q) named_over += e.named - e.named_labelled;
      if (!e.alone_empty) ++alone_avail;
      if (!e.empty && !e.alone_empty) {  // the gain: epochs where both have a domain
        cwx.push_back(e.h[0][1] - e.h[0][0]);
        cwy.push_back(e.h[1][1] - e.h[1][0]);
        awx.push_back(e.alone_h[0][1] - e.alone_h[0][0]);
        awy.push_back(e.alone_h[1][1] - e.alone_h[1][0]);
      }
      const double ts = static_cast<double>(e.t_us - fl::kFlightStartUs) * 1e-6;
      if (!e.over_q) {
        ++within;
        if (e.have_truth) {
          ++within_checked;
          if (!e.inside) {
            ++within_out;
            std::printf("  ROBOT %d TRUTH OUTSIDE at %.2f s (labelled bounds %zu <= q %u)%s\n", r.id, ts, e.labelled,
                        r.q, e.empty ? ", empty domain" : "");
          }
        }
      } else {
        ++over;
        if (e.have_truth && !e.inside) ++over_out;
        char b[48];
        std::snprintf(b, sizeof b, "%s%.1f(%zu)", over_list.empty() ? "" : " ", ts, e.labelled);  // (n): labelled
        over_list += b;
      }
    }
    ok &= within_out == 0;
    std::printf(
        "robot %d (q = %u): %zu epochs, truth inside in %zu of %zu checked epochs with at most q labelled "
        "bounds violated%s\n",
        r.id, r.q, n, within_checked - within_out, within_checked, within_out == 0 ? "" : "  <-- FAILED");
    std::printf("  epochs with more than q by the labels (or tracked on from one): %zu (truth outside in %zu)%s%s\n",
                over, over_out, over_list.empty() ? "" : ", at s (labelled bounds): ", over_list.c_str());
    std::printf(
        "  availability: %zu of %zu epochs with a domain (%.1f %%), integrity flag down (HPL <= %.2f m, VPL "
        "<= %.2f m) in %zu\n",
        avail, n, n ? 100.0 * static_cast<double>(avail) / static_cast<double>(n) : 0.0, r.hal_m, r.val_m, n - flags);
    std::printf("  hull width x mean %.3f m p95 %.3f m, y mean %.3f m p95 %.3f m; HPL mean %.3f m p95 %.3f m\n",
                mean(wx), pct(wx, 95), mean(wy), pct(wy, 95), mean(hpl), pct(hpl, 95));
    std::printf(
        "  outliers named by the solver (Result::outliers): %zu, covered by a label %zu, not covered %zu (%zu of "
        "them in epochs beyond q)\n",
        named, named_lab, named - named_lab, named_over);
    std::printf("  %s\n", r.assembler_line.c_str());
    if (!awx.empty())
      std::printf(
          "  cooperation gain (%zu epochs both with a domain; alone: %zu of %zu available): width x %.3f m "
          "with teammates vs %.3f m alone (p95 %.3f vs %.3f), y %.3f vs %.3f m (p95 %.3f vs %.3f)\n",
          cwx.size(), alone_avail, n, mean(cwx), mean(awx), pct(cwx, 95), pct(awx, 95), mean(cwy), mean(awy),
          pct(cwy, 95), pct(awy, 95));
  }
  if (!o.svg_path.empty()) {
    std::ofstream f(o.svg_path);
    f << fl::team_figure_svg(s);
    if (!f) {
      std::fprintf(stderr, "boundloc-team-replay: cannot write %s\n", o.svg_path.c_str());
      return 1;
    }
    std::printf("figure: %s\n", o.svg_path.c_str());
  }
  std::printf("%s\n", ok ? "truth inside every epoch whose labelled faults stay within q: yes"
                         : "TRUTH OUTSIDE IN AN EPOCH WHOSE LABELLED FAULTS STAY WITHIN q");
  return ok ? 0 : 3;
}
