// A static report page (report.html): the verdict, the checks with their limits and margins, every
// further metric, the run's facts and settings, an interactive 3D replay, the video, the filmstrip
// and the figures. Self-contained: CSS, three.js, the viewer's script and its data are inline; a
// Content-Security-Policy forbids every load but the page's own files (media are referenced by
// paths relative to the page, so the output folder can be moved or served as it is).
#pragma once

#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace colloco::report {

/// One metric. A checked one (a validation check of report.json: name, value, limit, passed)
/// is a row of the checks table, with its margin; an unchecked one a row of the metrics table.
/// A NaN limit shows as "—" (a value reported without a threshold).
///
/// The margin is how far the value is inside its limit, in the value's unit and in % of the
/// limit: limit − value for "≤", value − limit for "≥", limit − |value| for "|·| ≤"; negative
/// beyond the limit; for a range "∈" (lowerLimit ≤ value ≤ limit) the smaller of value −
/// lowerLimit and limit − value, in % of that bound. None ("—") for "=" checks, NaN values or
/// limits, and text values.
struct MetricRow {
  std::string name;
  double value = std::numeric_limits<double>::quiet_NaN();
  double limit = std::numeric_limits<double>::quiet_NaN();
  bool passed = true;
  std::string unit;              ///< shown after value and limit, e.g. "rad" (may be empty)
  std::string comparison = "≤";  ///< how value relates to limit when passing: ≤, ≥, |·| ≤, ∈, =
  double lowerLimit = std::numeric_limits<double>::quiet_NaN();  ///< "∈": the lower bound
  std::string text = {};       ///< shown instead of `value` when not empty, e.g. "no"
  std::string limitText = {};  ///< shown instead of `limit` when not empty, e.g. "did not fall"
  bool checked = true;         ///< false: reported without a check (no limit, margin, result)
};

/// The margin of a checked row as described at MetricRow (NaN when it has none).
double metricMargin(const MetricRow& row);

/// A picture on the page; path relative to report.html.
struct FigureRef {
  std::string path;
  std::string caption;
};

/// A further section (e.g. the replay settings, a robustness sweep): a heading, facts, a table of
/// unchecked metrics (rows with ids "metric-NAME", as the page's own) and figures.
struct ReportSection {
  std::string title;
  std::vector<std::pair<std::string, std::string>> facts;
  std::vector<FigureRef> figures;
  std::vector<MetricRow> metrics = {};
};

struct ReportPage {
  std::string title = "colloco report";
  std::string subtitle;  ///< e.g. the scenario file and the date
  bool passed = true;    ///< the overall verdict
  std::vector<MetricRow> metrics;
  /// Further facts as key/value pairs (NLP size, iterations, solve time, ...), shown as a list.
  std::vector<std::pair<std::string, std::string>> facts;
  /// Sections right after the facts (e.g. the replay settings, the open-loop comparison).
  std::vector<ReportSection> details;
  /// The 3D replay's data (viewerJson in colloco/report/viewer.hpp); empty: no viewer. The page
  /// then inlines three.js (threeJsSources) and its script. The viewer reads the page's address:
  /// "#t=SECONDS" or "#t=end" opens it at that time; "#selftest" draws the first and the last
  /// frame, moving the time slider through its own input event, and writes into the element
  /// #viewer-selftest "webgl=yes frames=N drawn=P changed=C result=R": P pixels of the first
  /// frame differ from the background, C pixels differ between the two frames, and R is ok,
  /// blank (P < 1 % of the canvas) or unchanged (C < 0.1 %).
  std::string viewer;
  std::string video;      ///< relative path of video.mp4; empty: no video section
  std::string filmstrip;  ///< relative path of filmstrip.png; empty: none
  std::vector<FigureRef> figures;
  std::vector<ReportSection> sections;
};

/// The page as an HTML5 document; every text is HTML-escaped. Rows carry ids "check-NAME"
/// (checked) and "metric-NAME" (unchecked; characters other than letters, digits, '-', '_', '.'
/// become '_'). Throws std::runtime_error when the page has a viewer
/// and three.js cannot be read.
std::string renderReportHtml(const ReportPage& page);

/// renderReportHtml(page) written to `path` atomically (temporary file, then rename). Throws
/// std::runtime_error naming the path on failure.
void writeReportHtml(const std::string& path, const ReportPage& page);

/// `s` with &, <, >, " and ' replaced by HTML entities.
std::string escapeHtml(const std::string& s);

}  // namespace colloco::report
