#!/usr/bin/env python3
"""Writes `mra run`'s arm trajectories as MoveIt-style JointTrajectory YAML.

    joint_trajectory.py --joints panda_joint1,...,panda_joint7 [--velocity V] TRAJECTORY.txt...

Each TRAJECTORY.txt (results/<experiment>/trajectories/LABEL-problemN.txt: a '#' header, then one
waypoint per line, the chain's joint values in radians) becomes TRAJECTORY.yaml beside it:

    joint_trajectory:
      joint_names: [panda_joint1, ...]
      points:
        - {positions: [...], time_from_start: {secs: 0, nsecs: 0}}

time_from_start paces each segment so that no joint moves faster than V rad/s (default 1), a
simple timing for replay; retime with MoveIt's time parameterization for execution. The joint
names are the planning group's chain joints in chain order (the order the arm domain uses).
"""
import argparse
import math
import sys


def waypoints(path):
    out = []
    with open(path) as f:
        for n, line in enumerate(f, 1):
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            try:
                out.append([float(v) for v in line.strip("()").replace(",", " ").split()])
            except ValueError:
                sys.exit(f"{path}:{n}: expected joint values in radians, got '{line}'")
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--joints", required=True, help="comma-separated joint names, chain order")
    parser.add_argument("--velocity", type=float, default=1.0, help="rad/s per joint (default 1)")
    parser.add_argument("files", nargs="+")
    args = parser.parse_args()
    names = [n for n in args.joints.split(",") if n]
    if not args.velocity > 0:
        sys.exit("--velocity: must be > 0")
    for path in args.files:
        points = waypoints(path)
        if not points:
            sys.exit(f"{path}: no waypoints")
        for n, p in enumerate(points):
            if len(p) != len(names):
                sys.exit(f"{path}: waypoint {n} has {len(p)} values for {len(names)} joints")
        lines = ["joint_trajectory:", "  joint_names: [" + ", ".join(names) + "]", "  points:"]
        t = 0.0
        for i, p in enumerate(points):
            if i:
                t += max(abs(a - b) for a, b in zip(p, points[i - 1])) / args.velocity
            secs = int(math.floor(t))
            nsecs = int(round((t - secs) * 1e9))
            if nsecs >= 1000000000:
                secs, nsecs = secs + 1, nsecs - 1000000000
            values = ", ".join(repr(v) for v in p)
            lines.append(f"    - {{positions: [{values}], time_from_start: "
                         f"{{secs: {secs}, nsecs: {nsecs}}}}}")
        out = path[:-4] + ".yaml" if path.endswith(".txt") else path + ".yaml"
        with open(out, "w") as f:
            f.write("\n".join(lines) + "\n")
        print(out)


if __name__ == "__main__":
    main()
