"""The declutter policy stepped from Python: sense -> predicates -> plan -> IK -> act, one step at a time.

    PYTHONPATH=build/python python3 examples/declutter_policy.py --scene scenes/stack.json
    PYTHONPATH=build/python python3 examples/declutter_policy.py --random 4 --seed 3 --perception ground-truth
"""
import argparse

import declutter


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scene", help="scene file (scenes/*.json)")
    ap.add_argument("--random", type=int, help="a random scene of N objects")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--perception", choices=["depth", "ground-truth"], default="depth")
    ap.add_argument("--record", help="write the episode record (episode.json) here")
    args = ap.parse_args()

    env = declutter.Env(scene=args.scene, random=args.random, seed=args.seed, perception=args.perception)
    obs = env.reset()
    print(f"start: {len(obs.objects)} objects seen, depth {obs.depth.shape if obs.depth is not None else None}")
    while not env.done:
        print(f"  step {obs.step['index']}: {len(obs.facts)} facts, plan {obs.plan}, acting {obs.chosen.text}")
        obs, info = env.step()  # no argument: the declutter policy's own choice
    m = env.metrics
    print(f"{env.outcome}: {m['actions']} actions ({m['grasps']} grasps, {m['pushes']} pushes), "
          f"removed {m['removed']} of {m['objects_start']}")
    if args.record:
        env.record(args.record)
        print(f"record: {args.record}")


if __name__ == "__main__":
    main()
