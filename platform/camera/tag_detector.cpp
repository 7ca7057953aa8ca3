// SPDX-License-Identifier: Apache-2.0
#include "boundloc/platform/camera/tag_detector.hpp"

#include <cerrno>
#include <cmath>
#include <sstream>

extern "C" {
#include <apriltag/apriltag.h>
#include <apriltag/tag16h5.h>
#include <apriltag/tag25h9.h>
#include <apriltag/tag36h11.h>
#include <apriltag/tagStandard41h12.h>
}

namespace boundloc::platform::camera {

namespace bc = boundloc::camera;

struct TagDetector::Lib {
  apriltag_family_t* family = nullptr;
  apriltag_detector_t* detector = nullptr;
  bc::TagFamily which = bc::TagFamily::Tag36h11;
  ~Lib() {
    // Detector first, then the family (PROTOCOLS.md 5.2).
    if (detector) apriltag_detector_destroy(detector);
    if (family) {
      switch (which) {
        case bc::TagFamily::Tag36h11: tag36h11_destroy(family); break;
        case bc::TagFamily::Tag25h9: tag25h9_destroy(family); break;
        case bc::TagFamily::Tag16h5: tag16h5_destroy(family); break;
        case bc::TagFamily::TagStandard41h12: tagStandard41h12_destroy(family); break;
      }
    }
  }
};

std::string DetectorConfig::validate() const {
  std::ostringstream e;
  if (nthreads < 1 || nthreads > 8) e << "nthreads " << nthreads << " not in 1..8";
  else if (!(quad_decimate <= 1.0f))
    e << "quad_decimate " << quad_decimate
      << " > 1 is not allowed: decimation shifts corners by -0.5 px and loses small tags (use 1)";
  else if (quad_sigma != 0.0f)
    e << "quad_sigma " << quad_sigma << " != 0 is not allowed: the library would blur the caller's image in place "
      << "and the corner bound was not validated with it (use 0)";
  else if (!(decode_sharpening >= 0.0 && decode_sharpening <= 1.0))
    e << "decode_sharpening " << decode_sharpening << " not in [0, 1]";
  else if (max_hamming < 0 || max_hamming > 2) e << "max_hamming " << max_hamming << " not in 0..2";
  else if (!(min_decision_margin >= 0.0f)) e << "min_decision_margin must be >= 0";
  else if (!(min_side_px >= 0.0 && std::isfinite(min_side_px))) e << "min_side_px must be >= 0";
  else if (!(border_margin_px >= 0.0 && std::isfinite(border_margin_px))) e << "border_margin_px must be >= 0";
  else if (!(pixel_bound_px >= 0.0 && std::isfinite(pixel_bound_px))) e << "pixel_bound_px must be >= 0";
  return e.str();
}

std::string DetectorConfig::validate_bound() const {
  std::string base = validate();
  if (!base.empty()) return base;
  std::ostringstream e;
  const double floor = refine_edges ? kMinBoundRefinePx : kMinBoundNoRefinePx;
  if (pixel_bound_px < floor)
    e << "pixel_bound_px " << pixel_bound_px << " is below the validated minimum " << floor
      << " px for refine_edges = " << (refine_edges ? "true" : "false");
  else if (min_side_px < kMinValidatedSidePx)
    e << "min_side_px " << min_side_px << " is below the validated minimum " << kMinValidatedSidePx
      << " px: corners of smaller tags exceed the pixel bound";
  else if (border_margin_px < 1.0)
    e << "border_margin_px " << border_margin_px << " < 1: tags cut by the image edge give wrong corners";
  return e.str();
}

std::unique_ptr<TagDetector> TagDetector::create(const DetectorConfig& config, std::string& error) {
  error = config.validate();
  if (!error.empty()) return nullptr;
  std::unique_ptr<TagDetector> d(new TagDetector());
  d->config_ = config;
  d->lib_ = std::make_unique<Lib>();
  Lib& L = *d->lib_;
  L.which = config.family;
  switch (config.family) {
    case bc::TagFamily::Tag36h11: L.family = tag36h11_create(); break;
    case bc::TagFamily::Tag25h9: L.family = tag25h9_create(); break;
    case bc::TagFamily::Tag16h5: L.family = tag16h5_create(); break;
    case bc::TagFamily::TagStandard41h12: L.family = tagStandard41h12_create(); break;
  }
  L.detector = apriltag_detector_create();
  if (!L.family || !L.detector) {
    error = "AprilTag library: cannot create the detector or the family";
    return nullptr;
  }
  errno = 0;
  apriltag_detector_add_family_bits(L.detector, L.family, 2);
  if (errno == ENOMEM) {
    error = "AprilTag library: out of memory building the decode table";
    return nullptr;
  }
  L.detector->nthreads = config.nthreads;
  L.detector->quad_decimate = 1.0f;  // validated <= 1; the library treats <= 1 as none
  L.detector->quad_sigma = 0.0f;
  L.detector->refine_edges = config.refine_edges;
  L.detector->decode_sharpening = config.decode_sharpening;
  L.detector->debug = false;
  return d;
}

TagDetector::~TagDetector() = default;

double TagDetector::border_scale() const noexcept {
  return static_cast<double>(lib_->family->total_width) / lib_->family->width_at_border;
}

bool TagDetector::detect(const cv::Mat& gray, std::vector<TagDetection>& out, std::string& error) {
  out.clear();
  if (gray.empty()) {
    error = "empty image";
    return false;
  }
  if (gray.type() != CV_8UC1 || gray.dims != 2) {
    error = "image must be 8-bit single-channel (CV_8UC1)";
    return false;
  }
  if (gray.cols < 16 || gray.rows < 16 || gray.cols >= 32768 || gray.rows >= 32768) {
    error = "image size out of range (16..32767 pixels per side)";
    return false;
  }
  // Zero-copy view; the library reads it only (quad_sigma = 0, no decimation).
  image_u8_t im{gray.cols, gray.rows, static_cast<int32_t>(gray.step[0]), const_cast<uint8_t*>(gray.ptr<uint8_t>(0))};
  errno = 0;
  zarray_t* dets = apriltag_detector_detect(lib_->detector, &im);
  if (dets == nullptr) {
    error = "AprilTag library returned no result";
    return false;
  }
  if (errno == EAGAIN) {
    apriltag_detections_destroy(dets);
    error = "AprilTag library could not start its worker threads";
    return false;
  }
  ++counters_.frames;
  const int n = zarray_size(dets);
  out.reserve(static_cast<std::size_t>(n));
  const double W = gray.cols, H = gray.rows, m = config_.border_margin_px;
  for (int i = 0; i < n; ++i) {
    apriltag_detection_t* d = nullptr;
    zarray_get(dets, i, &d);
    ++counters_.detections;
    if (d->hamming > config_.max_hamming) {
      ++counters_.dropped_hamming;
      continue;
    }
    if (d->decision_margin < config_.min_decision_margin) {
      ++counters_.dropped_margin;
      continue;
    }
    TagDetection t;
    t.id = static_cast<std::uint32_t>(d->id);
    t.hamming = d->hamming;
    t.decision_margin = d->decision_margin;
    bool near_border = false;
    for (int k = 0; k < 4; ++k)
      // Library convention: (0, 0) is the top-left corner of the first pixel; ours: its centre.
      t.corners_px[static_cast<std::size_t>(k)] = {d->p[k][0] - 0.5, d->p[k][1] - 0.5};
    // A tag cut by the image edge can still give a quad whose side is the edge:
    // require the whole white border (the homography's image of the outer
    // square, total_width / width_at_border times the black one) inside the image.
    const double outer = static_cast<double>(lib_->family->total_width) / lib_->family->width_at_border;
    for (int k = 0; k < 4; ++k) {
      const double a = (k == 0 || k == 3) ? -outer : outer, b = k < 2 ? outer : -outer;
      const double w = MATD_EL(d->H, 2, 0) * a + MATD_EL(d->H, 2, 1) * b + MATD_EL(d->H, 2, 2);
      const double u = (MATD_EL(d->H, 0, 0) * a + MATD_EL(d->H, 0, 1) * b + MATD_EL(d->H, 0, 2)) / w;
      const double v = (MATD_EL(d->H, 1, 0) * a + MATD_EL(d->H, 1, 1) * b + MATD_EL(d->H, 1, 2)) / w;
      if (!(w > 0.0) || !(u >= m && v >= m && u <= W - m && v <= H - m)) near_border = true;
    }
    t.centre_px = {d->c[0] - 0.5, d->c[1] - 0.5};
    double side = 1e300;
    for (std::size_t k = 0; k < 4; ++k) {
      const auto& a = t.corners_px[k];
      const auto& b = t.corners_px[(k + 1) % 4];
      side = std::min(side, std::hypot(a[0] - b[0], a[1] - b[1]));
    }
    t.min_side_px = side;
    if (near_border) {
      ++counters_.dropped_border;
      continue;
    }
    if (side < config_.min_side_px) {
      ++counters_.dropped_small;
      continue;
    }
    out.push_back(t);
  }
  apriltag_detections_destroy(dets);
  return true;
}

}  // namespace boundloc::platform::camera
