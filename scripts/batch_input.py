"""Writes N requests of the batch protocol, one per line, to standard output: `davenport`
(uniformly random rotations, fixed non-orthogonal axes; the default), `euler` (ZXZ), `screw`
(random rigid motions, fixed lines) or `ik3c` (random poses, the paper's robot).

    python3 scripts/batch_input.py 1000000 > dav.jsonl
    python3 scripts/batch_input.py 1000000 ik3c > ik.jsonl
"""
import json
import math
import random
import sys


def main() -> None:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 1_000_000
    op = sys.argv[2] if len(sys.argv) > 2 else "davenport"
    lines = [
        {"direction": [0, 0, 1], "point": [0, 0, 0]},
        {"direction": [1, 0, 1], "point": [0.5, 0, 0]},
        {"direction": [0, 1, 0], "point": [0, 0, 1]},
    ]
    robot = {
        "degrees": True,
        "links": [{"alpha": -30, "a": 35}, {"alpha": 70, "a": 0}, {"alpha": 0, "a": 30}],
        "tool": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 50], [0, 0, 0, 1]],
    }
    rng = random.Random(1)
    axes = [[0.3, 0.2, 1.0], [1.0, 0.4, -0.1], [-0.2, 1.0, 0.5]]
    out = sys.stdout
    for i in range(n):
        q = [rng.gauss(0, 1) for _ in range(4)]
        norm = math.sqrt(sum(x * x for x in q))
        w, x, y, z = (v / norm for v in q)
        r = [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
        if op == "davenport":
            req = {"id": i, "op": "davenport", "axes": axes, "rotation": r}
        elif op == "euler":
            req = {"id": i, "op": "euler", "convention": "ZXZ", "rotation": r}
        else:
            m = [row + [rng.uniform(-50, 50)] for row in r] + [[0, 0, 0, 1]]
            if op == "screw":
                req = {"id": i, "op": "screw", "lines": lines, "transform": m}
            else:
                req = {"id": i, "op": "ik3c", "robot": robot, "pose": m}
        out.write(json.dumps(req) + "\n")


if __name__ == "__main__":
    main()
