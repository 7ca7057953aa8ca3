// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// `boundloc-sim export`: a campaign's configurations as problem files
/// (formats/problem-v1.md) with `truth`, so outside tools run on the same inputs.
#include <string>

#include "boundloc/sim/campaign.hpp"

#if BOUNDLOC_SIM_HAVE_COMMON
#include "boundloc/sim/problem_json.hpp"  // problem_to_json(), the problem writer export uses
#endif

namespace boundloc::sim {

/// Writes one problem file per configuration of campaign `what` (single, coop, reduced,
/// trajectory) into dir (created), named <what>-NNNNN.json. False with a message on error.
[[nodiscard]] bool export_campaign(const std::string& what, const CampaignOptions& opt, const std::string& dir,
                                   std::size_t& n_written, std::string& error);

/// The problems (and truths) of campaign `what`, in configuration order.
[[nodiscard]] bool campaign_problems(const std::string& what, const CampaignOptions& opt,
                                     std::vector<Problem>& problems, std::vector<std::vector<Pose>>& truths,
                                     std::string& error);

}  // namespace boundloc::sim
