// A small self-contained SVG line-plot writer for csrbf-bench (no plotting
// stack to install): axes with "nice" ticks, optional log10 x and y axes,
// one polyline with markers per series, a legend to the right.
//
// Layout is fixed and public (kMargin* below) so that tests can check where a
// data point lands: the plot area spans x in [kMarginLeft, width -
// kMarginRight] and y in [kMarginTop, height - kMarginBottom], the axis range
// is the data range widened to the enclosing ticks (linear) or whole decades
// (log), or the range the caller fixed. Points that are not finite, or not
// > 0 on a log axis, are skipped (never drawn at a bogus place).
//
// Output is well-formed XML (text is escaped); every marker is a <circle>,
// <rect> or <path> carrying data-x / data-y attributes with the data value.
// Thread-compatible.
#ifndef CSRBF_TOOLS_BENCH_SVG_PLOT_H_
#define CSRBF_TOOLS_BENCH_SVG_PLOT_H_

#include <string>
#include <vector>

namespace csrbf::bench {

struct PlotSeries {
  std::string name;
  std::vector<double> x, y;  // same length
  bool line = true;          // join the points (false: markers only)
};

struct PlotOptions {
  std::string title, x_label, y_label;
  bool log_x = false, log_y = false;
  int width = 720, height = 440;
  // Fixed axis range when lo < hi; otherwise derived from the data.
  double x_lo = 0, x_hi = 0, y_lo = 0, y_hi = 0;
};

inline constexpr double kMarginLeft = 70, kMarginRight = 200, kMarginTop = 36,
                        kMarginBottom = 52;

class SvgPlot {
 public:
  explicit SvgPlot(PlotOptions options) : opt_(std::move(options)) {}
  void Add(PlotSeries s) { series_.push_back(std::move(s)); }
  // Computes the axes and returns the document.
  std::string Render();

  // Valid after Render(): pixel coordinates of a data value.
  double MapX(double x) const;
  double MapY(double y) const;
  double x_lo() const { return xr_.lo; }
  double x_hi() const { return xr_.hi; }
  double y_lo() const { return yr_.lo; }
  double y_hi() const { return yr_.hi; }

 private:
  struct Range {
    double lo = 0, hi = 1;
    std::vector<double> ticks;
    bool log = false;
  };
  static Range MakeRange(std::vector<double> values, bool log, double fixed_lo, double fixed_hi);

  PlotOptions opt_;
  std::vector<PlotSeries> series_;
  Range xr_, yr_;
};

// Escapes & < > " ' for XML text and attribute values.
std::string XmlEscape(const std::string& s);

// "Nice" tick positions covering [lo, hi] (1, 2 or 5 times a power of ten,
// about `target` of them), for linear axes. Empty for a non-finite range.
std::vector<double> NiceTicks(double lo, double hi, int target);

}  // namespace csrbf::bench

#endif  // CSRBF_TOOLS_BENCH_SVG_PLOT_H_
