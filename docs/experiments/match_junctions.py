"""Compares the junctions of two graph.geojson files (thinmap's nav2 export), the second moved
back by a shift: node and edge counts and the share of each side's junctions with a junction of
the other within 0.3 m (any, not one to one, so a little above `stability.shift`; with
--one-to-one, pairs taken nearest first, each junction in one pair, as `stability.shift` does).

    python3 match_junctions.py A.geojson B.geojson DX,DY [--one-to-one]
"""

import json
import math
import sys

TOLERANCE_M = 0.3


def load(path, dx=0.0, dy=0.0):
    features = json.load(open(path))["features"]
    nodes = {
        f["properties"]["id"]: f["geometry"]["coordinates"]
        for f in features
        if f["geometry"]["type"] == "Point"
    }
    edges = [f["properties"] for f in features if f["geometry"]["type"] == "LineString"]
    degree = {}
    for e in edges:
        degree[e["startid"]] = degree.get(e["startid"], 0) + 1
    junctions = [(x - dx, y - dy) for i, (x, y) in nodes.items() if degree.get(i, 0) >= 3]
    # One LineString per direction.
    return junctions, len(nodes), len(edges) // 2


def matched(ours, theirs):
    near = sum(
        1 for p in ours if any(math.dist(p, q) <= TOLERANCE_M for q in theirs)
    )
    return near / max(len(ours), 1)


def one_to_one(ours, theirs):
    pairs = sorted(
        (math.dist(p, q), i, j)
        for i, p in enumerate(ours)
        for j, q in enumerate(theirs)
        if math.dist(p, q) <= TOLERANCE_M
    )
    used_ours, used_theirs = set(), set()
    for _, i, j in pairs:
        if i not in used_ours and j not in used_theirs:
            used_ours.add(i)
            used_theirs.add(j)
    return len(used_ours) / max(len(ours), 1), len(used_theirs) / max(len(theirs), 1)


def main():
    dx, dy = map(float, sys.argv[3].split(","))
    a, a_nodes, a_edges = load(sys.argv[1])
    b, b_nodes, b_edges = load(sys.argv[2], dx, dy)
    if "--one-to-one" in sys.argv[4:]:
        shares = one_to_one(a, b)
    else:
        shares = matched(a, b), matched(b, a)
    change = abs(a_nodes - b_nodes) / max(a_nodes, 1)
    print(
        f"nodes {a_nodes} / {b_nodes} ({100 * change:.1f} %), edges {a_edges} / {b_edges}, "
        f"junctions {len(a)} / {len(b)}, matched {100 * shares[0]:.1f} % / "
        f"{100 * shares[1]:.1f} %"
    )


if __name__ == "__main__":
    main()
