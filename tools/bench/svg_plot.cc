#include "tools/bench/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace csrbf::bench {
namespace {

const char* const kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                               "#8c564b", "#e377c2", "#17becf", "#7f7f7f", "#bcbd22"};
constexpr int kColorCount = sizeof(kColors) / sizeof(kColors[0]);

std::string Num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}

std::string TickLabel(double v) {
  char b[32];
  const double a = std::fabs(v);
  if (a != 0 && (a >= 1e6 || a < 1e-3)) std::snprintf(b, sizeof b, "%.0e", v);
  else std::snprintf(b, sizeof b, "%g", v);
  return b;
}

bool Usable(double v, bool log) { return std::isfinite(v) && (!log || v > 0); }

// Marker shape k (cycled) centred at (px, py).
std::string Marker(int k, double px, double py, const char* color, double dx, double dy) {
  const std::string data = " data-x=\"" + TickLabel(dx) + "\" data-y=\"" + TickLabel(dy) + "\"";
  const double r = 3.5;
  switch (k % 4) {
    case 0:
      return "<circle cx=\"" + Num(px) + "\" cy=\"" + Num(py) + "\" r=\"" + Num(r) +
             "\" fill=\"" + color + "\"" + data + "/>\n";
    case 1:
      return "<rect x=\"" + Num(px - r) + "\" y=\"" + Num(py - r) + "\" width=\"" + Num(2 * r) +
             "\" height=\"" + Num(2 * r) + "\" fill=\"" + color + "\"" + data + "/>\n";
    case 2:
      return "<path d=\"M" + Num(px) + " " + Num(py - r - 1) + " L" + Num(px + r + 1) + " " +
             Num(py + r) + " L" + Num(px - r - 1) + " " + Num(py + r) + " Z\" fill=\"" + color +
             "\"" + data + "/>\n";
    default:
      return "<path d=\"M" + Num(px) + " " + Num(py - r - 1) + " L" + Num(px + r + 1) + " " +
             Num(py) + " L" + Num(px) + " " + Num(py + r + 1) + " L" + Num(px - r - 1) + " " +
             Num(py) + " Z\" fill=\"" + color + "\"" + data + "/>\n";
  }
}

}  // namespace

std::string XmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

std::vector<double> NiceTicks(double lo, double hi, int target) {
  std::vector<double> t;
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(hi > lo) || target < 1) return t;
  const double raw = (hi - lo) / target;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  double step = p;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * p;
    if (step >= raw) break;
  }
  const double first = std::floor(lo / step + 1e-9) * step;
  for (double v = first; v <= hi + step * 0.5 + 1e-12 && t.size() < 100; v += step)
    t.push_back(std::fabs(v) < step * 1e-9 ? 0.0 : v);
  // The last tick must cover hi.
  while (!t.empty() && t.back() < hi - step * 1e-9) t.push_back(t.back() + step);
  return t;
}

SvgPlot::Range SvgPlot::MakeRange(std::vector<double> v, bool log, double flo, double fhi) {
  Range r;
  r.log = log;
  if (flo < fhi && Usable(flo, log) && Usable(fhi, log)) {
    r.lo = flo;
    r.hi = fhi;
  } else {
    v.erase(std::remove_if(v.begin(), v.end(), [log](double d) { return !Usable(d, log); }),
            v.end());
    if (v.empty()) {
      r.lo = log ? 1 : 0;
      r.hi = log ? 10 : 1;
    } else {
      r.lo = *std::min_element(v.begin(), v.end());
      r.hi = *std::max_element(v.begin(), v.end());
    }
    if (log) {
      r.lo = std::pow(10.0, std::floor(std::log10(r.lo) + 1e-9));
      r.hi = std::pow(10.0, std::ceil(std::log10(r.hi) - 1e-9));
      if (!(r.hi > r.lo)) r.hi = r.lo * 10;
    } else {
      if (!(r.hi > r.lo)) {
        const double pad = r.lo == 0 ? 1 : std::fabs(r.lo) * 0.1;
        r.lo -= pad;
        r.hi += pad;
      }
      std::vector<double> t = NiceTicks(r.lo, r.hi, 6);
      if (t.size() >= 2) {
        r.lo = t.front();
        r.hi = t.back();
      }
    }
  }
  if (log) {
    const double a = std::log10(r.lo), b = std::log10(r.hi);
    const int da = int(std::ceil(a - 1e-9)), db = int(std::floor(b + 1e-9));
    for (int d = da; d <= db; ++d) r.ticks.push_back(std::pow(10.0, d));
    if (r.ticks.size() < 3) {  // few decades: add 2x and 5x ticks
      std::vector<double> more;
      for (int d = int(std::floor(a)); d <= int(std::ceil(b)); ++d)
        for (double m : {1.0, 2.0, 5.0}) {
          const double v = m * std::pow(10.0, d);
          if (v >= r.lo * (1 - 1e-9) && v <= r.hi * (1 + 1e-9)) more.push_back(v);
        }
      r.ticks = more;
    }
  } else {
    for (double t : NiceTicks(r.lo, r.hi, 6))
      if (t >= r.lo - 1e-12 * std::fabs(r.hi - r.lo) && t <= r.hi + 1e-12 * std::fabs(r.hi - r.lo))
        r.ticks.push_back(t);
  }
  return r;
}

double SvgPlot::MapX(double x) const {
  const double w = opt_.width - kMarginLeft - kMarginRight;
  const double f = xr_.log ? (std::log10(x) - std::log10(xr_.lo)) /
                                 (std::log10(xr_.hi) - std::log10(xr_.lo))
                           : (x - xr_.lo) / (xr_.hi - xr_.lo);
  return kMarginLeft + f * w;
}

double SvgPlot::MapY(double y) const {
  const double h = opt_.height - kMarginTop - kMarginBottom;
  const double f = yr_.log ? (std::log10(y) - std::log10(yr_.lo)) /
                                 (std::log10(yr_.hi) - std::log10(yr_.lo))
                           : (y - yr_.lo) / (yr_.hi - yr_.lo);
  return opt_.height - kMarginBottom - f * h;
}

std::string SvgPlot::Render() {
  std::vector<double> xs, ys;
  for (const PlotSeries& s : series_) {
    const size_t n = std::min(s.x.size(), s.y.size());
    for (size_t i = 0; i < n; ++i)
      if (Usable(s.x[i], opt_.log_x) && Usable(s.y[i], opt_.log_y)) {
        xs.push_back(s.x[i]);
        ys.push_back(s.y[i]);
      }
  }
  xr_ = MakeRange(xs, opt_.log_x, opt_.x_lo, opt_.x_hi);
  yr_ = MakeRange(ys, opt_.log_y, opt_.y_lo, opt_.y_hi);
  const double W = opt_.width, H = opt_.height;
  const double x0 = kMarginLeft, x1 = W - kMarginRight, y0 = H - kMarginBottom, y1 = kMarginTop;
  std::string o;
  o += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  o += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(opt_.width) +
       "\" height=\"" + std::to_string(opt_.height) + "\" viewBox=\"0 0 " +
       std::to_string(opt_.width) + " " + std::to_string(opt_.height) +
       "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  o += "<rect x=\"0\" y=\"0\" width=\"" + Num(W) + "\" height=\"" + Num(H) + "\" fill=\"white\"/>\n";
  o += "<text x=\"" + Num((x0 + x1) / 2) + "\" y=\"20\" text-anchor=\"middle\" font-size=\"14\">" +
       XmlEscape(opt_.title) + "</text>\n";
  // Grid and ticks.
  for (double t : xr_.ticks) {
    const double px = MapX(t);
    o += "<line x1=\"" + Num(px) + "\" y1=\"" + Num(y0) + "\" x2=\"" + Num(px) + "\" y2=\"" +
         Num(y1) + "\" stroke=\"#e0e0e0\"/>\n";
    o += "<text x=\"" + Num(px) + "\" y=\"" + Num(y0 + 16) + "\" text-anchor=\"middle\">" +
         XmlEscape(TickLabel(t)) + "</text>\n";
  }
  for (double t : yr_.ticks) {
    const double py = MapY(t);
    o += "<line x1=\"" + Num(x0) + "\" y1=\"" + Num(py) + "\" x2=\"" + Num(x1) + "\" y2=\"" +
         Num(py) + "\" stroke=\"#e0e0e0\"/>\n";
    o += "<text x=\"" + Num(x0 - 6) + "\" y=\"" + Num(py + 4) + "\" text-anchor=\"end\">" +
         XmlEscape(TickLabel(t)) + "</text>\n";
  }
  o += "<rect x=\"" + Num(x0) + "\" y=\"" + Num(y1) + "\" width=\"" + Num(x1 - x0) +
       "\" height=\"" + Num(y0 - y1) + "\" fill=\"none\" stroke=\"black\"/>\n";
  o += "<text x=\"" + Num((x0 + x1) / 2) + "\" y=\"" + Num(H - 12) + "\" text-anchor=\"middle\">" +
       XmlEscape(opt_.x_label + (opt_.log_x ? " (log scale)" : "")) + "</text>\n";
  o += "<text transform=\"translate(16," + Num((y0 + y1) / 2) +
       ") rotate(-90)\" text-anchor=\"middle\">" +
       XmlEscape(opt_.y_label + (opt_.log_y ? " (log scale)" : "")) + "</text>\n";
  // Series: clipped to the plot area so a fixed range cannot draw over the legend.
  o += "<clipPath id=\"area\"><rect x=\"" + Num(x0 - 5) + "\" y=\"" + Num(y1 - 5) +
       "\" width=\"" + Num(x1 - x0 + 10) + "\" height=\"" + Num(y0 - y1 + 10) + "\"/></clipPath>\n";
  for (size_t k = 0; k < series_.size(); ++k) {
    const PlotSeries& s = series_[k];
    const char* color = kColors[k % kColorCount];
    const size_t n = std::min(s.x.size(), s.y.size());
    o += "<g clip-path=\"url(#area)\">\n";
    if (s.line) {
      std::string pts;
      for (size_t i = 0; i < n; ++i)
        if (Usable(s.x[i], opt_.log_x) && Usable(s.y[i], opt_.log_y))
          pts += Num(MapX(s.x[i])) + "," + Num(MapY(s.y[i])) + " ";
      if (!pts.empty())
        o += "<polyline points=\"" + pts + "\" fill=\"none\" stroke=\"" + color +
             "\" stroke-width=\"1.6\"/>\n";
    }
    for (size_t i = 0; i < n; ++i)
      if (Usable(s.x[i], opt_.log_x) && Usable(s.y[i], opt_.log_y))
        o += Marker(int(k), MapX(s.x[i]), MapY(s.y[i]), color, s.x[i], s.y[i]);
    o += "</g>\n";
    // Legend entry.
    const double ly = y1 + 10 + 18 * double(k);
    o += "<line x1=\"" + Num(x1 + 12) + "\" y1=\"" + Num(ly) + "\" x2=\"" + Num(x1 + 36) +
         "\" y2=\"" + Num(ly) + "\" stroke=\"" + color + "\" stroke-width=\"1.6\"/>\n";
    o += "<text x=\"" + Num(x1 + 42) + "\" y=\"" + Num(ly + 4) + "\">" + XmlEscape(s.name) +
         "</text>\n";
  }
  o += "</svg>\n";
  return o;
}

}  // namespace csrbf::bench
