// Line charts as inline SVG text, for the self-contained HTML report: panels stacked in one
// figure, each with linear axes, ticks, labels, lines, points with error bars and a legend.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace siloscope::compare {

// '<', '>', '&', '"' and '\'' as character references: text that is safe in HTML and SVG, in
// element content and in attribute values.
std::string xml_escape(std::string_view text);

struct ChartSeries {
  std::string label;   // legend entry; empty: not in the legend
  std::string colour;  // CSS colour, e.g. "#d62728"
  std::string dash;    // SVG stroke-dasharray, empty for solid
  bool line = true;    // joined by a line (broken at non-finite values)
  bool markers = false;
  std::vector<double> x, y;
  std::vector<double> error;  // symmetric error bars in y (empty: none)
};

struct ChartPanel {
  double height = 300;  // px, plot area plus its margins
  std::string x_label, y_label;
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;
  std::vector<ChartSeries> series;
  std::vector<double> x_marks;  // dashed vertical lines (the fit window's ends)
  bool zero_line = false;       // a line at y = 0
  bool legend = true;           // top left, inside the plot area
};

struct Chart {
  std::string id;      // unique in the page: prefixes the ids of the clip paths
  double width = 760;  // px
  std::string title;   // above the first panel
  std::vector<ChartPanel> panels;
};

// One <svg> element with explicit width, height and viewBox. Points outside a panel's ranges are
// clipped to it. Throws std::invalid_argument for an empty or inverted range.
std::string render_svg(const Chart& chart);

// Tick positions for [lo, hi]: steps of 1, 2 or 5 times a power of ten, about `target` of them.
std::vector<double> nice_ticks(double lo, double hi, int target = 6);

}  // namespace siloscope::compare
