// report.html: escaped content, atomic write, and the page renders in headless Chromium with the
// metrics table in the DOM and visible in a screenshot.
#include "colloco/report/html.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "colloco/mujoco/filmstrip.hpp"
#include "colloco/mujoco/video.hpp"
#include "colloco/report/figures.hpp"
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

report::ReportPage samplePage() {
  report::ReportPage page;
  page.title = "kick <validation>";
  page.subtitle = "scenarios/kick.yaml";
  page.passed = false;
  page.metrics = {{"joint_rms", 0.0123, 0.05, true, "rad"},
                  {"joint_max", 0.21, 0.1, false, "rad"},
                  {"forward_speed_error", -0.02, NAN, true, "m/s"},
                  {"cycles", 3, 2, true, "", "≥"}};
  page.facts = {{"NLP variables", "1234"}, {"Ipopt iterations", "57"}};
  return page;
}

TEST(ReportHtml, ContentIsEscapedAndComplete) {
  report::ReportPage page = samplePage();
  page.video = "video.mp4";
  page.filmstrip = "filmstrip.png";
  page.figures = {{"figures/joint_angles.png", "Joint angles & more"}};
  const std::string html = report::renderReportHtml(page);
  EXPECT_NE(html.find("<title>kick &lt;validation&gt;</title>"), std::string::npos);
  EXPECT_NE(html.find("<table class=\"metrics\""), std::string::npos);
  EXPECT_NE(html.find("joint_rms"), std::string::npos);
  EXPECT_NE(html.find("0.0123 rad"), std::string::npos);
  EXPECT_NE(html.find("Validation failed"), std::string::npos);
  EXPECT_NE(html.find("<video controls"), std::string::npos);
  EXPECT_NE(html.find("src=\"video.mp4\""), std::string::npos);
  EXPECT_NE(html.find("src=\"figures/joint_angles.png\""), std::string::npos);
  EXPECT_NE(html.find("Joint angles &amp; more"), std::string::npos);
  EXPECT_EQ(html.find("<validation>"), std::string::npos);
  EXPECT_EQ(report::escapeHtml("a<b>&\"'"), "a&lt;b&gt;&amp;&quot;&#39;");

  const std::string dir = test::makeTempDir("report");
  report::writeReportHtml(dir + "/report.html", page);
  EXPECT_EQ(slurp(dir + "/report.html"), html);
  EXPECT_THROW(report::writeReportHtml(dir + "/no/such/report.html", page), std::runtime_error);
}

// Further sections (the robustness sweep) follow the figures, escaped like the rest.
TEST(ReportHtml, SectionsFollowTheFigures) {
  report::ReportPage page = samplePage();
  page.figures = {{"figures/joints.png", "Joints"}};
  page.sections = {{"Robustness <sweep>",
                    {{"pass rate", "92.0 % (Wilson 95 %: 87.4–95.0 %)"}},
                    {{"figures/robustness_margins.png", "Margins & limits"}}}};
  const std::string html = report::renderReportHtml(page);
  const size_t figures = html.find("<h2>Figures</h2>");
  const size_t section = html.find("<h2>Robustness &lt;sweep&gt;</h2>");
  ASSERT_NE(figures, std::string::npos);
  ASSERT_NE(section, std::string::npos);
  EXPECT_LT(figures, section);
  EXPECT_NE(html.find("<dt>pass rate</dt><dd>92.0 % (Wilson 95 %: 87.4–95.0 %)</dd>", section),
            std::string::npos);
  EXPECT_NE(html.find("src=\"figures/robustness_margins.png\"", section), std::string::npos);
  EXPECT_NE(html.find("Margins &amp; limits", section), std::string::npos);
}

std::string chromium(const std::string& args) {
  return "timeout 60 chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
         "--disable-background-networking --disable-component-update --disable-sync "
         "--disable-dev-shm-usage --user-data-dir=$(mktemp -d) " +
         args + " 2>/dev/null";
}

TEST(ReportHtml, RendersInHeadlessChromium) {
  const std::string dir = test::makeTempDir("report_chromium");
  // media the page embeds: a short video and a figure
  {
    mj::VideoWriter video(dir + "/video.mp4", 64, 48);
    mj::Image frame(64, 48, 128);
    for (int k = 0; k < 5; ++k) video.write(frame);
    video.finish();
  }
  report::Figure f;
  f.panels.resize(1);
  f.panels[0].yLabel = "q [rad]";
  f.panels[0].series.push_back(report::Series("plan", {0, 1, 2}, {0, 1, 0}));
  report::FigureOptions fo;
  fo.width = 400;
  fo.heightPerRow = 250;
  report::plotFigure(dir + "/angles", f, fo);

  report::ReportPage page = samplePage();
  page.video = "video.mp4";
  page.figures = {{"angles.png", "Joint angles"}};
  const std::string html = dir + "/report.html";
  report::writeReportHtml(html, page);

  // the table is in the DOM after rendering
  const test::CommandResult dom = test::runCommand(chromium("--dump-dom file://" + html));
  ASSERT_EQ(dom.exitCode, 0) << dom.err;
  EXPECT_NE(dom.out.find("<table class=\"metrics\""), std::string::npos) << dom.out;
  EXPECT_NE(dom.out.find("forward_speed_error"), std::string::npos);
  EXPECT_NE(dom.out.find("<video"), std::string::npos);

  // and visible: the screenshot is not blank and shows the dark table header
  const std::string shot = dir + "/screenshot.png";
  const test::CommandResult r =
      test::runCommand(chromium("--screenshot=" + shot + " --window-size=1000,800 file://" + html));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  ASSERT_TRUE(fs::exists(shot));
  const mj::Image img = mj::readPng(shot);
  EXPECT_EQ(img.width, 1000);
  EXPECT_EQ(img.height, 800);
  long nonWhite = 0, header = 0, failRed = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const auto* p = img.pixel(x, y);
      nonWhite += p[0] < 240 || p[1] < 240 || p[2] < 240;
      // the table header background #37474f
      header +=
          std::abs(p[0] - 0x37) < 12 && std::abs(p[1] - 0x47) < 12 && std::abs(p[2] - 0x4f) < 12;
      // the "Validation failed" badge #c62828
      failRed +=
          std::abs(p[0] - 0xc6) < 15 && std::abs(p[1] - 0x28) < 15 && std::abs(p[2] - 0x28) < 15;
    }
  EXPECT_GT(nonWhite, 1000 * 800 / 50) << "the page is not blank";
  EXPECT_GT(header, 3000) << "the metrics table header is visible";
  EXPECT_GT(failRed, 500) << "the verdict badge is visible";
}

}  // namespace
}  // namespace colloco
