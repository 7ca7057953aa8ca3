// SPDX-License-Identifier: Apache-2.0
// describe(ProblemCheck): "what at where", with both indices filled in.
#include <charconv>
#include <string_view>

#include "boundloc/problem.hpp"

namespace boundloc {
namespace {

/// Appends text to out[n..] (truncating); out keeps one byte for the terminator.
struct Writer {
  std::span<char> out;
  std::size_t n = 0;
  void put(std::string_view s) noexcept {
    for (char c : s) {
      if (n + 1 >= out.size()) return;
      out[n++] = c;
    }
  }
  void put_index(std::size_t i) noexcept {
    char buf[16];
    const auto r = std::to_chars(buf, buf + sizeof buf, i);
    put("[");
    put(std::string_view(buf, static_cast<std::size_t>(r.ptr - buf)));
    put("]");
  }
};

}  // namespace

std::size_t describe(const ProblemCheck& check, std::span<char> out) noexcept {
  if (out.empty()) return 0;
  Writer w{out};
  w.put(to_string(check.error));
  const std::string_view field = to_string(check.field);
  if (!field.empty()) {
    w.put(" at ");
    // "robots[].image_points": the first "[]" takes the item index.
    const std::size_t slot = field.find("[]");
    if (slot != std::string_view::npos && check.index) {
      w.put(field.substr(0, slot));
      w.put_index(*check.index);
      w.put(field.substr(slot + 2));
    } else {
      w.put(field);
      // "inter_ranges": the item index follows (the base station has one item only).
      if (check.index && check.field == ProblemField::InterRange) w.put_index(*check.index);
    }
    if (check.sub_index) {
      static constexpr std::string_view kPoseNames[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
      if (check.field == ProblemField::RobotPrior && *check.sub_index < 6) {
        w.put(".");
        w.put(kPoseNames[*check.sub_index]);
      } else {
        w.put_index(*check.sub_index);
      }
    }
  }
  out[w.n] = '\0';
  return w.n;
}

}  // namespace boundloc
