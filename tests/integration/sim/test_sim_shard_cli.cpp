// SPDX-License-Identifier: Apache-2.0
// boundloc-sim --shard K/N and merge on the command line: the merged report equals the
// unsharded one apart from its header line (command and wall time); a missing shard, a
// partial of another seed and a damaged partial give exit 2 and a message naming them.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

/// Exit status of cmd; its stderr in err.
int run(const std::string& cmd, const fs::path& dir, std::string* err = nullptr) {
  const fs::path e = dir / "stderr.txt";
  const int st = std::system((cmd + " > /dev/null 2> " + e.string()).c_str());
  if (err) *err = read_text(e);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/// The report without its header line (the one with the command and the wall time).
std::string body(const std::string& md) {
  std::string out;
  std::istringstream in(md);
  for (std::string line; std::getline(in, line);)
    if (line.find("wall time") == std::string::npos) out += line + "\n";
  return out;
}

TEST(SimShardCli, ShardsMergeIntoTheUnshardedReportAndBadPartialsExitTwo) {
  const std::string exe = BOUNDLOC_SIM_EXE;
  const fs::path d = fs::temp_directory_path() / ("boundloc_shard_cli_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  const std::string opts = " --positions 3 --epochs 8 --no-progress --no-wallclock";
  // GIVEN the unsharded tracking campaign and its 3 shards
  ASSERT_EQ(run(exe + " tracking --threads 2" + opts + " --out " + (d / "u").string(), d), 0);
  for (int k = 1; k <= 3; ++k)
    ASSERT_EQ(
        run(exe + " tracking --threads 1 --shard " + std::to_string(k) + "/3" + opts + " --out " + (d / "s").string(),
            d),
        0);
  const std::string p = (d / "s" / "tracking.part-").string();
  // WHEN merged; THEN the same report
  ASSERT_EQ(
      run(exe + " merge --out " + (d / "m").string() + " " + p + "1-of-3.txt " + p + "2-of-3.txt " + p + "3-of-3.txt",
          d),
      0);
  EXPECT_EQ(body(read_text(d / "m" / "tracking.md")), body(read_text(d / "u" / "tracking.md")));
  // AND the same figure of the visibility classes (landmarks in view read back from the partials)
  EXPECT_NE(read_text(d / "u" / "tracking.md").find("by visibility class"), std::string::npos);
  EXPECT_EQ(read_text(d / "m" / "fig9_visibility.svg"), read_text(d / "u" / "fig9_visibility.svg"));
  EXPECT_FALSE(read_text(d / "u" / "fig9_visibility.svg").empty());
  // AND a missing shard, another seed, a damaged file and a bad --shard give exit 2, named
  std::string err;
  EXPECT_EQ(run(exe + " merge --out " + (d / "m2").string() + " " + p + "1-of-3.txt " + p + "3-of-3.txt", d, &err), 2);
  EXPECT_NE(err.find("missing shard 2 of 3"), std::string::npos) << err;
  ASSERT_EQ(run(exe + " tracking --seed 5 --threads 1 --shard 2/3" + opts + " --out " + (d / "seed").string(), d), 0);
  EXPECT_EQ(run(exe + " merge --out " + (d / "m3").string() + " " + p + "1-of-3.txt " +
                    (d / "seed" / "tracking.part-2-of-3.txt").string() + " " + p + "3-of-3.txt",
                d, &err),
            2);
  EXPECT_NE(err.find("another seed"), std::string::npos) << err;
  std::string text = read_text(p + "2-of-3.txt");
  text[text.size() / 2] = text[text.size() / 2] == '1' ? '2' : '1';
  std::ofstream(d / "damaged.txt", std::ios::binary) << text;
  EXPECT_EQ(run(exe + " merge --out " + (d / "m4").string() + " " + p + "1-of-3.txt " + (d / "damaged.txt").string() +
                    " " + p + "3-of-3.txt",
                d, &err),
            2);
  EXPECT_NE(err.find("field '"), std::string::npos) << err;
  EXPECT_EQ(run(exe + " tracking --shard 4/3 --out " + (d / "x").string(), d, &err), 2);
  EXPECT_NE(err.find("--shard"), std::string::npos) << err;
  EXPECT_EQ(run(exe + " merge --out " + (d / "m5").string() + " " + (d / "nothing").string(), d, &err), 2);
  EXPECT_NE(err.find("cannot open"), std::string::npos) << err;
}

}  // namespace
