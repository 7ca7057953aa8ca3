// SPDX-License-Identifier: Apache-2.0
// Damaged problem files through the real boundloc-solve (issue 12, point 11): every run
// exits 0 or 2, never by a signal, and the result it writes is valid JSON.
#include <gtest/gtest.h>

#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// One mutation of the kinds of the report: flips, cuts, inserts, truncation, deep
/// nesting, numbers out of range, invalid UTF-8.
std::string mutate(std::string s, std::mt19937_64& g) {
  auto pos = [&] { return s.empty() ? std::size_t{0} : static_cast<std::size_t>(g() % s.size()); };
  const int kind = static_cast<int>(g() % 8);
  switch (kind) {
    case 0:  // byte flips
      for (int k = 0, n = 1 + static_cast<int>(g() % 4); k < n && !s.empty(); ++k) s[pos()] = static_cast<char>(g());
      break;
    case 1: {  // cut
      const std::size_t a = pos();
      s.erase(a, 1 + g() % 40);
      break;
    }
    case 2: {  // insert random bytes or a piece of the file itself
      const std::size_t a = pos(), b = pos();
      std::string ins = g() % 2 ? s.substr(b, g() % 60) : std::string(1 + g() % 8, static_cast<char>(g()));
      s.insert(a, ins);
      break;
    }
    case 3:  // truncation
      s.resize(pos());
      break;
    case 4: {  // deep nesting in place of a value
      const std::size_t a = s.find(": ", pos());
      const std::size_t depth = g() % 2 ? 100000 : 70;
      if (a != std::string::npos) s.insert(a + 2, std::string(depth, "[{"[g() % 2]));
      break;
    }
    case 5: {  // a number out of range or with too many digits
      static const char* kNums[] = {"1e999",           "-1e999",          "1e-999", "123456789012345678901234567890",
                                    "1e309",           "0.1e99999999999", "-0",     "4.9e-324",
                                    "9007199254740993"};
      const std::size_t a = s.find_first_of("0123456789", pos());
      if (a != std::string::npos) s.replace(a, 1, kNums[g() % (sizeof kNums / sizeof kNums[0])]);
      break;
    }
    case 6: {  // invalid UTF-8 inside a string (the format name, a key)
      const std::size_t a = s.find('"', pos());
      static const char* kBad[] = {"\xff", "\xc3", "\xed\xa0\x80", "\xf8\x88\x80\x80\x80", "\xc0\xaf"};
      if (a != std::string::npos) s.insert(a + 1, kBad[g() % 5]);
      break;
    }
    default: {  // a NUL or control byte
      s.insert(pos(), 1, static_cast<char>(g() % 32));
      break;
    }
  }
  return s;
}

}  // namespace

TEST(SolveToolRobustness, MutatedProblemFilesExitZeroOrTwoNeverASignal) {
  const fs::path data = fs::path(BOUNDLOC_TEST_DATA_DIR) / "problems";
  std::vector<std::string> bases;
  for (const char* n : {"one_robot.json", "two_robots.json", "minimal_defaults.json", "three_robots_one_blind.json"}) {
    // A box budget keeps a mutant that stays valid quick to solve.
    auto doc = nlohmann::json::parse(slurp(data / n));
    doc["solver"]["max_boxes"] = 300;
    bases.push_back(doc.dump(1));
  }
  const std::uint64_t seed = std::random_device{}();
  // BOUNDLOC_MUTANTS=1500 runs the report's count.
#if defined(__SANITIZE_ADDRESS__)
  int n_files = 100;
#else
  int n_files = 300;
#endif
  if (const char* e = std::getenv("BOUNDLOC_MUTANTS")) n_files = std::atoi(e);
  std::printf("seed %" PRIu64 ", %d mutated files\n", seed, n_files);
  std::mt19937_64 g(seed);
  const fs::path dir = fs::temp_directory_path() / ("boundloc_mutants_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  int n_zero = 0, n_two = 0, n_other = 0;
  for (int i = 0; i < n_files; ++i) {
    std::string text = bases[static_cast<std::size_t>(i) % bases.size()];
    for (int k = 0, n = 1 + static_cast<int>(g() % 3); k < n; ++k) text = mutate(text, g);
    const fs::path in = dir / ("m" + std::to_string(i) + ".json"),
                   out = dir / ("m" + std::to_string(i) + ".result.json");
    std::ofstream(in, std::ios::binary) << text;
    const std::string cmd =
        std::string(BOUNDLOC_SOLVE_EXE) + " " + in.string() + " -o " + out.string() + " --quiet 2>/dev/null";
    const int rc = std::system(cmd.c_str());
    const bool exited = WIFEXITED(rc) && (WEXITSTATUS(rc) == 0 || WEXITSTATUS(rc) == 2);
    if (exited && WEXITSTATUS(rc) == 0) ++n_zero;
    else if (exited) ++n_two;
    else ++n_other;
    EXPECT_TRUE(exited) << "mutant " << i << " (seed " << seed << "): status " << rc << ", kept as " << in;
    if (!exited) continue;  // keep the file for the report
    if (fs::exists(out)) {
      const std::string res = slurp(out);
      EXPECT_TRUE(nlohmann::json::accept(res)) << "mutant " << i << ": result is not valid JSON: " << out;
      fs::remove(out);
    } else {
      EXPECT_TRUE(false) << "mutant " << i << ": no result written";
    }
    fs::remove(in);
  }
  std::printf("exit 0: %d, exit 2: %d, other (signal or exit 134 = abort): %d\n", n_zero, n_two, n_other);
  if (n_other == 0) fs::remove_all(dir);
}
