"""Scenarios from Python against the CLI (the same library functions): equal results, the same
error messages, validation verdicts, and the GIL released during solves and replays."""
import json
import threading

import pytest

import colloco

GRID = 21  # Bryson-Denham on a coarse grid: a solve of a few tens of milliseconds


@pytest.fixture(scope="module")
def bryson(source_dir):
    return str(source_dir / "scenarios/examples/bryson_denham.yaml")


def with_validation(source_dir, tmp_path, validation):
    """Bryson-Denham with a `validation` map (the URDF path made absolute)."""
    text = (source_dir / "scenarios/examples/bryson_denham.yaml").read_text()
    text = text.replace("../../models/examples/slider.urdf",
                        str(source_dir / "models/examples/slider.urdf"))
    path = tmp_path / "bryson_validated.yaml"
    path.write_text(text + "validation:\n" + validation)
    return str(path)


def test_optimize_equals_cli(bryson, cli, tmp_path):
    sol = colloco.optimize(colloco.load_scenario(bryson), grid=GRID)
    assert sol.converged and sol.status == "optimal"
    cli("optimize", bryson, "--grid", GRID, "--out", tmp_path, "--quiet")
    stored = json.loads((tmp_path / "solution.json").read_text())
    doc = sol.document
    # the same solve: every number of the trajectory and the solve's outcome, bit for bit
    assert doc["trajectory"] == stored["trajectory"]
    for key in ("objective", "iterations", "status", "converged"):
        assert doc["solve"][key] == stored["solve"][key]
    assert doc["nlp"] == stored["nlp"]
    # and the objects: arrays by name
    phase = sol.trajectory.phases[0]
    states = phase.states_by_name
    assert set(states) == {"slide", "slide_velocity"}
    assert phase.times.shape == (GRID,) and states["slide"].shape == (GRID,)
    row = phase.state_names.index("slide")
    # stored one array per grid point
    assert states["slide"].tolist() == [x[row] for x in stored["trajectory"]["phases"][0]["states"]]
    assert abs(sol.objective - 8.0) < 0.1  # the known optimum 4 / (9 l) = 8, coarse grid


def test_run_equals_cli_and_validates(source_dir, cli, tmp_path):
    scenario = with_validation(source_dir, tmp_path,
                               "  joint_rms_rad: {max: 1.0}\n  fell: {equals: false}\n")
    solution, report = colloco.run(scenario, out_dir=str(tmp_path / "py"), grid=GRID)
    proc = cli("run", scenario, "--grid", GRID, "--no-render", "--quiet", "--out", tmp_path / "cli",
               check=False)
    assert proc.returncode == 0, proc.stderr
    stored = json.loads((tmp_path / "cli/report.json").read_text())
    assert report.passed is True and stored["validation"]["passed"] is True
    assert report.report["replay"] == stored["replay"]
    assert report.report["validation"] == stored["validation"]
    assert json.loads((tmp_path / "py/report.json").read_text())["replay"] == stored["replay"]
    samples = report.samples
    assert samples["q"].shape == (len(samples["t"]), 1) and samples["joints"] == ["slide"]


def test_failing_validation(source_dir, cli, tmp_path):
    scenario = with_validation(source_dir, tmp_path, "  joint_rms_rad: {max: 0.0}\n")
    sc = colloco.load_scenario(scenario)
    report = colloco.replay(sc, colloco.optimize(sc, grid=GRID), out_dir=str(tmp_path / "py"))
    assert report.passed is False
    assert [c["passed"] for c in report.checks] == [False]
    proc = cli("run", scenario, "--grid", GRID, "--no-render", "--quiet", "--out", tmp_path / "cli",
               check=False)
    assert proc.returncode == 1


def test_bad_scenario_raises_with_the_cli_message(source_dir, cli, tmp_path):
    bad = tmp_path / "bad_scenario.yaml"
    text = (source_dir / "scenarios/examples/bryson_denham.yaml").read_text()
    bad.write_text(text.replace("objective: effort", "objective: effort\nobjectiv: time"))
    with pytest.raises(colloco.InputError) as err:
        colloco.load_scenario(str(bad))
    assert str(bad) in str(err.value) and "objectiv" in str(err.value)
    proc = cli("run", bad, "--no-render", "--quiet", "--out", tmp_path / "out", check=False)
    assert proc.returncode == 2
    assert proc.stderr.strip() == f"colloco: error: {err.value}"
    with pytest.raises(colloco.InputError, match="missing.yaml"):
        colloco.load_scenario(str(tmp_path / "missing.yaml"))
    with pytest.raises(ValueError, match="at least 2 points"):
        colloco.optimize(colloco.load_scenario(str(source_dir / "scenarios/examples/bryson_denham.yaml")), grid=1)


def overlap(a, b):
    """Length of the intersection of two (start, end) intervals, negative when disjoint."""
    return min(a[1], b[1]) - max(a[0], b[0])


def solve_in_two_threads(scenarios, release_gil):
    barrier = threading.Barrier(len(scenarios))
    results = [None] * len(scenarios)

    def work(k):
        barrier.wait()
        results[k] = colloco.optimize(scenarios[k], grid=61, release_gil=release_gil)

    threads = [threading.Thread(target=work, args=(k,)) for k in range(len(scenarios))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return results


def test_two_solves_run_concurrently(source_dir):
    scenarios = [colloco.load_scenario(str(source_dir / "scenarios/examples" / f))
                 for f in ("bryson_denham.yaml", "double_integrator_min_time.yaml")]
    a, b = solve_in_two_threads(scenarios, release_gil=True)
    assert a.converged and b.converged
    # the solves' own start and end times (taken inside the C++ call) intersect
    assert overlap(a.interval, b.interval) > 0, (a.interval, b.interval)
    # negative control: holding the GIL serializes them, the intervals are disjoint
    a, b = solve_in_two_threads(scenarios, release_gil=False)
    assert overlap(a.interval, b.interval) <= 0, (a.interval, b.interval)


def replay_in_two_threads(sc, sol, folder, release_gil):
    barrier = threading.Barrier(2)
    reports = [None, None]

    def work(k):
        barrier.wait()
        reports[k] = colloco.replay(sc, sol, out_dir=str(folder / f"r{k}"), release_gil=release_gil)

    threads = [threading.Thread(target=work, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return reports


def test_two_replays_run_concurrently(bryson, tmp_path):
    sc = colloco.load_scenario(bryson)
    sol = colloco.optimize(sc, grid=GRID)
    a, b = replay_in_two_threads(sc, sol, tmp_path / "free", release_gil=True)
    assert overlap(a.interval, b.interval) > 0, (a.interval, b.interval)
    assert a.report["replay"] == b.report["replay"]  # deterministic
    # negative control: holding the GIL serializes them
    a, b = replay_in_two_threads(sc, sol, tmp_path / "held", release_gil=False)
    assert overlap(a.interval, b.interval) <= 0, (a.interval, b.interval)


def test_kick_end_to_end_equals_cli(source_dir, cli, tmp_path):
    kick = str(source_dir / "scenarios/kick.yaml")
    solution, report = colloco.run(kick, out_dir=str(tmp_path / "py"))
    cli("run", kick, "--no-render", "--quiet", "--out", tmp_path / "cli")
    stored = json.loads((tmp_path / "cli/report.json").read_text())
    assert report.passed is stored["validation"]["passed"] is True
    for key in ("scenario", "model", "nlp", "replay", "validation"):
        assert report.report[key] == stored[key], key
    assert solution.objective == stored["solve"]["objective"]


def test_render_video(bryson, tmp_path):
    sc = colloco.load_scenario(bryson)
    report = colloco.replay(sc, colloco.optimize(sc, grid=GRID), out_dir=str(tmp_path))
    frames = report.render_video(str(tmp_path / "video.mp4"))
    assert frames > 0 and (tmp_path / "video.mp4").stat().st_size > 1000


def test_saved_solution_is_the_cli_file(bryson, cli, tmp_path):
    sol = colloco.optimize(colloco.load_scenario(bryson), grid=GRID)
    sol.save(str(tmp_path / "py" / "solution.json"))
    cli("optimize", bryson, "--grid", GRID, "--out", tmp_path / "cli", "--quiet")
    ours = json.loads((tmp_path / "py/solution.json").read_text())
    theirs = json.loads((tmp_path / "cli/solution.json").read_text())
    for key in ("objective", "iterations", "status"):
        assert ours["solve"][key] == theirs["solve"][key]
    ours.pop("solve"), theirs.pop("solve")  # the rest of "solve" is timing
    assert isinstance(theirs.pop("run_id"), str)  # the CLI stamps the command's run id
    assert ours == theirs  # the same document, paths relative to each file's folder


def test_robustness_equals_cli(source_dir, cli, tmp_path):
    """colloco.robustness gives robustness.json's content, whatever the thread count."""
    scenario = with_validation(
        source_dir, tmp_path,
        "  joint_rms_rad: {max: 0.02}\n"
        "robustness:\n  samples: 4\n  bisections: 2\n"
        "  factors:\n    kp: {uniform: [0.2, 2.0]}\n    initial_position: {uniform: [-0.05, 0.05]}\n")
    cli("optimize", scenario, "--grid", GRID, "--out", tmp_path / "plan", "--quiet")
    solution = str(tmp_path / "plan/solution.json")
    sc = colloco.load_scenario(scenario)
    one = colloco.robustness(sc, solution, threads=1)
    two = colloco.robustness(sc, solution, threads=2)
    assert one == two
    assert one["samples"] == 4 and len(one["sample_results"]) == 4
    assert one["wilson_95"][0] <= one["pass_rate"] <= one["wilson_95"][1]
    cli("robustness", solution, "--scenario", scenario, "--out", tmp_path / "cli", "--quiet",
        check=False)
    stored = json.loads((tmp_path / "cli/robustness.json").read_text())
    for key in ("pass_rate", "wilson_95", "sample_results", "margins", "metrics", "nominal"):
        assert one[key] == stored[key], key
    plain = tmp_path / "plain"
    plain.mkdir()
    without = with_validation(source_dir, plain, "  fell: {equals: false}\n")
    with pytest.raises(Exception, match="no `robustness` map"):
        colloco.robustness(colloco.load_scenario(without), solution)
