// Inline SVG line charts (see svg_chart.hpp).
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "siloscope/compare/svg_chart.hpp"

namespace siloscope::compare {
namespace {

// Margins of a panel's plot area, px: room for the tick labels and the axis labels.
constexpr double kLeft = 78, kRight = 18, kTop = 14, kBottom = 46, kTitle = 26;

std::string number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f", v);
  return buffer;
}

std::string tick_label(double v, double step) {
  if (std::abs(v) < 1e-9 * step) v = 0.0;
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*f",
                step >= 1 ? 0 : static_cast<int>(std::ceil(-std::log10(step))), v);
  if (std::abs(v) >= 1e5 || (v != 0 && std::abs(v) < 1e-3))
    std::snprintf(buffer, sizeof buffer, "%.3g", v);
  return buffer;
}

struct Frame {
  double left, top, width, height;
  const ChartPanel& panel;
  double x(double v) const {
    return left + width * (v - panel.x_min) / (panel.x_max - panel.x_min);
  }
  double y(double v) const {
    return top + height * (panel.y_max - v) / (panel.y_max - panel.y_min);
  }
};

void draw_series(std::ostringstream& out, const Frame& f, const ChartSeries& s) {
  const std::size_t n = std::min(s.x.size(), s.y.size());
  const std::string dash = s.dash.empty() ? "" : " stroke-dasharray=\"" + s.dash + "\"";
  if (s.line) {
    std::string points;
    auto flush = [&] {
      if (points.find(' ') != std::string::npos)
        out << "<polyline fill=\"none\" stroke=\"" << s.colour << "\" stroke-width=\"1.8\"" << dash
            << " points=\"" << points << "\"/>\n";
      points.clear();
    };
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
        flush();
        continue;
      }
      if (!points.empty()) points += ' ';
      points += number(f.x(s.x[i])) + "," + number(f.y(s.y[i]));
    }
    flush();
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
    const double cx = f.x(s.x[i]), cy = f.y(s.y[i]);
    if (i < s.error.size() && std::isfinite(s.error[i]) && s.error[i] > 0) {
      const double lo = f.y(s.y[i] - s.error[i]), hi = f.y(s.y[i] + s.error[i]);
      out << "<path stroke=\"" << s.colour << "\" stroke-width=\"1\" fill=\"none\" d=\"M"
          << number(cx) << "," << number(lo) << "V" << number(hi) << "M" << number(cx - 3) << ","
          << number(lo) << "h6M" << number(cx - 3) << "," << number(hi) << "h6\"/>\n";
    }
    if (s.markers)
      out << "<circle cx=\"" << number(cx) << "\" cy=\"" << number(cy) << "\" r=\"2.6\" fill=\""
          << s.colour << "\"/>\n";
  }
}

void draw_legend(std::ostringstream& out, const Frame& f) {
  double y = f.top + 16;
  std::ostringstream entries;
  std::size_t count = 0, longest = 0;
  for (const ChartSeries& s : f.panel.series) {
    if (s.label.empty()) continue;
    const double x = f.left + 12;
    if (s.line)
      entries << "<line x1=\"" << number(x) << "\" y1=\"" << number(y - 4) << "\" x2=\""
              << number(x + 26) << "\" y2=\"" << number(y - 4) << "\" stroke=\"" << s.colour
              << "\" stroke-width=\"1.8\""
              << (s.dash.empty() ? "" : " stroke-dasharray=\"" + s.dash + "\"") << "/>\n";
    if (s.markers)
      entries << "<circle cx=\"" << number(x + 13) << "\" cy=\"" << number(y - 4)
              << "\" r=\"2.6\" fill=\"" << s.colour << "\"/>\n";
    entries << "<text x=\"" << number(x + 34) << "\" y=\"" << number(y) << "\">"
            << xml_escape(s.label) << "</text>\n";
    longest = std::max(longest, s.label.size());
    y += 17;
    ++count;
  }
  if (count == 0) return;
  // The box is sized for the longest label at about 6.6 px a character of the 12 px font.
  out << "<rect x=\"" << number(f.left + 4) << "\" y=\"" << number(f.top + 3) << "\" width=\""
      << number(44 + 6.6 * static_cast<double>(longest)) << "\" height=\""
      << number(17.0 * count + 6)
      << "\" fill=\"#ffffff\" fill-opacity=\"0.9\" stroke=\"#bbbbbb\"/>\n"
      << entries.str();
}

void draw_panel(std::ostringstream& out, const Frame& f, const std::string& clip) {
  const ChartPanel& p = f.panel;
  if (!(p.x_max > p.x_min) || !(p.y_max > p.y_min) || !std::isfinite(p.x_max - p.x_min) ||
      !std::isfinite(p.y_max - p.y_min))
    throw std::invalid_argument("chart panel '" + p.y_label + "': empty or non-finite axis range");
  out << "<g class=\"panel\">\n<clipPath id=\"" << clip << "\"><rect x=\"" << number(f.left)
      << "\" y=\"" << number(f.top) << "\" width=\"" << number(f.width) << "\" height=\""
      << number(f.height) << "\"/></clipPath>\n";
  out << "<rect x=\"" << number(f.left) << "\" y=\"" << number(f.top) << "\" width=\""
      << number(f.width) << "\" height=\"" << number(f.height)
      << "\" fill=\"#ffffff\" stroke=\"#444444\"/>\n";
  const std::vector<double> xt = nice_ticks(p.x_min, p.x_max), yt = nice_ticks(p.y_min, p.y_max, 5);
  const double xs = xt.size() > 1 ? xt[1] - xt[0] : 1.0, ys = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
  for (double t : xt) {
    const double x = f.x(t);
    out << "<line class=\"grid\" x1=\"" << number(x) << "\" y1=\"" << number(f.top) << "\" x2=\""
        << number(x) << "\" y2=\"" << number(f.top + f.height) << "\"/>\n"
        << "<text x=\"" << number(x) << "\" y=\"" << number(f.top + f.height + 16)
        << "\" text-anchor=\"middle\">" << tick_label(t, xs) << "</text>\n";
  }
  for (double t : yt) {
    const double y = f.y(t);
    out << "<line class=\"grid\" x1=\"" << number(f.left) << "\" y1=\"" << number(y) << "\" x2=\""
        << number(f.left + f.width) << "\" y2=\"" << number(y) << "\"/>\n"
        << "<text x=\"" << number(f.left - 6) << "\" y=\"" << number(y + 4)
        << "\" text-anchor=\"end\">" << tick_label(t, ys) << "</text>\n";
  }
  out << "<text class=\"axis-label\" x=\"" << number(f.left + f.width / 2) << "\" y=\""
      << number(f.top + f.height + 36) << "\" text-anchor=\"middle\">" << xml_escape(p.x_label)
      << "</text>\n";
  const double ly = f.top + f.height / 2;
  out << "<text class=\"axis-label\" x=\"" << number(f.left - 56) << "\" y=\"" << number(ly)
      << "\" text-anchor=\"middle\" transform=\"rotate(-90 " << number(f.left - 56) << " "
      << number(ly) << ")\">" << xml_escape(p.y_label) << "</text>\n";
  out << "<g clip-path=\"url(#" << clip << ")\">\n";
  for (double m : p.x_marks)
    if (std::isfinite(m))
      out << "<line x1=\"" << number(f.x(m)) << "\" y1=\"" << number(f.top) << "\" x2=\""
          << number(f.x(m)) << "\" y2=\"" << number(f.top + f.height)
          << "\" stroke=\"#999999\" stroke-dasharray=\"4 3\"/>\n";
  if (p.zero_line && p.y_min < 0 && p.y_max > 0)
    out << "<line x1=\"" << number(f.left) << "\" y1=\"" << number(f.y(0)) << "\" x2=\""
        << number(f.left + f.width) << "\" y2=\"" << number(f.y(0)) << "\" stroke=\"#777777\"/>\n";
  for (const ChartSeries& s : p.series) draw_series(out, f, s);
  out << "</g>\n";
  if (p.legend) draw_legend(out, f);
  out << "</g>\n";
}

}  // namespace

std::string xml_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  return out;
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> ticks;
  if (!(hi > lo) || !std::isfinite(hi - lo)) return ticks;
  const double raw = (hi - lo) / std::max(1, target);
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  double step = power;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * power >= raw) {
      step = m * power;
      break;
    }
  for (double t = std::ceil(lo / step - 1e-9) * step; t <= hi + 1e-9 * step; t += step)
    ticks.push_back(t);
  return ticks;
}

std::string render_svg(const Chart& chart) {
  double height = chart.title.empty() ? 0 : kTitle;
  for (const ChartPanel& p : chart.panels) height += p.height;
  std::ostringstream out;
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << number(chart.width)
      << "\" height=\"" << number(height) << "\" viewBox=\"0 0 " << number(chart.width) << " "
      << number(height) << "\" role=\"img\" aria-label=\"" << xml_escape(chart.title) << "\">\n";
  double top = 0;
  if (!chart.title.empty()) {
    out << "<text class=\"title\" x=\"" << number(chart.width / 2)
        << "\" y=\"18\" text-anchor=\"middle\">" << xml_escape(chart.title) << "</text>\n";
    top = kTitle;
  }
  for (std::size_t i = 0; i < chart.panels.size(); ++i) {
    const ChartPanel& p = chart.panels[i];
    const Frame f{kLeft, top + kTop, chart.width - kLeft - kRight, p.height - kTop - kBottom, p};
    draw_panel(out, f, chart.id + "-clip" + std::to_string(i));
    top += p.height;
  }
  out << "</svg>\n";
  return out.str();
}

}  // namespace siloscope::compare
