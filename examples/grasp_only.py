"""A grasp-only baseline without the planner: grasp the highest object whose grasp is legal (nothing
on it, nothing blocking it), never push; stop when no grasp is legal or the executor's stop rules end
the episode.

    PYTHONPATH=build/python python3 examples/grasp_only.py --random 4 --seed 2 --perception ground-truth
"""
import argparse

import declutter


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scene")
    ap.add_argument("--random", type=int)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--perception", choices=["depth", "ground-truth"], default="depth")
    ap.add_argument("--record")
    args = ap.parse_args()

    env = declutter.Env(scene=args.scene, random=args.random, seed=args.seed, perception=args.perception)
    obs = env.reset()
    while not env.done:
        top = {o.id: float(o.points[:, 2].max()) if len(o.points) else 0.0 for o in obs.objects}
        grasps = sorted((a for a in env.legal_actions() if a.type == "grasp"), key=lambda a: -top.get(a.object, 0.0))
        for action in grasps:
            try:
                obs, info = env.step(action)
                print(f"  {info['action']}")
                break
            except declutter.BadInput as e:
                print(f"  refused {action.text}: {e}")
        else:
            print("no legal grasp: stopping")
            break
    m = env.metrics
    print(f"{env.outcome}: {m['grasps']} grasps, removed {m.get('removed', 0)} of {m.get('objects_start', 0)}")
    if args.record:
        env.record(args.record)


if __name__ == "__main__":
    main()
