// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// Helpers of the boundloc-node process harnesses (node/test_node.cpp, team/test_team_nodes.cpp):
/// files, the environment, and the BOUNDLOC_NODE_FRAMES / BOUNDLOC_NODE_SLOWDOWN settings.
#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>

namespace node_harness {

inline std::string slurp(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}
inline std::string env_or(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? std::string(v) : fallback;
}
inline bool pgm_frames() { return env_or("BOUNDLOC_NODE_FRAMES", "jpg") == "pgm"; }
inline double slowdown() { return std::max(1.0, std::strtod(env_or("BOUNDLOC_NODE_SLOWDOWN", "1").c_str(), nullptr)); }

}  // namespace node_harness
