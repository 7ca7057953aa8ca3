// SPDX-License-Identifier: Apache-2.0
#include "boundloc/sim/export.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "boundloc/sim/tracking.hpp"

namespace boundloc::sim {

bool campaign_problems(const std::string& what, const CampaignOptions& opt, std::vector<Problem>& problems,
                       std::vector<std::vector<Pose>>& tr, std::string& error) {
  problems.clear();
  tr.clear();
  if (what == "trajectory") {
    std::vector<TrajectoryEpoch> ep;
    trajectory_problems(opt, problems, ep);
    for (const auto& e : ep) tr.push_back({e.truth[0], e.truth[1]});
    return true;
  }
  CampaignKind kind;
  if (what == "single") kind = CampaignKind::Single;
  else if (what == "coop" || what == "estimates" || what == "timing") kind = CampaignKind::Coop;
  else if (what == "reduced") kind = CampaignKind::Reduced;
  else {
    error = "unknown campaign '" + what + "' (single, coop, reduced, trajectory)";
    return false;
  }
  for (const Config& c : make_configs(kind, opt)) {
    Problem p;
    std::string why;
    if (!make_problem(c.scenario, c.seed, p, &why)) {
      error = "configuration " + std::to_string(problems.size()) + ": " + why;
      return false;
    }
    problems.push_back(p);
    tr.push_back(truths(c.scenario));
  }
  return true;
}

bool export_campaign(const std::string& what, const CampaignOptions& opt, const std::string& dir,
                     std::size_t& n_written, std::string& error) {
  n_written = 0;
#if BOUNDLOC_SIM_HAVE_COMMON
  if (what == "trajectory-sequence" || what == "trajectory-dropouts-sequence") {
    std::vector<Problem> problems;
    std::vector<TrajectoryEpoch> ep;
    std::vector<std::array<bool, 2>> lost;
    trajectory_sequence(opt, what == "trajectory-dropouts-sequence", problems, ep, lost);
    std::vector<double> t_s;
    std::vector<std::vector<Pose>> tr;
    for (const auto& e : ep) {
      t_s.push_back(e.t_s);
      tr.push_back({e.truth[0], e.truth[1]});
    }
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    const std::string path = (std::filesystem::path(dir) / (what + ".json")).string();
    std::ofstream f(path);
    f << sequence_to_json(trajectory_motion(opt), t_s, problems, tr).dump(1) << "\n";
    if (!f) {
      error = "cannot write " + path;
      return false;
    }
    n_written = 1;
    return true;
  }
#endif
  std::vector<Problem> problems;
  std::vector<std::vector<Pose>> tr;
  if (!campaign_problems(what, opt, problems, tr, error)) return false;
#if BOUNDLOC_SIM_HAVE_COMMON
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    error = "cannot create " + dir + ": " + ec.message();
    return false;
  }
  for (std::size_t i = 0; i < problems.size(); ++i) {
    char name[64];
    std::snprintf(name, sizeof name, "%s-%05zu.json", what.c_str(), i);
    const std::string path = (std::filesystem::path(dir) / name).string();
    std::ofstream f(path);
    // 17 significant digits: the intervals are read back exactly
    f << problem_to_json(problems[i], tr[i]).dump(1) << "\n";
    if (!f) {
      error = "cannot write " + path;
      return false;
    }
    ++n_written;
  }
  return true;
#else
  (void)dir;
  error = "this build has no JSON support (target boundloc_sim_common, nlohmann-json, missing)";
  return false;
#endif
}

}  // namespace boundloc::sim
