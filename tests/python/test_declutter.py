"""The Python module (issue 18), run by CTest with PYTHONPATH=build/python: the same episode through
Python and through `declutter run`, bad arguments, the arrays' shapes and dtypes, the lower-level
functions and the examples."""
import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest

import declutter

SOURCE = os.environ.get("DECLUTTER_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
BINARY = os.environ.get("DECLUTTER_BINARY_DIR", os.path.join(SOURCE, "build"))
SCENES = os.path.join(SOURCE, "scenes")

# Wall-clock times differ between any two runs; everything else in a record must not.
TIMES = {"wall_time_s", "sense_s", "segmentation_s", "predicates_s", "planning_s", "motion_s", "execution_s",
         "stage_time_s", "time_s"}


def strip_times(x):
    if isinstance(x, dict):
        return {k: strip_times(v) for k, v in x.items() if k not in TIMES}
    if isinstance(x, list):
        return [strip_times(v) for v in x]
    return x


def first_difference(a, b, path="$"):
    if type(a) != type(b):
        return f"{path}: {a!r} != {b!r}"
    if isinstance(a, dict):
        for k in sorted(set(a) | set(b)):
            if k not in a or k not in b:
                return f"{path}.{k}: only in one record"
            d = first_difference(a[k], b[k], f"{path}.{k}")
            if d:
                return d
        return None
    if isinstance(a, list):
        if len(a) != len(b):
            return f"{path}: {len(a)} != {len(b)} entries"
        for i, (x, y) in enumerate(zip(a, b)):
            d = first_difference(x, y, f"{path}[{i}]")
            if d:
                return d
        return None
    return None if a == b else f"{path}: {a!r} != {b!r}"


def run_cli(args, cwd):
    r = subprocess.run([os.path.join(BINARY, "declutter"), "run"] + args, cwd=cwd, capture_output=True, text=True,
                       timeout=600)
    return r


@pytest.mark.parametrize("kind", ["scene", "random"])
def test_same_episode_through_python_and_the_cli(tmp_path, kind):
    # Ground-truth perception: the loop is reproducible whatever the machine's load (the depth path
    # is reproducible on a quiet machine only, README "Known limits").
    if kind == "scene":
        scene = os.path.join(SCENES, "thesis", "row_of_three.json")
        env = declutter.Env(scene=scene, seed=4, perception="ground-truth")
        cli = ["--scene", scene, "--seed", "4", "--perception", "ground-truth"]
        out = "thesis_row_of_three"
    else:
        env = declutter.Env(random=3, seed=5, perception="ground-truth", too_wide=0.0)
        cli = ["--random", "3", "--seed", "5", "--too-wide", "0", "--perception", "ground-truth"]
        out = "random_3_seed_5_too_wide_0"
    obs = env.reset()
    steps = 0
    while not env.done:
        assert obs.chosen is not None
        obs, info = env.step()
        steps += 1
        assert steps < 100
    env.record(str(tmp_path / "python.json"))
    # The CLI in a fresh directory, so its default --out leaves the command line as Python's.
    r = run_cli(cli, cwd=str(tmp_path))
    assert r.returncode in (0, 3), r.stdout + r.stderr
    with open(tmp_path / "episodes" / out / "episode.json") as f:
        from_cli = json.load(f)
    with open(tmp_path / "python.json") as f:
        from_python = json.load(f)
    assert from_python["command"] == from_cli["command"]
    a, b = strip_times(from_python), strip_times(from_cli)
    assert a == b, first_difference(a, b)
    assert from_python["executed"], "the episode did something"
    assert env.episode["outcome"] == from_cli["outcome"] == env.outcome
    assert env.metrics["actions"] == len(from_cli["executed"])


def test_observation_arrays_shapes_and_dtypes():
    env = declutter.Env(scene=os.path.join(SCENES, "stack.json"), seed=0)
    obs = env.reset()
    h, w = 480, 640
    assert obs.depth.dtype == np.float32 and obs.depth.shape == (h, w)
    assert np.isnan(obs.depth).any() and np.nanmin(obs.depth) > 0.3 and np.nanmax(obs.depth) < 5.0
    assert obs.rgb.dtype == np.uint8 and obs.rgb.shape == (h, w, 3)
    assert obs.labels.dtype == np.int32 and obs.labels.shape == (h, w)
    assert obs.cloud.dtype == np.float64 and obs.cloud.ndim == 2 and obs.cloud.shape[1] == 3
    assert obs.cloud.shape[0] == np.count_nonzero(~np.isnan(obs.depth))
    # The cloud is in the base frame: the table top at z = 0 holds most points' heights near 0.
    assert abs(float(np.median(obs.cloud[:, 2]))) < 0.05
    # Views, not copies: the same memory on every access, read-only.
    assert obs.depth.__array_interface__["data"][0] == obs.depth.__array_interface__["data"][0]
    assert not obs.depth.flags.writeable and not obs.depth.flags.owndata
    assert obs.frame.X_BC.shape == (4, 4) and obs.frame.intrinsics["width"] == w
    assert len(obs.objects) == 2
    for o in obs.objects:
        assert o.points.dtype == np.float64 and o.points.shape[1] == 3 and o.points.shape[0] > 50
        assert o.hull_vertices.shape[1] == 3 and o.hull_triangles.dtype == np.int32 and o.hull_triangles.shape[1] == 3
        assert o.hull_triangles.max() < o.hull_vertices.shape[0]
        assert o.footprint.shape[1] == 2 and o.footprint.shape[0] >= 3
        assert o.centroid.shape == (3,) and o.box_axes.shape == (3, 3) and o.box_extents.shape == (3,)
        assert o.name == f"o{o.id}"
    # Every fact with the check behind it.
    assert all(f["fact"].startswith("(" + f["predicate"]) and f["reason"] for f in obs.facts)
    assert obs.plan and obs.plan[0] == obs.chosen.text
    # An observation outlives the step that replaced it.
    depth_before = obs.depth.copy()
    obs2, info = env.step()
    assert np.array_equal(obs.depth, depth_before, equal_nan=True)
    assert info["action"] == obs.plan[0]
    assert "actions" in info["metrics"] and info["step"]["index"] == 0


def convex_outline(xy):
    """Andrew's monotone chain in Python, counter-clockwise, collinear points dropped."""
    pts = sorted(map(tuple, xy))
    cross = lambda o, a, b: (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    lower, upper = [], []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return np.array(lower[:-1] + upper[:-1])


def object_arrays(obs):
    return [{k: getattr(o, k).copy() for k in ("points", "hull_vertices", "hull_triangles", "footprint")}
            for o in obs.objects]


def test_object_arrays_are_views_read_when_asked_and_survive_later_steps():
    # Two episodes of the same seed (ground truth: the same objects): one reads the first
    # observation's arrays at once, the other only after stepping on to the end.
    args = dict(random=3, seed=5, perception="ground-truth", too_wide=0.0)
    eager = object_arrays(declutter.Env(**args).reset())
    env = declutter.Env(**args)
    first = env.reset()
    while not env.done:
        env.step()
    assert env.metrics["actions"] >= 1
    late = object_arrays(first)
    assert len(late) == len(eager) == 3
    for a, b in zip(eager, late):
        for k in a:
            assert a[k].dtype == b[k].dtype and a[k].shape == b[k].shape and np.array_equal(a[k], b[k]), k
    for o in first.objects:
        # Views of the object's memory: laid out as N x 3 (the centroid is the points' mean), the same
        # memory on every access, read-only; the footprint is kept once computed.
        assert np.allclose(o.points.mean(axis=0), o.centroid, atol=1e-12)
        for k in ("points", "hull_vertices", "hull_triangles", "footprint"):
            x, y = getattr(o, k), getattr(o, k)
            assert x.__array_interface__["data"][0] == y.__array_interface__["data"][0], k
            assert not x.flags.writeable, k
        # The footprint is the convex outline of the hull's vertices on the table.
        assert np.array_equal(o.footprint, convex_outline(o.hull_vertices[:, :2]))
        fx, fy = o.footprint[:, 0], o.footprint[:, 1]
        assert 0.5 * np.sum(fx * np.roll(fy, -1) - np.roll(fx, -1) * fy) > 0  # counter-clockwise


def test_records_reach_python_as_their_json_text_reads(tmp_path):
    env = declutter.Env(random=3, seed=5, perception="ground-truth", too_wide=0.0)
    obs = env.reset()
    infos = []
    while not env.done:
        obs, info = env.step()
        infos.append(info)
    env.record(str(tmp_path / "episode.json"))
    with open(tmp_path / "episode.json") as f:
        from_file = json.load(f)
    # Exactly what json.load reads from episode.json: keys, order, ints as int, floats as float.
    assert env.episode == from_file
    assert list(env.episode) == list(from_file)
    assert isinstance(env.metrics["actions"], int) and not isinstance(env.metrics["actions"], bool)
    assert isinstance(env.metrics["wall_time_s"], float)
    # Each step's info carries that step's record as it stands in the file.
    assert 1 <= len(infos) <= len(from_file["steps"])
    for i, info in enumerate(infos):
        assert info["step"] == from_file["steps"][i]


def test_bad_arguments_raise_with_a_clear_message(tmp_path):
    with pytest.raises(declutter.BadInput, match="exactly one of scene=FILE and random=N"):
        declutter.Env()
    with pytest.raises(declutter.BadInput, match="exactly one of"):
        declutter.Env(scene="scenes/stack.json", random=3)
    with pytest.raises(ValueError, match="no_such_scene.json"):
        declutter.Env(scene=str(tmp_path / "no_such_scene.json"))
    with pytest.raises(declutter.BadInput, match=r"perception"):
        declutter.Env(random=2, perception="lidar")
    with pytest.raises(declutter.BadInput, match=r"\$\.predicates.*grasp_clearance_m|grasp_clearance_m"):
        declutter.Env(random=2, config={"predicates": {"grasp_clearance_m": -1}})
    with pytest.raises(declutter.BadInput, match="unknown|not allowed|bogus"):
        declutter.Env(random=2, config={"bogus": 1})
    with pytest.raises(declutter.BadInput, match="too_wide"):
        declutter.Env(random=2, too_wide=2.0).reset()
    with pytest.raises(declutter.BadInput, match="objects must be in 1..20"):
        declutter.Env(random=0).reset()
    bad_scene = tmp_path / "bad.json"
    bad_scene.write_text(json.dumps({"objects": [{"id": 0, "shape": "box", "size_m": [0.05, 0.05, -0.05],
                                                  "position_m": [0.6, 0, 0.025]}]}))
    with pytest.raises(declutter.BadInput, match=r"bad\.json.*\$\.objects\[0\]\.size_m"):
        declutter.Env(scene=str(bad_scene))
    env = declutter.Env(random=2, seed=1, perception="ground-truth", too_wide=0.0)
    with pytest.raises(declutter.BadInput, match="call reset"):
        env.step()
    obs = env.reset()
    with pytest.raises(declutter.BadInput, match="no object o77"):
        env.step(declutter.Grasp(77))
    with pytest.raises(declutter.BadInput, match="direction must be 0..3"):
        declutter.Push(obs.objects[0].id, 4)
    with pytest.raises(TypeError):
        env.step("grasp o0")
    # A refused action changes nothing: the policy's step still works.
    assert env.observation.chosen == obs.chosen
    env.step()
    with pytest.raises(declutter.BadInput, match=r"search must be one of"):
        declutter.plan("(define (domain d))", "", search="dijkstra")
    with pytest.raises(declutter.BadInput, match=r"domain\.pddl:1:"):
        declutter.plan("(define (domain", "(define (problem p))")


def test_caller_actions_and_legal_actions(tmp_path):
    env = declutter.Env(random=3, seed=5, perception="ground-truth", too_wide=0.0)
    obs = env.reset()
    legal = env.legal_actions()
    assert obs.chosen in legal
    assert all(a.type in ("grasp", "push") for a in legal)
    other = next(a for a in legal if a.type == "grasp" and a != obs.chosen)
    obs2, info = env.step(other)
    assert info["action"] == other.text
    assert info["step"]["action_source"] == "caller"
    env.record(str(tmp_path / "e.json"))
    with open(tmp_path / "e.json") as f:
        rec = json.load(f)
    assert rec["executed"][0] == other.text and rec["steps"][0]["action_source"] == "caller"


def test_lower_level_functions():
    scene = declutter.generate_scene(3, seed=2)
    assert len(scene["objects"]) == 3 and scene["generator"]["seed"] == 2
    assert declutter.generate_scene(3, seed=2) == scene  # seeded
    frame = declutter.render(scene, seed=1)
    assert frame.depth.shape == (480, 640) and frame.depth.dtype == np.float32
    clean = declutter.render(scene, seed=1, noise=False)
    assert np.array_equal(declutter.render(scene, seed=1).depth, frame.depth, equal_nan=True)
    assert not np.array_equal(clean.depth, frame.depth, equal_nan=True)
    seg = declutter.segment(frame)
    assert seg.status == "ok" and len(seg.objects) >= 2
    state = declutter.predicates(seg)
    assert "(:init" in state.problem_pddl and len(state.objects) == len(seg.objects)
    # Objects alone (no table outline): the same objects, without the table's off-table checks.
    assert [o["name"] for o in declutter.predicates(seg.objects).objects] == [o["name"] for o in state.objects]
    domain = declutter.table_clearing_domain()
    result = declutter.plan(domain, state.problem_pddl, search="astar")
    assert result["status"] == "solved" and result["steps"]
    verdict = declutter.validate(domain, state.problem_pddl, result["steps"])
    assert verdict["valid"] and verdict["cost"] == result["cost"]
    bad = declutter.validate(domain, state.problem_pddl, result["steps"][:-1] + result["steps"][:1])
    assert not bad["valid"] and bad["error"]
    with pytest.raises(declutter.BadInput, match="declutter.Object"):
        declutter.predicates([1, 2])


@pytest.mark.parametrize("example", ["declutter_policy.py", "random_policy.py", "grasp_only.py"])
def test_examples_run(tmp_path, example):
    env = dict(os.environ)
    record = str(tmp_path / "episode.json")
    r = subprocess.run([sys.executable, os.path.join(SOURCE, "examples", example), "--random", "2", "--seed", "3",
                        "--perception", "ground-truth", "--record", record], capture_output=True, text=True, env=env,
                       timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr
    with open(record) as f:
        rec = json.load(f)
    if example == "grasp_only.py":
        # This scene needs a push first: the baseline finds no legal grasp and stops by itself, its
        # record still "running" (the executor's stop rules did not end it).
        assert "no legal grasp" in r.stdout or rec["metrics"]["grasps"] >= 1
    else:
        assert rec["outcome"] != "running" and rec["metrics"]["actions"] >= 1
