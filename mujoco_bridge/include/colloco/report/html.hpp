// A static report page (report.html): the verdict, the metrics table, the video, the filmstrip and
// the figures. Self-contained HTML and CSS (no scripts, no network); media are referenced by
// paths relative to the page, so the output folder can be moved or served as it is.
#pragma once

#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace colloco::report {

/// One row of the metrics table, as a validation check of report.json: name, value, limit,
/// passed. A NaN limit shows as "—" (a value reported without a threshold).
struct MetricRow {
  std::string name;
  double value = std::numeric_limits<double>::quiet_NaN();
  double limit = std::numeric_limits<double>::quiet_NaN();
  bool passed = true;
  std::string unit;              ///< shown after value and limit, e.g. "rad" (may be empty)
  std::string comparison = "≤";  ///< how value relates to limit when passing, e.g. "≤", "≥"
};

/// A picture on the page; path relative to report.html.
struct FigureRef {
  std::string path;
  std::string caption;
};

/// A further section after the figures (e.g. a robustness sweep): a heading, facts and figures.
struct ReportSection {
  std::string title;
  std::vector<std::pair<std::string, std::string>> facts;
  std::vector<FigureRef> figures;
};

struct ReportPage {
  std::string title = "colloco report";
  std::string subtitle;  ///< e.g. the scenario file and the date
  bool passed = true;    ///< the overall verdict
  std::vector<MetricRow> metrics;
  /// Further facts as key/value pairs (NLP size, iterations, solve time, ...), shown as a list.
  std::vector<std::pair<std::string, std::string>> facts;
  std::string video;      ///< relative path of video.mp4; empty: no video section
  std::string filmstrip;  ///< relative path of filmstrip.png; empty: none
  std::vector<FigureRef> figures;
  std::vector<ReportSection> sections;
};

/// The page as an HTML5 document; every text is HTML-escaped.
std::string renderReportHtml(const ReportPage& page);

/// renderReportHtml(page) written to `path` atomically (temporary file, then rename). Throws
/// std::runtime_error naming the path on failure.
void writeReportHtml(const std::string& path, const ReportPage& page);

/// `s` with &, <, >, " and ' replaced by HTML entities.
std::string escapeHtml(const std::string& s);

}  // namespace colloco::report
