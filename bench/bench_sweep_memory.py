"""Peak memory of a sweep against its size (500 and 5,000 very short runs; 100,000 on demand),
and the wall time of assembling its final tables.

Runs ``shipstab sweep`` as a subprocess (``-j 2``, loky) on a 40 x 10 x 5 m box barge with
3-second runs (10 KG x 5 Hs x N realisations), and samples the resident set size (VmRSS, from
/proc) of the sweep process and of every process below it (the loky workers) every 0.1 s. A
sweep whose memory stays flat shows about the same peaks at 100,000 runs as at 500: the
workers return rows only, the main process keeps counters only (a grid sweep no per-row
objects), part files go to disk as batches finish, and the final tables are assembled from
the part files without holding the rows twice.

Assembly: the time from the last batch to the tables written, i.e. from the progress line
that counts the last run (the sweep's stderr is a pipe, so it writes plain progress lines)
to the modification time of ``boundary.parquet``, the last table written. It covers closing
the workers, reading runs.parquet and the part files (``OutputDir.finished_rows``) and
``write_results`` (cells, boundary, three Parquet files). The main process's peak is given
for three phases: the runs, the assembly (until ``boundary.parquet`` appears), and the end
(the command reading the tables back and printing its summary).

    .venv/bin/python bench/bench_sweep_memory.py                      # 500 and 5,000 runs
    .venv/bin/python bench/bench_sweep_memory.py --runs 500 5000 100000   # 15-20 min, 2 cores

Run counts are multiples of 50. The sweep runs in a temporary directory with the shipstab that
``python -m shipstab_cli`` imports there: the installed one, or with ``PYTHONPATH=DIR`` the
checkout in DIR (to measure another version). Linux only (reads /proc).
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

CASE = """\
schema_version: 1
name: bench-memory
hull:
  box: {{length: 40, breadth: 10, depth: 5}}
  panel_size: 2.5
loading:
  displacement: 1025
  lcg: 20
  kg: [3.0, 3.25, 3.5, 3.75, 4.0, 4.25, 4.5, 4.75, 5.0, 5.25]
  radii_of_gyration: {{roll: 3.5, pitch: 10, yaw: 10}}
seaway:
  hs: [1.0, 1.5, 2.0, 2.5, 3.0]
  tp: 4*sqrt(hs)
hydrodynamics: {{radiation: none, roll_damping: {{fraction_of_critical: 0.05}}}}
simulation: {{duration: 3, time_step: 0.1, ramp: 0.5, realisations: {n}}}
"""


def _rss_kb(pid: int) -> int:
    try:
        with open(f"/proc/{pid}/status") as fh:
            for line in fh:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1])
    except OSError:
        pass
    return 0


def _children(root: int) -> list[int]:
    parent: dict[int, int] = {}
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/stat") as fh:
                fields = fh.read().rsplit(")", 1)[1].split()
            parent[int(entry)] = int(fields[1])
        except (OSError, IndexError, ValueError):
            continue
    out, frontier = [], [root]
    while frontier:
        p = frontier.pop()
        kids = [c for c, pp in parent.items() if pp == p]
        out += kids
        frontier += kids
    return out


def measure(n_realisations: int, jobs: int, folder: Path) -> dict[str, float]:
    """Run one sweep: wall time, assembly time (s), peak RSS (MB) of the main process during
    the runs and during the assembly, of one worker, and of the whole tree."""
    case = folder / f"bench-{n_realisations}.yaml"
    case.write_text(CASE.format(n=n_realisations))
    out = folder / f"out-{n_realisations}"
    n_total = 50 * n_realisations
    cmd = [sys.executable, "-m", "shipstab_cli.cli", "sweep", str(case), "-o", str(out),
           "-j", str(jobs), "--force"]
    t0 = time.perf_counter()
    # cwd: not this checkout, whose directory ``-m`` would put before PYTHONPATH
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                            cwd=folder)
    peaks = {"main": 0, "main_assembly": 0, "main_end": 0, "worker": 0, "total": 0}
    written = out / "boundary.parquet"  # --force: absent until the assembly writes it
    last_batch: list[float] = []  # time.time() of the progress line counting the last run
    stderr: list[str] = []
    stop = threading.Event()

    def read_progress() -> None:
        assert proc.stderr is not None
        for line in proc.stderr:
            stderr.append(line)
            if line.startswith(f"{n_total}/{n_total} "):
                last_batch.append(time.time())

    def sample() -> None:
        while not stop.is_set():
            main = _rss_kb(proc.pid)
            workers = [_rss_kb(c) for c in _children(proc.pid)]
            key = ("main" if not last_batch else
                   "main_assembly" if not written.exists() else "main_end")
            peaks[key] = max(peaks[key], main)
            peaks["worker"] = max([peaks["worker"], *workers])
            peaks["total"] = max(peaks["total"], main + sum(workers))
            stop.wait(0.1)

    threads = [threading.Thread(target=f, daemon=True) for f in (read_progress, sample)]
    for t in threads:
        t.start()
    rc = proc.wait()
    stop.set()
    for t in threads:
        t.join()
    wall = time.perf_counter() - t0
    if rc != 0:
        sys.stderr.write("".join(stderr[-20:]))
        raise SystemExit(f"sweep failed with status {rc}")
    import pyarrow.parquet as pq

    n = pq.read_metadata(out / "runs.parquet").num_rows
    if n != n_total or not last_batch:
        raise SystemExit(f"expected {n_total} runs and a last progress line, got {n} runs")
    assembly = (out / "boundary.parquet").stat().st_mtime - last_batch[0]
    shutil.rmtree(out, ignore_errors=True)
    return {"runs": n, "wall_s": wall, "assembly_s": assembly,
            **{k: v / 1024.0 for k, v in peaks.items()}}


def main() -> None:
    """Measure the sweeps of the given sizes, smallest first, and print a line for each."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, nargs="+", default=[500, 5000], metavar="N",
                    help="runs of each sweep, multiples of 50 (default: 500 5000)")
    ap.add_argument("--jobs", type=int, default=2)
    args = ap.parse_args()
    sizes = sorted(set(args.runs))
    if any(n < 50 or n % 50 for n in sizes):
        ap.error("--runs: multiples of 50 (10 KG x 5 Hs x realisations)")
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for n in sizes:
            rows.append(measure(n // 50, args.jobs, Path(tmp)))
            r = rows[-1]
            print(f"  {r['runs']} runs done in {r['wall_s']:.1f} s", file=sys.stderr, flush=True)
    print(f"{'runs':>7s} {'wall s':>8s} {'runs/s':>7s} {'main MB':>8s} {'main MB':>9s} "
          f"{'main MB':>8s} {'worker MB':>10s} {'tree MB':>8s} {'assembly s':>11s}")
    print(f"{'':>7s} {'':>8s} {'':>7s} {'runs':>8s} {'assembly':>9s} {'end':>8s}")
    for r in rows:
        print(f"{r['runs']:7d} {r['wall_s']:8.1f} {r['runs'] / r['wall_s']:7.1f} "
              f"{r['main']:8.1f} {r['main_assembly']:9.1f} {r['main_end']:8.1f} "
              f"{r['worker']:10.1f} {r['total']:8.1f} {r['assembly_s']:11.2f}")
    if len(rows) > 1:
        growth = rows[-1]["total"] - rows[0]["total"]
        print(f"peak RSS of the whole tree grows by {growth:+.1f} MB for "
              f"{rows[-1]['runs'] - rows[0]['runs']} more runs")


if __name__ == "__main__":
    main()
