// SPDX-License-Identifier: Apache-2.0
#pragma once
// Reading back the SVG text that boundloc_report writes (figure layout tests): text
// elements, attributes, panels. No std::regex: GCC 12's <regex> trips
// -Wmaybe-uninitialized under the ASan build's -O2.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace boundloc::test::svg {

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

/// The number in attribute `name` of the first element at or after `from`; -1 if none.
inline double attr(const std::string& s, std::size_t from, const std::string& name) {
  const auto at = s.find(" " + name + "='", from);
  return at == std::string::npos ? -1 : std::stod(s.substr(at + name.size() + 3));
}

struct Text {
  std::string attrs, body;
  double y = -1;  // -1: no y attribute (the rotated y-axis label)
  double x = -1;
  double size = 0;     // font size, px
  std::string anchor;  // "start", "middle" or "end"
  /// Horizontal extent, estimated at 0.6 em a character (DejaVu Sans averages ~0.56 em).
  [[nodiscard]] double left() const { return x - (anchor == "end" ? 1.0 : anchor == "middle" ? 0.5 : 0.0) * width(); }
  [[nodiscard]] double right() const { return left() + width(); }
  [[nodiscard]] double width() const { return 0.6 * size * static_cast<double>(body.size()); }
};

/// Every <text ATTRS>BODY</text> of an SVG.
inline std::vector<Text> texts(const std::string& s) {
  std::vector<Text> out;
  for (std::size_t p = s.find("<text"); p != std::string::npos; p = s.find("<text", p + 1)) {
    const std::size_t gt = s.find('>', p);
    const std::size_t end = gt == std::string::npos ? gt : s.find("</text>", gt);
    if (end == std::string::npos) break;
    Text t;
    t.attrs = s.substr(p + 5, gt - p - 5);
    t.body = s.substr(gt + 1, end - gt - 1);
    if (t.body.find('<') != std::string::npos) continue;  // not a plain text element
    const std::string a = " " + t.attrs;
    if (a.find(" y='") != std::string::npos) t.y = attr(a, 0, "y");
    if (a.find(" x='") != std::string::npos) t.x = attr(a, 0, "x");
    t.size = attr(a, 0, "font-size");
    const auto an = a.find(" text-anchor='");
    t.anchor = an == std::string::npos ? "start" : a.substr(an + 14, a.find('\'', an + 14) - an - 14);
    out.push_back(t);
  }
  return out;
}

/// One panel: the plot frame and the SVG text of its group.
struct Panel {
  double frame_bottom;
  std::string plot, after;  // inside the clipped plot area / after it (legend below)
  std::string axes;         // before the plot area (title, ticks, axis labels)
  double frame_x = 0, frame_y = 0, frame_w = 0, frame_h = 0;
};

inline std::vector<Panel> panels(const std::string& s) {
  std::vector<Panel> out;
  const std::string start = "<g>\n<rect x='";
  for (auto at = s.find(start); at != std::string::npos;) {
    const auto next = s.find(start, at + 1);
    const std::string seg = s.substr(at, next == std::string::npos ? std::string::npos : next - at);
    const double x = attr(seg, 0, "x"), y = attr(seg, 0, "y"), w = attr(seg, 0, "width"), h = attr(seg, 0, "height");
    const auto plot0 = seg.find("overflow='hidden'>"), plot1 = seg.find("</g></svg>");
    if (plot0 != std::string::npos && plot1 != std::string::npos)
      out.push_back({y + h, seg.substr(plot0, plot1 - plot0), seg.substr(plot1), seg.substr(0, plot0), x, y, w, h});
    at = next;
  }
  return out;
}

}  // namespace boundloc::test::svg
