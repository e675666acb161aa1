"""Prints a scenario YAML for N UAVs: the paper's arena and start area scaled to keep its density.

The paper flies 25 UAVs in a 40 m square. For N UAVs the arena's side grows with sqrt(N / 25).
The start strip is half the arena wide, 3 m from its southern edge, with 4 m^2 per UAV: the
paper's strip (20 m x 3 m, 2.4 m^2 per UAV, 1.5 m apart) is denser than random placement can fill
for large N (it jams near 55 % of the disc packing; 2.4 m^2 is 74 %).
Usage: deploy/lib/scaled_scenario.py N [--max-time-s T] [--linger-s S] [--transport dds|local] [--out FILE]
"""
import argparse
import math
import sys

PAPER_AGENTS, PAPER_SIDE_M, STRIP_M2_PER_UAV, EDGE_GAP_M = 25, 40.0, 4.0, 3.0


def scenario(agents: int, max_time_s: float | None, linger_s: float | None, transport: str | None = None) -> str:
    side = PAPER_SIDE_M * math.sqrt(agents / PAPER_AGENTS)
    width = side / 2
    height = max(3.0, agents * STRIP_M2_PER_UAV / width)
    y_min = -side / 2 + EDGE_GAP_M
    lines = [
        f"agents: {agents}",
        "world:",
        f"  arena: {{size_m: {side:.3f}}}",
        "  start:",
        f"    area: {{x_min: {-width / 2:.3f}, x_max: {width / 2:.3f}, y_min: {y_min:.3f}, y_max: {y_min + height:.3f}}}",
    ]
    if max_time_s is not None:
        lines.append(f"  max_time_s: {max_time_s:g}")
    lockstep = []
    if linger_s is not None:
        lockstep.append(f"  linger_s: {linger_s:g}")
    if transport is not None:
        lockstep.append(f"  transport: {transport}")
    if lockstep:
        lines += ["lockstep:", *lockstep]
    return "\n".join(lines) + "\n"


def main(argv):
    p = argparse.ArgumentParser(prog="scaled_scenario.py", description=__doc__.splitlines()[0])
    p.add_argument("agents", type=int)
    p.add_argument("--max-time-s", type=float)
    p.add_argument("--linger-s", type=float)
    p.add_argument("--transport", choices=["dds", "local"])
    p.add_argument("--out")
    a = p.parse_args(argv)
    if a.agents < 1:
        p.error("N must be at least 1")
    text = scenario(a.agents, a.max_time_s, a.linger_s, a.transport)
    if a.out:
        with open(a.out, "w") as f:
            f.write(text)
    else:
        sys.stdout.write(text)


if __name__ == "__main__":
    main(sys.argv[1:])
