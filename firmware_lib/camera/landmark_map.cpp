// SPDX-License-Identifier: Apache-2.0
#include "boundloc/camera/landmark_map.hpp"

#include <charconv>
#include <cmath>

#include "boundloc/decimal.hpp"

namespace boundloc::camera {
namespace {

constexpr std::size_t kMaxLineTokens = 16;
// Absolute slack for the rounding of the rotation built from facing/up (about 1e-16 relative).
constexpr double kRotationSlackM = 1e-12;

struct Tokens {
  std::array<std::string_view, kMaxLineTokens> t{};
  std::size_t n = 0;
  bool overflow = false;
};

bool is_blank(char c) noexcept { return c == ' ' || c == '\t' || c == '\r'; }

Tokens split(std::string_view line) noexcept {
  Tokens out;
  const std::size_t hash = line.find('#');
  if (hash != std::string_view::npos) line = line.substr(0, hash);
  std::size_t i = 0;
  while (i < line.size()) {  // bounded by the line length
    while (i < line.size() && is_blank(line[i])) ++i;
    if (i >= line.size()) break;
    std::size_t j = i;
    while (j < line.size() && !is_blank(line[j])) ++j;
    if (out.n == kMaxLineTokens) {
      out.overflow = true;
      break;
    }
    out.t[out.n++] = line.substr(i, j - i);
    i = j;
  }
  return out;
}

/// A decimal: v to nearest, enc its outward enclosure (boundloc/decimal.hpp).
bool to_double(std::string_view s, double& v, Interval& enc) noexcept {
  if (decimal_enclosure(s, enc) != DecimalError::Ok) return false;
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec == std::errc::result_out_of_range && enc.lb() <= 0.0 && enc.ub() >= 0.0) v = 0.0;  // underflow
  else if (r.ec != std::errc{}) return false;
  return r.ptr == s.data() + s.size() && std::isfinite(v);
}

bool to_u32(std::string_view s, std::uint32_t& v) noexcept {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc{} && r.ptr == s.data() + s.size();
}

double norm3(const std::array<double, 3>& a) noexcept { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

}  // namespace

std::uint32_t family_id_count(TagFamily f) noexcept {
  switch (f) {
    case TagFamily::Tag36h11: return 587;
    case TagFamily::Tag25h9: return 35;
    case TagFamily::Tag16h5: return 30;
    case TagFamily::TagStandard41h12: return 2115;
  }
  return 0;
}

std::string_view family_name(TagFamily f) noexcept {
  switch (f) {
    case TagFamily::Tag36h11: return "tag36h11";
    case TagFamily::Tag25h9: return "tag25h9";
    case TagFamily::Tag16h5: return "tag16h5";
    case TagFamily::TagStandard41h12: return "tagStandard41h12";
  }
  return "?";
}

bool family_from_name(std::string_view name, TagFamily& out) noexcept {
  for (TagFamily f : {TagFamily::Tag36h11, TagFamily::Tag25h9, TagFamily::Tag16h5, TagFamily::TagStandard41h12}) {
    if (family_name(f) == name) {
      out = f;
      return true;
    }
  }
  return false;
}

std::string_view map_error_text(MapError e) noexcept {
  switch (e) {
    case MapError::Ok: return "ok";
    case MapError::BadHeader: return "first record must be 'boundloc-landmarks 1'";
    case MapError::BadFamily: return "unknown tag family";
    case MapError::BadRecord: return "malformed record (expected 'tag' with 13 numbers, or 'family NAME')";
    case MapError::BadNumber: return "not a finite number";
    case MapError::BadValue:
      return "value out of range (size <= 0, negative bound, a size, bound or coordinate over 1e6 m, rot_bound >= "
             "pi/2, bad facing/up)";
    case MapError::UnknownTagId: return "tag id not in the family";
    case MapError::DuplicateTagId: return "tag id listed twice";
    case MapError::CapacityFull: return "too many tags (kMaxTags)";
  }
  return "?";
}

MapError LandmarkMap::add(const TagSurvey& tag) noexcept {
  if (tag.id >= family_id_count(family_)) return MapError::UnknownTagId;
  if (find(tag.id) != nullptr) return MapError::DuplicateTagId;
  if (!(std::isfinite(tag.size_m) && tag.size_m > 0.0 && tag.size_m <= kMaxMapCoordinateM &&
        std::isfinite(tag.pos_bound_m) && tag.pos_bound_m >= 0.0 && tag.pos_bound_m <= kMaxMapCoordinateM &&
        std::isfinite(tag.rot_bound_rad) && tag.rot_bound_rad >= 0.0 && tag.rot_bound_rad < 1.5))
    return MapError::BadValue;
  for (double c : tag.p_w)
    if (!std::isfinite(c)) return MapError::BadNumber;
  for (double c : tag.p_w)
    if (!(std::fabs(c) <= kMaxMapCoordinateM)) return MapError::BadValue;
  // Orthonormal with det +1, to 1e-9.
  const auto& R = tag.R_w_tag;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double d = 0.0;
      for (int k = 0; k < 3; ++k)
        d += R[static_cast<std::size_t>(k)][static_cast<std::size_t>(i)] *
             R[static_cast<std::size_t>(k)][static_cast<std::size_t>(j)];
      if (!(std::fabs(d - (i == j ? 1.0 : 0.0)) < 1e-9)) return MapError::BadValue;
    }
  const double det = R[0][0] * (R[1][1] * R[2][2] - R[1][2] * R[2][1]) -
                     R[0][1] * (R[1][0] * R[2][2] - R[1][2] * R[2][0]) +
                     R[0][2] * (R[1][0] * R[2][1] - R[1][1] * R[2][0]);
  if (!(det > 0.0)) return MapError::BadValue;
  return tags_.push_back(tag) ? MapError::Ok : MapError::CapacityFull;
}

const TagSurvey* LandmarkMap::find(std::uint32_t id) const noexcept {
  for (const TagSurvey& t : tags_)
    if (t.id == id) return &t;
  return nullptr;
}

bool rotation_from_facing_up(const std::array<double, 3>& facing, const std::array<double, 3>& up,
                             std::array<std::array<double, 3>, 3>& R_w_tag) noexcept {
  const double nf = norm3(facing);
  const double nu = norm3(up);
  if (!(std::isfinite(nf) && std::isfinite(nu) && nf > 0.0 && nu > 0.0)) return false;
  std::array<double, 3> z{-facing[0] / nf, -facing[1] / nf, -facing[2] / nf};
  std::array<double, 3> y{-up[0] / nu, -up[1] / nu, -up[2] / nu};
  const double d = y[0] * z[0] + y[1] * z[1] + y[2] * z[2];
  for (std::size_t i = 0; i < 3; ++i) y[i] -= d * z[i];
  const double ny = norm3(y);
  if (!(ny > 1e-6)) return false;  // facing and up (nearly) parallel
  for (double& c : y) c /= ny;
  const std::array<double, 3> x{y[1] * z[2] - y[2] * z[1], y[2] * z[0] - y[0] * z[2], y[0] * z[1] - y[1] * z[0]};
  for (std::size_t i = 0; i < 3; ++i) {
    R_w_tag[i][0] = x[i];
    R_w_tag[i][1] = y[i];
    R_w_tag[i][2] = z[i];
  }
  return true;
}

bool parse_landmark_map(std::string_view text, LandmarkMap& out, MapParseError& err) noexcept {
  out.clear();
  out.set_family(TagFamily::Tag36h11);
  err = {};
  bool have_header = false;
  std::size_t line_no = 0;
  std::size_t pos = 0;
  auto fail = [&](MapError e) {
    err = {e, line_no};
    out.clear();
    return false;
  };
  while (pos < text.size()) {  // each pass consumes one line
    std::size_t eol = text.find('\n', pos);
    if (eol == std::string_view::npos) eol = text.size();
    const std::string_view line = text.substr(pos, eol - pos);
    pos = eol + 1;
    ++line_no;
    const Tokens tk = split(line);
    if (tk.overflow) return fail(MapError::BadRecord);
    if (tk.n == 0) continue;
    if (!have_header) {
      if (tk.n != 2 || tk.t[0] != "boundloc-landmarks" || tk.t[1] != "1") return fail(MapError::BadHeader);
      have_header = true;
      continue;
    }
    if (tk.t[0] == "family") {
      TagFamily f{};
      if (tk.n != 2) return fail(MapError::BadRecord);
      if (!family_from_name(tk.t[1], f)) return fail(MapError::BadFamily);
      if (!out.tags().empty()) return fail(MapError::BadRecord);  // family must come before tags
      out.set_family(f);
      continue;
    }
    if (tk.t[0] != "tag" || tk.n != 14) return fail(MapError::BadRecord);
    TagSurvey tag;
    if (!to_u32(tk.t[1], tag.id)) return fail(MapError::BadNumber);
    std::array<double, 12> v{};
    std::array<Interval, 12> enc{};
    for (std::size_t i = 0; i < 12; ++i)
      if (!to_double(tk.t[i + 2], v[i], enc[i])) return fail(MapError::BadNumber);
    tag.size_m = v[0];
    tag.p_w = {v[1], v[2], v[3]};
    if (!rotation_from_facing_up({v[4], v[5], v[6]}, {v[7], v[8], v[9]}, tag.R_w_tag)) return fail(MapError::BadValue);
    // Decimals read outward: the bounds rounded up, and the centre's and the size's
    // distance from their decimals (at most the width of their enclosures; a corner
    // moves by at most sqrt(2)/2 of the size's) added to the position bound. The
    // facing/up decimals' rounding is within kRotationSlackM.
    if (!(v[10] >= 0.0)) return fail(MapError::BadValue);
    Interval slack = Interval(enc[10].ub()) + Interval(enc[0].ub() - enc[0].lb());
    for (std::size_t i = 1; i <= 3; ++i) slack += Interval(enc[i].ub() - enc[i].lb());
    tag.pos_bound_m = slack.ub();
    tag.rot_bound_rad = enc[11].ub();
    const MapError e = out.add(tag);
    if (e != MapError::Ok) return fail(e);
  }
  if (!have_header) {
    line_no = 0;
    return fail(MapError::BadHeader);
  }
  return true;
}

std::array<double, 3> tag_point_t(double size_m, std::int32_t k) noexcept {
  const double s = 0.5 * size_m;
  switch (k) {
    case 0: return {-s, s, 0.0};
    case 1: return {s, s, 0.0};
    case 2: return {s, -s, 0.0};
    case 3: return {-s, -s, 0.0};
    default: return {0.0, 0.0, 0.0};
  }
}

Interval rotation_defect(const TagSurvey& tag) noexcept {
  // R_w_tag is orthonormal only to add()'s tolerance; the surveyed orientation is the
  // rotation Q nearest to it, and |R o - Q o| <= max |s_i - 1| |o| <= |R^T R - I|_F |o|
  // (singular values s_i > 0: |s - 1| <= |s^2 - 1|), enclosed in interval arithmetic.
  const auto& R = tag.R_w_tag;
  Interval f2(0.0);
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j) {
      Interval d(i == j ? -1.0 : 0.0);
      for (std::size_t k = 0; k < 3; ++k) d += Interval(R[k][i]) * Interval(R[k][j]);
      f2 += sqr(d);
    }
  return sqrt(f2);
}

void tag_landmarks(const TagSurvey& tag, std::array<LandmarkBox, kLandmarksPerTag>& out) noexcept {
  const Interval defect = rotation_defect(tag);
  for (std::int32_t k = 0; k < kLandmarksPerTag; ++k) {
    const std::array<double, 3> o = tag_point_t(tag.size_m, k);
    // A rotation by at most theta moves a point at distance |o| by the chord
    // 2 |o| sin(theta / 2) <= |o| theta.
    const Interval arm = sqrt(sqr(Interval(o[0])) + sqr(Interval(o[1])) + sqr(Interval(o[2])));
    const Interval slack =
        Interval(tag.pos_bound_m) + arm * (Interval(tag.rot_bound_rad) + defect) + Interval(kRotationSlackM);
    const Interval pm(-slack.ub(), slack.ub());
    LandmarkBox& b = out[static_cast<std::size_t>(k)];
    b.id = landmark_id(tag.id, k);
    for (std::size_t i = 0; i < 3; ++i) {
      Interval c(tag.p_w[i]);
      for (std::size_t j = 0; j < 3; ++j) c += Interval(tag.R_w_tag[i][j]) * Interval(o[j]);
      b.p_w[i] = c + pm;
    }
  }
}

bool landmark_box(const LandmarkMap& map, std::int32_t landmark, LandmarkBox& out) noexcept {
  if (landmark < 0) return false;
  const TagSurvey* tag = map.find(tag_of_landmark(landmark));
  if (tag == nullptr) return false;
  std::array<LandmarkBox, kLandmarksPerTag> all;
  tag_landmarks(*tag, all);
  out = all[static_cast<std::size_t>(point_of_landmark(landmark))];
  return true;
}

}  // namespace boundloc::camera
