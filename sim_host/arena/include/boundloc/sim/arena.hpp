// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// A real flight arena as a scenario: the MILUV devkit configuration
/// (../shared/data/miluv-config/): AprilTag and UWB anchor positions per
/// constellation, the robots' UWB tag moment arms, and the RealSense camera's
/// intrinsics (kalibr radtan = OpenCV k1 k2 p1 p2).
///
/// The files give tag centres only. Assumptions: a tag below kFloorHeightM is on the floor facing up
/// (its top edge towards +x); any other tag is on a wall, upright (top edge
/// +z), facing the arena's vertical axis through the origin. The tag size is
/// a parameter (MILUV does not give it in these files).

#include <array>
#include <map>
#include <string>
#include <vector>

#include "boundloc/camera/camera_model.hpp"
#include "boundloc/camera/landmark_map.hpp"

namespace boundloc::sim {

/// A small YAML subset: nested block mappings (indentation), scalars (plain,
/// 'single' or "double" quoted), flow lists [a, b], block lists (- item),
/// comments. Enough for the MILUV files; anything else is an error.
struct YamlNode {
  std::string scalar;                   ///< value when a scalar or flow list (text as written)
  std::map<std::string, YamlNode> map;  ///< children when a mapping; block list items are "0", "1", ...
  bool is_map = false;
};
/// Parses `text`; false with `error` ("line N: ...") on anything outside the subset.
bool parse_yaml(const std::string& text, YamlNode& root, std::string& error);
/// Parses a flow list of numbers "[1, 2.5, -3]" (quotes around it allowed).
bool parse_number_list(const std::string& s, std::vector<double>& out);

using Vec3d = std::array<double, 3>;

/// The arena's configuration.
struct ArenaConfig {
  std::map<std::string, std::map<int, Vec3d>> tag_constellations;     ///< constellation -> tag id -> centre (W)
  std::map<std::string, std::map<int, Vec3d>> anchor_constellations;  ///< constellation -> anchor id -> position
  std::map<std::string, std::map<int, Vec3d>> uwb_tag_arms;           ///< robot -> UWB tag id -> arm (robot frame)
  boundloc::camera::CameraModel camera;                               ///< cam0 (checked)
};

/// Height below which a tag is taken to be on the floor (m).
inline constexpr double kFloorHeightM = 0.3;

/// Reads apriltags_apriltags.yaml, uwb_anchors.yaml, uwb_tags.yaml and
/// realsense_ifo001_intrinsics.yaml from `dir`; false with a message naming the file.
bool load_miluv_arena(const std::string& dir, ArenaConfig& out, std::string& error);

/// A landmark map of one tag constellation under the orientation assumptions above.
bool arena_landmark_map(const ArenaConfig& arena, const std::string& constellation, double tag_size_m,
                        double pos_bound_m, double rot_bound_rad, boundloc::camera::LandmarkMap& out,
                        std::string& error);

/// The `boundloc-landmarks 1` text of a map (facing/up recovered from R_w_tag), full precision.
std::string format_landmark_map(const boundloc::camera::LandmarkMap& map);

}  // namespace boundloc::sim
