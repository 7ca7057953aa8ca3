// SPDX-License-Identifier: Apache-2.0
#pragma once
/// A small SVG plot writer for reports: data coordinates mapped to a panel,
/// rectangles, polylines, markers, axes with ticks, a legend, several panels.
#include <string>
#include <vector>

namespace boundloc::report {

/// One panel (axes) of a figure, in data coordinates.
class SvgPanel {
 public:
  SvgPanel(double x_min, double x_max, double y_min, double y_max, std::string title, std::string x_label,
           std::string y_label, bool equal_aspect = false);
  /// Axis-aligned rectangle [x0,x1] x [y0,y1]; `opacity` is the fill's, `stroke_opacity` the outline's.
  void rect(double x0, double x1, double y0, double y1, const std::string& fill, const std::string& stroke,
            double opacity = 0.5, double stroke_opacity = 1.0);
  /// Filled area between the curves lo(x) and hi(x) (same length as xs; NaN breaks the band).
  void band(const std::vector<double>& xs, const std::vector<double>& lo, const std::vector<double>& hi,
            const std::string& fill, double opacity = 0.3);
  /// Polyline through the points (NaN breaks the line).
  void line(const std::vector<double>& xs, const std::vector<double>& ys, const std::string& stroke, double width = 1.5,
            const std::string& dash = "");
  /// Marker: "o" circle, "." filled dot, "x" cross, "+" plus, "s" square, "^" triangle,
  /// "^o" triangle outline (what it surrounds stays visible).
  void marker(double x, double y, const std::string& shape, const std::string& color, double size = 4.0);
  /// Text at (x, y); `anchor` "start" (default), "middle" or "end".
  void text(double x, double y, const std::string& s, const std::string& color = "#000", double size = 11.0,
            const std::string& anchor = "");
  /// Legend entry; kind "line", "dash", "line:<dasharray>" (a line with the dash pattern the curve
  /// uses, e.g. "line:6,3"), "rect", a marker shape ("o", ".", "s", "^", "^o", "x", "+"), or
  /// "note" (the label alone, no key).
  void legend(const std::string& label, const std::string& color, const std::string& kind = "line");
  /// Where the legend goes: top right (default) or bottom right of the plot area.
  void legend_bottom(bool bottom) { legend_bottom_ = bottom; }
  /// Puts the legend below the axes, outside the plot area (entries in rows): it never
  /// hides data. The panel's bottom margin grows by the legend's rows.
  void legend_below(bool below) { legend_below_ = below; }
  /// Tick labels with only the decimals the tick step needs (1, 0.5, 0.25), not two.
  void compact_ticks(bool compact) { compact_ticks_ = compact; }
  /// Tick steps in data units (0 keeps the automatic step of about six ticks).
  void tick_steps(double x_step, double y_step) {
    x_step_ = x_step;
    y_step_ = y_step;
  }

  /// Renders into a group at pixel offset (ox, oy) with pixel size (w, h).
  [[nodiscard]] std::string render(double ox, double oy, double w, double h) const;

 private:
  struct Item {
    enum Kind { Rect, Line, Marker, Text, Band } kind;
    std::vector<double> v;
    std::string a, b, c;
    double p = 0, q = 0;
    std::vector<double> w;  // band: upper curve
  };
  [[nodiscard]] std::string tick_label(double t, double step) const;
  [[nodiscard]] std::string render_legend(double x_left, double x_right, double y_top) const;
  double x0_, x1_, y0_, y1_;
  std::string title_, xl_, yl_;
  bool equal_;
  bool legend_bottom_ = false, legend_below_ = false, compact_ticks_ = false;
  double x_step_ = 0, y_step_ = 0;
  std::vector<Item> items_;
  std::vector<std::pair<std::string, std::pair<std::string, std::string>>> legend_;
};

/// A figure of panels laid out in a grid; writes a standalone SVG file.
class SvgFigure {
 public:
  SvgFigure(int cols, int rows, double panel_w = 420, double panel_h = 360);
  SvgPanel& add(SvgPanel p);
  /// A figure title (bold) and an optional subtitle above the panels ('\n' starts another
  /// subtitle line); the figure grows by their height. Keep each line within the figure
  /// width (about 9 px a character of the title, 6.6 of the subtitle).
  void title(std::string title, std::string subtitle = "");
  /// Heights of the rows in pixels (one per row; missing rows keep panel_h).
  void row_heights(std::vector<double> h) { row_h_ = std::move(h); }
  /// Writes the file; returns false on an I/O error.
  [[nodiscard]] bool write(const std::string& path) const;
  [[nodiscard]] std::string str() const;

 private:
  [[nodiscard]] double row_h(int r) const;
  [[nodiscard]] double header_h() const;
  [[nodiscard]] std::vector<std::string> subtitle_lines() const;
  int cols_, rows_;
  double pw_, ph_;
  std::string title_, subtitle_;
  std::vector<double> row_h_;
  std::vector<SvgPanel> panels_;
};

}  // namespace boundloc::report
