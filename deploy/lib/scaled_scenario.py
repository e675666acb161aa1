"""Prints a scenario YAML for N UAVs: the paper's arena and start area scaled to keep its density.

The paper flies 25 UAVs in a 40 m square. For N UAVs the arena's side grows with sqrt(N / 25).
The start strip is half the arena wide, 3 m in from its southern edge, with 4 m^2 per UAV: the
paper's strip (20 m x 3 m, 2.4 m^2 per UAV, 1.5 m apart) is denser than random placement can fill
for large N (it jams near 55 % of the disc packing; 2.4 m^2 is 74 %). The SoNS formation gets
one node per UAV where it can (N a multiple of 5 from 10 to 105 whose line fits along the
arena's side: 5 supervisors of N/5 - 1 sampling UAVs each); its formed start is placed along the south edge by the world, which refuses a line that
does not fit.
Usage: deploy/lib/scaled_scenario.py N [--max-time-s T] [--linger-s S] [--transport dds|local] [--out FILE]
"""
import argparse
import math
import sys

PAPER_AGENTS, PAPER_SIDE_M, STRIP_M2_PER_UAV, EDGE_GAP_M = 25, 40.0, 4.0, 3.0
MAX_SAMPLING_PER_SUPERVISOR = 20  # controllers.sons.sampling_per_supervisor's limit
SONS_INSET_M = 0.5  # world.sons_start.inset_m's default


def scenario(agents: int, max_time_s: float | None, linger_s: float | None, transport: str | None = None) -> str:
    side = PAPER_SIDE_M * math.sqrt(agents / PAPER_AGENTS)
    width = side / 2
    height = max(3.0, agents * STRIP_M2_PER_UAV / width)
    lines = [
        f"agents: {agents}",
        "world:",
        f"  arena: {{size_m: {side:.3f}}}",
        f"  start: {{edge: south, width_m: {width:.3f}, depth_m: {height:.3f}, inset_m: {EDGE_GAP_M:.3f}}}",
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
    line_m = agents - 5 - 1 + 2 * SONS_INSET_M  # its sampling UAVs 1 m apart, each end inset from the edges
    if agents % 5 == 0 and 10 <= agents <= 5 * (1 + MAX_SAMPLING_PER_SUPERVISOR) and line_m <= side:
        lines += ["controllers:", f"  sons: {{supervisors: 5, sampling_per_supervisor: {agents // 5 - 1}}}"]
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
