"""Writes N `davenport` requests of the batch protocol (uniformly random rotations, fixed
non-orthogonal axes), one per line, to standard output.

    python3 scripts/batch_input.py 1000000 > dav.jsonl
"""
import json
import math
import random
import sys


def main() -> None:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 1_000_000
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
        out.write(json.dumps({"id": i, "op": "davenport", "axes": axes, "rotation": r}) + "\n")


if __name__ == "__main__":
    main()
