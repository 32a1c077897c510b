#include "colloco/report/html.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "colloco/mujoco/mjcf.hpp"

namespace colloco::report {

namespace {

std::string formatValue(double x) {
  if (std::isnan(x)) return "—";
  if (std::isinf(x)) return x > 0 ? "∞" : "−∞";
  char buf[32];
  const double a = std::abs(x);
  if (a != 0 && (a < 1e-3 || a >= 1e6))
    std::snprintf(buf, sizeof(buf), "%.3e", x);
  else
    std::snprintf(buf, sizeof(buf), "%.4g", x);
  return buf;
}

// a relative or absolute path in an attribute: escape, and keep it a file reference
std::string attrPath(const std::string& p) {
  return escapeHtml(p);
}

const char* kStyle = R"css(
body { font-family: "DejaVu Sans", Arial, sans-serif; margin: 24px auto; max-width: 1100px;
       color: #222; background: #fff; padding: 0 16px; }
h1 { font-size: 26px; margin-bottom: 4px; }
.subtitle { color: #555; margin-top: 0; }
.verdict { display: inline-block; padding: 6px 14px; border-radius: 4px; font-weight: bold;
           color: #fff; margin: 8px 0 16px 0; }
.verdict.passed { background: #2e7d32; }
.verdict.failed { background: #c62828; }
table.metrics { border-collapse: collapse; margin: 8px 0 24px 0; min-width: 60%; }
table.metrics th, table.metrics td { border: 1px solid #bbb; padding: 6px 12px; text-align: left; }
table.metrics th { background: #37474f; color: #fff; }
table.metrics tr:nth-child(even) td { background: #f2f4f5; }
table.metrics td.num { text-align: right; font-family: "DejaVu Sans Mono", monospace; }
td.pass { color: #2e7d32; font-weight: bold; }
td.fail { color: #c62828; font-weight: bold; }
dl.facts { display: grid; grid-template-columns: max-content auto; gap: 4px 16px; }
dl.facts dt { font-weight: bold; }
dl.facts dd { margin: 0; }
video, img { max-width: 100%; border: 1px solid #ddd; }
figure { margin: 16px 0; }
figcaption { color: #555; font-size: 14px; }
)css";

}  // namespace

std::string escapeHtml(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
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
  }
  return out;
}

std::string renderReportHtml(const ReportPage& page) {
  std::ostringstream o;
  const auto facts = [&](const std::vector<std::pair<std::string, std::string>>& list) {
    o << "<dl class=\"facts\">\n";
    for (const auto& [k, v] : list)
      o << "<dt>" << escapeHtml(k) << "</dt><dd>" << escapeHtml(v) << "</dd>\n";
    o << "</dl>\n";
  };
  const auto figure = [&](const FigureRef& f) {
    o << "<figure><img src=\"" << attrPath(f.path) << "\" alt=\"" << escapeHtml(f.caption) << "\">";
    if (!f.caption.empty()) o << "<figcaption>" << escapeHtml(f.caption) << "</figcaption>";
    o << "</figure>\n";
  };
  o << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
    << "<title>" << escapeHtml(page.title) << "</title>\n<style>" << kStyle << "</style>\n"
    << "</head>\n<body>\n";
  o << "<h1>" << escapeHtml(page.title) << "</h1>\n";
  if (!page.subtitle.empty())
    o << "<p class=\"subtitle\">" << escapeHtml(page.subtitle) << "</p>\n";
  o << "<div class=\"verdict " << (page.passed ? "passed" : "failed") << "\" id=\"verdict\">"
    << (page.passed ? "Validation passed" : "Validation failed") << "</div>\n";

  if (!page.metrics.empty()) {
    o << "<h2>Metrics</h2>\n<table class=\"metrics\" id=\"metrics\">\n<thead><tr><th>Check</th>"
      << "<th>Value</th><th>Limit</th><th>Result</th></tr></thead>\n<tbody>\n";
    for (const MetricRow& r : page.metrics) {
      const std::string unit = r.unit.empty() ? "" : " " + escapeHtml(r.unit);
      o << "<tr><td>" << escapeHtml(r.name) << "</td><td class=\"num\">" << formatValue(r.value)
        << (std::isnan(r.value) ? "" : unit) << "</td><td class=\"num\">";
      if (std::isnan(r.limit))
        o << "—";
      else
        o << escapeHtml(r.comparison) << " " << formatValue(r.limit) << unit;
      o << "</td><td class=\"" << (r.passed ? "pass" : "fail") << "\">"
        << (r.passed ? "passed" : "failed") << "</td></tr>\n";
    }
    o << "</tbody>\n</table>\n";
  }

  if (!page.facts.empty()) {
    o << "<h2>Run</h2>\n";
    facts(page.facts);
  }

  if (!page.video.empty())
    o << "<h2>Video</h2>\n<video controls preload=\"metadata\" src=\"" << attrPath(page.video)
      << "\">Your browser cannot play <a href=\"" << attrPath(page.video)
      << "\">the video</a>.</video>\n"
      << "<p class=\"subtitle\">MuJoCo replay under PD + feedforward; the plan is the translucent"
         " ghost.</p>\n";

  if (!page.filmstrip.empty())
    o << "<h2>Filmstrip</h2>\n<figure><img src=\"" << attrPath(page.filmstrip)
      << "\" alt=\"filmstrip\"></figure>\n";

  if (!page.figures.empty()) {
    o << "<h2>Figures</h2>\n";
    for (const FigureRef& f : page.figures) figure(f);
  }
  for (const ReportSection& sec : page.sections) {
    o << "<h2>" << escapeHtml(sec.title) << "</h2>\n";
    if (!sec.facts.empty()) facts(sec.facts);
    for (const FigureRef& f : sec.figures) figure(f);
  }
  o << "</body>\n</html>\n";
  return o.str();
}

void writeReportHtml(const std::string& path, const ReportPage& page) {
  mj::writeFileAtomically(path, renderReportHtml(page));
}

}  // namespace colloco::report
