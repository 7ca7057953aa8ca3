// SPDX-License-Identifier: Apache-2.0
// Prints what boundloc's own MCAP reader sees in a file, as the expectation for the
// @mcap/core check: {"channels": {topic: messages}, "metadata": [names]}. Exit 2 if unreadable.
#include <cstdio>
#include <map>

#include <nlohmann/json.hpp>

#include "mcap.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: mcap_summary FILE.mcap\n");
    return 2;
  }
  boundloc::mcap::Reader r;
  if (!r.open(argv[1])) {
    std::fprintf(stderr, "mcap_summary: %s\n", r.error().c_str());
    return 2;
  }
  nlohmann::json j;
  j["channels"] = nlohmann::json::object();
  for (const auto& [id, ch] : r.channels()) j["channels"][ch.topic] = 0;
  for (const auto& m : r.messages())
    j["channels"][r.channels().at(m.channel_id).topic] =
        j["channels"][r.channels().at(m.channel_id).topic].get<int>() + 1;
  j["metadata"] = nlohmann::json::array();
  for (const auto& md : r.metadata()) j["metadata"].push_back(md.name);
  std::printf("%s\n", j.dump().c_str());
  return 0;
}
