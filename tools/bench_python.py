#!/usr/bin/env python3
"""Overhead of stepping an episode from Python (issue 18): the same episode run by `declutter run` and
stepped through declutter.Env (env.step() until done, then env.record), each as a whole process, in
pairs (the order alternating from pair to pair, so a change of the machine's load hits both sides).

Per kind it prints the mean and standard deviation of: the process wall time, its CPU time (user +
system, from the child's rusage: less sensitive than wall time to other work on a shared machine),
the episode's own wall_time_s, and the episode's time outside the executor's stages (wall_time_s
minus the sum of stage_time_s: where building observations and step records for Python would show),
and the paired difference of each stage's time.
Then the overhead of Python against the CLI as the mean of the pairs' relative differences, with its
standard deviation, a 95% interval of the mean and the median pair (robust to a
load spike that hits one run of a pair; target: at most +5%). The Python side also reports
how long `import declutter` took inside its process.

    PYTHONPATH=build/python nice -n 10 python3 tools/bench_python.py --scene scenes/stack.json --repeats 10
"""
import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

PY_EPISODE = """
import sys, time
t0 = time.perf_counter()
import declutter
t_import = time.perf_counter() - t0
scene, seed, perception, record = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4]
env = declutter.Env(scene=scene, seed=seed, perception=perception)
obs = env.reset()
while not env.done:
    obs, info = env.step()
env.record(record)
print(f"import_s {t_import:.6f}")
"""

# Student's t, 97.5% quantile, for n - 1 degrees of freedom (n pairs).
T975 = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447, 7: 2.365, 8: 2.306, 9: 2.262, 10: 2.228,
        11: 2.201, 12: 2.179, 13: 2.160, 14: 2.145, 15: 2.131, 16: 2.120, 17: 2.110, 18: 2.101, 19: 2.093,
        20: 2.086, 25: 2.060, 30: 2.042, 40: 2.021, 49: 2.010}


def t975(df):
    keys = sorted(k for k in T975 if k <= df)
    return T975[keys[-1]] if keys else T975[1]


def timed(cmd, env):
    t0 = time.perf_counter()
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    try:
        out, err = p.communicate(timeout=1800)
    except subprocess.TimeoutExpired:
        p.kill()
        sys.exit(f"bench python: {' '.join(cmd)} ran past 1800 s")
    dt = time.perf_counter() - t0
    if p.returncode not in (0, 3):
        sys.exit(f"bench python: {' '.join(cmd)} failed ({p.returncode}):\n{out}{err}")
    return dt, out


def child_cpu():
    import resource
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def mean_sd(xs):
    return statistics.mean(xs), (statistics.stdev(xs) if len(xs) > 1 else 0.0)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scene", default=os.path.join(ROOT, "scenes", "stack.json"))
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--perception", choices=["depth", "ground-truth"], default="depth")
    ap.add_argument("--repeats", type=int, default=5, help="pairs of episodes (1..50)")
    ap.add_argument("--binary", default=os.path.join(ROOT, "build", "declutter"))
    args = ap.parse_args()
    if not 1 <= args.repeats <= 50:
        sys.exit("bench python: --repeats must be in 1..50")
    if not os.path.exists(args.binary):
        sys.exit(f"bench python: {args.binary}: no such binary (build it first)")
    if not os.path.exists(args.scene):
        sys.exit(f"bench python: {args.scene}: no such scene file")
    env = dict(os.environ)
    env.setdefault("PYTHONPATH", os.path.join(ROOT, "build", "python"))
    keys = ("process", "cpu", "episode", "outside")
    rows = {"cli": {k: [] for k in keys}, "python": {k: [] for k in keys}}
    stages = {"cli": [], "python": []}  # per episode: {stage: seconds}
    imports = []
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
                cpu0 = child_cpu()
                wall, stdout = timed(cmd, env)
                cpu = child_cpu() - cpu0
                if kind == "python":
                    imports.extend(float(l.split()[1]) for l in stdout.splitlines() if l.startswith("import_s "))
                with open(record) as f:
                    rec = json.load(f)
                m = rec["metrics"]
                outside = m["wall_time_s"] - sum(m["stage_time_s"].values())
                stages[kind].append(dict(m["stage_time_s"]))
                for k, v in zip(keys, (wall, cpu, m["wall_time_s"], outside)):
                    rows[kind][k].append(v)
                print(f"  {i}: {kind:6s} {wall:6.2f} s process ({cpu:5.2f} s CPU), {m['wall_time_s']:6.2f} s episode "
                      f"({1000 * outside:6.1f} ms outside its stages), {m['actions']} actions, {rec['outcome']}",
                      flush=True)
    n = args.repeats
    print(f"scene {args.scene}, perception {args.perception}, {n} pairs (mean +- sd):")
    for kind in ("cli", "python"):
        r = rows[kind]
        parts = [f"{k} {mean_sd(r[k])[0]:6.3f} +- {mean_sd(r[k])[1]:5.3f} s" for k in keys]
        print(f"  {kind:6s} " + ", ".join(parts))
    if imports:
        print(f"  python: import declutter {mean_sd(imports)[0]:.3f} +- {mean_sd(imports)[1]:.3f} s")
    print("  python overhead, mean of the pairs' relative differences (sd; 95% interval of the mean):")
    for k in ("process", "cpu", "episode"):
        d = [100 * (p / c - 1) for p, c in zip(rows["python"][k], rows["cli"][k])]
        mu, sd = mean_sd(d)
        half = t975(n - 1) * sd / math.sqrt(n) if n > 1 else float("nan")
        print(f"    {k:8s} {mu:+6.1f}% (sd {sd:4.1f}; {mu - half:+.1f}% .. {mu + half:+.1f}%; median {statistics.median(d):+.1f}%)")
    d = [1000 * (p - c) for p, c in zip(rows["python"]["outside"], rows["cli"]["outside"])]
    mu, sd = mean_sd(d)
    print(f"    outside the stages: {mu:+.1f} ms per episode (sd {sd:.1f})")
    names = sorted(set().union(*stages["cli"], *stages["python"]))
    parts = []
    for name in names:
        d = [1000 * (p.get(name, 0.0) - c.get(name, 0.0)) for p, c in zip(stages["python"], stages["cli"])]
        parts.append(f"{name} {statistics.mean(d):+.1f}")
    print("    in the stages, python - cli (mean ms per episode): " + ", ".join(parts))
    print("  target: process and episode wall time at most +5%")


if __name__ == "__main__":
    main()
