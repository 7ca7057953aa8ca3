// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// The landmark map: surveyed AprilTags and the world boxes of their corners.
///
/// File format `boundloc-landmarks 1` (text, one record per line, `#` starts a
/// comment, fields separated by blanks; also described in tests/data/camera/README.md):
///
///     boundloc-landmarks 1
///     family tag36h11
///     # id size_m   x y z (centre, W)   nx ny nz (facing)   ux uy uz (up)   pos_bound_m rot_bound_rad
///     tag 7  0.160  -1.5 8.0 1.2         0 -1 0              0 0 1           0.002       0.01
///
/// - `size_m` is the side of the black square (the library's tag size), exact.
/// - `facing` is the outward normal of the printed face (towards a viewer),
///   `up` the direction from the tag's bottom edge to its top edge as seen
///   upright; both in W, need not be unit, `up` need not be exactly orthogonal
///   to `facing` (it is orthogonalised). They fix the tag frame T of the
///   AprilTag library (origin at the centre, x right, y down, z into the tag):
///   z_T = -facing, y_T = -up, x_T = y_T x z_T.
/// - `pos_bound_m`: the true centre lies within +-pos_bound_m of (x, y, z) on
///   each axis of W. `rot_bound_rad`: the true orientation differs from the
///   surveyed one by a rotation of angle at most rot_bound_rad (< pi/2).
/// - ids must be valid for the family (tag36h11: 0..586) and unique.
/// - Decimals are read outward (formats/problem-v1.md, decimals): the parsed
///   pos_bound_m and rot_bound_rad are the file's rounded up, and pos_bound_m
///   also covers the rounding of the centre and of size_m to doubles.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "boundloc/camera/image_point.hpp"
#include "boundloc/static_vector.hpp"

namespace boundloc::camera {

/// Maximum number of tags in a map.
inline constexpr std::size_t kMaxTags = 128;

/// Tag families the map may name, with their id counts.
enum class TagFamily : std::uint8_t { Tag36h11, Tag25h9, Tag16h5, TagStandard41h12 };

/// Number of valid ids of a family (tag36h11: 587).
[[nodiscard]] std::uint32_t family_id_count(TagFamily f) noexcept;
/// Family name as the AprilTag library spells it ("tag36h11").
[[nodiscard]] std::string_view family_name(TagFamily f) noexcept;
/// Family from its name; false if unknown.
[[nodiscard]] bool family_from_name(std::string_view name, TagFamily& out) noexcept;

/// One surveyed tag.
struct TagSurvey {
  std::uint32_t id = 0;                            ///< tag id within the map's family
  double size_m = 0.0;                             ///< side of the black square
  std::array<double, 3> p_w{};                     ///< centre in W
  std::array<std::array<double, 3>, 3> R_w_tag{};  ///< rotation tag frame T -> W, row-major
  double pos_bound_m = 0.0;                        ///< per-axis half-width of the centre's box
  double rot_bound_rad = 0.0;                      ///< bound on the orientation error angle
};

/// Why a map file or record was refused.
enum class MapError : std::uint8_t {
  Ok,
  BadHeader,
  BadFamily,
  BadRecord,
  BadNumber,
  BadValue,
  UnknownTagId,
  DuplicateTagId,
  CapacityFull
};
/// Short English text of a MapError.
[[nodiscard]] std::string_view map_error_text(MapError e) noexcept;

/// Where parsing stopped: the error and the 1-based line number (0 = whole file).
struct MapParseError {
  MapError error = MapError::Ok;  ///< what was wrong (Ok = parsed)
  std::size_t line = 0;           ///< 1-based line number of the error (0 = whole file)
};

/// Largest size, position bound and |coordinate| of a tag, m: corner boxes stay finite
/// (a 5e160 m tag gave infinite ones; found by fuzz_landmark_map).
inline constexpr double kMaxMapCoordinateM = 1e6;

/// A fixed-capacity landmark map (no heap).
class LandmarkMap {
 public:
  /// Adds a tag after checking it (finite values, size > 0, bounds >= 0, each at most
  /// kMaxMapCoordinateM,
  /// rotation orthonormal, id valid for the family and new).
  [[nodiscard]] MapError add(const TagSurvey& tag) noexcept;
  /// The tag with this id, or nullptr if the map has none.
  [[nodiscard]] const TagSurvey* find(std::uint32_t id) const noexcept;
  /// The tags added so far, in order of addition (view into the map).
  [[nodiscard]] std::span<const TagSurvey> tags() const noexcept { return tags_.span(); }
  /// Tag family of every tag in the map.
  [[nodiscard]] TagFamily family() const noexcept { return family_; }
  /// Sets the tag family (ids already added are not re-checked).
  void set_family(TagFamily f) noexcept { family_ = f; }
  /// Removes all tags (the family is kept).
  void clear() noexcept { tags_.clear(); }

 private:
  StaticVector<TagSurvey, kMaxTags> tags_;
  TagFamily family_ = TagFamily::Tag36h11;
};

/// Builds the tag frame rotation from the facing and up directions (see file
/// format); false if either is zero, not finite, or they are parallel.
[[nodiscard]] bool rotation_from_facing_up(const std::array<double, 3>& facing, const std::array<double, 3>& up,
                                           std::array<std::array<double, 3>, 3>& R_w_tag) noexcept;

/// Parses a `boundloc-landmarks 1` text into `out` (cleared first). On error
/// returns false and says which line and why. Work is bounded by text.size().
[[nodiscard]] bool parse_landmark_map(std::string_view text, LandmarkMap& out, MapParseError& err) noexcept;

/// Tag-frame coordinates (metres) of point k (0..3 corner in library order, 4 centre).
[[nodiscard]] std::array<double, 3> tag_point_t(double size_m, std::int32_t k) noexcept;

/// Upper bound of |R^T R - I|_F for the surveyed R_w_tag: a point at distance r from the
/// centre is within r times it of its image by the nearest rotation (outward rounded).
[[nodiscard]] Interval rotation_defect(const TagSurvey& tag) noexcept;

/// World boxes of the tag's four corners and centre (landmark ids tag*5+k).
/// Each box contains the true point whenever the true centre and orientation
/// are within the survey bounds; rounding is outward.
void tag_landmarks(const TagSurvey& tag, std::array<LandmarkBox, kLandmarksPerTag>& out) noexcept;

/// World box of one landmark id; false if its tag is not in the map.
[[nodiscard]] bool landmark_box(const LandmarkMap& map, std::int32_t landmark, LandmarkBox& out) noexcept;

}  // namespace boundloc::camera
