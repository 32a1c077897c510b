#include "colloco/report/figures.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "../process_util.hpp"

#include "colloco/muscle/muscle.hpp"

namespace colloco::report {

namespace {

namespace fs = std::filesystem;

// twelve hues that stay apart on white (the ten of matplotlib's "tab10", black and goldenrod)
const char* const kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b",
                                "#e377c2", "#7f7f7f", "#bcbd22", "#17becf", "#000000", "#b8860b"};
constexpr int kPaletteSize = sizeof(kPalette) / sizeof(kPalette[0]);
static_assert(kPaletteSize == kSeriesColors, "the palette has kSeriesColors colours");

using mj::detail::shellQuote;
using mj::detail::uniqueSuffix;
std::string readText(const fs::path& path) {
  return mj::detail::readTail(path.string(), 1500);
}

// gnuplot single-quoted string: no escapes, '' for a quote; newlines would end the command
std::string gpQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'')
      out += "''";
    else if (c == '\n' || c == '\r')
      out += ' ';
    else
      out += c;
  }
  return out + "'";
}

std::string num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.9g", x);
  return buf;
}

std::string range(double lo, double hi) {
  return "[" + (std::isfinite(lo) ? num(lo) : std::string("*")) + ":" +
         (std::isfinite(hi) ? num(hi) : std::string("*")) + "]";
}

const char* styleName(Series::Style s) {
  switch (s) {
    case Series::Style::Points:
      return "points pt 7 ps 0.6";
    case Series::Style::LinesPoints:
      return "linespoints pt 7 ps 0.6";
    case Series::Style::Steps:
      return "steps";
    case Series::Style::Lines:
      break;
  }
  return "lines";
}

// a gnuplot key position outside the axes (in a margin)
bool outsideLegend(const std::string& legend) {
  for (const char* word : {"outside", "below", "above", "margin"})
    if (legend.find(word) != std::string::npos) return true;
  return false;
}

void checkFigure(const Figure& f) {
  if (f.panels.empty()) throw std::invalid_argument("figure '" + f.title + "': no panels");
  if (f.columns < 1) throw std::invalid_argument("figure '" + f.title + "': columns must be >= 1");
  for (const Panel& p : f.panels) {
    if (p.series.empty())
      throw std::invalid_argument("figure '" + f.title + "', panel '" + p.title + "': no series");
    for (const Series& s : p.series) {
      const std::string where =
          "figure '" + f.title + "', panel '" + p.title + "', series '" + s.label + "'";
      if (s.x.size() != s.y.size())
        throw std::invalid_argument(where + ": x and y have different sizes (" +
                                    std::to_string(s.x.size()) + ", " + std::to_string(s.y.size()) +
                                    ")");
      bool finite = false;
      for (size_t i = 0; i < s.x.size() && !finite; ++i)
        finite = std::isfinite(s.x[i]) && std::isfinite(s.y[i]);
      if (!finite) throw std::invalid_argument(where + ": no finite point");
      if (!(s.width > 0)) throw std::invalid_argument(where + ": line width must be > 0");
    }
  }
}

// The plotting commands (after the terminal and output are set), data in dNN_MM.dat.
std::string plotBody(const Figure& f) {
  std::ostringstream o;
  const int n = static_cast<int>(f.panels.size());
  const int cols = std::min(f.columns, n);
  const int rows = (n + cols - 1) / cols;
  o << "set multiplot layout " << rows << "," << cols;
  if (!f.title.empty()) o << " title " << gpQuote(f.title) << " font ',13'";
  o << "\n";
  for (int p = 0; p < n; ++p) {
    const Panel& panel = f.panels[p];
    o << "set title " << gpQuote(panel.title) << "\n";
    o << "set xlabel " << gpQuote(panel.xLabel) << "\nset ylabel " << gpQuote(panel.yLabel) << "\n";
    o << (panel.grid ? "set grid\n" : "unset grid\n");
    if (panel.yTics.empty()) {
      o << "set ytics autofreq\n";
    } else {
      o << "set ytics (";
      for (size_t k = 0; k < panel.yTics.size(); ++k)
        o << (k ? ", " : "") << gpQuote(panel.yTics[k].second) << " " << num(panel.yTics[k].first);
      o << ")\n";
    }
    if (panel.legend == "off")
      o << "unset key\n";
    else
      // an inside key covers the data behind it; an outside one is left transparent, so that
      // its box does not cover the axis label next to it
      o << "set key " << panel.legend << " noautotitle"
        << (outsideLegend(panel.legend) ? "" : " opaque") << "\n";
    // a little room above and below autoscaled data, so that a line at the data's extreme
    // (e.g. a limit) is not hidden by the border
    o << "set offsets 0, 0, graph 0.05, graph 0.05\n";
    o << "set xrange " << range(panel.xMin, panel.xMax) << "\n";
    o << "set yrange " << range(panel.yMin, panel.yMax) << "\n";
    o << "plot ";
    for (size_t s = 0; s < panel.series.size(); ++s) {
      const Series& series = panel.series[s];
      const std::string color = series.color.empty() ? kPalette[s % kPaletteSize] : series.color;
      // past the palette, the colours come round again with another dash pattern
      const size_t round = series.color.empty() ? s / kPaletteSize : 0;
      const size_t dash = series.dashType > 0 ? static_cast<size_t>(series.dashType)
                          : series.dashed     ? 2
                          : round             ? 2 + round
                                              : 1;
      if (s) o << ", \\\n     ";
      o << "'d" << p << "_" << s << ".dat' using 1:2 with " << styleName(series.style) << " lw "
        << num(series.width) << " dt " << dash << " lc rgb " << gpQuote(color);
      if (!series.label.empty()) o << " title " << gpQuote(series.label);
    }
    o << "\n";
  }
  o << "unset multiplot\n";
  return o.str();
}

void checkLegend(const std::string& legend) {
  // a gnuplot key position: words only, so the script cannot be broken by it
  for (char c : legend)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == ' ' || c == '.' || c == ','))
      throw std::invalid_argument("figure: bad legend position '" + legend + "'");
}

}  // namespace

FigureFiles plotFigure(const std::string& basePath, const Figure& figure,
                       const FigureOptions& options) {
  checkFigure(figure);
  for (const Panel& p : figure.panels) checkLegend(p.legend);
  if (!options.png && !options.svg) throw std::invalid_argument("figure: neither PNG nor SVG");
  if (options.width < 100 || options.heightPerRow < 80 || options.width > 10000 ||
      options.heightPerRow > 10000)
    throw std::invalid_argument("figure: size out of range");
  const int n = static_cast<int>(figure.panels.size());
  const int cols = std::min(figure.columns, n);
  const int rows = (n + cols - 1) / cols;
  const int height = rows * options.heightPerRow + (figure.title.empty() ? 0 : 30);

  // a private folder next to the outputs, so the final rename stays on one file system
  const fs::path base(basePath);
  const fs::path parent = base.has_parent_path() ? base.parent_path() : fs::path(".");
  const fs::path dir = parent / ("." + base.filename().string() + ".tmp." + uniqueSuffix());
  std::error_code ec;
  if (!fs::is_directory(parent, ec))
    throw FigureError(basePath + ": the folder " + parent.string() + " does not exist");
  if (!fs::create_directory(dir, ec) || ec)
    throw FigureError(basePath + ": cannot create a temporary folder in " + parent.string() +
                      (ec ? ": " + ec.message() : std::string()));
  struct Cleanup {
    fs::path dir;
    ~Cleanup() {
      std::error_code ignored;
      fs::remove_all(dir, ignored);
    }
  } cleanup{dir};

  // data files: one per series, two columns
  for (int p = 0; p < n; ++p) {
    const Panel& panel = figure.panels[p];
    for (size_t s = 0; s < panel.series.size(); ++s) {
      std::ofstream out(dir / ("d" + std::to_string(p) + "_" + std::to_string(s) + ".dat"));
      const Series& series = panel.series[s];
      for (size_t i = 0; i < series.x.size(); ++i) {
        const double x = series.x[i], y = series.y[i];
        out << (std::isfinite(x) ? num(x) : "NaN") << ' ' << (std::isfinite(y) ? num(y) : "NaN")
            << '\n';
      }
      if (!out) throw FigureError(basePath + ": cannot write the plot data");
    }
  }

  const std::string body = plotBody(figure);
  const std::string font = gpQuote(options.font);
  std::ostringstream script;
  script << "set encoding utf8\n";
  if (options.png)
    script << "set terminal pngcairo size " << options.width << "," << height << " noenhanced font "
           << font << " background '#ffffff'\nset output 'out.png'\n"
           << body << "unset output\n";
  if (options.svg)
    script << "set terminal svg size " << options.width << "," << height << " noenhanced font "
           << font << " background '#ffffff'\nset output 'out.svg'\n"
           << body << "unset output\n";
  {
    std::ofstream out(dir / "figure.gp");
    out << script.str();
    if (!out) throw FigureError(basePath + ": cannot write the gnuplot script");
  }

  const std::string cmd = "cd " + shellQuote(dir.string()) + " && " + shellQuote(options.gnuplot) +
                          " figure.gp >log.txt 2>&1 </dev/null";
  const int status = std::system(cmd.c_str());
  const bool ok = status != -1 && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  // gnuplot exits 0 after a failed write: the files must also be complete
  if (!ok || (options.png && !mj::detail::completePng((dir / "out.png").string())) ||
      (options.svg && !mj::detail::completeSvg((dir / "out.svg").string()))) {
    std::string why = readText(dir / "log.txt");
    if (status != -1 && WIFEXITED(status) && WEXITSTATUS(status) == 127)
      why = options.gnuplot + " was not found (Debian package gnuplot-nox)";
    throw FigureError(basePath + ": gnuplot failed" + (why.empty() ? "" : ": " + why));
  }

  FigureFiles files;
  auto place = [&](const char* tmpName, const std::string& ext, std::string& target) {
    target = basePath + ext;
    fs::rename(dir / tmpName, target, ec);
    if (ec) throw FigureError(target + ": cannot write the figure: " + ec.message());
  };
  if (options.png) place("out.png", ".png", files.png);
  if (options.svg) place("out.svg", ".svg", files.svg);
  return files;
}

std::string seriesColor(int i) {
  return kPalette[((i % kPaletteSize) + kPaletteSize) % kPaletteSize];
}

std::string planColor(int i) {
  const std::string c = seriesColor(i);
  char out[8];
  unsigned rgb[3];
  for (int k = 0; k < 3; ++k) {
    rgb[k] = static_cast<unsigned>(std::stoul(c.substr(1 + 2 * k, 2), nullptr, 16));
    rgb[k] = static_cast<unsigned>(std::lround(0.55 * rgb[k]));
  }
  std::snprintf(out, sizeof(out), "#%02x%02x%02x", rgb[0], rgb[1], rgb[2]);
  return out;
}

Series planSeries(std::string label, std::vector<double> x, std::vector<double> y, int colorIndex) {
  Series s{std::move(label), std::move(x), std::move(y)};
  s.dashed = true;
  s.width = 1.5;
  s.color = colorIndex < 0 ? std::string("#000000") : planColor(colorIndex);
  return s;
}

Series simulationSeries(std::string label, std::vector<double> x, std::vector<double> y,
                        int colorIndex) {
  Series s{std::move(label), std::move(x), std::move(y)};
  s.width = 2.5;
  s.color = colorIndex < 0 ? std::string("#d62728") : seriesColor(colorIndex);
  return s;
}

Figure planVersusSimulation(const std::string& title, const std::vector<std::string>& names,
                            const std::vector<double>& planTime,
                            const std::vector<std::vector<double>>& plan,
                            const std::vector<double>& simTime,
                            const std::vector<std::vector<double>>& sim, const std::string& unit,
                            int columns) {
  if (plan.size() != names.size() || (!sim.empty() && sim.size() != names.size()))
    throw std::invalid_argument("figure '" + title +
                                "': one plan (and simulation) series per name");
  Figure f;
  f.title = title;
  f.columns = std::max(1, std::min<int>(columns, static_cast<int>(names.size())));
  for (size_t i = 0; i < names.size(); ++i) {
    Panel p;
    p.title = names[i];
    p.yLabel = names[i] + (unit.empty() ? "" : " [" + unit + "]");
    // the plan drawn last: its thin dashed line stays visible on MuJoCo's
    if (!sim.empty()) p.series.push_back(simulationSeries("MuJoCo", simTime, sim[i]));
    p.series.push_back(report::planSeries("plan", planTime, plan[i]));
    f.panels.push_back(std::move(p));
  }
  return f;
}

Figure timeSeries(const std::string& title, const std::vector<std::string>& names,
                  const std::vector<double>& time, const std::vector<std::vector<double>>& values,
                  const std::string& yLabel, Series::Style style) {
  if (values.size() != names.size())
    throw std::invalid_argument("figure '" + title + "': one series per name");
  Figure f;
  f.title = title;
  Panel p;
  p.yLabel = yLabel;
  for (size_t i = 0; i < names.size(); ++i) {
    Series s{names[i], time, values[i]};
    s.style = style;
    p.series.push_back(std::move(s));
  }
  f.panels.push_back(std::move(p));
  return f;
}

Figure paperForceVelocity(double slowC3, double slowC4, double fastC3, double fastC4) {
  Figure f;
  f.title = "Force-velocity relation (paper Fig. 1)";
  f.columns = 2;
  const double vmax = -1.0;  // normalised: v / |v_max|
  auto panel = [&](const std::string& name, double c3, double c4) {
    Panel p;
    p.title = name + " muscle (c3 = " + num(c3) + ", c4 = " + num(c4) + ")";
    p.xLabel = "v / |v_max| (< 0: shortening)";
    p.yLabel = "f_FV";
    p.legend = "off";
    p.yMin = 0.0;
    p.yMax = 1.4;
    Series s{"f_FV", {}, {}};
    for (int i = 0; i <= 300; ++i) {
      const double v = -1.0 + 1.5 * i / 300.0;
      s.x.push_back(v);
      s.y.push_back(forceVelocity(v, vmax, c3, c4));
    }
    p.series.push_back(std::move(s));
    return p;
  };
  f.panels.push_back(panel("Slow", slowC3, slowC4));
  f.panels.push_back(panel("Fast", fastC3, fastC4));
  return f;
}

Figure paperTensionLength(double c1, double c2) {
  Figure f;
  f.title = "Tension-length relation (paper Fig. 2)";
  Panel p;
  p.title = "c1 = " + num(c1) + ", c2 = " + num(c2);
  p.xLabel = "l / l0";
  p.yLabel = "f_TL";
  p.legend = "off";
  p.yMin = 0.0;
  p.yMax = 1.05;
  Series s{"f_TL", {}, {}};
  for (int i = 0; i <= 400; ++i) {
    const double l = 0.5 + 1.1 * i / 400.0;
    s.x.push_back(l);
    s.y.push_back(tensionLength(l, 1.0, c1, c2));
  }
  p.series.push_back(std::move(s));
  f.panels.push_back(std::move(p));
  return f;
}

Figure paperActivationDynamics(double b1, double b2, double b3, double stepOff, double duration) {
  if (!(b2 > 0) || !(duration > 0) || !(stepOff >= 0))
    throw std::invalid_argument("activation figure: b2, duration must be > 0, stepOff >= 0");
  Figure f;
  f.title = "Activation dynamics, b1 = " + num(b1) + ", b2 = " + num(b2) + ", b3 = " + num(b3) +
            " (paper Fig. 3)";
  f.columns = 2;
  Panel response;
  response.title = "Response to an excitation step";
  response.yLabel = "u, gamma, f_AD";
  response.legend = "below";
  response.yMin = 0.0;
  response.yMax = 1.05;
  Series u{"excitation u", {}, {}}, gamma{"calcium gamma", {}, {}}, fad{"f_AD(gamma)", {}, {}};
  u.style = Series::Style::Steps;
  u.dashed = true;
  // closed form of gamma' = b2 (b3 u - gamma), gamma(0) = 0, for piecewise-constant u
  const int samples = 500;
  const double gammaOff = b3 * (1.0 - std::exp(-b2 * stepOff));
  for (int i = 0; i <= samples; ++i) {
    const double t = duration * i / samples;
    const double uu = t < stepOff ? 1.0 : 0.0;
    const double g =
        t < stepOff ? b3 * (1.0 - std::exp(-b2 * t)) : gammaOff * std::exp(-b2 * (t - stepOff));
    u.x.push_back(t);
    u.y.push_back(uu);
    gamma.x.push_back(t);
    gamma.y.push_back(g);
    fad.x.push_back(t);
    fad.y.push_back(activationFactor(g, b1));
  }
  response.series = {u, gamma, fad};
  Panel curve;
  curve.title = "Activation factor";
  curve.xLabel = "calcium concentration gamma";
  curve.yLabel = "f_AD";
  curve.legend = "off";
  curve.yMin = 0.0;
  curve.yMax = 1.05;
  Series c{"f_AD", {}, {}};
  for (int i = 0; i <= 300; ++i) {
    const double g = 1.0 * i / 300.0;
    c.x.push_back(g);
    c.y.push_back(activationFactor(g, b1));
  }
  curve.series.push_back(std::move(c));
  f.panels = {response, curve};
  return f;
}

Figure paperKickAngles(const std::vector<double>& planTime, const std::vector<double>& hipPlan,
                       const std::vector<double>& kneePlan, const std::vector<double>& simTime,
                       const std::vector<double>& hipSim, const std::vector<double>& kneeSim) {
  auto degrees = [](const std::vector<double>& rad) {
    std::vector<double> d(rad.size());
    for (size_t i = 0; i < rad.size(); ++i) d[i] = rad[i] * (180.0 / 3.14159265358979323846);
    return d;
  };
  Figure f;
  f.title = "Kick: joint angles (paper Fig. 10)";
  f.columns = 2;
  auto panel = [&](const std::string& name, const std::vector<double>& plan,
                   const std::vector<double>& sim) {
    Panel p;
    p.title = name;
    p.yLabel = name + " angle [deg]";
    p.legend = "below";
    if (!sim.empty()) p.series.push_back(simulationSeries("MuJoCo replay", simTime, degrees(sim)));
    p.series.push_back(planSeries("optimal plan", planTime, degrees(plan)));
    return p;
  };
  f.panels.push_back(panel("Hip", hipPlan, hipSim));
  f.panels.push_back(panel("Knee", kneePlan, kneeSim));
  return f;
}

Figure paperExcitationCalcium(const std::vector<std::string>& muscles,
                              const std::vector<double>& time,
                              const std::vector<std::vector<double>>& excitation,
                              const std::vector<std::vector<double>>& calcium) {
  if (excitation.size() != muscles.size() || calcium.size() != muscles.size())
    throw std::invalid_argument("excitation figure: one excitation and calcium series per muscle");
  Figure f;
  f.title = "Kick: controls and calcium concentrations (paper Fig. 11)";
  Panel u, g;
  u.title = "Excitations u (controls, corresponding to EMG)";
  u.yLabel = "u";
  u.yMin = -0.02;
  u.yMax = 1.05;
  u.legend = "outside right top";
  g.title = "Calcium ion concentrations gamma";
  g.yLabel = "gamma";
  g.yMin = -0.02;
  g.legend = "outside right top";
  for (size_t i = 0; i < muscles.size(); ++i) {
    u.series.push_back(Series{muscles[i], time, excitation[i]});
    g.series.push_back(Series{muscles[i], time, calcium[i]});
  }
  f.panels = {u, g};
  return f;
}

}  // namespace colloco::report
