// SPDX-License-Identifier: Apache-2.0
// boundloc-corner-accuracy on the AprilTag library's real photographs, its
// reference-file reader, and its exit statuses.
#include "boundloc/sim/corner_accuracy.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace bs = boundloc::sim;
namespace fs = std::filesystem;

namespace {

const std::string kPhotos = std::string(BOUNDLOC_SHARED_DIR) + "/data/apriltag-test-images";

struct ToolRun {
  int status;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

ToolRun run(const std::string& args) {
  const std::string tag = std::to_string(::getpid());
  const fs::path o = fs::temp_directory_path() / ("boundloc_ca_out_" + tag),
                 e = fs::temp_directory_path() / ("boundloc_ca_err_" + tag);
  const std::string cmd =
      std::string(BOUNDLOC_CORNER_ACCURACY_EXE) + " " + args + " > " + o.string() + " 2> " + e.string();
  const int rc = std::system(cmd.c_str());
  ToolRun r{WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, slurp(o), slurp(e)};
  fs::remove(o);
  fs::remove(e);
  return r;
}

std::string photos() {
  return kPhotos + "/33369213973_9d9bb4cc96_c.jpg " + kPhotos + "/34085369442_304b6bafd9_c.jpg " + kPhotos +
         "/34139872896_defdb2f8d9_c.jpg";
}

}  // namespace

TEST(CornerAccuracy, ParsesReferenceLines) {
  std::vector<bs::ReferenceTag> ref;
  std::string err;
  ASSERT_TRUE(
      bs::parse_reference_tags("# comment\n\n0, (277.9247 327.4884), (250.3570 329.7265), (251.6721 357.3356), "
                               "(279.4720 354.6839)\r\n12,(1 2),(3 4),(5 6),(7 8)\n",
                               ref, err))
      << err;
  ASSERT_EQ(ref.size(), 2u);
  EXPECT_EQ(ref[0].id, 0u);
  EXPECT_EQ(ref[0].line, 3u);
  EXPECT_DOUBLE_EQ(ref[0].p[2][1], 357.3356);
  EXPECT_EQ(ref[1].id, 12u);
  EXPECT_DOUBLE_EQ(ref[1].p[3][0], 7.0);
  for (const char* bad : {"0, (1 2), (3 4), (5 6)", "x, (1 2), (3 4), (5 6), (7 8)", "0, (1 2), (3 4), (5 6), (7 8) 9",
                          "-1, (1 2), (3 4), (5 6), (7 8)", "0, (nan 2), (3 4), (5 6), (7 8)"}) {
    EXPECT_FALSE(bs::parse_reference_tags(std::string("0, (1 2), (3 4), (5 6), (7 8)\n") + bad, ref, err)) << bad;
    EXPECT_NE(err.find("line 2"), std::string::npos) << err;
  }
}

// GIVEN the three Swarmathon photographs and their reference detections
// WHEN the tool runs with the settings the references were made with
// THEN every reference tag is found and the worst corner error is the 0.14 px of RealPhotos
TEST(CornerAccuracy, RealPhotosWithReferenceSettings) {
  const ToolRun r = run("--reference-settings --max-error 0.25 --require-all --quiet " + photos());
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("47/47 reference tags matched"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("worst corner coordinate error 0.139 px"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("suggested pixel_bound_px = 1.50"), std::string::npos) << r.out;
  std::printf("%s", r.out.c_str());
}

TEST(CornerAccuracy, ChecksAndExitStatuses) {
  // The flight defaults drop the small and hamming-2 tags of these photos.
  ToolRun r = run("--require-all --quiet " + photos());
  EXPECT_EQ(r.status, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("not detected"), std::string::npos) << r.err;
  r = run("--reference-settings --max-error 0.05 --quiet " + photos());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("exceeds --max-error"), std::string::npos) << r.err;
  r = run("--help");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("Usage: boundloc-corner-accuracy"), std::string::npos) << r.out;
  for (const char* bad :
       {"", "--bogus x.jpg", "--refine 2 x.jpg", "--safety 0.5 x.jpg", "--max-error", "--family nope x.jpg"}) {
    r = run(bad);
    EXPECT_EQ(r.status, 2) << bad;
    EXPECT_FALSE(r.err.empty()) << bad;
  }
  // Missing and malformed reference files name the file (and the line).
  const fs::path d = fs::temp_directory_path() / ("boundloc_ca_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  fs::copy_file(kPhotos + "/34139872896_defdb2f8d9_c.jpg", d / "a.jpg");
  r = run((d / "a.jpg").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("a.txt"), std::string::npos) << r.err;
  std::ofstream(d / "a.txt") << "0, (1 2), (3 4), (5 6), (7 8)\n0, (1 2), (3 4)\n";
  r = run((d / "a.jpg").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("a.txt: line 2"), std::string::npos) << r.err;
  std::ofstream(d / "b.txt") << "0, (1 2), (3 4), (5 6), (7 8)\n";
  std::ofstream(d / "b.jpg") << "not an image";
  r = run((d / "b.jpg").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("b.jpg: cannot read the image"), std::string::npos) << r.err;
  fs::remove_all(d);
}
