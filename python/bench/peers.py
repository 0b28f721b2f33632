"""ppide.shortest_path against extremitypathfinder and pyvisgraph on the same scenes.

Each scene is ``ppide gen --shape polygons --obstacles N --vertices 5N --seed S`` (simple
polygons in a 100 m square, which all three take). Every library is timed from its input
(the obstacles' vertices) to the path: building its visibility graph and answering the one
query, a fresh environment each repetition; the peers' query alone on a prepared environment is
timed too. The lengths must agree: all three compute the exact Euclidean shortest path.

    pip install 'extremitypathfinder[numba]' pyvisgraph tqdm
    python python/bench/peers.py [--ppide target/release/ppide] [--without-numba]

extremitypathfinder runs its numba kernels when numba is installed (compiled once, before the
timing), and pure Python otherwise or with --without-numba. Prints a Markdown table
(docs/python.md); times are medians over the repetitions.
"""

import argparse
import json
import statistics
import subprocess
import sys
import time

import numpy as np

import ppide

SCENES = [(10, 1), (50, 1), (50, 2), (100, 1)]
WORKSPACE = ((0.0, 0.0), (100.0, 100.0))


def scene(binary, obstacles, seed):
    text = subprocess.run(
        [binary, "gen", "--shape", "polygons", "--obstacles", str(obstacles),
         "--vertices", str(5 * obstacles), "--seed", str(seed)],
        capture_output=True, text=True, check=True,
    ).stdout
    s = json.loads(text)
    return [np.array(o["vertices"], dtype=float) for o in s["obstacles"]], tuple(s["start"]), tuple(s["goal"])


def timed(run, budget=2.0, most=15):
    """Median seconds of run() over repetitions (at least one, at most `most`, about
    `budget` seconds in all), and its last result."""
    times, spent = [], 0.0
    while not times or (spent < budget and len(times) < most):
        t = time.perf_counter()
        result = run()
        dt = time.perf_counter() - t
        times.append(dt)
        spent += dt
    return statistics.median(times), result


def clockwise(polygon):
    x, y = polygon[:, 0], polygon[:, 1]
    area = 0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y)
    return polygon if area < 0 else polygon[::-1]


def extremity(obstacles, start, goal):
    from extremitypathfinder import PolygonEnvironment

    (x0, y0), (x1, y1) = WORKSPACE
    env = PolygonEnvironment()
    env.store([(x0, y0), (x1, y0), (x1, y1), (x0, y1)], [clockwise(o) for o in obstacles])
    return env


def visgraph(obstacles):
    import pyvisgraph as vg

    g = vg.VisGraph()
    g.build([[vg.Point(x, y) for x, y in o] for o in obstacles], workers=1, status=False)
    return g


def visgraph_length(g, start, goal):
    import pyvisgraph as vg

    path = g.shortest_path(vg.Point(*start), vg.Point(*goal))
    return sum(np.hypot(b.x - a.x, b.y - a.y) for a, b in zip(path, path[1:]))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--ppide", default="target/release/ppide", help="the ppide binary (for gen)")
    parser.add_argument("--without-numba", action="store_true", help="extremitypathfinder in pure Python")
    args = parser.parse_args()
    if args.without_numba:
        sys.modules["numba"] = None  # its import fails: extremitypathfinder falls back
    from extremitypathfinder import utils_numba

    numba = getattr(utils_numba, "using_numba", True)
    print(f"extremitypathfinder {'with numba' if numba else 'in pure Python'}")
    print()
    # Compile extremitypathfinder's kernels (and warm every library) before timing.
    obstacles, start, goal = scene(args.ppide, 10, 1)
    extremity(obstacles, start, goal).find_shortest_path(start, goal)
    visgraph_length(visgraph(obstacles), start, goal)
    ppide.shortest_path(obstacles, start, goal, WORKSPACE)
    print("| scene | vertices | ppide.shortest_path | extremitypathfinder | pyvisgraph "
          "| extremitypathfinder, query | pyvisgraph, query | lengths (m) |")
    print("|---|---|---|---|---|---|---|---|")
    for n, seed in SCENES:
        obstacles, start, goal = scene(args.ppide, n, seed)
        ours, (_, length) = timed(lambda: ppide.shortest_path(obstacles, start, goal, WORKSPACE))
        e_build, e_length = timed(lambda: extremity(obstacles, start, goal).find_shortest_path(start, goal)[1])
        env = extremity(obstacles, start, goal)
        e_query, _ = timed(lambda: env.find_shortest_path(start, goal))
        v_build, v_length = timed(lambda: visgraph_length(visgraph(obstacles), start, goal))
        g = visgraph(obstacles)
        v_query, _ = timed(lambda: visgraph_length(g, start, goal))
        agree = max(abs(e_length - length), abs(v_length - length)) <= 1e-9 * length
        print(
            f"| {n} polygons, seed {seed} | {sum(len(o) for o in obstacles)} "
            f"| {ours * 1e3:.3f} ms | {e_build * 1e3:.1f} ms ({e_build / ours:,.0f}×) "
            f"| {v_build * 1e3:.1f} ms ({v_build / ours:,.0f}×) | {e_query * 1e3:.2f} ms "
            f"| {v_query * 1e3:.2f} ms | {length:.6f}, {e_length:.6f}, {v_length:.6f}"
            f"{'' if agree else ' (DIFFER)'} |",
            flush=True,
        )


if __name__ == "__main__":
    main()
