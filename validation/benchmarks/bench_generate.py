"""Throughput of the ensemble-parallel reference generation: ``mpiexec -n N`` against a
serial run of the same case (issue 13 target: >= 1.7x at N = 2).

Each run is a fresh process generating one case into a temporary folder (nothing is
written to ``validation/reference``); serial and parallel runs alternate, ``--repeat``
times each, so a change of the machine's load hits both. Printed per run: the wall time
of the generation itself (the sidecar's ``wall_time_s``: from opening the checkpoint to
the stored file, imports excluded), the points per second, the process wall time
(imports and MPI start included) and the load average before the run; then the ratio of
the median throughputs. The load average says how much of the 2 cores the other users
of the machine took meanwhile: read the ratio with it.

Run::

    .venv/bin/python -m validation.benchmarks.bench_generate --case fig6_cr0p3 \\
        --model boussinesq --level fine --ranks 2 --repeat 3
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

__all__ = ["run_once", "run"]

ROOT = Path(__file__).resolve().parents[2]

_SCRIPT = """
import sys
from pathlib import Path
from validation import cases, parallel
cases.generate(sys.argv[1], sys.argv[2], sys.argv[3], directory=Path(sys.argv[4]),
               comm=parallel.world(), ranks_per_point=int(sys.argv[5]), progress=False)
"""


def run_once(case: str, model: str, level: str, ranks: int, ranks_per_point: int = 1) -> dict:
    """One generation in a fresh process (``ranks`` > 1: under ``mpiexec -n ranks``).

    Returns
    -------
    dict
        ``ranks``, ``points``, ``generation_s`` (sidecar wall time [s]),
        ``points_per_s``, ``process_s`` [s], ``process_cpu_s`` (CPU time of every
        process of the run [s]), ``load_before`` (1-min load average),
        ``points_per_group``.
    """
    with tempfile.TemporaryDirectory() as tmp:
        cmd = [sys.executable, "-c", _SCRIPT, case, model, level, tmp, str(ranks_per_point)]
        if ranks > 1:
            cmd = [str(Path(sys.executable).parent / "mpiexec"), "-n", str(ranks), *cmd]
        env = {**os.environ, "PYTHONPATH": str(ROOT), "OMP_NUM_THREADS": "1"}
        load = os.getloadavg()[0]
        cpu0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, env=env, cwd=ROOT)
        wall = time.perf_counter() - t0
        cpu1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        from validation import cases

        meta = json.loads((Path(tmp) / f"{cases.file_stem(case, model, level)}.json").read_text())
    stats = meta["statistics"]
    return {
        "ranks": ranks,
        "points": stats["points"],
        "generation_s": meta["wall_time_s"],
        "points_per_s": stats["points"] / meta["wall_time_s"],
        "process_s": wall,
        "process_cpu_s": (cpu1.ru_utime + cpu1.ru_stime) - (cpu0.ru_utime + cpu0.ru_stime),
        "load_before": load,
        "points_per_group": stats["parallel"]["points_per_group"],
    }


def run(case: str, model: str, level: str, ranks: int = 2, repeat: int = 3) -> dict:
    """Alternate ``repeat`` serial and ``repeat`` ``ranks``-rank runs; print each and the
    ratio of the median throughputs (parallel / serial). Returns the rows and the ratio."""
    rows = []
    for _ in range(repeat):
        for n in (1, ranks):
            r = run_once(case, model, level, n)
            rows.append(r)
            print(
                f"ranks {r['ranks']}: {r['points']} points in {r['generation_s']:.2f} s "
                f"({r['points_per_s']:.2f} points/s; process {r['process_s']:.1f} s wall, "
                f"{r['process_cpu_s']:.1f} s CPU; "
                f"load before {r['load_before']:.2f}; points per group "
                f"{r['points_per_group']})",
                flush=True,
            )
    med = {
        n: statistics.median(r["points_per_s"] for r in rows if r["ranks"] == n) for n in (1, ranks)
    }
    ratio = med[ranks] / med[1]
    print(f"{case}/{model}/{level}: median throughput {ranks} ranks / serial = {ratio:.2f}x")
    return {"rows": rows, "ratio": ratio}


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--case", default="fig6_cr0p3")
    p.add_argument("--model", default="boussinesq")
    p.add_argument("--level", default="fine")
    p.add_argument("--ranks", type=int, default=2)
    p.add_argument("--repeat", type=int, default=3)
    a = p.parse_args(argv)
    run(a.case, a.model, a.level, a.ranks, a.repeat)
    return 0


if __name__ == "__main__":
    sys.exit(main())
