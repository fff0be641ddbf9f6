"""Wall and CPU time of issue #22's size refusals (minimum of 5 runs each), for one or more
checkouts side by side, interleaved so that a change of load hits them alike.

    python benchmarks/bench_refusals.py CHECKOUT [CHECKOUT ...]

Each CHECKOUT is a repository folder with its own ``.venv`` (the README's setup). Every
command must exit 2 with one line of error (asserted).
"""

import os
import resource
import subprocess
import sys
import tempfile
import time

cmds = [
    "simulate --track-km 1e5",
    "map --dx-m 1e-4 --dy-m 1e-4",
    "map --speeds-kmh 90:396:0.01",
    "sweep --points -1,0",
    "chart --values 6:16:0.0001",
    "comfort --record missing.csv",
]
dirs = sys.argv[1:]
n = 5
res = {}
for _ in range(n):
    for d in dirs:
        for c in cmds:
            r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
            t0 = time.perf_counter()
            p = subprocess.run(
                [
                    f"{d}/.venv/bin/railride",
                    *c.split(),
                    "--out",
                    os.path.join(tempfile.gettempdir(), "rb_x.csv"),
                ],
                check=False,
                capture_output=True,
                text=True,
                cwd=tempfile.gettempdir(),
            )
            w = time.perf_counter() - t0
            r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
            cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
            assert p.returncode == 2 and len(p.stderr.strip().splitlines()) == 1, (
                c,
                p.returncode,
                p.stderr,
            )
            res.setdefault((d, c), []).append((w, cpu))
print("load", os.getloadavg())
for c in cmds:
    print(
        f"{c:32s}",
        "  ".join(
            f"{os.path.basename(d)}: wall {min(x[0] for x in res[(d, c)]):.2f} cpu {min(x[1] for x in res[(d, c)]):.2f}"
            for d in dirs
        ),
    )
