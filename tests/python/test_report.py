"""dwell.report: figures and report.html from run directories made by the real `dwell run`."""

from __future__ import annotations

import hashlib
import json
import os
import subprocess
import sys
import xml.etree.ElementTree as ET
from html.parser import HTMLParser
from pathlib import Path
from typing import Callable, Dict, List

import numpy as np
import pytest

from conftest import PYTHON_DIR, report_env

from dwell.report import EXIT_BAD_OPTION, EXIT_BAD_RUN, EXIT_UNAVAILABLE, load_run, make_report
from dwell.report.decimate import change_indices, minmax_indices, path_indices, runs_by_value, spans
from dwell.report.rundir import RunDirectoryError

EXPECTED_FIGURES = ("trajectory", "errors", "bounded", "budget", "dwell")
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


class References(HTMLParser):
    """Every src= and href= of a page."""

    def __init__(self) -> None:
        super().__init__()
        self.refs: List[str] = []
        self.tags: List[str] = []

    def handle_starttag(self, tag: str, attrs) -> None:
        self.tags.append(tag)
        for name, value in attrs:
            if name in ("src", "href") and value is not None:
                self.refs.append(value)


def references(page: Path) -> References:
    parser = References()
    parser.feed(page.read_text(encoding="utf-8"))
    return parser


def digest(directory: Path) -> Dict[str, str]:
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(directory.iterdir()) if p.is_file()}


class Reported:
    def __init__(self, directory: Path, result, before: Dict[str, str]) -> None:
        self.directory, self.result, self.before = directory, result, before


@pytest.fixture(scope="session")
def reported_runs(make_run: Callable[..., Path]) -> Callable[[str], Reported]:
    """reported_runs(scenario) -> its run directory with the report made (once per session)."""
    done: Dict[str, Reported] = {}

    def get(scenario: str) -> Reported:
        if scenario not in done:
            directory = make_run(scenario)
            before = digest(directory)
            done[scenario] = Reported(directory, make_report(directory), before)
        return done[scenario]

    return get


@pytest.fixture
def reported(reported_runs: Callable[[str], Reported]) -> Callable[[str], Path]:
    return lambda scenario: reported_runs(scenario).directory


# --- the report of each built-in scenario --------------------------------------------------


def test_report_builds_for_each_builtin_scenario(builtin_scenario: str, reported_runs: Callable[[str], Reported]) -> None:
    made = reported_runs(builtin_scenario)
    directory, result = made.directory, made.result
    assert result.html == directory / "report.html"
    assert result.skipped == [], f"figures skipped for {builtin_scenario}: {result.skipped}"
    for name in EXPECTED_FIGURES:
        for fmt in ("png", "svg"):
            path = directory / "figures" / f"{name}.{fmt}"
            assert path.is_file() and path.stat().st_size > 0, f"{path} missing or empty"
            assert path in result.figures
    after = {k: v for k, v in digest(directory).items() if k in made.before}
    assert after == made.before, "the report changed the run's data files"
    assert not list(directory.rglob("*.tmp-*")), "temporary files left behind"


def test_every_expected_file_is_a_valid_image(builtin_scenario: str, reported: Callable[[str], Path]) -> None:
    directory = reported(builtin_scenario)
    assert (directory / "report.html").stat().st_size > 0
    for name in EXPECTED_FIGURES:
        png = (directory / "figures" / f"{name}.png").read_bytes()
        assert png.startswith(PNG_MAGIC)
        width, height = int.from_bytes(png[16:20], "big"), int.from_bytes(png[20:24], "big")
        assert 800 <= width <= 2000 and 500 <= height <= 2400, f"{name}.png is {width}x{height}"
        root = ET.parse(directory / "figures" / f"{name}.svg").getroot()
        assert root.tag.endswith("svg")


def test_html_references_only_files_that_exist(builtin_scenario: str, reported: Callable[[str], Path]) -> None:
    directory = reported(builtin_scenario)
    page = directory / "report.html"
    parsed = references(page)
    local = [r for r in parsed.refs if not r.startswith("#")]
    assert local, "the report links no files"
    for ref in local:
        assert "://" not in ref and not ref.startswith("//"), f"external reference {ref} (the report must work offline)"
        assert not Path(ref).is_absolute(), f"absolute reference {ref}"
        target = (directory / ref).resolve()
        assert target.is_file(), f"report.html references {ref}, which does not exist"
        assert directory.resolve() in target.parents, f"{ref} points outside the run directory"
    for name in EXPECTED_FIGURES:
        assert f"figures/{name}.png" in local and f"figures/{name}.svg" in local
    for tag in ("script", "link", "iframe"):
        assert tag not in parsed.tags, f"report.html has a <{tag}> (it must be self-contained)"


def test_html_holds_metrics_dwell_table_and_scenario(builtin_scenario: str, reported: Callable[[str], Path]) -> None:
    directory = reported(builtin_scenario)
    text = (directory / "report.html").read_text(encoding="utf-8")
    run = load_run(directory)
    assert run.title in text
    # the metrics table: a header row, then one row per metric of summary.json
    assert "<h3>Metrics</h3><table id='metrics'>" in text
    metrics = text.split("<table id='metrics'>", 1)[1].split("</tbody>", 1)[0]
    assert metrics.count("<tr>") == 1 + len(run.metrics) and len(run.metrics) > 5
    assert "Dwell times per cycle" in text
    # one table row per cycle of cycles.csv
    body = text.split("Dwell times per cycle", 1)[1].split("<tbody>", 1)[1].split("</tbody>", 1)[0]
    assert body.count("<tr>") == len(run.cycles)
    from html import escape
    for line in run.scenario_text.splitlines():
        if line.strip():
            assert escape(line) in text, f"scenario line missing from report.html: {line}"


def test_figures_follow_the_metadata_not_the_name(copy_run: Callable[..., Path]) -> None:
    """A renamed scenario with a polygon region, a union and a polyline path still gets every figure."""
    directory = copy_run("ch4-observer")
    summary = json.loads((directory / "summary.json").read_text())
    summary["scenario"] = "renamed-by-test"
    summary["region"]["geometry"] = {"type": "union", "members": [
        {"type": "polygon", "components": [0, 1], "vertices": [[-1, -1], [1, -1], [1, 1], [-1, 1]]},
        {"type": "disc", "components": [0, 1], "center": [1.5, 0], "radius": 0.4},
        {"type": "camera-cone", "components": [0, 1]},  # a later chapter's shape: noted, not fatal
    ]}
    summary["path"]["geometry"] = {"type": "polyline", "components": [0, 1], "closed": True,
                                   "waypoints": [[-1.5, -1.5], [1.5, -1.5], [1.5, 1.5], [-1.5, 1.5]]}
    summary["metrics"]["a_metric_added_later"] = 42
    (directory / "summary.json").write_text(json.dumps(summary))
    result = make_report(directory)
    assert result.skipped == []
    assert any("camera-cone" in note for note in result.notes)
    text = (directory / "report.html").read_text()
    assert "renamed-by-test (seed 1)" in text
    assert "a_metric_added_later" in text
    assert "camera-cone" in text


def test_chapter2_draws_the_landmark_the_camera_and_the_bezier_path(reported: Callable[[str], Path]) -> None:
    """Figs 2-2, 2-5: the top-down view of a unicycle run shows the landmark and the camera's cones,
    the Bézier reference is drawn, and nothing of chapter 2 is left as a 'not drawn' note."""
    directory = reported("ch2-certified")
    text = (directory / "report.html").read_text()
    assert "Star: the landmark" in text
    assert "the reference q_d (2-6)" in text
    assert "not drawn" not in text and "could not be drawn" not in text
    summary = json.loads((directory / "summary.json").read_text())
    assert summary["bounded_quantity"] == "V" and summary["threshold_quantity"] == "V"  # V_σ (2-32)
    assert summary["saturation"]["ticks"] == 0


def test_the_relay_shows_its_learning_and_other_designs_do_not_list_it(reported: Callable[[str], Path]) -> None:
    """Figs 5-5..5-7: the relay's time series records its design values, and its report draws them;
    a design without them neither draws nor lists the figure as skipped."""
    relay = reported("ch5-relay-learning")
    header = (relay / "timeseries.csv").read_text().split("\n", 1)[0].split(",")
    summary = json.loads((relay / "summary.json").read_text())
    assert header[-len(summary["design_values"]):] == summary["design_values"]
    assert (relay / "figures" / "learning.png").read_bytes().startswith(PNG_MAGIC)
    assert "figures/learning.png" in references(relay / "report.html").refs
    other = reported("ch4-reset")
    assert not (other / "figures" / "learning.png").exists()
    assert "learning" not in (other / "report.html").read_text()  # neither drawn nor listed as skipped
    assert "W_hat_norm" not in (other / "timeseries.csv").read_text().split("\n", 1)[0]


def test_an_explorer_run_shows_no_threshold_and_its_worst_case_reset_error(copy_run: Callable[..., Path]) -> None:
    """The chapter 5 explorer's metadata: threshold 0 (none) and e_tilde_r,I under its own name."""
    from dwell.report.tables import parameters_table
    directory = copy_run("ch4-reset")
    summary = json.loads((directory / "summary.json").read_text())
    assert "reset_bound" not in summary and "reset" not in summary["bound_names"]  # other designs: no such key
    summary.update({"threshold": 0.0, "threshold_quantity": "none", "reset_bound": 0.2})
    summary["bound_names"]["reset"] = "etilde_r_I"
    (directory / "summary.json").write_text(json.dumps(summary))
    rows = {row[0]: row[1:] for row in parameters_table(load_run(directory)).rows}
    assert rows["threshold ê_T"] == ["none", ""]
    assert rows["worst-case reset error ẽ_r,I (etilde_r_I)"][1] == "m"
    assert float(rows["worst-case reset error ẽ_r,I (etilde_r_I)"][0]) == 0.2


def test_a_relay_run_shows_no_threshold_and_its_bound_at_the_target(make_run: Callable[..., Path]) -> None:
    """The chapter 5 relay: threshold 0 (none: Theorem 5.1 has none) and e_tilde_r,I as the bound at the target."""
    from dwell.report.figures import implied_limits
    from dwell.report.tables import parameters_table
    directory = make_run("ch5-relay-learning")
    summary = json.loads((directory / "summary.json").read_text())
    assert summary["design"] == "chapter5-relay"
    assert summary["threshold"] == 0.0 and summary["threshold_quantity"] == "none"
    assert summary["bound_names"]["threshold"] == "" and summary["bound_names"]["reset"] == "etilde_r_I"
    assert summary["reset_bound"] == 0.2 and summary["upper_bound"] == 0.6
    assert summary["metrics"]["threshold"] == 0.0
    run = load_run(directory)
    assert run.threshold is None
    assert all(limit.kind != "threshold" for signal in ("e", "e_hat", "e_tilde") for limit in implied_limits(run, signal))
    rows = {row[0]: row[1:] for row in parameters_table(run).rows}
    assert rows["threshold ê_T"] == ["none", ""]
    assert not any(label.startswith("worst-case reset error") for label in rows)
    assert rows["bound on ‖ẽ_r‖ at the target ẽ_r,I (etilde_r_I)"][1] == "m"
    assert float(rows["bound on ‖ẽ_r‖ at the target ẽ_r,I (etilde_r_I)"][0]) == 0.2


def test_figures_are_skipped_not_failed_when_the_run_lacks_what_they_need(copy_run: Callable[..., Path]) -> None:
    directory = copy_run("ch3-sim")
    summary = json.loads((directory / "summary.json").read_text())
    del summary["bounded_quantity"]
    (directory / "summary.json").write_text(json.dumps(summary))
    result = make_report(directory)
    assert [name for name, _ in result.skipped] == ["bounded"]
    assert "bounded_quantity" in result.skipped[0][1]
    assert "bounded" in (directory / "report.html").read_text()  # says what was not drawn


def test_only_remakes_some_figures_and_the_page_keeps_the_others(copy_run: Callable[..., Path]) -> None:
    directory = copy_run("ch4-reset")
    make_report(directory)
    before = {name: (directory / "figures" / f"{name}.svg").stat().st_mtime_ns for name in EXPECTED_FIGURES}
    done = subprocess.run([sys.executable, "-m", "dwell.report", str(directory), "--only", "budget,dwell",
                           "--formats", "png", "-q"], capture_output=True, text=True, env=report_env(), check=False)
    assert done.returncode == 0 and done.stdout == "", done.stderr
    refs = [r for r in references(directory / "report.html").refs if r.startswith("figures/")]
    for name in EXPECTED_FIGURES:
        assert f"figures/{name}.png" in refs, f"report.html dropped {name}"
        if name not in ("budget", "dwell"):
            assert f"figures/{name}.svg" in refs
            assert (directory / "figures" / f"{name}.svg").stat().st_mtime_ns == before[name], f"{name} remade"
    assert list(dict.fromkeys(r for r in refs if r.endswith(".png"))) == [f"figures/{n}.png" for n in EXPECTED_FIGURES]
    result = make_report(directory, only=["errors"], formats=["svg"])
    assert result.figures == [directory / "figures" / "errors.svg"]
    refs = references(directory / "report.html").refs
    assert all(f"figures/{name}.png" in refs for name in EXPECTED_FIGURES if name != "errors")
    assert "figures/errors.svg" in refs and "figures/errors.png" not in refs  # the page shows what was just made
    with pytest.raises(ValueError, match=r"unknown figure nope; expected one of: trajectory, errors, bounded, "):
        make_report(directory, only=["nope"])


BAD_OPTIONS = {
    "unknown figure": (["--only", "trajectory,nope"], "--only 'trajectory,nope': unknown figure nope; expected a "
                       "comma-separated list of: trajectory, errors, bounded, budget, learning, dwell"),
    "no figure": (["--only", ""], "--only '': no figure given; expected a comma-separated list of: trajectory, "),
    "unknown format": (["--formats", "jpg"], "--formats 'jpg': unknown figure format jpg; expected a "
                       "comma-separated list of: png, svg, pdf"),
    "no format": (["--formats", ""], "--formats '': no figure format given; expected a comma-separated list of: png, "),
}


@pytest.mark.parametrize("bad", sorted(BAD_OPTIONS))
def test_a_bad_option_is_one_line_and_exit_2(bad: str, copy_run: Callable[..., Path]) -> None:
    args, message = BAD_OPTIONS[bad]
    directory = copy_run("ch4-reset")
    before = digest(directory)
    done = subprocess.run([sys.executable, "-m", "dwell.report", str(directory), *args], capture_output=True,
                          text=True, env=report_env(), check=False)
    assert done.returncode == EXIT_BAD_OPTION == 2, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"dwell.report: error: {message}"), done.stderr
    assert digest(directory) == before and not (directory / "figures").exists()


def test_written_files_get_the_umask_mode_not_mkstemps(copy_run: Callable[..., Path]) -> None:
    directory = copy_run("ch4-reset")
    old = os.umask(0o027)
    try:
        result = make_report(directory, only=["budget"])
    finally:
        os.umask(old)
    for path in [result.html, *result.figures]:
        assert path.stat().st_mode & 0o777 == 0o640, f"{path.name}: {oct(path.stat().st_mode & 0o777)}"


def test_the_report_package_imports_without_the_compiled_module(tmp_path: Path) -> None:
    """With only python/ on the path (no _dwell): `from dwell import report` works, other names are AttributeErrors."""
    code = ("import dwell\n"
            "from dwell import report\n"
            "import dwell.report.rundir\n"
            "assert report.EXIT_BAD_RUN == 2 and not hasattr(dwell, 'x') and not hasattr(dwell, 'run')\n"
            "try:\n"
            "    dwell.run\n"
            "except AttributeError as e:\n"
            "    assert isinstance(e.__cause__, ImportError) and '_dwell' in str(e), e\n"
            "    print('ok')\n")
    env = dict(os.environ, PYTHONPATH=str(PYTHON_DIR))
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, cwd=tmp_path,
                          check=False)
    assert done.returncode == 0 and done.stdout == "ok\n", done.stderr


# --- broken run directories --------------------------------------------------------------


def _truncate_mid_line(path: Path) -> None:
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2 + 7])


def _truncate_rows(path: Path) -> None:
    lines = path.read_text().splitlines(keepends=True)
    path.write_text("".join(lines[: len(lines) // 2]))


def _replace_value(path: Path) -> None:
    lines = path.read_text().splitlines(keepends=True)
    fields = lines[5].rstrip("\n").split(",")
    fields[3] = "abc"
    lines[5] = ",".join(fields) + "\n"  # file line 6
    path.write_text("".join(lines))


DAMAGE = {
    "no summary.json": ("summary.json", lambda p: p.unlink(), "missing"),
    "no timeseries.csv": ("timeseries.csv", lambda p: p.unlink(), "missing"),
    "no cycles.csv": ("cycles.csv", lambda p: p.unlink(), "missing"),
    "no scenario.yaml": ("scenario.yaml", lambda p: p.unlink(), "missing"),
    "timeseries.csv cut mid-line": ("timeseries.csv", _truncate_mid_line, "truncated"),
    "timeseries.csv cut at a row": ("timeseries.csv", _truncate_rows, "truncated"),
    "timeseries.csv empty": ("timeseries.csv", lambda p: p.write_text(""), "empty"),
    "timeseries.csv not numeric": ("timeseries.csv", _replace_value, "line 6"),
    "summary.json cut": ("summary.json", _truncate_mid_line, "not valid JSON"),
    "cycles.csv cut at a row": ("cycles.csv", _truncate_rows, "truncated"),
}


@pytest.mark.parametrize("damage", sorted(DAMAGE))
def test_a_broken_run_directory_names_the_file(damage: str, copy_run: Callable[..., Path]) -> None:
    name, hurt, words = DAMAGE[damage]
    directory = copy_run("ch3-sim")
    hurt(directory / name)
    with pytest.raises(RunDirectoryError) as caught:
        make_report(directory)
    message = str(caught.value)
    assert name in message, message
    assert words in message, message
    assert caught.value.path.name == name
    assert not (directory / "report.html").exists(), "a report was written for a broken run directory"

    # The command line: exit 2 and one line naming the file, no traceback.
    done = subprocess.run([sys.executable, "-m", "dwell.report", str(directory)], capture_output=True, text=True,
                          env=report_env(), check=False)
    assert done.returncode == EXIT_BAD_RUN, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and name in lines[0] and "error" in lines[0], done.stderr


def test_not_a_run_directory(tmp_path: Path) -> None:
    with pytest.raises(RunDirectoryError, match="no such run directory"):
        load_run(tmp_path / "absent")
    with pytest.raises(RunDirectoryError, match="summary.json"):
        load_run(tmp_path)


def test_missing_matplotlib_says_so_in_one_line(make_run: Callable[..., Path], tmp_path: Path) -> None:
    fake = tmp_path / "fake" / "matplotlib"
    fake.mkdir(parents=True)
    (fake / "__init__.py").write_text("raise ImportError('No module named matplotlib', name='matplotlib')\n")
    directory = make_run("ch4-reset")
    done = subprocess.run([sys.executable, "-m", "dwell.report", str(directory)], capture_output=True, text=True,
                          env=report_env(str(fake.parent)), check=False)
    assert done.returncode == EXIT_UNAVAILABLE, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "matplotlib" in lines[0], done.stderr


# --- the dwell command line ------------------------------------------------------------------


def test_dwell_report_command(dwell_binary: Path, copy_run: Callable[..., Path], tmp_path: Path) -> None:
    directory = copy_run("ch4-reset")
    done = subprocess.run([str(dwell_binary), "report", str(directory)], capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stderr
    assert (directory / "report.html").is_file() and "report.html" in done.stdout
    (directory / "timeseries.csv").unlink()
    done = subprocess.run([str(dwell_binary), "report", str(directory)], capture_output=True, text=True, check=False)
    assert done.returncode == 2
    assert len(done.stderr.strip().splitlines()) == 1 and "timeseries.csv" in done.stderr
    assert done.stderr.startswith("dwell: error:")
    env = dict(os.environ, DWELL_PYTHON=str(tmp_path / "no-python"))
    done = subprocess.run([str(dwell_binary), "report", str(directory)], capture_output=True, text=True, env=env,
                          check=False)
    assert done.returncode == 3
    assert len(done.stderr.strip().splitlines()) == 1 and "python" in done.stderr.lower()


def test_dwell_run_makes_the_report_by_default(dwell_binary: Path, tmp_path: Path) -> None:
    with_report, without = tmp_path / "with", tmp_path / "without"
    done = subprocess.run([str(dwell_binary), "run", "ch4-reset", "-o", str(with_report), "-q"], capture_output=True,
                          text=True, check=False)
    assert done.returncode == 0, done.stderr
    assert (with_report / "report.html").is_file() and (with_report / "figures" / "trajectory.png").is_file()
    done = subprocess.run([str(dwell_binary), "run", "ch4-reset", "-o", str(without), "-q", "--no-report"],
                          capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stderr
    assert not (without / "report.html").exists() and (without / "summary.json").is_file()
    env = dict(os.environ, DWELL_PYTHON=str(tmp_path / "no-python"))
    elsewhere = tmp_path / "no-python-run"
    done = subprocess.run([str(dwell_binary), "run", "ch4-reset", "-o", str(elsewhere), "-q"], capture_output=True,
                          text=True, env=env, check=False)
    assert done.returncode == 0, "a missing Python must not fail the run"
    assert (elsewhere / "summary.json").is_file() and not (elsewhere / "report.html").exists()
    assert sum("python" in line.lower() for line in done.stderr.splitlines()) == 1, done.stderr


# --- rendering and decimation (the report's speed: bench/report_bench.py) ----------------


def test_parallel_rendering_writes_the_same_files(copy_run: Callable[..., Path], tmp_path: Path) -> None:
    serial = copy_run("ch4-reset")
    make_report(serial, jobs=1)
    parallel = tmp_path / "parallel"
    import shutil
    shutil.copytree(serial, parallel)
    shutil.rmtree(parallel / "figures")
    (parallel / "report.html").unlink()
    make_report(parallel, jobs=3)
    assert digest(serial / "figures") == digest(parallel / "figures"), "figures differ between serial and parallel"
    assert (serial / "report.html").read_text() == (parallel / "report.html").read_text()


def test_plotted_lines_are_decimated_but_keep_the_peaks(make_run: Callable[..., Path]) -> None:
    from matplotlib.collections import LineCollection

    from dwell.report.figures import figures_for

    run = load_run(make_run("ch3-sim"))
    e = run.series["e"]
    for spec, skipped in figures_for(run):
        assert skipped is None, f"{spec.name}: {skipped}"
        fig = spec.build(run)
        for ax in fig.axes:
            for line in ax.get_lines():
                assert len(line.get_xdata()) <= 5000, f"{spec.name}: a line of {len(line.get_xdata())} points"
            for collection in ax.collections:
                if isinstance(collection, LineCollection):
                    assert sum(len(p) for p in collection.get_segments()) <= 6000
        if spec.name == "errors":
            plotted = fig.axes[0].get_lines()[0].get_ydata()
            assert np.max(plotted) == np.max(e) and np.min(plotted) == np.min(e)


def test_minmax_decimation_keeps_extremes() -> None:
    rng = np.random.default_rng(3)
    y = np.cumsum(rng.normal(size=100_003))
    y[77_777] = 1e6
    y[12_345] = np.nan
    idx = minmax_indices(y, 2000)
    assert len(idx) <= 2002 and np.all(np.diff(idx) > 0)
    assert idx[0] == 0 and idx[-1] == len(y) - 1
    assert 77_777 in idx and np.nanargmin(y) in idx
    assert np.array_equal(minmax_indices(y[:1500], 2000), np.arange(1500))


def test_path_decimation_keeps_mode_changes() -> None:
    mode = np.zeros(50_000)
    mode[10_001:20_000] = 1
    mode[30_000:30_003] = 1
    changes = change_indices(mode)
    assert list(changes) == [10_001, 20_000, 30_000, 30_003]
    idx = path_indices(len(mode), 3000, keep=changes)
    assert set(changes) <= set(idx) and len(idx) <= 3000 + 2 + 2 * len(changes)
    pieces = runs_by_value(np.column_stack((idx, idx)), mode[idx])
    assert [v for _, v in pieces] == [0, 1, 0, 1, 0]
    for (a, _), (b, _) in zip(pieces, pieces[1:]):
        assert np.array_equal(a[-1], b[0]), "pieces must join"
    assert spans(np.arange(5.0), np.array([0, 0, 1, 1, 0])) == [(0.0, 2.0, 0.0), (2.0, 4.0, 1.0), (4.0, 4.0, 0.0)]
