// report.html as `colloco run` builds it (scenarios/cli/run_page.hpp): every metric of a report
// has its row in the page Chromium renders, with booleans as words; the 3D viewer draws a
// non-blank canvas and its time slider moves the robot (the page's own self-test and two real
// screenshots); the page makes no network request. Chromium runs headless with SwiftShader's
// software WebGL; the tests that start it are named *Chromium* and hold a ctest resource lock.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "colloco/model/model.hpp"
#include "colloco/mujoco/filmstrip.hpp"
#include "colloco/mujoco/handle.hpp"
#include "colloco/mujoco/mjcf.hpp"
#include "colloco/mujoco/solution_replay.hpp"
#include "colloco/muscle/muscle.hpp"
#include "colloco/report/html.hpp"
#include "colloco/report/viewer.hpp"
#include "run_page.hpp"
#include "support/leg_swing.hpp"
#include "support/run_command.hpp"

namespace colloco {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Headless Chromium with software WebGL (ANGLE on SwiftShader), no first-run, sync or update
// traffic, a fresh profile, a small window. Its stderr (D-Bus noise) is dropped.
std::string chromium(const std::string& args) {
  return "timeout 90 chromium --headless --no-sandbox --use-gl=angle --use-angle=swiftshader "
         "--enable-unsafe-swiftshader --disable-quic --no-first-run "
         "--disable-background-networking --disable-component-update --disable-sync "
         "--disable-dev-shm-usage --hide-scrollbars --window-size=900,720 "
         "--user-data-dir=$(mktemp -d) " +
         args + " 2>/dev/null";
}

std::string dumpDom(const std::string& url) {
  const auto start = std::chrono::steady_clock::now();
  const test::CommandResult r = test::runCommand(chromium("--dump-dom '" + url + "'"));
  EXPECT_EQ(r.exitCode, 0) << r.err;
  std::cout << "[ chromium ] --dump-dom " << url << ": "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()
            << " s\n";
  return r.out;
}

// The kick leg (URDF visuals: pelvis, thigh, shank, foot) following a swing under PD control.
struct LegReplay {
  Model model = loadUrdf(std::string(COLLOCO_MODELS_DIR) + "/kick_leg/leg.urdf");
  std::string mjcf = mj::exportMjcf(model, {});
  mj::ModelPtr m = mj::loadXmlString(mjcf, "leg.xml");
  mj::ReplayResult result = test::legSwing(model, m.get(), 0.6, 1.2, 0.9);
  /// The same replay with every sample in the first sample's pose (robot and plan).
  mj::ReplayResult frozen() const {
    mj::ReplayResult r = result;
    for (auto& s : r.samples) {
      s.q = result.samples.front().q;
      s.qPlan = result.samples.front().qPlan;
    }
    return r;
  }
};

// A report.json with every kind of entry "replay" has: numbers, null, booleans, strings, nested
// objects, lists of objects (named by "name" or "geom"), lists of numbers, empty lists, settings
// and open-loop results; and checks of each bound kind.
json sampleReport() {
  return json::parse(R"({
    "replay": {
      "joint_rms_rad": 0.0021, "joint_max_rad": 0.0093, "fell": false, "fell_at_s": null,
      "cycles": 3.0, "support_force_ratio": 1.02, "contact_agreement": 0.97,
      "forward_speed_error": -0.013, "feedback_ratio": 0.31,
      "joints": [{"name": "hip", "rms": 0.002, "max": 0.009, "unit": "rad"},
                 {"name": "knee", "rms": 0.003, "max": 0.008, "unit": "rad"}],
      "feet": [{"geom": "fl_foot", "slip_m": 0.012, "agreement": 0.98}],
      "contact_forces": [], "cycle_forward_speed_error_relative": [0.02, 0.031],
      "muscles": {"reserve_torque_rms_nm": 0.27, "calcium_max_deviation": 9e-06},
      "mode": "torque", "open_loop": false, "periodic": true, "servo": true,
      "timestep_s": 0.0005, "control_rate_hz": 1000.0, "latency_s": 0.002,
      "sensor_noise": {"position": 0.001, "velocity": 0.01, "seed": 1},
      "gains": {"hip": {"kp": 300.0, "kd": 10.0}, "knee": {"kp": 200.0, "kd": 8.0}},
      "plant_model": null, "torque_bounds_beyond_drive": [],
      "open_loop_joint_rms_rad": 0.05, "open_loop_joint_max_rad": 0.2, "open_loop_fell": true
    },
    "validation": {"passed": true, "recommended": false, "checks": [
      {"name": "joint_rms_rad", "value": 0.0021, "limit": {"max": 0.01}, "passed": true},
      {"name": "fell", "value": false, "limit": {"equals": false}, "passed": true},
      {"name": "cycles", "value": 3.0, "limit": {"min": 2.0}, "passed": true},
      {"name": "support_force_ratio", "value": 1.02, "limit": {"min": 0.9, "max": 1.1},
       "passed": true},
      {"name": "forward_speed_error", "value": -0.013, "limit": {"max_abs": 0.01},
       "passed": false}]}
  })");
}

// The row ids the page must have for `report`: "check-NAME" for each check, "metric-KEY" for
// every other entry of "replay", objects and lists of objects flattened to dotted names (an
// element by its "name" or "geom").
std::vector<std::string> expectedRowIds(const json& report) {
  std::vector<std::string> ids;
  std::set<std::string> checked;
  for (const auto& c : report["validation"]["checks"]) {
    checked.insert(c["name"].get<std::string>());
    ids.push_back("check-" + c["name"].get<std::string>());
  }
  std::function<void(const std::string&, const json&)> leaves = [&](const std::string& name,
                                                                    const json& v) {
    if (v.is_object()) {
      for (const auto& [k, x] : v.items()) leaves(name + "." + k, x);
    } else if (v.is_array() && !v.empty() && v[0].is_object()) {
      for (const auto& e : v) {
        const std::string element =
            e.contains("name") ? e["name"].get<std::string>() : e["geom"].get<std::string>();
        for (const auto& [k, x] : e.items()) leaves(name + "." + element + "." + k, x);
      }
    } else {
      ids.push_back("metric-" + name);
    }
  };
  for (const auto& [k, v] : report["replay"].items())
    if (!checked.count(k)) leaves(k, v);
  return ids;
}

// The <tr> of `id` in a DOM dump ("" when there is none).
std::string row(const std::string& dom, const std::string& id) {
  const size_t at = dom.find("<tr id=\"" + id + "\"");
  if (at == std::string::npos) return "";
  return dom.substr(at, dom.find("</tr>", at) - at);
}

std::vector<std::string> missingRows(const std::string& dom, const json& report) {
  std::vector<std::string> missing;
  for (const std::string& id : expectedRowIds(report))
    if (row(dom, id).empty()) missing.push_back(id);
  return missing;
}

struct PageParts {
  run::RunScenario scenario;
  SolveReport solve;
  std::string runId = "20260101T000000Z-00000000";
  std::vector<report::FigureRef> figures;
};

report::ReportPage runPage(const json& report, const LegReplay& leg, const PageParts& parts,
                           const json& robustness = json()) {
  return cli::runReportPage({parts.scenario, parts.solve, parts.runId, report, true, robustness,
                             parts.figures, "", "", leg.model, leg.m.get(), leg.result});
}

TEST(ReportHtml, MarginsOfEachComparison) {
  report::MetricRow r;
  r.value = 0.2;
  r.limit = 0.5;
  EXPECT_DOUBLE_EQ(report::metricMargin(r), 0.3);
  r.comparison = "≥";
  EXPECT_DOUBLE_EQ(report::metricMargin(r), -0.3);
  r.comparison = "|·| ≤";
  r.value = -0.7;
  EXPECT_NEAR(report::metricMargin(r), -0.2, 1e-15);
  r.comparison = "∈";
  r.lowerLimit = -1.0;
  EXPECT_NEAR(report::metricMargin(r), 0.3, 1e-15);  // nearer the lower bound
  r.value = 0.45;
  EXPECT_NEAR(report::metricMargin(r), 0.05, 1e-15);
  r.comparison = "=";
  EXPECT_TRUE(std::isnan(report::metricMargin(r)));
  r.comparison = "≤";
  r.text = "no";
  EXPECT_TRUE(std::isnan(report::metricMargin(r)));
  r.text.clear();
  r.checked = false;
  EXPECT_TRUE(std::isnan(report::metricMargin(r)));

  // on the page: signed, in the unit and in % of the limit; beyond the limit marked
  report::ReportPage page;
  page.metrics = {{"err", 0.2, 0.5, true, "rad"}, {"speed", 0.4, 0.5, false, "m/s", "≥"}};
  const std::string html = report::renderReportHtml(page);
  EXPECT_NE(row(html, "check-err").find("+0.3 rad (+60.0 %)"), std::string::npos) << html;
  EXPECT_NE(row(html, "check-speed").find("class=\"num margin neg\">−0.1 m/s (−20.0 %)"),
            std::string::npos)
      << html;
}

TEST(ReportHtml, ViewerDataSubsamplesThePosesOfRobotAndPlan) {
  const LegReplay leg;
  report::ViewerOptions vo;
  vo.maxFrames = 40;
  report::ViewerSummary summary;
  const json v = json::parse(report::viewerJson(leg.model, leg.m.get(), leg.result, vo, &summary));
  ASSERT_EQ(v["t"].size(), 40u);
  EXPECT_EQ(summary.frames, 40);
  EXPECT_DOUBLE_EQ(v["t"][0].get<double>(), 0.0);
  EXPECT_NEAR(v["t"].back().get<double>(), leg.result.samples.back().t, 1e-4);
  ASSERT_TRUE(summary.ghost);
  ASSERT_EQ(v["plan"].size(), 40u);
  const size_t nb = static_cast<size_t>(summary.bodies);
  EXPECT_GE(nb, 3u);  // pelvis, thigh, shank (and foot)
  for (const auto& f : v["sim"]) ASSERT_EQ(f.size(), 7 * nb);
  EXPECT_EQ(v["geoms"].size(), static_cast<size_t>(summary.geoms));
  for (const auto& g : v["geoms"]) {
    EXPECT_LT(g["b"].get<size_t>(), nb);
    EXPECT_NE(g["type"], "plane");
  }
  // poses move: some body's position differs between the first and the last frame, and the
  // quaternions are unit
  double moved = 0;
  for (size_t k = 0; k < 7 * nb; ++k)
    if (k % 7 < 3)
      moved = std::max(moved,
                       std::abs(v["sim"][0][k].get<double>() - v["sim"].back()[k].get<double>()));
  EXPECT_GT(moved, 0.05);
  for (size_t j = 0; j < nb; ++j) {
    double n = 0;
    for (int c = 3; c < 7; ++c) n += std::pow(v["sim"][5][7 * j + c].get<double>(), 2);
    EXPECT_NEAR(n, 1.0, 1e-3);
  }
  // the frozen replay: the same pose in every frame
  const json f = json::parse(report::viewerJson(leg.model, leg.m.get(), leg.frozen(), vo));
  EXPECT_EQ(f["sim"][0], f["sim"].back());
  EXPECT_THROW(report::viewerJson(leg.model, leg.m.get(), mj::ReplayResult{}, vo),
               std::invalid_argument);
  vo.maxFrames = 1;
  EXPECT_THROW(report::viewerJson(leg.model, leg.m.get(), leg.result, vo), std::invalid_argument);
}

// A dense mesh (a UV sphere of 4800 triangles) is decimated to the triangle budget.
TEST(ReportHtml, ViewerDrawsTheMusclesAndTheStruckBall) {
  const Model model = loadUrdf(std::string(COLLOCO_MODELS_DIR) + "/kick_leg/leg.urdf");
  const MuscleModel muscles =
      loadMuscles(std::string(COLLOCO_MODELS_DIR) + "/kick_leg/muscles.yaml", model);
  mj::MjcfOptions mo;
  mo.tendons = mj::drawnMuscles(muscles);
  mo.ball.enabled = true;
  mo.ball.position = Vec3(0.6, 0.0, -0.7);
  mo.ball.striker = "ankle";
  const mj::ModelPtr m = mj::loadXmlString(mj::exportMjcf(model, mo), "leg.xml");
  // frames with rising activations; the last two move the ball, as a follow-through does
  std::vector<mj::ReplayFrame> frames(6);
  for (size_t k = 0; k < frames.size(); ++k) {
    mj::ReplayFrame& f = frames[k];
    f.t = 0.05 * k;
    f.qSim = (VecX(2) << 0.2 * k, 0.3).finished();
    f.qPlan = f.qSim;
    f.activation = VecX::Constant(5, 0.2 * k);
    if (k >= 4) {
      f.qPlan.resize(0);  // past the plan's end
      f.qposMuJoCo.assign(m->qpos0, m->qpos0 + m->nq);
      f.qposMuJoCo[m->jnt_qposadr[mj_name2id(m.get(), mjOBJ_JOINT, "ball")]] += 0.5 * (k - 3);
    }
  }
  report::ViewerSummary summary;
  const json v = json::parse(report::viewerJson(model, m.get(), frames, {}, &summary));
  ASSERT_EQ(v["tendons"].size(), 5u);
  for (const auto& t : v["tendons"]) EXPECT_EQ(t["n"], 3);  // origin, via point, insertion
  ASSERT_EQ(v["ten"].size(), frames.size());
  EXPECT_EQ(v["ten"][0].size(), 5u * 3 * 3);
  ASSERT_TRUE(v["act"].is_array());
  EXPECT_DOUBLE_EQ(v["act"][5][0].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(v["act"][0][0].get<double>(), 0.0);
  // the muscles move with the leg
  EXPECT_NE(v["ten"][0], v["ten"][3]);
  // the ghost holds the plan's last pose past its end
  ASSERT_TRUE(v["plan"].is_array());
  EXPECT_EQ(v["plan"][4], v["plan"][3]);
  // the ball is drawn and flies in the last frames: some stored body moves by 0.5 m in x
  bool flies = false;
  for (size_t j = 0; 7 * j < v["sim"][5].size(); ++j)
    flies |=
        std::abs(v["sim"][5][7 * j].get<double>() - v["sim"][3][7 * j].get<double>() - 1.0) < 1e-3;
  EXPECT_TRUE(flies);
  // without activations the muscles keep their colour: no "act"
  for (auto& f : frames) f.activation.resize(0);
  EXPECT_TRUE(json::parse(report::viewerJson(model, m.get(), frames))["act"].is_null());
  EXPECT_THROW(report::viewerJson(model, m.get(), std::vector<mj::ReplayFrame>{}),
               std::invalid_argument);
}

TEST(ReportHtml, ViewerDecimatesLargeMeshes) {
  const std::string dir = test::makeTempDir("viewer_mesh");
  std::ostringstream obj;
  const int rings = 40, segments = 60;
  for (int i = 0; i <= rings; ++i)
    for (int j = 0; j < segments; ++j) {
      const double th = M_PI * i / rings, ph = 2 * M_PI * j / segments;
      obj << "v " << 0.1 * std::sin(th) * std::cos(ph) << " " << 0.1 * std::sin(th) * std::sin(ph)
          << " " << 0.1 * std::cos(th) << "\n";
    }
  int faces = 0;
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      const int a = i * segments + j + 1, b = i * segments + (j + 1) % segments + 1;
      const int c = a + segments, d = b + segments;
      obj << "f " << a << " " << c << " " << b << "\nf " << b << " " << c << " " << d << "\n";
      faces += 2;
    }
  test::writeFile(dir + "/ball.obj", obj.str());
  test::writeFile(dir + "/robot.urdf", R"(<robot name="ball"><link name="base"/>
  <joint name="swing" type="revolute"><parent link="base"/><child link="arm"/>
    <axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="50" velocity="10"/></joint>
  <link name="arm"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01"
    ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 -0.3"/><geometry><mesh filename="ball.obj"/></geometry></visual>
  </link></robot>)");
  const Model model = loadUrdf(dir + "/robot.urdf");
  const mj::ModelPtr m = mj::loadXmlString(mj::exportMjcf(model, {}), "ball.xml");
  const mj::Replayer replayer(model, m.get());
  mj::ReplayOptions ro;
  ro.duration = 0.1;
  const mj::ReplayResult result = replayer.run(
      [](double t, VecX& q, VecX& v, VecX& u) {
        q = VecX::Constant(1, t);
        v = VecX::Ones(1);
        u = VecX::Zero(1);
      },
      ro);
  report::ViewerOptions vo;
  vo.maxMeshTriangles = 600;
  report::ViewerSummary s;
  const json v = json::parse(report::viewerJson(model, m.get(), result, vo, &s));
  EXPECT_GE(s.meshTrianglesOriginal, faces - 2 * segments);  // MuJoCo drops the poles' slivers
  EXPECT_LE(s.meshTriangles, 600);
  EXPECT_GT(s.meshTriangles, 100);
  ASSERT_EQ(v["meshes"].size(), 1u);
  const size_t nv = v["meshes"][0]["v"].size() / 3;
  EXPECT_EQ(v["meshes"][0]["f"].size(), static_cast<size_t>(3 * s.meshTriangles));
  for (const auto& i : v["meshes"][0]["f"]) EXPECT_LT(i.get<size_t>(), nv);
  // within the budget: the mesh as MuJoCo has it
  vo.maxMeshTriangles = 100000;
  report::viewerJson(model, m.get(), result, vo, &s);
  EXPECT_EQ(s.meshTriangles, s.meshTrianglesOriginal);
}

// The viewer data cannot end its <script> element, whatever the names in it.
TEST(ReportHtml, ViewerDataCannotCloseItsScript) {
  report::ReportPage page;
  page.viewer = R"({"t":[0],"name":"</script><script>alert(1)</script>"})";
  const std::string html = report::renderReportHtml(page);
  const size_t data = html.find("<script type=\"application/json\" id=\"viewer-data\">");
  ASSERT_NE(data, std::string::npos);
  EXPECT_EQ(html.find("</script><script>alert"), std::string::npos);
  EXPECT_NE(html.find("\\u003c/script>\\u003cscript>alert(1)", data), std::string::npos);
}

TEST(ReportHtml, UnitsFromTheKeysSuffix) {
  const LegReplay leg;
  json report = sampleReport();
  report["replay"]["ball_speed_m_s"] = 14.4;
  report["replay"]["knee_speed_rad_s"] = 25.9;
  report["replay"]["plan_duration_s"] = 0.23;
  const std::string html = report::renderReportHtml(runPage(report, leg, PageParts{}));
  // compound suffixes before their last part: a speed in m/s is not a time in s
  EXPECT_NE(row(html, "metric-ball_speed_m_s").find("14.4 m/s"), std::string::npos)
      << row(html, "metric-ball_speed_m_s");
  EXPECT_NE(row(html, "metric-knee_speed_rad_s").find("25.9 rad/s"), std::string::npos)
      << row(html, "metric-knee_speed_rad_s");
  EXPECT_NE(row(html, "metric-plan_duration_s").find("0.23 s"), std::string::npos)
      << row(html, "metric-plan_duration_s");
}

TEST(ReportHtml, EveryMetricRowIsInTheDomInChromium) {
  const LegReplay leg;
  const json report = sampleReport();
  const std::string dir = test::makeTempDir("report_rows");
  report::writeReportHtml(dir + "/report.html", runPage(report, leg, PageParts{}));
  const std::string dom = dumpDom("file://" + dir + "/report.html");
  const std::vector<std::string> missing = missingRows(dom, report);
  EXPECT_TRUE(missing.empty()) << "missing rows: " << ::testing::PrintToString(missing);
  EXPECT_GT(expectedRowIds(report).size(), 40u);

  // booleans as words, never as 0 or 1
  EXPECT_NE(row(dom, "check-fell").find(">did not fall</td><td class=\"num\">did not fall<"),
            std::string::npos)
      << row(dom, "check-fell");
  EXPECT_NE(row(dom, "metric-servo").find(">yes<"), std::string::npos);
  EXPECT_NE(row(dom, "metric-open_loop").find(">no<"), std::string::npos);
  EXPECT_NE(row(dom, "metric-open_loop_fell").find(">fell<"), std::string::npos);
  EXPECT_NE(row(dom, "metric-fell_at_s").find(">—<"), std::string::npos);
  // limits and margins, units from the key or the element's "unit"
  EXPECT_NE(row(dom, "check-joint_rms_rad").find("≤ 0.01 rad"), std::string::npos);
  EXPECT_NE(row(dom, "check-joint_rms_rad").find("+0.0079 rad (+79.0 %)"), std::string::npos)
      << row(dom, "check-joint_rms_rad");
  EXPECT_NE(row(dom, "check-support_force_ratio").find("∈ [0.9, 1.1]"), std::string::npos);
  EXPECT_NE(row(dom, "check-forward_speed_error").find("−0.003 (−30.0 %)"), std::string::npos)
      << row(dom, "check-forward_speed_error");
  EXPECT_NE(row(dom, "metric-joints.knee.max").find("0.008 rad"), std::string::npos);
  EXPECT_NE(row(dom, "metric-gains.hip.kp").find(">300<"), std::string::npos);
  // the settings and the open loop in their own sections, the viewer present
  const size_t settings = dom.find("<h2>Replay settings</h2>");
  const size_t openLoop = dom.find("<h2>Open loop</h2>");
  ASSERT_NE(settings, std::string::npos);
  ASSERT_NE(openLoop, std::string::npos);
  EXPECT_GT(dom.find("id=\"metric-timestep_s\""), settings);
  EXPECT_GT(dom.find("id=\"metric-open_loop_joint_rms_rad\""), openLoop);
  EXPECT_NE(dom.find("<dt>MuJoCo integrator</dt>"), std::string::npos);
  EXPECT_NE(dom.find("id=\"viewer-canvas\""), std::string::npos);
}

// The check itself fails for a page that leaves a metric out.
TEST(ReportHtml, PageWithoutAMetricFailsTheRowCheckInChromium) {
  const LegReplay leg;
  const json report = sampleReport();
  json reduced = report;
  reduced["replay"].erase("feedback_ratio");
  reduced["replay"]["gains"].erase("knee");
  const std::string dir = test::makeTempDir("report_rows_missing");
  report::writeReportHtml(dir + "/report.html", runPage(reduced, leg, PageParts{}));
  const std::string dom = dumpDom("file://" + dir + "/report.html");
  EXPECT_EQ(missingRows(dom, report),
            (std::vector<std::string>{"metric-feedback_ratio", "metric-gains.knee.kd",
                                      "metric-gains.knee.kp"}));
  EXPECT_TRUE(missingRows(dom, reduced).empty());
}

// The self-test of report.html#selftest, as written into #viewer-selftest.
std::string selftest(const std::string& dom) {
  const std::string open = "<pre id=\"viewer-selftest\">";
  const size_t at = dom.find(open);
  if (at == std::string::npos) return "";
  return dom.substr(at + open.size(), dom.find("</pre>", at) - at - open.size());
}

long field(const std::string& s, const std::string& key) {
  const size_t at = s.find(key + "=");
  return at == std::string::npos ? -1 : std::stol(s.substr(at + key.size() + 1));
}

std::string viewerPage(const std::string& dir, const LegReplay& leg, const mj::ReplayResult& r) {
  report::ReportPage page;
  page.title = "viewer";
  page.viewer = report::viewerJson(leg.model, leg.m.get(), r);
  report::writeReportHtml(dir + "/report.html", page);
  return dir + "/report.html";
}

TEST(ReportHtml, ViewerSelfTestDrawsAndTheSliderMovesTheRobotInChromium) {
  const LegReplay leg;
  const std::string moving = viewerPage(test::makeTempDir("viewer_moving"), leg, leg.result);
  const std::string s = selftest(dumpDom("file://" + moving + "#selftest"));
  ASSERT_NE(s.find("webgl=yes"), std::string::npos) << s;
  EXPECT_NE(s.find("result=ok"), std::string::npos) << s;
  EXPECT_EQ(field(s, "frames"), 300);
  EXPECT_EQ(field(s, "slider"), 299) << "the slider ends at the last frame";
  EXPECT_GT(field(s, "drawn"), 800 * 450 / 10) << s;
  EXPECT_GT(field(s, "changed"), 800 * 450 / 1000) << s;

  // negative: every frame in the same pose draws the same picture
  const std::string frozen = viewerPage(test::makeTempDir("viewer_frozen"), leg, leg.frozen());
  const std::string f = selftest(dumpDom("file://" + frozen + "#selftest"));
  EXPECT_NE(f.find("result=unchanged"), std::string::npos) << f;
  EXPECT_EQ(field(f, "changed"), 0) << f;
  EXPECT_GT(field(f, "drawn"), 800 * 450 / 10) << f;
}

// The canvas in a screenshot: the box of the pixels of its background colour #dfe7ef.
struct Box {
  int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
};
Box canvasBox(const mj::Image& img) {
  Box b;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const auto* p = img.pixel(x, y);
      if (std::abs(p[0] - 0xdf) <= 2 && std::abs(p[1] - 0xe7) <= 2 && std::abs(p[2] - 0xef) <= 2) {
        b.x0 = std::min(b.x0, x);
        b.y0 = std::min(b.y0, y);
        b.x1 = std::max(b.x1, x);
        b.y1 = std::max(b.y1, y);
      }
    }
  return b;
}

// Pixels of the canvas (as found in `a`) that differ between two screenshots.
long canvasDifference(const std::string& page, const std::string& dir) {
  for (const char* t : {"0", "end"}) {
    const auto start = std::chrono::steady_clock::now();
    const test::CommandResult r = test::runCommand(
        chromium("--screenshot=" + dir + "/t_" + t + ".png 'file://" + page + "#t=" + t + "'"));
    EXPECT_EQ(r.exitCode, 0) << r.err;
    std::cout << "[ chromium ] --screenshot #t=" << t << ": "
              << std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()
              << " s\n";
  }
  const mj::Image a = mj::readPng(dir + "/t_0.png"), b = mj::readPng(dir + "/t_end.png");
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  const Box box = canvasBox(a);
  EXPECT_GT(box.x1 - box.x0, 400) << "the canvas is in the screenshot";
  EXPECT_GT(box.y1 - box.y0, 200);
  long differ = 0;
  for (int y = box.y0; y <= box.y1; ++y)
    for (int x = box.x0; x <= box.x1; ++x) {
      const auto *p = a.pixel(x, y), *q = b.pixel(x, y);
      differ +=
          std::abs(p[0] - q[0]) > 16 || std::abs(p[1] - q[1]) > 16 || std::abs(p[2] - q[2]) > 16;
    }
  return differ;
}

TEST(ReportHtml, ViewerScreenshotsAtTwoTimesDifferInChromium) {
  const LegReplay leg;
  const std::string dir = test::makeTempDir("viewer_shots");
  const long moving = canvasDifference(viewerPage(dir, leg, leg.result), dir);
  EXPECT_GT(moving, 2000) << "the robot moved between t = 0 and the end";
  // negative: the same pose at both times gives the same canvas
  const std::string frozenDir = test::makeTempDir("viewer_shots_frozen");
  EXPECT_EQ(canvasDifference(viewerPage(frozenDir, leg, leg.frozen()), frozenDir), 0);
}

// References that would load something from elsewhere: src/href/url()/@import of an http(s) or
// protocol-relative address. (three.js's text contains the XHTML namespace URI and comments with
// addresses; those load nothing, so only references are looked for.)
std::vector<std::string> remoteReferences(const std::string& html) {
  std::vector<std::string> found;
  for (const char* pattern : {"src=\"http", "href=\"http", "src=\"//", "href=\"//", "url(http",
                              "url(\"http", "url('http", "url(//", "@import"}) {
    if (html.find(pattern) != std::string::npos) found.push_back(pattern);
  }
  return found;
}

// URL requests Chromium's network stack started for the page: in the net log (--log-net-log),
// URL_REQUEST_START_JOB events whose network isolation key is the file:// page's site. The
// browser's own background requests (component updates, accounts) have other keys ("null null",
// google.com) and are not the page's. Files the page reads (file://) do not go through the
// network stack and are not in the log at all, so every listed URL is a network request.
std::vector<std::string> pageRequests(const std::string& netLog) {
  json log;
  try {
    log = json::parse(slurp(netLog));
  } catch (const json::exception& e) {
    ADD_FAILURE() << netLog << ": " << e.what();
    return {};
  }
  const int startJob = log["constants"]["logEventTypes"]["URL_REQUEST_START_JOB"].get<int>();
  std::vector<std::string> urls;
  for (const auto& e : log["events"]) {
    if (e.value("type", -1) != startJob || !e.contains("params")) continue;
    const json& p = e["params"];
    if (p.value("network_isolation_key", "").find("file://") == std::string::npos) continue;
    urls.push_back(p.value("url", ""));
  }
  return urls;
}

std::vector<std::string> requestsOpening(const std::string& page) {
  const std::string netLog = page + ".netlog.json";
  const auto start = std::chrono::steady_clock::now();
  const test::CommandResult r =
      test::runCommand(chromium("--log-net-log=" + netLog + " --dump-dom 'file://" + page + "'"));
  EXPECT_EQ(r.exitCode, 0) << r.err;
  std::cout << "[ chromium ] --log-net-log: "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()
            << " s\n";
  return pageRequests(netLog);
}

TEST(ReportHtml, PageMakesNoNetworkRequestInChromium) {
  const LegReplay leg;
  const std::string dir = test::makeTempDir("report_network");
  // the page with all it shows: viewer, video, filmstrip and a figure next to it
  const mj::Image frame(64, 48, 128);
  mj::writePng(dir + "/filmstrip.png", frame);
  mj::writePng(dir + "/fig.png", frame);
  PageParts parts;
  parts.figures = {{"fig.png", "a figure"}};
  report::ReportPage page = runPage(sampleReport(), leg, parts);
  page.filmstrip = "filmstrip.png";
  page.video = "video.mp4";
  report::writeReportHtml(dir + "/report.html", page);
  const std::string html = slurp(dir + "/report.html");
  EXPECT_TRUE(remoteReferences(html).empty()) << ::testing::PrintToString(remoteReferences(html));
  EXPECT_NE(html.find("<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none';"),
            std::string::npos);
  EXPECT_TRUE(requestsOpening(dir + "/report.html").empty());

  // negative: a plain page with a remote image is caught, in the text and in the net log
  test::writeFile(
      dir + "/remote.html",
      "<!DOCTYPE html><html><body><img src=\"http://127.0.0.1:9/x.png\"></body></html>");
  EXPECT_EQ(remoteReferences(slurp(dir + "/remote.html")), std::vector<std::string>{"src=\"http"});
  EXPECT_EQ(requestsOpening(dir + "/remote.html"),
            std::vector<std::string>{"http://127.0.0.1:9/x.png"});
  // and the report page's policy blocks such a reference before it becomes a request
  page.figures.push_back({"http://127.0.0.1:9/x.png", "remote"});
  report::writeReportHtml(dir + "/blocked.html", page);
  EXPECT_FALSE(remoteReferences(slurp(dir + "/blocked.html")).empty());
  EXPECT_TRUE(requestsOpening(dir + "/blocked.html").empty());
}

}  // namespace
}  // namespace colloco
