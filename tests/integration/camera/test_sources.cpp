// SPDX-License-Identifier: Apache-2.0
// Frame sources: folders of timestamped images, video files, V4L2 devices; errors instead of crashes.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "boundloc/platform/camera/frame_source.hpp"

namespace pc = boundloc::platform::camera;

namespace {

std::string make_dir(const char* tag) {
  std::string t = std::string("/tmp/boundloc_src_") + tag + "_XXXXXX";
  return ::mkdtemp(t.data());
}

cv::Mat pattern(int v) {
  cv::Mat m(48, 64, CV_8UC1, cv::Scalar(v));
  cv::rectangle(m, cv::Rect(8, 8, 16, 16), cv::Scalar(255 - v), cv::FILLED);
  return m;
}

bool has_text(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

void write_pgm(const std::string& path, const cv::Mat& m) {
  std::ofstream f(path, std::ios::binary);
  f << "P5\n# comment\n" << m.cols << " " << m.rows << "\n255\n";
  for (int y = 0; y < m.rows; ++y) f.write(reinterpret_cast<const char*>(m.ptr(y)), m.cols);
}

}  // namespace

TEST(FrameSources, FolderInTimeOrderWithBadFrames) {
  const std::string d = make_dir("folder");
  ASSERT_TRUE(cv::imwrite(d + "/frame_0000300.png", pattern(30)));
  ASSERT_TRUE(cv::imwrite(d + "/100.png", pattern(10)));
  ASSERT_TRUE(cv::imwrite(d + "/cam_200.jpg", pattern(20)));
  write_pgm(d + "/250.pgm", pattern(25));
  std::ofstream(d + "/150.png") << "this is not a png";                        // corrupt
  std::ofstream(d + "/275.pgm", std::ios::binary) << "P5\n64 48\n255\nshort";  // truncated
  std::ofstream(d + "/notes.txt") << "ignored";
  ASSERT_TRUE(cv::imwrite(d + "/no_stamp.png", pattern(0)));  // skipped: no timestamp
  std::string err;
  auto src = pc::open_frame_source("folder:" + d, err);
  ASSERT_TRUE(src) << err;
  EXPECT_TRUE(has_text(src->describe(), "6 frames")) << src->describe();
  pc::Frame f;
  const std::uint64_t times[] = {100, 150, 200, 250, 275, 300};
  const pc::FrameStatus want[] = {pc::FrameStatus::Ok, pc::FrameStatus::BadFrame, pc::FrameStatus::Ok,
                                  pc::FrameStatus::Ok, pc::FrameStatus::BadFrame, pc::FrameStatus::Ok};
  for (int i = 0; i < 6; ++i) {
    const pc::FrameStatus st = src->read(f, err);
    EXPECT_EQ(st, want[i]) << i << ": " << err;
    if (st == pc::FrameStatus::Ok) {
      EXPECT_EQ(f.t_sample_us, times[i]);
      EXPECT_EQ(f.image.cols, 64);
    } else {
      EXPECT_TRUE(has_text(err, "corrupt") || has_text(err, "truncated")) << err;
    }
  }
  EXPECT_EQ(src->read(f, err), pc::FrameStatus::EndOfStream);
  EXPECT_EQ(src->read(f, err), pc::FrameStatus::EndOfStream);
  // A file removed after opening: a bad frame, then the stream goes on.
  auto src2 = pc::open_frame_source(d, err);  // plain path: a directory
  ASSERT_TRUE(src2) << err;
  ::unlink((d + "/100.png").c_str());
  EXPECT_EQ(src2->read(f, err), pc::FrameStatus::BadFrame);
  EXPECT_TRUE(has_text(err, "no such file")) << err;
  EXPECT_EQ(src2->read(f, err), pc::FrameStatus::BadFrame);  // 150.png, corrupt
  EXPECT_EQ(src2->read(f, err), pc::FrameStatus::Ok);
  EXPECT_EQ(f.t_sample_us, 200u);
}

TEST(FrameSources, FolderErrors) {
  std::string err;
  EXPECT_FALSE(pc::open_frame_source("folder:/nonexistent/boundloc", err));
  EXPECT_TRUE(has_text(err, "no such directory")) << err;
  const std::string d = make_dir("empty");
  EXPECT_FALSE(pc::open_frame_source("folder:" + d, err));
  EXPECT_TRUE(has_text(err, "no images")) << err;
  ASSERT_TRUE(cv::imwrite(d + "/a_10.png", pattern(1)));
  ASSERT_TRUE(cv::imwrite(d + "/b_10.png", pattern(2)));
  EXPECT_FALSE(pc::open_frame_source("folder:" + d, err));
  EXPECT_TRUE(has_text(err, "two images with timestamp 10")) << err;
  EXPECT_FALSE(pc::open_frame_source("folder:", err));
  EXPECT_FALSE(pc::open_frame_source("folder:/etc/hostname", err));
  EXPECT_TRUE(has_text(err, "not a directory")) << err;
}

TEST(FrameSources, PnmReader) {
  const std::string d = make_dir("pnm");
  std::string err;
  write_pgm(d + "/1.pgm", pattern(40));
  const cv::Mat m = pc::read_pnm(d + "/1.pgm", err);
  ASSERT_FALSE(m.empty()) << err;
  EXPECT_EQ(cv::norm(m, pattern(40), cv::NORM_INF), 0.0);
  std::ofstream(d + "/2.pgm") << "P2\n2 2\n255\n1 2 3 4\n";  // ASCII PGM: not supported
  EXPECT_TRUE(pc::read_pnm(d + "/2.pgm", err).empty());
  std::ofstream(d + "/3.pgm") << "P5\n99999999 2\n255\n";
  EXPECT_TRUE(pc::read_pnm(d + "/3.pgm", err).empty());
  std::ofstream(d + "/4.pgm") << "P5\n2 2\n65535\n";
  EXPECT_TRUE(pc::read_pnm(d + "/4.pgm", err).empty());
  EXPECT_TRUE(has_text(err, "maxval")) << err;
  EXPECT_TRUE(pc::read_pnm(d + "/none.pgm", err).empty());
  EXPECT_TRUE(has_text(err, "no such file")) << err;
}

TEST(FrameSources, VideoFile) {
  const std::string d = make_dir("video");
  const std::string path = d + "/clip.avi";
  {
    cv::VideoWriter w(path, cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25.0, cv::Size(64, 48),
                      true);
    ASSERT_TRUE(w.isOpened());
    for (int i = 0; i < 10; ++i) {
      cv::Mat bgr;
      cv::cvtColor(pattern(20 * i), bgr, cv::COLOR_GRAY2BGR);
      w.write(bgr);
    }
  }
  std::string err;
  auto src = pc::open_frame_source("video:" + path, err);
  ASSERT_TRUE(src) << err;
  pc::Frame f;
  int n = 0;
  std::uint64_t last = 0;
  pc::FrameStatus st;
  while ((st = src->read(f, err)) == pc::FrameStatus::Ok && n < 100) {
    EXPECT_EQ(f.image.cols, 64);
    if (n > 0) {
      EXPECT_GT(f.t_sample_us, last);
    }
    last = f.t_sample_us;
    ++n;
  }
  EXPECT_EQ(n, 10);
  EXPECT_EQ(st, pc::FrameStatus::EndOfStream) << err;
  EXPECT_FALSE(pc::open_frame_source("video:" + d + "/missing.avi", err));
  EXPECT_TRUE(has_text(err, "no such file")) << err;
  std::ofstream(d + "/corrupt.avi", std::ios::binary) << std::string(5000, '\x5a');
  EXPECT_FALSE(pc::open_frame_source(d + "/corrupt.avi", err));
  EXPECT_TRUE(has_text(err, "cannot open the video file")) << err;
}

TEST(FrameSources, V4l2DeviceMissingOrNotACamera) {
  std::string err;
  EXPECT_FALSE(pc::open_frame_source("v4l2:/dev/video_boundloc_none", err));
  EXPECT_TRUE(has_text(err, "no such device")) << err;
  EXPECT_FALSE(pc::open_frame_source("/dev/video_boundloc_none", err));
  EXPECT_FALSE(pc::open_frame_source("v4l2:/dev/null", err));
  EXPECT_TRUE(has_text(err, "cannot open the V4L2 device")) << err;
  EXPECT_FALSE(pc::open_frame_source("v4l2:", err));
  EXPECT_TRUE(has_text(err, "empty path")) << err;
}
