"""A random policy over the legal actions: at each step, a seeded random choice among the actions whose
PDDL preconditions hold (env.legal_actions()); one that fails the arm's IK check is refused by
env.step (declutter.BadInput, nothing changes) and another is drawn. The episode ends by the
executor's own stop rules (table clear, no plan, budgets, repeated layout).

    PYTHONPATH=build/python python3 examples/random_policy.py --random 4 --seed 2 --perception ground-truth
"""
import argparse
import random

import declutter


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scene")
    ap.add_argument("--random", type=int)
    ap.add_argument("--seed", type=int, default=0, help="seeds the scene, the sensor noise and the policy")
    ap.add_argument("--perception", choices=["depth", "ground-truth"], default="depth")
    ap.add_argument("--record")
    args = ap.parse_args()

    rng = random.Random(args.seed)
    env = declutter.Env(scene=args.scene, random=args.random, seed=args.seed, perception=args.perception)
    env.reset()
    while not env.done:
        candidates = env.legal_actions()
        rng.shuffle(candidates)
        for action in candidates:
            try:
                obs, info = env.step(action)
                print(f"  {info['action']}: {info['outcome']}")
                break
            except declutter.BadInput as e:  # infeasible for the arm: try another
                print(f"  refused {action.text}: {e}")
        else:
            print("no legal action passes the IK check: stopping")
            break
    m = env.metrics
    print(f"{env.outcome}: {m['actions']} actions, removed {m.get('removed', 0)} of {m.get('objects_start', 0)}, "
          f"{m['disturbances']} disturbances")
    if args.record:
        env.record(args.record)


if __name__ == "__main__":
    main()
