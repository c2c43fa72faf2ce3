#!/usr/bin/env python3
"""Overhead of stepping an episode from Python (issue 18): the same episode run by `declutter run` and
stepped through declutter.Env (env.step() until done, then env.record), alternating, each as a whole
process; prints the medians of the process wall time and of the episode's own wall_time_s, and the
overhead of Python against the CLI (target: at most 5%).

    PYTHONPATH=build/python python3 tools/bench_python.py --scene scenes/stack.json --repeats 5
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

PY_EPISODE = """
import sys, declutter
scene, seed, perception, record = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4]
env = declutter.Env(scene=scene, seed=seed, perception=perception)
obs = env.reset()
while not env.done:
    obs, info = env.step()
env.record(record)
"""


def timed(cmd, env=None):
    t0 = time.perf_counter()
    r = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=1800)
    dt = time.perf_counter() - t0
    if r.returncode not in (0, 3):
        sys.exit(f"bench python: {' '.join(cmd)} failed ({r.returncode}):\n{r.stdout}{r.stderr}")
    return dt


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scene", default=os.path.join(ROOT, "scenes", "stack.json"))
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--perception", choices=["depth", "ground-truth"], default="depth")
    ap.add_argument("--repeats", type=int, default=5, help="episodes of each kind (1..50)")
    ap.add_argument("--binary", default=os.path.join(ROOT, "build", "declutter"))
    args = ap.parse_args()
    if not 1 <= args.repeats <= 50:
        sys.exit("bench python: --repeats must be in 1..50")
    if not os.path.exists(args.binary):
        sys.exit(f"bench python: {args.binary}: no such binary (build it first)")
    env = dict(os.environ)
    env.setdefault("PYTHONPATH", os.path.join(ROOT, "build", "python"))
    rows = {"cli": [], "python": []}
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(args.repeats):
            order = ["cli", "python"] if i % 2 == 0 else ["python", "cli"]
            for kind in order:
                out = os.path.join(tmp, f"{kind}_{i}")
                if kind == "cli":
                    cmd = [args.binary, "run", "--scene", args.scene, "--seed", str(args.seed), "--perception",
                           args.perception, "--out", out]
                    record = os.path.join(out, "episode.json")
                else:
                    record = out + ".json"
                    cmd = [sys.executable, "-c", PY_EPISODE, args.scene, str(args.seed), args.perception, record]
                wall = timed(cmd, env)
                with open(record) as f:
                    rec = json.load(f)
                rows[kind].append((wall, rec["metrics"]["wall_time_s"], rec["metrics"]["actions"], rec["outcome"]))
                print(f"  {i}: {kind:6s} {wall:7.2f} s process, {rec['metrics']['wall_time_s']:7.2f} s episode, "
                      f"{rec['metrics']['actions']} actions, {rec['outcome']}", flush=True)
    med = {k: (statistics.median(r[0] for r in v), statistics.median(r[1] for r in v)) for k, v in rows.items()}
    print(f"scene {args.scene}, perception {args.perception}, {args.repeats} repeats (medians):")
    for k in ("cli", "python"):
        print(f"  {k:6s} process {med[k][0]:7.2f} s   episode {med[k][1]:7.2f} s")
    print(f"  python overhead: process {100 * (med['python'][0] / med['cli'][0] - 1):+.1f}%, "
          f"episode {100 * (med['python'][1] / med['cli'][1] - 1):+.1f}% (target <= +5%)")


if __name__ == "__main__":
    main()
