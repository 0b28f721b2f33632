"""The Python package returns what the command line prints, and raises what it says.

Each test runs the same input through ``ppide`` (the binary, built by the ``ppide_binary``
fixture if needed) and through the package, and compares; compute times aside, the values
are equal, not close.
"""

import json
import math
import os
import pathlib
import subprocess

import numpy as np
import pytest

import ppide

ROOT = pathlib.Path(__file__).resolve().parents[2]

# Fields that are measured compute times: they differ from run to run.
TIMES = {
    "micros",
    "plan_micros",
    "plan_micros_median",
    "round_micros_median",
    "round_micros_max",
    "round_micros_p99",
    "predict_micros",
    "micros_per_window",
}

SCENE = {
    "workspace": {"min": [0.0, 0.0], "max": [100.0, 100.0]},
    "start": [5.0, 50.0],
    "goal": [95.0, 50.0],
    "obstacles": [
        {"kind": "segment", "vertices": [[40.0, 20.0], [40.0, 60.0]]},
        {"kind": "polygon", "vertices": [[60.0, 40.0], [70.0, 40.0], [70.0, 60.0], [60.0, 60.0]]},
    ],
}


@pytest.fixture(scope="session")
def ppide_binary():
    """The ppide binary: $PPIDE_BIN, or built from this checkout (cargo build --release)."""
    if os.environ.get("PPIDE_BIN"):
        return os.environ["PPIDE_BIN"]
    subprocess.run(
        ["cargo", "build", "--quiet", "--release", "-p", "ppide-cli"], cwd=ROOT, check=True
    )
    return str(ROOT / "target" / "release" / "ppide")


def cli(binary, args, stdin=None):
    """What the command prints: (exit code, stdout lines, stderr)."""
    done = subprocess.run(
        [binary, *args], input=stdin, capture_output=True, text=True, cwd=ROOT
    )
    return done.returncode, done.stdout.splitlines(), done.stderr


def without_times(record):
    return {k: v for k, v in record.items() if k not in TIMES}


def generated(binary, *args):
    code, lines, err = cli(binary, ["gen", *args])
    assert code == 0, err
    return "\n".join(lines)


@pytest.mark.parametrize("planner", ["paper", "visgraph", "astar"])
def test_plan_returns_the_line_ppide_plan_prints(ppide_binary, planner):
    scene = generated(ppide_binary, "--obstacles", "10", "--vertices", "50", "--seed", "3")
    code, lines, err = cli(ppide_binary, ["plan", "-", "--planner", planner], scene)
    assert code == 0, err
    printed = json.loads(lines[0])
    from_text = ppide.plan(scene, planner=planner)
    from_dict = ppide.plan(json.loads(scene), planner=planner)
    assert list(from_text) == list(printed), "same fields, same order"
    assert without_times(from_text) == without_times(printed)
    assert without_times(from_dict) == without_times(printed)
    assert from_text["planner"] == planner


def test_plan_smooth_and_options_are_the_commands(ppide_binary):
    code, lines, _ = cli(ppide_binary, ["plan", "-", "--smooth"], json.dumps(SCENE))
    assert code == 0
    assert without_times(ppide.plan(SCENE, smooth=True)) == without_times(json.loads(lines[0]))
    code, lines, _ = cli(
        ppide_binary, ["plan", "-", "--planner", "astar", "--cell", "0.25"], json.dumps(SCENE)
    )
    got = ppide.plan(SCENE, planner="astar", cell=0.25)
    assert without_times(got) == without_times(json.loads(lines[0]))


def test_simulate_returns_the_report_and_the_trace_ppide_simulate_writes(ppide_binary, tmp_path):
    scene = generated(
        ppide_binary, "--obstacles", "4", "--vertices", "14", "--seed", "5", "--dynamic"
    )
    trace_file = tmp_path / "trace.json"
    code, lines, err = cli(
        ppide_binary,
        ["simulate", "-", "--predictor", "cv", "--margin", "0.2", "--trace", str(trace_file)],
        scene,
    )
    assert code == 0, err
    printed = json.loads(lines[0])
    got = ppide.simulate(scene, predictor="cv", margin=0.2, trace=True)
    trace = got.pop("trace")
    assert list(got) == list(printed)
    assert without_times(got) == without_times(printed)
    assert trace == json.loads(trace_file.read_text())
    assert "trace" not in ppide.simulate(scene, predictor="cv", margin=0.2)


@pytest.mark.parametrize("planner", ["astar", "spacetime"])
def test_simulate_takes_every_round_planner(ppide_binary, planner):
    scene = generated(
        ppide_binary, "--obstacles", "4", "--vertices", "14", "--seed", "2", "--dynamic"
    )
    code, lines, err = cli(ppide_binary, ["simulate", "-", "--planner", planner, "--predictor", "ar"], scene)
    assert code == 0, err
    got = ppide.simulate(scene, planner=planner, predictor="ar")
    assert without_times(got) == without_times(json.loads(lines[0]))


def test_simulate_takes_the_guarded_mode_and_an_obstacle_speed_bound(ppide_binary):
    scene = generated(
        ppide_binary, "--obstacles", "4", "--vertices", "14", "--seed", "2", "--dynamic"
    )
    args = ["simulate", "-", "--safety", "guarded", "--obstacle-speed-bound", "0.5"]
    code, lines, err = cli(ppide_binary, args + ["--predictor", "cv"], scene)
    assert code == 0, err
    got = ppide.simulate(scene, predictor="cv", safety="guarded", obstacle_speed_bound=0.5)
    assert without_times(got) == without_times(json.loads(lines[0]))
    assert got["safety"] == "guarded"
    # The scene's obstacles move at up to 1.5 m/s: a bound of 0.5 is broken, and counted.
    assert got["bound_violations"] > 0


def test_evaluate_returns_what_ppide_evaluate_prints(ppide_binary):
    code, lines, err = cli(ppide_binary, ["evaluate", "--predictor", "cv", "--benchmark", "hotel"])
    assert code == 0, err
    got = ppide.evaluate("cv", "hotel")
    assert without_times(got) == without_times(json.loads(lines[0]))
    assert got["windows"] == 1197
    code, lines, err = cli(ppide_binary, ["evaluate", "--predictor", "last", "--benchmark", "all"])
    every = ppide.evaluate("last", "all")
    assert [without_times(x) for x in every] == [without_times(json.loads(l)) for l in lines]
    assert [x["benchmark"] for x in every] == ["eth", "hotel", "univ", "zara1", "zara2", "average"]


def test_shortest_path_takes_and_returns_arrays_and_is_the_optimum(ppide_binary):
    wall = np.array([[40.0, 20.0], [40.0, 60.0]])
    path, length = ppide.shortest_path([wall], (5.0, 50.0), (95.0, 50.0), ((0, 0), (100, 100)))
    assert isinstance(path, np.ndarray) and path.dtype == np.float64
    # Around the wall's top end: the exact optimum has that vertex and nothing else.
    assert path.tolist() == [[5.0, 50.0], [40.0, 60.0], [95.0, 50.0]]
    assert length == pytest.approx(math.hypot(35, 10) + math.hypot(55, 10), rel=1e-15)
    # The same as ppide plan --planner visgraph on the same scene, bit for bit.
    obstacles = [np.array(o["vertices"]) for o in SCENE["obstacles"]]
    path, length = ppide.shortest_path(obstacles, SCENE["start"], SCENE["goal"], ((0, 0), (100, 100)))
    code, lines, _ = cli(ppide_binary, ["plan", "-", "--planner", "visgraph"], json.dumps(SCENE))
    printed = json.loads(lines[0])
    assert path.tolist() == printed["path"] and length == printed["length"]


def test_shortest_path_of_a_disc_robot_keeps_its_radius_clear(ppide_binary):
    scene = dict(SCENE, robot={"radius": 1.5})
    obstacles = [np.array(o["vertices"]) for o in SCENE["obstacles"]]
    path, length = ppide.shortest_path(
        obstacles, SCENE["start"], SCENE["goal"], ((0, 0), (100, 100)), radius=1.5
    )
    code, lines, _ = cli(ppide_binary, ["plan", "-", "--planner", "visgraph"], json.dumps(scene))
    printed = json.loads(lines[0])
    assert path.tolist() == printed["path"] and length == printed["length"]
    point = ppide.shortest_path(obstacles, SCENE["start"], SCENE["goal"], ((0, 0), (100, 100)))[1]
    assert length > point
    # Every vertex at least the radius from the wall's top end.
    assert min(math.hypot(x - 40.0, y - 60.0) for x, y in path) >= 1.5


def test_bad_input_raises_the_commands_message(ppide_binary):
    crossing = dict(SCENE)
    crossing["obstacles"] = [
        {"kind": "polygon", "vertices": [[60.0, 40.0], [70.0, 60.0], [70.0, 40.0], [60.0, 60.0]]}
    ]
    code, _, err = cli(ppide_binary, ["plan", "-"], json.dumps(crossing))
    assert code == 2
    with pytest.raises(ValueError) as caught:
        ppide.plan(crossing)
    assert "error: " + str(caught.value) == err.strip()
    assert str(caught.value) == "obstacles[0]: polygon edges 0 and 2 cross"
    with pytest.raises(ValueError) as caught:
        ppide.shortest_path(
            [np.array(crossing["obstacles"][0]["vertices"])], (5, 50), (95, 50), ((0, 0), (100, 100))
        )
    assert str(caught.value) == "obstacles[0]: polygon edges 0 and 2 cross"
    with pytest.raises(ValueError) as caught:
        ppide.plan(SCENE, planner="visgrap")
    assert str(caught.value).startswith("invalid value 'visgrap' for '--planner <PLANNER>'")
    with pytest.raises(ValueError) as caught:
        ppide.shortest_path([], (-5, 50), (95, 50), ((0, 0), (100, 100)))
    assert str(caught.value) == "start: outside the workspace"
    with pytest.raises(ValueError, match=r"^goal: not a finite number$"):
        ppide.shortest_path([], (5, 50), (math.nan, 50), ((0, 0), (100, 100)))
    with pytest.raises(ValueError, match=r"^obstacles\[0\]: must be an \(n, 2\) array"):
        ppide.shortest_path([np.zeros((3, 3))], (5, 50), (95, 50), ((0, 0), (100, 100)))
    with pytest.raises(ValueError) as caught:
        ppide.simulate(SCENE, predictor="nope")
    assert "unknown predictor" in str(caught.value)
    with pytest.raises(ValueError) as caught:
        ppide.evaluate("cv", "mars")
    assert str(caught.value).startswith("invalid value 'mars' for '--benchmark <BENCHMARK>'")


def test_no_path_raises_no_path_error(ppide_binary):
    pocket = dict(SCENE, goal=[87.0, 50.0])
    pocket["obstacles"] = [
        {"kind": "polygon", "vertices": [[85, 40], [100, 40], [100, 60], [85, 60], [85, 52], [90, 52], [90, 48], [85, 48]]},
        {"kind": "segment", "vertices": [[85, 48], [85, 52]]},
    ]
    code, _, err = cli(ppide_binary, ["plan", "-", "--planner", "visgraph"], json.dumps(pocket))
    assert code == 1 and err == "error: no path\n"
    with pytest.raises(ppide.NoPathError, match="^no path$"):
        ppide.plan(pocket, planner="visgraph")
    with pytest.raises(ppide.NoPathError):
        ppide.shortest_path(
            [np.array(o["vertices"], dtype=float) for o in pocket["obstacles"]],
            pocket["start"],
            pocket["goal"],
            ((0, 0), (100, 100)),
        )
    assert issubclass(ppide.NoPathError, ValueError)
