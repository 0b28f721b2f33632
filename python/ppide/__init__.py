"""ppide from Python: the PPIDE planner among moving obstacles, the exact Euclidean shortest
path, and the obstacle predictors on recorded pedestrians.

Every function hands its work to the library of the ``ppide`` command line, so
``plan``, ``simulate`` and ``evaluate`` return what ``ppide plan``, ``ppide simulate`` and
``ppide evaluate`` print (their JSON lines as dicts, keys in the same order), and raise the
line the command prints after ``error:``: ``NoPathError`` where the command exits with code 1
(no path exists), ``ValueError`` where it exits with code 2 (bad input). ``NoPathError`` is a
``ValueError`` too. Keyword options are the command's long options (``margin=0.3`` is
``--margin 0.3``, ``smooth=True`` is ``--smooth``), checked by the same code.
"""

import json

import numpy as np

from . import _ppide
from ._ppide import NoPathError

__all__ = ["plan", "simulate", "evaluate", "shortest_path", "NoPathError"]


def _scenario_text(scenario):
    """A scenario given as a dict (or anything json.dumps takes) or as JSON text."""
    if isinstance(scenario, (str, bytes, bytearray)):
        return scenario.decode() if isinstance(scenario, (bytes, bytearray)) else scenario
    return json.dumps(scenario, allow_nan=True)


def _option_args(options):
    """Keyword options as the command line's: ``name=value`` is ``--name value``."""
    args = []
    for key, value in options.items():
        flag = "--" + key.replace("_", "-")
        if value is True:
            args.append(flag)
        elif value is False or value is None:
            continue
        elif isinstance(value, (list, tuple)):
            args += [flag, ",".join(str(v) for v in value)]
        else:
            # str of a float is its shortest round-trip form: the command parses it exactly.
            args += [flag, str(value)]
    return args


def plan(scenario, planner="paper", smooth=False, **options):
    """Plans a path through a static scenario, as ``ppide plan``.

    ``scenario`` is a scenario (docs/scenario.md) as a dict or JSON text; ``planner`` is
    ``paper`` (the paper's Algorithm 1), ``visgraph`` (the exact optimum) or ``astar`` (grid
    A*; ``cell=`` sets its cell size). Returns the planner's JSON line as a dict: ``length``,
    ``straight``, ``ratio``, ``path``, ``repairs``, ``fallback``, ``micros`` (docs/output.md).
    """
    if "," in planner:
        raise ValueError("planner: one planner a call (paper, visgraph or astar)")
    args = ["-", "--planner", planner] + _option_args(dict(options, smooth=smooth))
    (line,) = _ppide.plan(_scenario_text(scenario), args)
    return json.loads(line)


def simulate(scenario, planner="ppide", predictor="bp", safety="receding", trace=False, **options):
    """Runs a dynamic scenario round by round, as ``ppide simulate``.

    Returns the run's report as a dict (the JSON line ``ppide simulate`` prints), with the key
    ``trace`` added, holding what ``--trace`` writes, when ``trace`` is true. Other options
    (``margin``, ``horizon``, ``sensor_noise``, ``cell``, ...) are the command's.
    """
    args = ["-", "--planner", planner, "--predictor", predictor, "--safety", safety]
    args += _option_args(options)
    line, recorded = _ppide.simulate(_scenario_text(scenario), args, bool(trace))
    report = json.loads(line)
    if trace:
        report["trace"] = json.loads(recorded)
    return report


def evaluate(predictor, benchmark, **options):
    """Scores a predictor on a standard ETH/UCY benchmark, as ``ppide evaluate``.

    ``benchmark`` is ``eth``, ``hotel``, ``univ``, ``zara1``, ``zara2`` (one dict) or ``all``
    (a list: the five benchmarks' dicts and their average). The recordings are built in;
    ``data=DIR`` reads them from a folder instead. Other options (``increments=True``,
    ``history=4``, ``framing="window"``, ...) are the command's.
    """
    args = ["--predictor", predictor, "--benchmark", benchmark] + _option_args(options)
    lines = [json.loads(line) for line in _ppide.evaluate(args)]
    return lines[0] if len(lines) == 1 else lines


def _vertices(name, array):
    points = np.asarray(array, dtype=np.float64)
    if points.ndim != 2 or points.shape[1] != 2:
        raise ValueError(f"{name}: must be an (n, 2) array of vertices, got shape {points.shape}")
    return points.tolist()


def _point(name, array):
    point = np.asarray(array, dtype=np.float64)
    if point.shape != (2,):
        raise ValueError(f"{name}: must be a point (x, y), got shape {point.shape}")
    return point.tolist()


def shortest_path(obstacles, start, goal, workspace, radius=0.0):
    """The exact Euclidean shortest path from ``start`` to ``goal``.

    ``obstacles`` is a list of (n, 2) arrays of vertices (n = 2: a segment; n >= 3: a simple
    polygon), ``workspace`` is ``((xmin, ymin), (xmax, ymax))``, ``radius`` a disc robot's
    (its centre is planned among the obstacles grown by it). Returns ``(path, length)``: the
    path's vertices as a (k, 2) array, start first, and its length. Touching a vertex or
    sliding along an edge is allowed; crossing or entering an obstacle is not. Raises
    ``NoPathError`` when no path exists and ``ValueError`` for bad input (with the message the
    command line gives for the same scenario).
    """
    (lo, hi) = workspace
    path, length = _ppide.shortest_path(
        [_vertices(f"obstacles[{i}]", o) for i, o in enumerate(obstacles)],
        _point("start", start),
        _point("goal", goal),
        [_point("workspace.min", lo), _point("workspace.max", hi)],
        float(radius),
    )
    return np.asarray(path, dtype=np.float64), length
