#include "colloco/report/html.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "colloco/mujoco/mjcf.hpp"
#include "colloco/report/viewer.hpp"
#include "viewer_script.hpp"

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

// a signed margin: "+0.012", "−0.3" (the minus sign of the value column)
std::string formatSigned(double x) {
  const std::string v = formatValue(std::abs(x));
  return (x < 0 ? "−" : "+") + v;
}

// an element id from a metric name: letters, digits, '-', '_', '.' kept, others as '_'
std::string idOf(const std::string& prefix, const std::string& name) {
  std::string id = prefix;
  for (char c : name)
    id += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.' ? c : '_';
  return id;
}

// JSON text inside <script type="application/json">: '<' only occurs in strings, where \u003c
// is the same character, so the text cannot close the element or open a comment
std::string scriptSafeJson(const std::string& json) {
  std::string out;
  out.reserve(json.size());
  for (char c : json) {
    if (c == '<')
      out += "\\u003c";
    else
      out += c;
  }
  return out;
}

// Everything the page loads is its own: inline style and scripts, and the media next to it
// (relative paths: file: when opened from disk, 'self' when served). No connections, frames,
// fonts, objects or forms.
const char* kContentSecurityPolicy =
    "default-src 'none'; script-src 'unsafe-inline'; style-src 'unsafe-inline'; "
    "img-src 'self' file: data: blob:; media-src 'self' file: blob:; connect-src 'none'; "
    "base-uri 'none'; form-action 'none'";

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
table.metrics td.num { text-align: right; font-family: "DejaVu Sans Mono", monospace;
                      white-space: nowrap; }
td.pass { color: #2e7d32; font-weight: bold; }
td.fail { color: #c62828; font-weight: bold; }
td.unchecked { color: #666; }
td.margin.neg { color: #c62828; }
.viewer canvas { width: 100%; max-width: 800px; height: auto; border: 1px solid #ccc;
                 display: block; background: #dfe7ef; }
.viewer-controls { display: flex; align-items: center; gap: 12px; max-width: 800px;
                   margin: 6px 0; }
.viewer-controls input[type=range] { flex: 1; }
#viewer-label { font-family: "DejaVu Sans Mono", monospace; min-width: 9em; }
#viewer-status, #viewer-selftest { color: #555; font-size: 13px; margin: 2px 0; }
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

double metricMargin(const MetricRow& row) {
  if (!row.checked || !row.text.empty() || !std::isfinite(row.value) || std::isnan(row.limit))
    return NAN;
  if (row.comparison == "≤") return row.limit - row.value;
  if (row.comparison == "≥") return row.value - row.limit;
  if (row.comparison == "|·| ≤") return row.limit - std::abs(row.value);
  if (row.comparison == "∈" && !std::isnan(row.lowerLimit))
    return std::min(row.value - row.lowerLimit, row.limit - row.value);
  return NAN;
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
    << "<meta http-equiv=\"Content-Security-Policy\" content=\"" << kContentSecurityPolicy
    << "\">\n"
    << "<title>" << escapeHtml(page.title) << "</title>\n<style>" << kStyle << "</style>\n"
    << "</head>\n<body>\n";
  o << "<h1>" << escapeHtml(page.title) << "</h1>\n";
  if (!page.subtitle.empty())
    o << "<p class=\"subtitle\">" << escapeHtml(page.subtitle) << "</p>\n";
  o << "<div class=\"verdict " << (page.passed ? "passed" : "failed") << "\" id=\"verdict\">"
    << (page.passed ? "Validation passed" : "Validation failed") << "</div>\n";

  const auto value = [&](const MetricRow& r) {
    const std::string unit = r.unit.empty() ? "" : " " + escapeHtml(r.unit);
    if (!r.text.empty()) return escapeHtml(r.text);
    return formatValue(r.value) + (std::isnan(r.value) ? "" : unit);
  };
  const auto anyChecked = [&](bool checked) {
    for (const MetricRow& r : page.metrics)
      if (r.checked == checked) return true;
    return false;
  };
  if (anyChecked(true)) {
    o << "<h2>Checks</h2>\n<table class=\"metrics\" id=\"checks\">\n<thead><tr><th>Check</th>"
      << "<th>Value</th><th>Limit</th><th>Margin</th><th>Result</th></tr></thead>\n<tbody>\n";
    for (const MetricRow& r : page.metrics) {
      if (!r.checked) continue;
      const std::string unit = r.unit.empty() ? "" : " " + escapeHtml(r.unit);
      o << "<tr id=\"" << escapeHtml(idOf("check-", r.name)) << "\"><td>" << escapeHtml(r.name)
        << "</td><td class=\"num\">" << value(r) << "</td><td class=\"num\">";
      if (!r.limitText.empty())
        o << escapeHtml(r.limitText);
      else if (std::isnan(r.limit))
        o << "—";
      else if (r.comparison == "∈")
        o << "∈ [" << formatValue(r.lowerLimit) << ", " << formatValue(r.limit) << "]" << unit;
      else
        o << escapeHtml(r.comparison) << " " << formatValue(r.limit) << unit;
      const double margin = metricMargin(r);
      o << "</td><td class=\"num margin" << (margin < 0 ? " neg" : "") << "\">";
      if (std::isnan(margin)) {
        o << "—";
      } else {
        o << formatSigned(margin) << unit;
        // in % of the bound the margin is measured from
        const double bound =
            r.comparison == "∈" && std::abs(r.value - r.lowerLimit) < std::abs(r.limit - r.value)
                ? r.lowerLimit
                : r.limit;
        if (bound != 0 && std::isfinite(bound)) {
          char pct[48];
          std::snprintf(pct, sizeof(pct), " (%s%.1f %%)", margin < 0 ? "−" : "+",
                        std::abs(100.0 * margin / bound));
          o << pct;
        }
      }
      o << "</td><td class=\"" << (r.passed ? "pass" : "fail") << "\">"
        << (r.passed ? "passed" : "failed") << "</td></tr>\n";
    }
    o << "</tbody>\n</table>\n<p class=\"subtitle\">Margin: how far the value is inside its "
         "limit (negative: beyond it), in the value's unit and in % of the limit.</p>\n";
  }
  const auto metricTable = [&](const std::vector<MetricRow>& rows, const std::string& id) {
    o << "<table class=\"metrics\" id=\"" << escapeHtml(id) << "\">\n<thead><tr><th>Metric</th>"
      << "<th>Value</th></tr></thead>\n<tbody>\n";
    for (const MetricRow& r : rows) {
      if (r.checked) continue;
      o << "<tr id=\"" << escapeHtml(idOf("metric-", r.name)) << "\"><td>" << escapeHtml(r.name)
        << "</td><td class=\"num\">" << value(r) << "</td></tr>\n";
    }
    o << "</tbody>\n</table>\n";
  };
  const auto section = [&](const ReportSection& sec, const std::string& id) {
    o << "<h2>" << escapeHtml(sec.title) << "</h2>\n";
    if (!sec.facts.empty()) facts(sec.facts);
    if (!sec.metrics.empty()) metricTable(sec.metrics, id);
    for (const FigureRef& f : sec.figures) figure(f);
  };
  if (anyChecked(false)) {
    o << "<h2>Replay metrics</h2>\n";
    metricTable(page.metrics, "replay-metrics");
    o << "<p class=\"subtitle\">—: does not apply to this run (null in report.json).</p>\n";
  }

  if (!page.facts.empty()) {
    o << "<h2>Run</h2>\n";
    facts(page.facts);
  }
  for (size_t k = 0; k < page.details.size(); ++k)
    section(page.details[k], "details-" + std::to_string(k));

  if (!page.viewer.empty()) {
    o << "<h2>3D replay</h2>\n<div class=\"viewer\" id=\"viewer\">\n"
      << "<canvas id=\"viewer-canvas\" width=\"800\" height=\"450\"></canvas>\n"
      << "<div class=\"viewer-controls\"><button id=\"viewer-play\" type=\"button\">Play</button>"
      << "<input type=\"range\" id=\"viewer-time\" min=\"0\" max=\"0\" step=\"1\" value=\"0\" "
         "aria-label=\"time\"><span id=\"viewer-label\">t = </span>"
      << "<label><input type=\"checkbox\" id=\"viewer-ghost\" checked> plan (ghost)</label>"
      << "<label><input type=\"checkbox\" id=\"viewer-follow\" checked> follow</label></div>\n"
      << "<p id=\"viewer-status\">The 3D replay needs JavaScript and WebGL.</p>\n"
      << "<p class=\"subtitle\">The MuJoCo replay (solid) and the plan (translucent blue). Drag "
         "to orbit, scroll to zoom, right-drag to pan; the slider scrubs time.</p>\n"
      << "<pre id=\"viewer-selftest\"></pre>\n</div>\n"
      << "<script type=\"application/json\" id=\"viewer-data\">" << scriptSafeJson(page.viewer)
      << "</script>\n<script>" << threeJsSources() << "</script>\n<script>"
      << detail::viewerScript() << "</script>\n";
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
  for (size_t k = 0; k < page.sections.size(); ++k)
    section(page.sections[k], "section-" + std::to_string(k));
  o << "</body>\n</html>\n";
  return o.str();
}

void writeReportHtml(const std::string& path, const ReportPage& page) {
  mj::writeFileAtomically(path, renderReportHtml(page));
}

}  // namespace colloco::report
