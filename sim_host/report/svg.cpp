// SPDX-License-Identifier: Apache-2.0
#include "boundloc/report/svg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace boundloc::report {
namespace {
std::string esc(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else o += c;
  }
  return o;
}
std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}
double nice_step(double span) {
  const double raw = span / 6.0;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (raw <= m * p) return m * p;
  return 10 * p;
}
}  // namespace

SvgPanel::SvgPanel(double x_min, double x_max, double y_min, double y_max, std::string title, std::string x_label,
                   std::string y_label, bool equal_aspect)
    : x0_(x_min),
      x1_(x_max),
      y0_(y_min),
      y1_(y_max),
      title_(std::move(title)),
      xl_(std::move(x_label)),
      yl_(std::move(y_label)),
      equal_(equal_aspect) {}

void SvgPanel::rect(double x0, double x1, double y0, double y1, const std::string& fill, const std::string& stroke,
                    double opacity, double stroke_opacity) {
  items_.push_back({Item::Rect, {x0, x1, y0, y1}, fill, stroke, "", opacity, stroke_opacity, {}});
}
void SvgPanel::band(const std::vector<double>& xs, const std::vector<double>& lo, const std::vector<double>& hi,
                    const std::string& fill, double opacity) {
  const std::size_t n = std::min(xs.size(), std::min(lo.size(), hi.size()));
  std::vector<double> v, w;
  for (std::size_t i = 0; i < n; ++i) {
    v.push_back(xs[i]);
    v.push_back(lo[i]);
    w.push_back(hi[i]);
  }
  items_.push_back({Item::Band, v, fill, "", "", opacity, 0, w});
}
void SvgPanel::line(const std::vector<double>& xs, const std::vector<double>& ys, const std::string& stroke,
                    double width, const std::string& dash) {
  std::vector<double> v;
  for (std::size_t i = 0; i < std::min(xs.size(), ys.size()); ++i) {
    v.push_back(xs[i]);
    v.push_back(ys[i]);
  }
  items_.push_back({Item::Line, v, stroke, dash, "", width, 0, {}});
}
void SvgPanel::marker(double x, double y, const std::string& shape, const std::string& color, double size) {
  items_.push_back({Item::Marker, {x, y}, shape, color, "", size, 0, {}});
}
void SvgPanel::text(double x, double y, const std::string& s, const std::string& color, double size,
                    const std::string& anchor) {
  items_.push_back({Item::Text, {x, y}, s, color, anchor, size, 0, {}});
}
void SvgPanel::legend(const std::string& label, const std::string& color, const std::string& kind) {
  legend_.push_back({label, {color, kind}});
}

std::string SvgPanel::tick_label(double t, double step) const {
  if (!compact_ticks_) return num(t);
  int d = 0;  // fewest decimals that show the step exactly
  while (d < 6 && std::fabs(step * std::pow(10.0, d) - std::round(step * std::pow(10.0, d))) > 1e-6) ++d;
  if (std::fabs(t) < step * 1e-6) t = 0.0;  // no "-0"
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", d, t);
  return b;
}

namespace {
constexpr double kLegendRow = 14.0;
double legend_entry_w(const std::string& label) { return 30.0 + 5.8 * static_cast<double>(label.size()); }
void legend_key(std::ostringstream& o, double lx, double ly, const std::string& color, const std::string& kind) {
  const double cx = lx + 7, cy = ly - 4;
  if (kind == "rect")
    o << "<rect x='" << num(lx) << "' y='" << num(ly - 8) << "' width='14' height='9' fill='" << color
      << "' fill-opacity='0.6'/>";
  else if (kind == "o")
    o << "<circle cx='" << num(cx) << "' cy='" << num(cy) << "' r='4' fill='none' stroke='" << color
      << "' stroke-width='1.2'/>";
  else if (kind == ".") o << "<circle cx='" << num(cx) << "' cy='" << num(cy) << "' r='2.5' fill='" << color << "'/>";
  else if (kind == "s")
    o << "<rect x='" << num(cx - 4) << "' y='" << num(cy - 4) << "' width='8' height='8' fill='" << color << "'/>";
  else if (kind == "^" || kind == "^o")
    o << "<path d='M" << num(cx) << "," << num(cy - 5) << " L" << num(cx + 5) << "," << num(cy + 4) << " L"
      << num(cx - 5) << "," << num(cy + 4) << " Z' "
      << (kind == "^" ? "fill='" + color + "'" : "fill='none' stroke='" + color + "' stroke-width='1.5'") << "/>";
  else if (kind == "note")
    ;  // text only
  else if (kind == "x")
    o << "<path d='M" << num(cx - 4) << "," << num(cy - 4) << " L" << num(cx + 4) << "," << num(cy + 4) << " M"
      << num(cx - 4) << "," << num(cy + 4) << " L" << num(cx + 4) << "," << num(cy - 4) << "' stroke='" << color
      << "' stroke-width='1.2'/>";
  else if (kind == "+")
    o << "<path d='M" << num(cx - 4) << "," << num(cy) << " L" << num(cx + 4) << "," << num(cy) << " M" << num(cx)
      << "," << num(cy - 4) << " L" << num(cx) << "," << num(cy + 4) << "' stroke='" << color
      << "' stroke-width='1.2'/>";
  else
    o << "<line x1='" << num(lx) << "' y1='" << num(cy) << "' x2='" << num(lx + 14) << "' y2='" << num(cy)
      << "' stroke='" << color << "' stroke-width='2'"
      << (kind == "dash"                                   ? std::string(" stroke-dasharray='3,2'")
          : kind.rfind("line:", 0) == 0 && kind.size() > 5 ? " stroke-dasharray='" + esc(kind.substr(5)) + "'"
                                                           : std::string())
      << "/>";
}
}  // namespace

std::string SvgPanel::render_legend(double x_left, double x_right, double y_top) const {
  // Rows of entries from x_left, wrapped at x_right; the first row's baseline at y_top + 12.
  std::ostringstream o;
  double lx = x_left, ly = y_top + 12;
  for (const auto& [label, ck] : legend_) {
    const double ew = legend_entry_w(label);
    if (lx > x_left && lx + ew > x_right) {
      lx = x_left;
      ly += kLegendRow;
    }
    legend_key(o, lx, ly, ck.first, ck.second);
    o << "<text x='" << num(ck.second == "note" ? lx : lx + 18) << "' y='" << num(ly) << "' font-size='10'>"
      << esc(label) << "</text>\n";
    lx += ew;
  }
  return o.str();
}

std::string SvgPanel::render(double ox, double oy, double w, double h) const {
  const double ml = 58, mr = 12, mt = 28;
  double mb = 44;
  int legend_rows = 0;
  if (legend_below_ && !legend_.empty()) {
    // Rows the legend needs at the full plot width (computed again below the axes).
    double lx = 0;
    legend_rows = 1;
    for (const auto& entry : legend_) {
      const double ew = legend_entry_w(entry.first);
      if (lx > 0 && lx + ew > w - ml - mr) {
        lx = 0;
        ++legend_rows;
      }
      lx += ew;
    }
    mb += 6 + kLegendRow * legend_rows;
  }
  double pw = w - ml - mr, ph = h - mt - mb;
  double sx = pw / (x1_ - x0_), sy = ph / (y1_ - y0_);
  if (equal_) {
    const double s = std::min(sx, sy);
    sx = sy = s;
    pw = s * (x1_ - x0_);
    ph = s * (y1_ - y0_);
  }
  auto X = [&](double x) { return ox + ml + (x - x0_) * sx; };
  auto Y = [&](double y) { return oy + mt + ph - (y - y0_) * sy; };
  std::ostringstream o;
  o << "<g>\n<rect x='" << num(ox + ml) << "' y='" << num(oy + mt) << "' width='" << num(pw) << "' height='" << num(ph)
    << "' fill='#fff' stroke='#333'/>\n";
  o << "<text x='" << num(ox + ml + pw / 2) << "' y='" << num(oy + 18)
    << "' text-anchor='middle' font-size='13' font-weight='bold'>" << esc(title_) << "</text>\n";
  const double stx = x_step_ > 0 ? x_step_ : nice_step(x1_ - x0_), sty = y_step_ > 0 ? y_step_ : nice_step(y1_ - y0_);
  for (double t = std::ceil(x0_ / stx) * stx; t <= x1_ + 1e-9; t += stx) {
    o << "<line x1='" << num(X(t)) << "' y1='" << num(oy + mt + ph) << "' x2='" << num(X(t)) << "' y2='" << num(oy + mt)
      << "' stroke='#eee'/>";
    o << "<text x='" << num(X(t)) << "' y='" << num(oy + mt + ph + 14) << "' text-anchor='middle' font-size='10'>"
      << esc(tick_label(t, stx)) << "</text>\n";
  }
  for (double t = std::ceil(y0_ / sty) * sty; t <= y1_ + 1e-9; t += sty) {
    o << "<line x1='" << num(ox + ml) << "' y1='" << num(Y(t)) << "' x2='" << num(ox + ml + pw) << "' y2='" << num(Y(t))
      << "' stroke='#eee'/>";
    o << "<text x='" << num(ox + ml - 4) << "' y='" << num(Y(t) + 3) << "' text-anchor='end' font-size='10'>"
      << esc(tick_label(t, sty)) << "</text>\n";
  }
  o << "<text x='" << num(ox + ml + pw / 2) << "' y='" << num(oy + mt + ph + 32)
    << "' text-anchor='middle' font-size='11'>" << esc(xl_) << "</text>\n";
  o << "<text transform='translate(" << num(ox + 14) << "," << num(oy + mt + ph / 2)
    << ") rotate(-90)' text-anchor='middle' font-size='11'>" << esc(yl_) << "</text>\n";
  o << "<svg x='" << num(ox + ml) << "' y='" << num(oy + mt) << "' width='" << num(pw) << "' height='" << num(ph)
    << "' overflow='hidden'><g transform='translate(" << num(-(ox + ml)) << "," << num(-(oy + mt)) << ")'>\n";
  for (const Item& it : items_) {
    switch (it.kind) {
      case Item::Rect: {
        const double rx = X(it.v[0]), ry = Y(it.v[3]);
        const double rw = std::max(0.6, X(it.v[1]) - rx), rh = std::max(0.6, Y(it.v[2]) - ry);
        o << "<rect x='" << num(rx) << "' y='" << num(ry) << "' width='" << num(rw) << "' height='" << num(rh)
          << "' fill='" << it.a << "' fill-opacity='" << it.p << "' stroke='" << it.b << "' stroke-width='0.4'";
        if (it.q < 1.0) o << " stroke-opacity='" << num(it.q) << "'";
        o << "/>\n";
        break;
      }
      case Item::Band: {
        // One closed path per run of finite points: along the lower curve, back along the upper.
        std::size_t i = 0;
        const std::size_t n = it.w.size();
        while (i < n) {
          auto ok = [&](std::size_t k) {
            return std::isfinite(it.v[2 * k]) && std::isfinite(it.v[2 * k + 1]) && std::isfinite(it.w[k]);
          };
          while (i < n && !ok(i)) ++i;
          std::size_t j = i;
          while (j < n && ok(j)) ++j;
          if (j > i) {
            o << "<path d='";
            for (std::size_t k = i; k < j; ++k)
              o << (k == i ? "M" : "L") << num(X(it.v[2 * k])) << "," << num(Y(it.v[2 * k + 1])) << " ";
            for (std::size_t k = j; k-- > i;) o << "L" << num(X(it.v[2 * k])) << "," << num(Y(it.w[k])) << " ";
            o << "Z' fill='" << it.a << "' fill-opacity='" << num(it.p) << "' stroke='none'/>\n";
          }
          i = j;
        }
        break;
      }
      case Item::Line: {
        o << "<path d='";
        bool pen = false;
        for (std::size_t i = 0; i + 1 < it.v.size(); i += 2) {
          if (!std::isfinite(it.v[i]) || !std::isfinite(it.v[i + 1])) {
            pen = false;
            continue;
          }
          o << (pen ? "L" : "M") << num(X(it.v[i])) << "," << num(Y(it.v[i + 1])) << " ";
          pen = true;
        }
        o << "' fill='none' stroke='" << it.a << "' stroke-width='" << num(it.p) << "'";
        if (!it.b.empty()) o << " stroke-dasharray='" << it.b << "'";
        o << "/>\n";
        break;
      }
      case Item::Marker: {
        const double cx = X(it.v[0]), cy = Y(it.v[1]), s = it.p;
        if (it.a == "o")
          o << "<circle cx='" << num(cx) << "' cy='" << num(cy) << "' r='" << num(s) << "' fill='none' stroke='" << it.b
            << "' stroke-width='1.2'/>\n";
        else if (it.a == ".")
          o << "<circle cx='" << num(cx) << "' cy='" << num(cy) << "' r='" << num(s) << "' fill='" << it.b << "'/>\n";
        else if (it.a == "^" || it.a == "^o")
          o << "<path d='M" << num(cx) << "," << num(cy - s) << " L" << num(cx + s) << "," << num(cy + 0.8 * s) << " L"
            << num(cx - s) << "," << num(cy + 0.8 * s) << " Z' "
            << (it.a == "^" ? "fill='" + it.b + "'" : "fill='none' stroke='" + it.b + "' stroke-width='1.5'") << "/>\n";
        else if (it.a == "s")
          o << "<rect x='" << num(cx - s) << "' y='" << num(cy - s) << "' width='" << num(2 * s) << "' height='"
            << num(2 * s) << "' fill='" << it.b << "'/>\n";
        else if (it.a == "+")
          o << "<path d='M" << num(cx - s) << "," << num(cy) << " L" << num(cx + s) << "," << num(cy) << " M" << num(cx)
            << "," << num(cy - s) << " L" << num(cx) << "," << num(cy + s) << "' stroke='" << it.b
            << "' stroke-width='1.2'/>\n";
        else
          o << "<path d='M" << num(cx - s) << "," << num(cy - s) << " L" << num(cx + s) << "," << num(cy + s) << " M"
            << num(cx - s) << "," << num(cy + s) << " L" << num(cx + s) << "," << num(cy - s) << "' stroke='" << it.b
            << "' stroke-width='1.2'/>\n";
        break;
      }
      case Item::Text:
        o << "<text x='" << num(X(it.v[0])) << "' y='" << num(Y(it.v[1])) << "' font-size='" << num(it.p) << "' fill='"
          << it.b << "'";
        if (!it.c.empty()) o << " text-anchor='" << it.c << "'";
        o << ">" << esc(it.a) << "</text>\n";
        break;
    }
  }
  o << "</g></svg>\n";
  if (legend_below_) {
    if (!legend_.empty()) o << render_legend(ox + ml, ox + w - mr, oy + mt + ph + 40);
    o << "</g>\n";
    return o.str();
  }
  std::size_t longest = 0;
  for (const auto& entry : legend_) longest = std::max(longest, entry.first.size());
  const double lx = ox + ml + pw - std::max(150.0, 26.0 + 5.8 * static_cast<double>(longest));
  double ly = legend_bottom_ ? oy + mt + ph - 6 - 14.0 * static_cast<double>(legend_.size()) + 14 : oy + mt + 14;
  if (!legend_.empty())
    o << "<rect x='" << num(lx - 4) << "' y='" << num(ly - 12) << "' width='" << num(ox + ml + pw - lx) << "' height='"
      << num(14.0 * static_cast<double>(legend_.size()) + 4) << "' fill='#fff' fill-opacity='0.85' stroke='#ccc'/>";
  for (const auto& [label, ck] : legend_) {
    legend_key(o, lx, ly, ck.first, ck.second);
    o << "<text x='" << num(ck.second == "note" ? lx : lx + 18) << "' y='" << num(ly) << "' font-size='10'>"
      << esc(label) << "</text>\n";
    ly += 14;
  }
  o << "</g>\n";
  return o.str();
}

SvgFigure::SvgFigure(int cols, int rows, double panel_w, double panel_h)
    : cols_(cols), rows_(rows), pw_(panel_w), ph_(panel_h) {}

void SvgFigure::title(std::string title, std::string subtitle) {
  title_ = std::move(title);
  subtitle_ = std::move(subtitle);
}

double SvgFigure::row_h(int r) const {
  return r >= 0 && static_cast<std::size_t>(r) < row_h_.size() ? row_h_[static_cast<std::size_t>(r)] : ph_;
}

std::vector<std::string> SvgFigure::subtitle_lines() const {
  std::vector<std::string> out;
  for (std::size_t at = 0; !subtitle_.empty() && at <= subtitle_.size();) {
    const std::size_t nl = std::min(subtitle_.find('\n', at), subtitle_.size());
    out.push_back(subtitle_.substr(at, nl - at));
    at = nl + 1;
  }
  return out;
}

double SvgFigure::header_h() const {
  if (title_.empty() && subtitle_.empty()) return 0.0;
  const std::size_t n = subtitle_lines().size();
  return n == 0 ? 30.0 : 48.0 + 14.0 * static_cast<double>(n - 1);
}

SvgPanel& SvgFigure::add(SvgPanel p) {
  panels_.push_back(std::move(p));
  return panels_.back();
}

std::string SvgFigure::str() const {
  std::ostringstream o;
  double total_h = header_h();
  for (int r = 0; r < rows_; ++r) total_h += row_h(r);
  o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << num(cols_ * pw_) << "' height='" << num(total_h)
    << "' font-family='sans-serif'>\n<rect width='100%' height='100%' fill='#fff'/>\n";
  if (!title_.empty())
    o << "<text x='" << num(cols_ * pw_ / 2) << "' y='20' text-anchor='middle' font-size='15' font-weight='bold'>"
      << esc(title_) << "</text>\n";
  double sy = title_.empty() ? 20 : 38;
  for (const std::string& line : subtitle_lines()) {
    o << "<text x='" << num(cols_ * pw_ / 2) << "' y='" << num(sy)
      << "' text-anchor='middle' font-size='11' fill='#444'>" << esc(line) << "</text>\n";
    sy += 14;
  }
  for (std::size_t i = 0; i < panels_.size(); ++i) {
    const int c = static_cast<int>(i) % cols_, r = static_cast<int>(i) / cols_;
    double y = header_h();
    for (int k = 0; k < r; ++k) y += row_h(k);
    o << panels_[i].render(c * pw_, y, pw_, row_h(r));
  }
  o << "</svg>\n";
  return o.str();
}

bool SvgFigure::write(const std::string& path) const {
  std::ofstream f(path);
  f << str();
  return static_cast<bool>(f);
}

}  // namespace boundloc::report
