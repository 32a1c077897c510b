// gnuplot figures: PNG and SVG files are written (valid signatures, requested size), the paper's
// figures draw, bad input and a missing gnuplot are errors that leave no file.
#include "colloco/report/figures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "colloco/mujoco/filmstrip.hpp"
#include "support/run_command.hpp"

namespace colloco {
namespace {

namespace fs = std::filesystem;

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void expectValidFigure(const report::FigureFiles& files, int width) {
  ASSERT_FALSE(files.png.empty());
  ASSERT_FALSE(files.svg.empty());
  const mj::PngHeader h = mj::readPngHeader(files.png);
  EXPECT_EQ(h.width, width);
  EXPECT_GT(h.height, 100);
  // the PNG is not a blank page: a decoded image has dark (axis, text) and coloured pixels
  const mj::Image img = mj::readPng(files.png);
  int dark = 0;
  for (size_t i = 0; i + 2 < img.rgb.size(); i += 3)
    dark += img.rgb[i] < 100 && img.rgb[i + 1] < 100 && img.rgb[i + 2] < 100;
  EXPECT_GT(dark, 500);
  const std::string svg = slurp(files.svg);
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_NE(svg.find("<path"), std::string::npos);
}

TEST(Figures, TimeSeriesPlanVersusSimulation) {
  std::vector<double> t, hipPlan, hipSim, kneePlan, kneeSim;
  for (int i = 0; i <= 100; ++i) {
    t.push_back(0.01 * i);
    hipPlan.push_back(std::sin(3 * t.back()));
    hipSim.push_back(std::sin(3 * t.back()) + 0.02 * std::cos(20 * t.back()));
    kneePlan.push_back(std::cos(2 * t.back()));
    kneeSim.push_back(std::cos(2 * t.back()) - 0.01);
  }
  const report::Figure f = report::planVersusSimulation(
      "Joint angles", {"hip_flexion", "knee"}, t, {hipPlan, kneePlan}, t, {hipSim, kneeSim}, "rad");
  EXPECT_EQ(f.panels.size(), 2u);
  const std::string dir = test::makeTempDir("figures");
  report::FigureOptions o;
  o.width = 800;
  const report::FigureFiles files = report::plotFigure(dir + "/joint_angles", f, o);
  EXPECT_EQ(files.png, dir + "/joint_angles.png");
  EXPECT_EQ(files.svg, dir + "/joint_angles.svg");
  expectValidFigure(files, 800);
  // labels are literal (no enhanced-text subscripts): the joint name is in the SVG as written
  EXPECT_NE(slurp(files.svg).find("hip_flexion"), std::string::npos);
  // only the two outputs: the temporary folder is gone
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir)) entries += 1 + 0 * e.is_regular_file();
  EXPECT_EQ(entries, 2);
}

TEST(Figures, ControlsWithGapsAndQuotes) {
  std::vector<double> t = {0, 0.1, 0.2, 0.3, 0.4}, u = {0, 1, NAN, 2, 1}, w = {1, 1, 1, 1, 1};
  report::Figure f = report::timeSeries("Controls: it's \"τ\"", {"u'1", "u2"}, t, {u, w},
                                        "torque [N·m]", report::Series::Style::Steps);
  const std::string dir = test::makeTempDir("figures");
  report::FigureOptions o;
  o.svg = false;
  const report::FigureFiles files = report::plotFigure(dir + "/controls", f, o);
  EXPECT_TRUE(files.svg.empty());
  EXPECT_EQ(mj::readPngHeader(files.png).width, 900);
}

TEST(Figures, PaperFigures) {
  const std::string dir = test::makeTempDir("paper_figures");
  report::FigureOptions o;
  o.width = 700;
  expectValidFigure(report::plotFigure(dir + "/fig1", report::paperForceVelocity(), o), 700);
  expectValidFigure(report::plotFigure(dir + "/fig2", report::paperTensionLength(), o), 700);
  expectValidFigure(report::plotFigure(dir + "/fig3", report::paperActivationDynamics(), o), 700);

  // Fig. 1's curves: f_FV(0) = 1, f_FV(v_max) = 0, and above 1 when lengthening
  const report::Figure fv = report::paperForceVelocity();
  ASSERT_EQ(fv.panels.size(), 2u);
  const report::Series& slow = fv.panels[0].series[0];
  EXPECT_NEAR(slow.y.front(), 0.0, 1e-12);  // v = v_max
  for (size_t i = 0; i < slow.x.size(); ++i)
    if (std::abs(slow.x[i]) < 1e-12) {
      EXPECT_NEAR(slow.y[i], 1.0, 1e-12);
    }
  EXPECT_GT(slow.y.back(), 1.0);
  // Fig. 2 peaks at 1.1 l0
  const report::Figure tensionLength = report::paperTensionLength();
  const report::Series& tl = tensionLength.panels[0].series[0];
  const size_t peak = std::max_element(tl.y.begin(), tl.y.end()) - tl.y.begin();
  EXPECT_NEAR(tl.x[peak], 1.1, 0.01);

  std::vector<double> t, hip, knee;
  for (int i = 0; i <= 50; ++i) {
    t.push_back(0.004 * i);
    hip.push_back(-0.4 + 1.5 * t.back() / 0.2);
    knee.push_back(1.2 * std::sin(M_PI * t.back() / 0.2));
  }
  expectValidFigure(
      report::plotFigure(dir + "/fig10", report::paperKickAngles(t, hip, knee, t, hip, knee), o),
      700);
  const std::vector<std::string> muscles = {"iliopsoas", "glutei", "rectus_femoris", "vasti",
                                            "hamstrings"};
  std::vector<std::vector<double>> u(5), gamma(5);
  for (int m = 0; m < 5; ++m)
    for (double tt : t) {
      u[m].push_back(tt < 0.02 * (m + 1) ? 1.0 : 0.0);
      gamma[m].push_back(1.0 - std::exp(-7.0 * tt));
    }
  expectValidFigure(
      report::plotFigure(dir + "/fig11", report::paperExcitationCalcium(muscles, t, u, gamma), o),
      700);
}

TEST(Figures, ErrorsLeaveNoFile) {
  const std::string dir = test::makeTempDir("figures");
  report::Figure empty;
  EXPECT_THROW(report::plotFigure(dir + "/empty", empty), std::invalid_argument);
  report::Figure mismatch;
  mismatch.panels.resize(1);
  mismatch.panels[0].series.push_back(report::Series("a", {0, 1}, {0}));
  EXPECT_THROW(report::plotFigure(dir + "/mismatch", mismatch), std::invalid_argument);
  report::Figure allNan;
  allNan.panels.resize(1);
  allNan.panels[0].series.push_back(report::Series("a", {0, 1}, {NAN, NAN}));
  EXPECT_THROW(report::plotFigure(dir + "/nan", allNan), std::invalid_argument);

  report::Figure ok;
  ok.panels.resize(1);
  ok.panels[0].series.push_back(report::Series("a", {0, 1}, {0, 1}));
  report::FigureOptions missing;
  missing.gnuplot = "/nonexistent/gnuplot";
  try {
    report::plotFigure(dir + "/ok", ok, missing);
    ADD_FAILURE() << "expected a FigureError";
  } catch (const report::FigureError& e) {
    EXPECT_NE(std::string(e.what()).find("gnuplot"), std::string::npos) << e.what();
  }
  EXPECT_THROW(report::plotFigure(dir + "/no/such/folder/fig", ok), report::FigureError);
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(Figures, PlanAndSimulationStylesAndTwelveDistinctColours) {
  const report::Series plan = report::planSeries("plan", {0, 1}, {0, 1});
  const report::Series sim = report::simulationSeries("MuJoCo", {0, 1}, {0, 1});
  EXPECT_TRUE(plan.dashed);
  EXPECT_FALSE(sim.dashed);
  EXPECT_LT(plan.width, sim.width);
  EXPECT_NE(plan.color, sim.color);
  std::set<std::string> colours;
  for (int i = 0; i < report::kSeriesColors; ++i) {
    colours.insert(report::seriesColor(i));
    // the plan's tone of a colour is darker in every channel that is not already black
    const std::string c = report::seriesColor(i), d = report::planColor(i);
    ASSERT_EQ(d.size(), 7u);
    for (int k = 0; k < 3; ++k) {
      const int a = std::stoi(c.substr(1 + 2 * k, 2), nullptr, 16);
      const int b = std::stoi(d.substr(1 + 2 * k, 2), nullptr, 16);
      EXPECT_LE(b, a);
      if (a > 0) {
        EXPECT_LT(b, a) << c << " " << d;
      }
    }
  }
  EXPECT_EQ(colours.size(), static_cast<size_t>(report::kSeriesColors));
  EXPECT_EQ(report::seriesColor(report::kSeriesColors), report::seriesColor(0));
  EXPECT_EQ(report::planSeries("p", {0}, {0}, 2).color, report::planColor(2));
  EXPECT_EQ(report::simulationSeries("s", {0}, {0}, 2).color, report::seriesColor(2));
  // the default legend is outside the data area
  EXPECT_EQ(report::Panel().legend.rfind("outside", 0), 0u);
}

TEST(Figures, NamedYTicksAreDrawn) {
  report::Figure f;
  report::Panel p;
  p.yLabel = "foot";
  p.yTics = {{1.0, "hind_left_foot"}, {2.0, "front_right_foot"}};
  p.series.push_back(report::Series("stance", {0, 1}, {1, 1}));
  p.series.push_back(report::Series("", {0, 1}, {2, NAN}));
  p.series.push_back(report::Series("", {0.5, 1}, {2, 2}));
  f.panels.push_back(p);
  const std::string dir = test::makeTempDir("figures");
  report::FigureOptions o;
  o.png = false;
  const std::string svg = slurp(report::plotFigure(dir + "/tics", f, o).svg);
  EXPECT_NE(svg.find("hind_left_foot"), std::string::npos);
  EXPECT_NE(svg.find("front_right_foot"), std::string::npos);
  // without named ticks the axis is numbered
  f.panels[0].yTics.clear();
  const std::string plain = slurp(report::plotFigure(dir + "/plain", f, o).svg);
  EXPECT_EQ(plain.find("hind_left_foot"), std::string::npos);
}

}  // namespace
}  // namespace colloco
