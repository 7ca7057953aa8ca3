// SPDX-License-Identifier: Apache-2.0
#include "boundloc/sim/frame_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <opencv2/imgproc.hpp>

extern "C" {
#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
}

namespace boundloc::sim {

namespace bc = boundloc::camera;

namespace {

Vec3 mul(const Mat3& R, const Vec3& a) {
  return {R[0][0] * a[0] + R[0][1] * a[1] + R[0][2] * a[2], R[1][0] * a[0] + R[1][1] * a[1] + R[1][2] * a[2],
          R[2][0] * a[0] + R[2][1] * a[1] + R[2][2] * a[2]};
}
Vec3 mul_t(const Mat3& R, const Vec3& a) {  // R^T a
  return {R[0][0] * a[0] + R[1][0] * a[1] + R[2][0] * a[2], R[0][1] * a[0] + R[1][1] * a[1] + R[2][1] * a[2],
          R[0][2] * a[0] + R[1][2] * a[1] + R[2][2] * a[2]};
}
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 add(const Vec3& a, const Vec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Vec3 scale(const Vec3& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
Vec3 cross3(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Vec3 normalized(const Vec3& a) { return scale(a, 1.0 / std::sqrt(dot(a, a))); }

// A world-fixed texture (so it moves with the camera like a room would): smooth grey blobs.
double background(const Vec3& d_w) {
  const double az = std::atan2(d_w[1], d_w[0]);
  const double el = std::asin(std::clamp(d_w[2], -1.0, 1.0));
  return 115.0 + 35.0 * std::sin(2.3 * az + 1.1) * std::cos(3.1 * el) + 15.0 * std::sin(7.7 * az) * std::sin(5.3 * el);
}

}  // namespace

CameraPose look_at(const Vec3& eye, const Vec3& target, const Vec3& up) {
  const Vec3 z = normalized(add(target, scale(eye, -1.0)));
  const Vec3 x = normalized(cross3(z, up));  // right = forward x up... camera y is down
  const Vec3 y = cross3(z, x);
  CameraPose p;
  for (std::size_t j = 0; j < 3; ++j) {
    p.R_cam_w[0][j] = x[j];
    p.R_cam_w[1][j] = y[j];
    p.R_cam_w[2][j] = z[j];
  }
  p.t_cam_w = scale(mul(p.R_cam_w, eye), -1.0);
  return p;
}

FrameRenderer::FrameRenderer(const bc::CameraModel& cam, bc::TagFamily family) : cam_(cam) {
  if (family != bc::TagFamily::Tag36h11) {
    error_ = "renderer: only tag36h11 bitmaps are implemented";
    return;
  }
  if (!(cam_.domain_half_width > 0.0)) {
    error_ = "renderer: camera model not checked (check_injective)";
    return;
  }
  apriltag_family_t* tf = tag36h11_create();
  cells_ = tf->total_width;
  black_cells_ = tf->width_at_border;
  ncodes_ = tf->ncodes;
  const int n = cells_;
  bitmaps_.assign(static_cast<std::size_t>(ncodes_) * static_cast<std::size_t>(n * n), 0);
  // The layout of the library's apriltag_to_image(): black everywhere, a one-cell
  // white ring outside the black border (when the border is not reversed), and the
  // code's bits, most significant first, at (bit_x, bit_y) inside the black border.
  const int white_w = tf->width_at_border + (tf->reversed_border ? 0 : 2);
  const int white_start = (tf->total_width - white_w) / 2;
  const int border_start = (tf->total_width - tf->width_at_border) / 2;
  for (std::uint32_t id = 0; id < ncodes_; ++id) {
    std::uint8_t* b = &bitmaps_[static_cast<std::size_t>(id) * static_cast<std::size_t>(n * n)];
    for (int i = 0; i < white_w - 1; ++i) {
      b[white_start * n + white_start + i] = 255;
      b[(white_start + i) * n + white_start + white_w - 1] = 255;
      b[(white_start + white_w - 1) * n + white_start + i + 1] = 255;
      b[(white_start + i + 1) * n + white_start] = 255;
    }
    const std::uint64_t code = tf->codes[id];
    for (std::uint32_t i = 0; i < tf->nbits; ++i)
      if (code & (static_cast<std::uint64_t>(1) << (tf->nbits - i - 1)))
        b[(static_cast<int>(tf->bit_y[i]) + border_start) * n + static_cast<int>(tf->bit_x[i]) + border_start] = 255;
  }
  tag36h11_destroy(tf);
  // Undistorted normalised coordinates at the pixel lattice (pixel edges at k - 0.5).
  const int W = static_cast<int>(cam_.width), H = static_cast<int>(cam_.height);
  lattice_x_.create(H + 1, W + 1, CV_64F);
  lattice_y_.create(H + 1, W + 1, CV_64F);
  for (int j = 0; j <= H; ++j)
    for (int i = 0; i <= W; ++i) {
      double x = 0, y = 0;
      if (!cam_.undistort_normalized(i - 0.5, j - 0.5, x, y)) {
        error_ = "renderer: lens model not invertible at the image edge";
        return;
      }
      lattice_x_.at<double>(j, i) = x;
      lattice_y_.at<double>(j, i) = y;
    }
  ok_ = true;
}

cv::Mat FrameRenderer::bitmap(std::uint32_t id) const {
  cv::Mat m(cells_, cells_, CV_8UC1, cv::Scalar(0));
  if (id >= ncodes_) return {};
  std::copy_n(&bitmaps_[static_cast<std::size_t>(id) * static_cast<std::size_t>(cells_ * cells_)], cells_ * cells_,
              m.ptr<std::uint8_t>(0));
  return m;
}

void FrameRenderer::render(const CameraPose& pose, std::span<const bc::TagSurvey> tags, const RenderSettings& s,
                           cv::Mat& out, std::vector<TagTruth>& truth) const {
  truth.clear();
  const int W = static_cast<int>(cam_.width), H = static_cast<int>(cam_.height);
  cv::Mat albedo(H, W, CV_32F);
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      const double x = 0.25 * (lattice_x_.at<double>(v, u) + lattice_x_.at<double>(v, u + 1) +
                               lattice_x_.at<double>(v + 1, u) + lattice_x_.at<double>(v + 1, u + 1));
      const double y = 0.25 * (lattice_y_.at<double>(v, u) + lattice_y_.at<double>(v, u + 1) +
                               lattice_y_.at<double>(v + 1, u) + lattice_y_.at<double>(v + 1, u + 1));
      albedo.at<float>(v, u) = static_cast<float>(background(normalized(mul_t(pose.R_cam_w, {x, y, 1.0}))));
    }
  // Far tags first, so nearer ones are drawn over them.
  std::vector<std::size_t> order(tags.size());
  std::iota(order.begin(), order.end(), 0);
  std::vector<double> depth(tags.size());
  for (std::size_t i = 0; i < tags.size(); ++i) depth[i] = mul(pose.R_cam_w, tags[i].p_w)[2] + pose.t_cam_w[2];
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return depth[a] > depth[b]; });

  const int ss = std::clamp(s.supersample, 1, 8);
  const double half_cells = 0.5 * cells_;
  for (std::size_t ti : order) {
    const bc::TagSurvey& tag = tags[ti];
    if (tag.id >= ncodes_) continue;
    const Vec3 c = add(mul(pose.R_cam_w, tag.p_w), pose.t_cam_w);
    const Vec3 ex = mul(pose.R_cam_w, {tag.R_w_tag[0][0], tag.R_w_tag[1][0], tag.R_w_tag[2][0]});
    const Vec3 ey = mul(pose.R_cam_w, {tag.R_w_tag[0][1], tag.R_w_tag[1][1], tag.R_w_tag[2][1]});
    const Vec3 n = mul(pose.R_cam_w, {tag.R_w_tag[0][2], tag.R_w_tag[1][2], tag.R_w_tag[2][2]});
    const double cell = tag.size_m / black_cells_;
    const double outer = half_cells * cell;
    TagTruth t;
    t.id = tag.id;
    t.front_facing = dot(c, n) > 0.0;
    // The whole tag, white border included, must be in front of the camera.
    bool in_front = true;
    for (int k = 0; k < 4; ++k) {
      const double sa = (k == 0 || k == 3) ? -1 : 1, sb = (k < 2) ? 1 : -1;
      in_front = in_front && add(c, add(scale(ex, sa * outer), scale(ey, sb * outer)))[2] > 1e-3;
    }
    if (!t.front_facing || !in_front) continue;
    t.view_angle_rad = std::acos(std::clamp(dot(c, n) / std::sqrt(dot(c, c)), -1.0, 1.0));
    bool ok = true;
    for (std::int32_t k = 0; k < 5; ++k) {
      const Vec3 o = bc::tag_point_t(tag.size_m, k);
      const Vec3 X = add(c, add(scale(ex, o[0]), scale(ey, o[1])));
      double ud = 0, vd = 0;
      ok = ok && cam_.project_distorted(X, ud, vd);
      if (k < 4) {
        t.corners_px[static_cast<std::size_t>(k)] = {ud, vd};
        t.corners_und_px[static_cast<std::size_t>(k)] = {cam_.fx * X[0] / X[2] + cam_.cx,
                                                         cam_.fy * X[1] / X[2] + cam_.cy};
      } else {
        t.centre_und_px = {cam_.fx * X[0] / X[2] + cam_.cx, cam_.fy * X[1] / X[2] + cam_.cy};
      }
    }
    if (!ok) continue;
    t.min_side_px = 1e300;
    for (std::size_t k = 0; k < 4; ++k)
      t.min_side_px = std::min(t.min_side_px, std::hypot(t.corners_px[k][0] - t.corners_px[(k + 1) % 4][0],
                                                         t.corners_px[k][1] - t.corners_px[(k + 1) % 4][1]));
    // Bounding box. The tag's outer square projects to a convex quad in
    // normalised coordinates (all of it is in front): clip its bounding box to
    // the lens domain, where D is injective, and take the distorted image of
    // that rectangle's boundary.
    const double h = cam_.domain_half_width;
    double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
    bool in_view = true;
    t.border_px = 1e300;
    for (int k = 0; k < 4; ++k) {
      const double sa = (k == 0 || k == 3) ? -1 : 1, sb = (k < 2) ? 1 : -1;
      const Vec3 X = add(c, add(scale(ex, sa * outer), scale(ey, sb * outer)));
      const double x = X[0] / X[2], y = X[1] / X[2];
      xmin = std::min(xmin, x);
      xmax = std::max(xmax, x);
      ymin = std::min(ymin, y);
      ymax = std::max(ymax, y);
      double ud = 0, vd = 0;
      in_view = in_view && std::fabs(x) <= h && std::fabs(y) <= h && cam_.project_distorted(X, ud, vd) && ud >= 0.0 &&
                vd >= 0.0 && ud <= W - 1.0 && vd <= H - 1.0;
      t.border_px = std::min({t.border_px, ud + 0.5, vd + 0.5, W - 0.5 - ud, H - 0.5 - vd});
    }
    t.in_view = in_view;
    truth.push_back(t);
    xmin = std::max(xmin, -h);
    xmax = std::min(xmax, h);
    ymin = std::max(ymin, -h);
    ymax = std::min(ymax, h);
    if (!(xmin < xmax && ymin < ymax)) continue;  // outside the field of view
    double umin = 1e300, umax = -1e300, vmin = 1e300, vmax = -1e300;
    constexpr int kEdgeSamples = 32;
    for (int i = 0; i <= kEdgeSamples; ++i) {
      const double f = static_cast<double>(i) / kEdgeSamples;
      const double xs[4] = {xmin + f * (xmax - xmin), xmax, xmin + f * (xmax - xmin), xmin};
      const double ys[4] = {ymin, ymin + f * (ymax - ymin), ymax, ymin + f * (ymax - ymin)};
      for (int e = 0; e < 4; ++e) {
        double xd = 0, yd = 0;
        cam_.distort_normalized(xs[e], ys[e], xd, yd);
        umin = std::min(umin, cam_.fx * xd + cam_.cx);
        umax = std::max(umax, cam_.fx * xd + cam_.cx);
        vmin = std::min(vmin, cam_.fy * yd + cam_.cy);
        vmax = std::max(vmax, cam_.fy * yd + cam_.cy);
      }
    }
    if (umax < -2 || vmax < -2 || umin > W + 1 || vmin > H + 1) continue;
    const int u0 = std::max(0, static_cast<int>(std::floor(umin)) - 2);
    const int u1 = std::min(W - 1, static_cast<int>(std::ceil(umax)) + 2);
    const int v0 = std::max(0, static_cast<int>(std::floor(vmin)) - 2);
    const int v1 = std::min(H - 1, static_cast<int>(std::ceil(vmax)) + 2);
    const std::uint8_t* bm = &bitmaps_[static_cast<std::size_t>(tag.id) * static_cast<std::size_t>(cells_ * cells_)];
    const double nc = dot(n, c);
    for (int v = v0; v <= v1; ++v)
      for (int u = u0; u <= u1; ++u) {
        const double x00 = lattice_x_.at<double>(v, u), x10 = lattice_x_.at<double>(v, u + 1);
        const double x01 = lattice_x_.at<double>(v + 1, u), x11 = lattice_x_.at<double>(v + 1, u + 1);
        const double y00 = lattice_y_.at<double>(v, u), y10 = lattice_y_.at<double>(v, u + 1);
        const double y01 = lattice_y_.at<double>(v + 1, u), y11 = lattice_y_.at<double>(v + 1, u + 1);
        double sum = 0;
        int hits = 0;
        for (int sj = 0; sj < ss; ++sj)
          for (int si = 0; si < ss; ++si) {
            const double fu = (si + 0.5) / ss, fv = (sj + 0.5) / ss;
            const double x = (1 - fv) * ((1 - fu) * x00 + fu * x10) + fv * ((1 - fu) * x01 + fu * x11);
            const double y = (1 - fv) * ((1 - fu) * y00 + fu * y10) + fv * ((1 - fu) * y01 + fu * y11);
            const Vec3 d{x, y, 1.0};
            const double den = dot(n, d);
            if (!(std::fabs(den) > 1e-12)) continue;
            const double lambda = nc / den;
            if (!(lambda > 0)) continue;
            const Vec3 q = add(scale(d, lambda), scale(c, -1.0));
            const int col = static_cast<int>(std::floor(dot(ex, q) / cell + half_cells));
            const int row = static_cast<int>(std::floor(dot(ey, q) / cell + half_cells));
            if (col < 0 || row < 0 || col >= cells_ || row >= cells_) continue;
            sum += bm[row * cells_ + col] ? s.white : s.black;
            ++hits;
          }
        if (hits == 0) continue;
        const double bg = albedo.at<float>(v, u);
        albedo.at<float>(v, u) = static_cast<float>((sum + (ss * ss - hits) * bg) / (ss * ss));
      }
  }
  // Lighting, optics, sensor.
  const double ca = std::cos(s.gradient_angle_rad), sa = std::sin(s.gradient_angle_rad);
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      const double g = s.gain * (1.0 + s.gradient * (((u - 0.5 * W) * ca + (v - 0.5 * H) * sa) / W));
      albedo.at<float>(v, u) = static_cast<float>(static_cast<double>(albedo.at<float>(v, u)) * g + s.offset);
    }
  if (s.blur_sigma_px > 0.0) cv::GaussianBlur(albedo, albedo, cv::Size(0, 0), s.blur_sigma_px);
  if (s.noise_sigma > 0.0) {
    cv::Mat noise(H, W, CV_32F);
    cv::RNG rng(s.seed);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, s.noise_sigma);
    albedo += noise;
  }
  albedo.convertTo(out, CV_8U);  // rounds and saturates
}

}  // namespace boundloc::sim
