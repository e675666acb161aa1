"""Writes the arena suite: one scenario YAML per convex arena, and suite.yaml, their index.

The families, their sizes and their splits are the table FAMILY_DESIGN below; the random
polygons' shapes come from --seed. Every arena gets the paper's density as a multiple of 5 UAVs
(N = clamp(5 round(area / 320), 10, 25), 25 UAVs per 1600 m^2, at most the paper's 25), a start relative to its edge 0,
and a SoNS formation of N nodes. Tuning uses seeds 1-30 on the train arenas; the report uses
seeds 101-130 on every arena (deploy/experiment.sh --suite arenas).
"""
import argparse
import hashlib
import math
import random
import sys
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[2]
DEFAULT_OUT = ROOT / "deploy" / "configs" / "arenas"
DEFAULT_SEED = 32

M2_PER_UAV = 64.0         # the paper's density: 25 UAVs in 1600 m^2
SUPERVISORS = 5           # the SoNS spine (controllers.sons.supervisors); N is a multiple of it
# At most 25, the paper's swarm: the SoNS hierarchy did not always settle with more nodes (in a
# 60 m square, formed SoNS-BS: 30 nodes stalled in 2 of 6 seeds, 45 in 1, 50 in 3; 10-25 in none).
MIN_AGENTS, MAX_AGENTS = 10, 25
SPACING_M = 1.0           # controllers.sons.spacing_m
INSET_M = 0.5             # world.sons_start.inset_m's default: every node this far inside every edge
FIT_SLACK_M = 1.0         # extra room the formed line must have along its edge
STRIP_M2_PER_UAV = 4.0    # decentralised start strip (as deploy/lib/scaled_scenario.py)
MIN_ANGLE_DEG = 30.0
COORD_DIGITS = 3

# (family, name, split, parameters). Rectangles: aspect long:short, start on the long or the short
# side. Regular octagons: ~1600 and ~6400 m^2 would not fit the SoNS line along one side (the side
# of a 1600 m^2 octagon is 18.2 m for a 19 m line), so theirs are 1000 and 10400 m^2.
# Random: the shape drawn from the seed, with this many vertices; sharp = one interior angle 30.2-32 deg; straight = two
# adjacent edges 3-8 deg apart.
FAMILY_DESIGN = [
    ("square", "square-20", "report", {"side": 20}),
    ("square", "square-40", "train", {"side": 40}),
    ("square", "square-80", "train", {"side": 80}),
    ("square", "square-120", "report", {"side": 120}),
    ("rectangle", "rect-2x1-long-1800", "train", {"aspect": 2, "start": "long", "area": 1800}),
    ("rectangle", "rect-2x1-short-1250", "train", {"aspect": 2, "start": "short", "area": 1250}),
    ("rectangle", "rect-4x1-long-6400", "train", {"aspect": 4, "start": "long", "area": 6400}),
    ("rectangle", "rect-4x1-short-900", "train", {"aspect": 4, "start": "short", "area": 900}),
    ("rectangle", "rect-2x1-long-5000", "report", {"aspect": 2, "start": "long", "area": 5000}),
    ("rectangle", "rect-2x1-short-6400", "report", {"aspect": 2, "start": "short", "area": 6400}),
    ("rectangle", "rect-4x1-long-1600", "report", {"aspect": 4, "start": "long", "area": 1600}),
    ("rectangle", "rect-4x1-short-400", "report", {"aspect": 4, "start": "short", "area": 400}),
    ("regular", "regular-3-1600", "train", {"sides": 3, "area": 1600}),
    ("regular", "regular-3-6400", "report", {"sides": 3, "area": 6400}),
    ("regular", "regular-5-1600", "report", {"sides": 5, "area": 1600}),
    ("regular", "regular-5-6400", "train", {"sides": 5, "area": 6400}),
    ("regular", "regular-6-1600", "train", {"sides": 6, "area": 1600}),
    ("regular", "regular-6-6400", "report", {"sides": 6, "area": 6400}),
    ("regular", "regular-8-1000", "report", {"sides": 8, "area": 1000}),
    ("regular", "regular-8-10400", "train", {"sides": 8, "area": 10400}),
    ("random", "random-450", "train", {"area": 450, "vertices": 6, "sharp": True}),
    ("random", "random-1400", "train", {"area": 1400, "vertices": 8, "straight": True}),
    ("random", "random-5500", "train", {"area": 5500, "vertices": 5, "sharp": True}),
    ("random", "random-14400", "train", {"area": 14400, "vertices": 7}),
    ("random", "random-700", "report", {"area": 700, "vertices": 8}),
    ("random", "random-2200", "report", {"area": 2200, "vertices": 5, "sharp": True}),
    ("random", "random-3500", "report", {"area": 3500, "vertices": 7, "straight": True}),
    ("random", "random-9000", "report", {"area": 9000, "vertices": 6, "sharp": True}),
]


class DesignError(Exception):
    pass


# Geometry of a polygon given as [(x, y), ...].

def area(poly):
    """Signed area (positive when counter-clockwise)."""
    return 0.5 * sum(x0 * y1 - x1 * y0 for (x0, y0), (x1, y1) in zip(poly, poly[1:] + poly[:1]))


def edges(poly):
    return list(zip(poly, poly[1:] + poly[:1]))


def edge_lengths(poly):
    return [math.dist(a, b) for a, b in edges(poly)]


def turns_deg(poly):
    """The exterior angle at each vertex: how far the direction turns (ccw positive) from the edge
    arriving at it to the edge leaving it. A convex ccw polygon has every one in (0, 180)."""
    out = []
    n = len(poly)
    for i in range(n):
        (ax, ay), (bx, by), (cx, cy) = poly[i - 1], poly[i], poly[(i + 1) % n]
        d0, d1 = math.atan2(by - ay, bx - ax), math.atan2(cy - by, cx - bx)
        out.append(math.degrees((d1 - d0 + math.pi) % (2 * math.pi) - math.pi))
    return out


def interior_angles_deg(poly):
    return [180.0 - t for t in turns_deg(poly)]


def is_convex_ccw(poly):
    n = len(poly)
    if n < 3:
        return False
    for i in range(n):
        (ax, ay), (bx, by), (cx, cy) = poly[i - 1], poly[i], poly[(i + 1) % n]
        if (bx - ax) * (cy - by) - (by - ay) * (cx - bx) <= 0:
            return False
    return abs(sum(turns_deg(poly)) - 360.0) < 1e-6  # turns once: not a star


def inward(a, b):
    """Unit direction of edge a -> b and its inward normal (left of it, for a ccw polygon)."""
    length = math.dist(a, b)
    ux, uy = (b[0] - a[0]) / length, (b[1] - a[1]) / length
    return (ux, uy), (-uy, ux)


def signed_distance(point, a, b):
    _, (nx, ny) = inward(a, b)
    return (point[0] - a[0]) * nx + (point[1] - a[1]) * ny


def line_room_m(poly, edge=0, inset=INSET_M, margin=INSET_M):
    """The length of the segment parallel to edge `edge`, `inset` inside it, whose points are at
    least `margin` inside every other edge: the longest line that starts along that edge."""
    a0, b0 = edges(poly)[edge]
    (ux, uy), (nx, ny) = inward(a0, b0)
    base = (a0[0] + inset * nx, a0[1] + inset * ny)
    lo, hi = -math.inf, math.inf
    for j, (a, b) in enumerate(edges(poly)):
        if j == edge:
            continue
        _, (mx, my) = inward(a, b)
        g = mx * ux + my * uy                     # d/dt of the distance to edge j
        c = signed_distance(base, a, b) - margin  # at t = 0
        if abs(g) < 1e-12:
            if c < 0:
                return 0.0
        elif g > 0:
            lo = max(lo, -c / g)
        else:
            hi = min(hi, -c / g)
    return max(0.0, hi - lo)


def strip_corners(poly, start):
    """The four corners of the decentralised start strip (world.start, with inset_m 0)."""
    a0, b0 = edges(poly)[start["edge"]]
    (ux, uy), (nx, ny) = inward(a0, b0)
    centre = start["offset"] * math.dist(a0, b0)
    out = []
    for s in (centre - start["width_m"] / 2, centre + start["width_m"] / 2):
        for d in (0.0, start["depth_m"]):
            out.append((a0[0] + s * ux + d * nx, a0[1] + s * uy + d * ny))
    return out


def strip_inside(poly, start, margin=INSET_M):
    return all(signed_distance(p, a, b) >= (-1e-9 if j == start["edge"] else margin)
               for p in strip_corners(poly, start) for j, (a, b) in enumerate(edges(poly)))


# The scenario of an arena.

def round_half_up(x):
    return math.floor(x + 0.5)


def agents_for(area_m2):
    n = SUPERVISORS * round_half_up(area_m2 / M2_PER_UAV / SUPERVISORS)
    return min(max(n, MIN_AGENTS), MAX_AGENTS)


def max_time_for(area_m2, agents):
    t = max(3000.0, 3000.0 * (area_m2 / agents) / M2_PER_UAV)
    return int(math.ceil(t / 100.0 - 1e-9) * 100)


def line_length_m(agents):
    """The formed SoNS line: its N - 5 sampling UAVs, SPACING_M apart."""
    return (agents - SUPERVISORS - 1) * SPACING_M


def start_strip(poly, agents):
    width = round(edge_lengths(poly)[0] / 2, 3)
    return {"edge": 0, "offset": 0.5, "width_m": width,
            "depth_m": round(max(3.0, agents * STRIP_M2_PER_UAV / width), 3)}


def fits(poly, agents):
    """The formed line fits along edge 0 and the start strip lies inside."""
    return (line_room_m(poly) >= line_length_m(agents) + FIT_SLACK_M
            and strip_inside(poly, start_strip(poly, agents)))


def rounded(poly):
    return [(round(x, COORD_DIGITS) + 0.0, round(y, COORD_DIGITS) + 0.0) for x, y in poly]


def centred(poly):
    """Moved so that its centroid is at (0, 0)."""
    a = area(poly)
    cx = sum((x0 + x1) * (x0 * y1 - x1 * y0) for (x0, y0), (x1, y1) in edges(poly)) / (6 * a)
    cy = sum((y0 + y1) * (x0 * y1 - x1 * y0) for (x0, y0), (x1, y1) in edges(poly)) / (6 * a)
    return [(x - cx, y - cy) for x, y in poly]


# The families.

def square(side):
    h = side / 2
    return [(-h, -h), (h, -h), (h, h), (-h, h)]


def rectangle(aspect, start, area_m2):
    short = math.sqrt(area_m2 / aspect)
    along, across = (short * aspect, short) if start == "long" else (short, short * aspect)
    return [(-along / 2, -across / 2), (along / 2, -across / 2), (along / 2, across / 2), (-along / 2, across / 2)]


def regular(sides, area_m2):
    """Edge 0 at the bottom, from its left end to its right end."""
    radius = math.sqrt(2 * area_m2 / (sides * math.sin(2 * math.pi / sides)))
    first = -math.pi / 2 - math.pi / sides
    return [(radius * math.cos(first + 2 * math.pi * k / sides), radius * math.sin(first + 2 * math.pi * k / sides))
            for k in range(sides)]


def rng_for(seed, name):
    digest = hashlib.sha256(f"arena-suite/{seed}/{name}".encode()).digest()
    return random.Random(int.from_bytes(digest[:8], "big"))


def closed_lengths(rng, directions):
    """Positive edge lengths, in these directions (increasing, less than 180 deg apart), for
    which the edges close (sum of l_i u_i = 0): random lengths, plus what closes them added to
    the two edges whose directions bracket the missing vector. None if an edge comes out short."""
    lengths = [rng.uniform(0.5, 1.5) for _ in directions]
    gx = -sum(l * math.cos(t) for l, t in zip(lengths, directions))
    gy = -sum(l * math.sin(t) for l, t in zip(lengths, directions))
    gap = math.atan2(gy, gx) % (2 * math.pi)
    n = len(directions)
    for j in range(n):
        t0, t1 = directions[j], directions[(j + 1) % n] + (2 * math.pi if j == n - 1 else 0)
        if t0 <= gap < t1 or t0 <= gap + 2 * math.pi < t1:
            det = math.cos(t0) * math.sin(t1) - math.sin(t0) * math.cos(t1)
            a = (gx * math.sin(t1) - gy * math.cos(t1)) / det
            b = (math.cos(t0) * gy - math.sin(t0) * gx) / det
            lengths[j] += a
            lengths[(j + 1) % n] += b
            break
    return lengths if min(lengths) >= 0.2 * max(lengths) else None


def random_polygon(rng, area_m2, n, sharp=False, straight=False, attempts=20000):
    """A convex polygon of n vertices with every interior angle >= 40 deg, except one of
    30.2-32 deg if `sharp`, and with one vertex turning only 3-8 deg if `straight`. Edge 0 is its
    longest edge; the whole is turned by a random angle and centred on (0, 0)."""
    agents = agents_for(area_m2)
    for _ in range(attempts):
        special = ([rng.uniform(148.0, 149.8)] if sharp else []) + ([rng.uniform(3.0, 8.0)] if straight else [])
        weights = [rng.uniform(0.5, 1.5) for _ in range(n - len(special))]
        rest = 360.0 - sum(special)
        turns = [rest * w / sum(weights) for w in weights]
        if any(not 20.0 <= t <= 140.0 for t in turns):  # the others: interior angles 40-160 deg
            continue
        turns += special
        rng.shuffle(turns)
        directions = [math.radians(sum(turns[1:i + 1])) for i in range(n)]  # edge i leaves vertex i
        lengths = closed_lengths(rng, directions)
        if lengths is None:
            continue
        poly, x, y = [], 0.0, 0.0
        for t, length in zip(directions, lengths):
            poly.append((x, y))
            x, y = x + length * math.cos(t), y + length * math.sin(t)
        scale = math.sqrt(area_m2 / area(poly))
        poly = [(px * scale, py * scale) for px, py in poly]
        longest = max(range(n), key=lambda i: edge_lengths(poly)[i])
        poly = poly[longest:] + poly[:longest]
        if min(edge_lengths(poly)) < 2.0 or not fits(poly, agents):
            continue
        turn = rng.uniform(0, 2 * math.pi)
        poly = [(px * math.cos(turn) - py * math.sin(turn), px * math.sin(turn) + py * math.cos(turn)) for px, py in poly]
        poly = rounded(centred(poly))
        if is_convex_ccw(poly) and min(interior_angles_deg(poly)) >= MIN_ANGLE_DEG and fits(poly, agents):
            return poly
    raise DesignError(f"no random polygon of {area_m2} m^2 fits after {attempts} attempts")


def polygon_of(family, name, params, seed):
    if family == "square":
        return square(params["side"])
    if family == "rectangle":
        return rectangle(params["aspect"], params["start"], params["area"])
    if family == "regular":
        return regular(params["sides"], params["area"])
    if family == "random":
        return random_polygon(rng_for(seed, name), params["area"], params["vertices"], params.get("sharp", False),
                              params.get("straight", False))
    raise DesignError(f"{name}: unknown family {family}")


# The files.

def command_line(seed):
    return f"deploy/lib/arena_suite.py --seed {seed}"


def describe(arena):
    return {k: arena[k] for k in ("name", "family", "split", "area_m2", "agents", "file", "vertices",
                                  "start_edge_m", "min_angle_deg", "min_turn_deg", "max_time_s")}


def make_arena(family, name, split, params, seed):
    poly = rounded(polygon_of(family, name, params, seed))
    if not is_convex_ccw(poly):
        raise DesignError(f"{name}: not convex and counter-clockwise")
    area_m2 = round(area(poly))
    agents = agents_for(area_m2)
    if not fits(poly, agents):
        raise DesignError(f"{name}: the SoNS line of {agents} UAVs ({line_length_m(agents):g} m) or the start strip "
                          f"does not fit along edge 0 ({line_room_m(poly):.1f} m of room)")
    angles = interior_angles_deg(poly)
    return {"name": name, "family": family, "split": split, "area_m2": round(area(poly), 1), "agents": agents,
            "file": f"{name}.yaml", "vertices": len(poly), "start_edge_m": round(edge_lengths(poly)[0], 3),
            "min_angle_deg": round(min(angles), 2), "min_turn_deg": round(180.0 - max(angles), 2),
            "max_time_s": max_time_for(area_m2, agents), "polygon": poly, "start": start_strip(poly, agents),
            "params": params}


def scenario_text(arena, seed):
    a, start = arena, arena["start"]
    points = ", ".join(f"[{x!r}, {y!r}]" for x, y in a["polygon"])
    what = ", ".join(f"{k} {v}" for k, v in a["params"].items())
    return "\n".join([
        f"# Arena {a['name']} of the arena suite (family {a['family']}: {what}; split {a['split']}):",
        f"# {a['area_m2']:g} m^2, {a['vertices']} vertices, {a['agents']} UAVs, start edge {a['start_edge_m']:g} m,",
        f"# smallest interior angle {a['min_angle_deg']:g} deg. A scenario overlay: a key left out keeps its default.",
        f"# Generated by: {command_line(seed)}  (do not edit; rerun it to regenerate)",
        f"agents: {a['agents']}",
        "world:",
        "  arena:",
        f"    polygon: [{points}]",
        "  region_m: 10.0",
        f"  max_time_s: {a['max_time_s']}",
        "  start:               # the decentralised start strip, along edge 0 (vertex 0 to vertex 1)",
        f"    edge: {start['edge']}",
        f"    offset: {start['offset']}",
        f"    width_m: {start['width_m']!r}",
        f"    depth_m: {start['depth_m']!r}",
        "  sons_start:          # the formed SoNS line along edge 0, every node inside",
        "    edge: 0",
        "    rw_brain: inside",
        "controllers:",
        "  sons:",
        f"    sampling_per_supervisor: {a['agents'] // SUPERVISORS - 1}",
        "",
    ])


def index_text(arenas, seed):
    body = yaml.safe_dump({"seed": seed, "arenas": [describe(a) for a in arenas]}, sort_keys=False,
                          default_flow_style=False)
    return "\n".join([
        "# The arena suite (issue 32): every arena's name, family, split, area, UAVs and scenario file.",
        "# Tuning uses seeds 1-30 on the train arenas; the report uses seeds 101-130 on every arena",
        "# (deploy/experiment.sh --suite arenas) and marks the train ones.",
        f"# Generated by: {command_line(seed)}  (do not edit; rerun it to regenerate)",
        body,
    ])


def generate(seed):
    """{file name: text} of the whole suite."""
    arenas = [make_arena(f, n, s, p, seed) for f, n, s, p in FAMILY_DESIGN]
    files = {a["file"]: scenario_text(a, seed) for a in arenas}
    files["suite.yaml"] = index_text(arenas, seed)
    return files


def main(argv):
    p = argparse.ArgumentParser(prog="deploy/lib/arena_suite.py", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", type=Path, default=DEFAULT_OUT,
                   help=f"folder for the files (default {DEFAULT_OUT.relative_to(ROOT)})")
    p.add_argument("--seed", type=int, default=DEFAULT_SEED, help=f"seed of the random polygons (default {DEFAULT_SEED})")
    args = p.parse_args(argv)
    try:
        files = generate(args.seed)
    except DesignError as e:
        print(f"arena_suite: {e}", file=sys.stderr)
        return 1
    args.out.mkdir(parents=True, exist_ok=True)
    for name, text in files.items():
        (args.out / name).write_text(text)
    print(f"arena_suite: wrote {len(files) - 1} arenas and suite.yaml in {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
