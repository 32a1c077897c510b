// Figures drawn by gnuplot (Debian `gnuplot-nox`, cairo PNG and SVG terminals): generic time
// series, and the paper's figures for the kick (Figs. 1–3 muscle relations, 10 hip and knee
// angles, 11 excitations and calcium concentrations).
//
// plotFigure writes the data and a gnuplot script to a fresh temporary folder, runs gnuplot,
// and moves the PNG and SVG into place only when gnuplot succeeded (atomic outputs); the
// temporary folder is always removed. Labels are printed literally (gnuplot's "enhanced" text
// mode is off, so joint names with underscores stay as they are). All inputs are plain vectors.
#pragma once

#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace colloco::report {

/// gnuplot is missing or failed; the message includes its error output.
class FigureError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One curve: y(x). NaN values leave a gap.
struct Series {
  std::string label;  ///< legend entry (may be empty)
  std::vector<double> x, y;
  enum class Style { Lines, Points, LinesPoints, Steps } style = Style::Lines;
  bool dashed = false;  ///< e.g. the plan, with the simulation solid
  int dashType = 0;     ///< > 0: this gnuplot dash type (3: dotted), in place of `dashed`
  std::string color;    ///< gnuplot colour ("#1f77b4", "red"); empty: the default sequence
  double width = 2.0;   ///< line width

  Series() = default;
  Series(std::string label_, std::vector<double> x_, std::vector<double> y_)
      : label(std::move(label_)), x(std::move(x_)), y(std::move(y_)) {}
};

/// One set of axes.
struct Panel {
  std::string title;
  std::string xLabel = "t [s]";  ///< with units, e.g. "t [s]"
  std::string yLabel;            ///< with units, e.g. "q [rad]"
  std::vector<Series> series;
  /// Axis ranges; NaN: automatic.
  double xMin = std::numeric_limits<double>::quiet_NaN();
  double xMax = std::numeric_limits<double>::quiet_NaN();
  double yMin = std::numeric_limits<double>::quiet_NaN();
  double yMax = std::numeric_limits<double>::quiet_NaN();
  bool grid = true;
  /// gnuplot key position; "off" hides the legend. The default puts the legend outside the data
  /// area, right of the axes, so that it never covers a curve.
  std::string legend = "outside right top";
  /// Named tick marks on the y axis (value, label), e.g. one row per foot; empty: automatic.
  std::vector<std::pair<double, std::string>> yTics;
};

/// Panels laid out in a grid (rows × columns, row by row), sharing one title.
struct Figure {
  std::string title;
  std::vector<Panel> panels;
  int columns = 1;  ///< panels per row
};

struct FigureOptions {
  int width = 900;               ///< [pixels] (PNG and SVG)
  int heightPerRow = 380;        ///< [pixels] per row of panels
  bool png = true;               ///< write <base>.png (pngcairo)
  bool svg = true;               ///< write <base>.svg
  std::string font = "Sans,11";  ///< cairo font
  std::string gnuplot = "gnuplot";
};

/// The files written.
struct FigureFiles {
  std::string png, svg;  ///< empty when not requested
};

/// Draws `figure` to `basePath`.png and `basePath`.svg (basePath without extension). Throws
/// std::invalid_argument for an empty figure, a series whose x and y sizes differ or that has no
/// finite point, and FigureError when gnuplot fails or the files cannot be written.
FigureFiles plotFigure(const std::string& basePath, const Figure& figure,
                       const FigureOptions& options = {});

// ---- helpers for the product's standard figures ---------------------------------------------

/// Colours of the series drawn without one: 12 distinct hues (gnuplot "#rrggbb"), so that a
/// panel of up to 12 series repeats none; plotFigure dashes the series past the 12th.
constexpr int kSeriesColors = 12;
/// Colour i (modulo kSeriesColors) of that sequence.
std::string seriesColor(int i);
/// The same hue darkened (each channel × 0.55): the plan's tone beside MuJoCo's seriesColor(i).
std::string planColor(int i);

/// The plan's look in figures that compare it with MuJoCo: dashed, thin (width 1.5) and dark:
/// planColor(colorIndex), or black when colorIndex < 0 (a panel with one compared signal).
Series planSeries(std::string label, std::vector<double> x, std::vector<double> y,
                  int colorIndex = -1);
/// MuJoCo's look beside planSeries: solid, thick (width 2.5), seriesColor(colorIndex), or red
/// when colorIndex < 0.
Series simulationSeries(std::string label, std::vector<double> x, std::vector<double> y,
                        int colorIndex = -1);

/// One panel per named signal: plan (planSeries) against simulation (simulationSeries), e.g.
/// joint angles.
/// plan[i] and sim[i] are the time series of names[i]; sim may be empty (plan only) and
/// planTime / simTime are their times [s]. `unit` goes into the y labels, e.g. "rad".
Figure planVersusSimulation(const std::string& title, const std::vector<std::string>& names,
                            const std::vector<double>& planTime,
                            const std::vector<std::vector<double>>& plan,
                            const std::vector<double>& simTime,
                            const std::vector<std::vector<double>>& sim, const std::string& unit,
                            int columns = 2);

/// One panel with several series over one time axis (controls, contact forces, tracking error).
Figure timeSeries(const std::string& title, const std::vector<std::string>& names,
                  const std::vector<double>& time, const std::vector<std::vector<double>>& values,
                  const std::string& yLabel, Series::Style style = Series::Style::Lines);

// ---- the paper's figures (Stelzer & von Stryk) ----------------------------------------------

/// Fig. 1: force–velocity factor f_FV over the normalised fibre velocity v / |v_max| ∈ [−1, 0.5]
/// for a slow (c3 = 0.1, c4 = 0.02; left) and a fast (c3 = 1.0, c4 = 0.1; right) muscle.
Figure paperForceVelocity(double slowC3 = 0.1, double slowC4 = 0.02, double fastC3 = 1.0,
                          double fastC4 = 0.1);
/// Fig. 2: tension–length factor f_TL over l / l0 ∈ [0.5, 1.6] (peak at 1.1).
Figure paperTensionLength(double c1 = 0.017, double c2 = 0.015);
/// Fig. 3: activation dynamics γ̇ = b2 (b3 u − γ), f_AD = (b1 γ)³ / (1 + (b1 γ)³): response of
/// γ and f_AD to an excitation u = 1 on [0, stepOff) and 0 after (left), and f_AD(γ) (right).
Figure paperActivationDynamics(double b1 = 7.0, double b2 = 7.0, double b3 = 1.0,
                               double stepOff = 0.5, double duration = 1.0);
/// Fig. 10: hip (left) and knee (right) angle over time [deg], the optimal plan and, if given
/// (non-empty), the MuJoCo simulation and a measured reference. Angles in radians.
Figure paperKickAngles(const std::vector<double>& planTime, const std::vector<double>& hipPlan,
                       const std::vector<double>& kneePlan, const std::vector<double>& simTime = {},
                       const std::vector<double>& hipSim = {},
                       const std::vector<double>& kneeSim = {});
/// Fig. 11: muscle excitations u_i (top, controls, "corresponding to EMG") and calcium ion
/// concentrations γ_i (bottom) over time, one series per muscle.
Figure paperExcitationCalcium(const std::vector<std::string>& muscles,
                              const std::vector<double>& time,
                              const std::vector<std::vector<double>>& excitation,
                              const std::vector<std::vector<double>>& calcium);

}  // namespace colloco::report
