// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: the landmark map reader (firmware_lib). No crash; every tag of an
// accepted map gives finite, non-empty corner boxes; a refusal names an error.
#include <string_view>

#include "boundloc/camera/landmark_map.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static boundloc::camera::LandmarkMap map;
  boundloc::camera::MapParseError err;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  if (!boundloc::camera::parse_landmark_map(text, map, err)) {
    FUZZ_CHECK(err.error != boundloc::camera::MapError::Ok && map.tags().empty());
    return 0;
  }
  for (const auto& t : map.tags()) {
    std::array<boundloc::camera::LandmarkBox, boundloc::camera::kLandmarksPerTag> lm{};
    boundloc::camera::tag_landmarks(t, lm);
    for (const auto& b : lm)
      for (std::size_t i = 0; i < 3; ++i)
        FUZZ_CHECK(!b.p_w[i].is_empty() && std::isfinite(b.p_w[i].lb()) && std::isfinite(b.p_w[i].ub()));
  }
  return 0;
}
