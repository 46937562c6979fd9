#include "tools/bench/svg_plot.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "tests/bench/xml_check.h"

namespace csrbf::bench {
namespace {

using test::CheckXml;
using test::XmlElement;

// The markers (elements carrying data-x) in document order.
std::vector<XmlElement> Markers(const std::string& svg) {
  std::vector<XmlElement> all, out;
  EXPECT_EQ(CheckXml(svg, &all), "");
  for (const XmlElement& e : all)
    if (e.attributes.count("data-x")) out.push_back(e);
  return out;
}

TEST(SvgPlot, IsWellFormedWithEscapedText) {
  SvgPlot p({"a < b & \"c\"", "x <units>", "y & z", false, false});
  p.Add({"series <1> & 'two'", {1, 2, 3}, {4, 5, 6}});
  const std::string svg = p.Render();
  std::vector<XmlElement> els;
  EXPECT_EQ(CheckXml(svg, &els), "");
  EXPECT_EQ(els.front().name, "svg");
  EXPECT_NE(svg.find("a &lt; b &amp; &quot;c&quot;"), std::string::npos);
  EXPECT_NE(svg.find("series &lt;1&gt; &amp; &apos;two&apos;"), std::string::npos);
}

TEST(SvgPlot, CheckerRejectsBrokenXml) {
  std::vector<XmlElement> els;
  EXPECT_NE(CheckXml("<svg><g></svg>", &els), "");
  EXPECT_NE(CheckXml("<svg a=1/>", &els), "");
  EXPECT_NE(CheckXml("<svg>a & b</svg>", &els), "");
  EXPECT_EQ(CheckXml("<svg><g a=\"1\"/>t &amp; u</svg>", &els), "");
}

TEST(SvgPlot, LinearPointsLandWhereTheyShould) {
  PlotOptions o{"t", "x", "y", false, false};
  o.width = 600;
  o.height = 400;
  o.x_lo = 0;
  o.x_hi = 10;
  o.y_lo = 20;
  o.y_hi = 40;
  SvgPlot p(o);
  p.Add({"s", {0, 5, 10}, {20, 30, 40}});
  const std::vector<XmlElement> m = Markers(p.Render());
  ASSERT_EQ(m.size(), 3u);
  const double left = kMarginLeft, right = 600 - kMarginRight;
  const double bottom = 400 - kMarginBottom, top = kMarginTop;
  const double want_x[] = {left, (left + right) / 2, right};
  const double want_y[] = {bottom, (bottom + top) / 2, top};
  for (int i = 0; i < 3; ++i) {
    ASSERT_EQ(m[size_t(i)].name, "circle");
    EXPECT_NEAR(std::atof(m[size_t(i)].attributes.at("cx").c_str()), want_x[i], 0.01);
    EXPECT_NEAR(std::atof(m[size_t(i)].attributes.at("cy").c_str()), want_y[i], 0.01);
  }
}

TEST(SvgPlot, LogAxisIsLogarithmicAndWidenedToDecades) {
  SvgPlot p({"t", "x", "y", true, false});
  p.Add({"s", {2, 20, 200}, {1, 2, 3}});
  const std::vector<XmlElement> m = Markers(p.Render());
  EXPECT_DOUBLE_EQ(p.x_lo(), 1);
  EXPECT_DOUBLE_EQ(p.x_hi(), 1000);
  ASSERT_EQ(m.size(), 3u);
  // Equal ratios give equal pixel steps.
  const double x0 = std::atof(m[0].attributes.at("cx").c_str());
  const double x1 = std::atof(m[1].attributes.at("cx").c_str());
  const double x2 = std::atof(m[2].attributes.at("cx").c_str());
  EXPECT_NEAR(x1 - x0, x2 - x1, 0.02);
  EXPECT_NEAR(x0, p.MapX(2), 0.01);
  EXPECT_NEAR(p.MapX(std::sqrt(1000.0)), (kMarginLeft + 720 - kMarginRight) / 2, 1e-6);
}

TEST(SvgPlot, AutoRangeCoversDataWithNiceEnds) {
  SvgPlot p({"t", "x", "y", false, false});
  p.Add({"s", {3, 7.5}, {41.3, 58.9}});
  p.Add({"t", {1}, {50}});
  (void)p.Render();
  EXPECT_LE(p.x_lo(), 1);
  EXPECT_GE(p.x_hi(), 7.5);
  EXPECT_LE(p.y_lo(), 41.3);
  EXPECT_GE(p.y_hi(), 58.9);
  EXPECT_DOUBLE_EQ(p.y_lo(), 40);
  EXPECT_DOUBLE_EQ(p.y_hi(), 60);
}

TEST(SvgPlot, SkipsUnplottablePoints) {
  SvgPlot p({"t", "x", "y", true, false});
  p.Add({"s", {-1, 0, NAN, 10, 100}, {1, 1, 1, INFINITY, 2}});
  const std::vector<XmlElement> m = Markers(p.Render());
  ASSERT_EQ(m.size(), 1u);  // only (100, 2)
  EXPECT_EQ(m[0].attributes.at("data-x"), "100");
}

TEST(SvgPlot, MarkersCycleShapesPerSeries) {
  SvgPlot p({"t", "x", "y", false, false});
  for (int k = 0; k < 4; ++k) p.Add({std::to_string(k), {1, 2}, {double(k), double(k + 1)}});
  const std::vector<XmlElement> m = Markers(p.Render());
  ASSERT_EQ(m.size(), 8u);
  EXPECT_EQ(m[0].name, "circle");
  EXPECT_EQ(m[2].name, "rect");
  EXPECT_EQ(m[4].name, "path");
}

TEST(NiceTicks, StepsAreOneTwoFive) {
  std::vector<double> t = NiceTicks(0, 1, 5);
  ASSERT_GE(t.size(), 2u);
  EXPECT_DOUBLE_EQ(t.front(), 0);
  EXPECT_NEAR(t[1] - t[0], 0.2, 1e-12);
  EXPECT_GE(t.back(), 1 - 1e-12);
  t = NiceTicks(13, 87, 6);
  EXPECT_NEAR(t[1] - t[0], 20, 1e-12);
  EXPECT_LE(t.front(), 13);
  EXPECT_GE(t.back(), 87);
  EXPECT_TRUE(NiceTicks(1, 1, 5).empty());
  EXPECT_TRUE(NiceTicks(0, NAN, 5).empty());
}

}  // namespace
}  // namespace csrbf::bench
