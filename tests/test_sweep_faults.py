"""Sweeps against their operators' accidents, with real processes and signals: two sweeps in one
directory, SIGTERM and Ctrl-C, SIGKILL of the main process (its workers must follow), a worker
killed mid-sweep (loky: reported, --resume completes; dask: retried, same tables), a full disk
(a real tmpfs when this runs as root, else skipped) and an injected OSError at every write
site. After every fault the resumed sweep must give the tables of an undisturbed one.

Cases: a 40 x 10 x 5 m box barge (T 2.5 m), no radiation, 60 s runs of a few hundredths of a
second each; the sweeps started in their own process are paced (``sweep_kill.paced_env``: each
run lasts at least ``BATCH_S``), so that a signal sent after the first part files finds them
still running.
"""

from __future__ import annotations

import errno
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import psutil
import pyarrow.parquet as pq
import pytest
from click.testing import CliRunner
from sweep_kill import paced_env

from shipstab_cli.cli import main

BARGE = """\
schema_version: 1
name: faults-barge
hull:
  box: {{length: 40, breadth: 10, depth: 5}}
  panel_size: 2.5
loading:
  displacement: 1025
  lcg: 20
  kg: {kg}
  radii_of_gyration: {{roll: 3.5, pitch: 10, yaw: 10}}
seaway:
  hs: [1.0, 2.0]
  tp: 4*sqrt(hs)
hydrodynamics: {{radiation: none, roll_damping: {{fraction_of_critical: 0.05}}}}
simulation: {{duration: {duration}, time_step: 0.1, ramp: 10, realisations: {n}}}
"""
TABLES = ("runs", "cells", "boundary")


def write_case(folder: Path, kg: str = "[3.0, 4.0, 4.5]", n: int = 4,
               duration: float = 60) -> Path:
    p = folder / "barge.yaml"
    p.write_text(BARGE.format(kg=kg, n=n, duration=duration))
    return p


def cli(*args: object):
    return CliRunner().invoke(main, [str(a) for a in args])


def frames(d: Path) -> dict[str, pd.DataFrame]:
    out = {t: pq.read_table(d / f"{t}.parquet", use_threads=False).to_pandas() for t in TABLES}
    out["runs"] = out["runs"].drop(columns=["wall_s"])
    return out


def assert_same_tables(a: Path, b: Path) -> None:
    fa, fb = frames(a), frames(b)
    for t in TABLES:
        pd.testing.assert_frame_equal(fa[t], fb[t], check_exact=True)


# Every batch (one run) of a sweep these tests start lasts at least this long (s): after its
# first part files it still has seconds to go when the signal or the kill comes.
BATCH_S = 0.4


def start(case: Path, out: Path, *extra: str) -> subprocess.Popen:
    cmd = [sys.executable, "-m", "shipstab_cli.cli", "sweep", str(case), "-o", str(out),
           "--batch-size", "1", "--quiet", *extra]
    # a job started in the background of a non-interactive shell (a CI runner may be one)
    # inherits SIGINT ignored, and Python then keeps it ignored: the child gets the default
    return subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=_default_signals, env=paced_env(BATCH_S))


def _default_signals() -> None:
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


def wait_for_parts(proc: subprocess.Popen, out: Path, n: int, timeout: float = 180) -> None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline and proc.poll() is None:
        parts = out / "parts"
        if parts.is_dir() and len(list(parts.glob("part-*.parquet"))) >= n:
            return
        time.sleep(0.02)
    raise AssertionError(f"no {n} part files before the sweep ended: {proc.stderr.read()}")


def descendants(pid: int) -> list[psutil.Process]:
    try:
        return psutil.Process(pid).children(recursive=True)
    except psutil.NoSuchProcess:
        return []


def _not_trackers(procs: list[psutil.Process]) -> list[psutil.Process]:
    """``procs`` without loky's resource tracker (a child of the sweep, not a worker)."""
    return [p for p in procs if "resource_tracker" not in " ".join(p.cmdline())]


def _alive(p: psutil.Process) -> bool:
    """Running and not a zombie (False for a process gone in between)."""
    try:
        return p.is_running() and p.status() != psutil.STATUS_ZOMBIE
    except psutil.NoSuchProcess:
        return False


def wait_gone(procs: list[psutil.Process], timeout: float) -> list[psutil.Process]:
    """The processes still alive (not zombies) after ``timeout`` s."""
    deadline = time.monotonic() + timeout
    alive = procs
    while alive and time.monotonic() < deadline:
        alive = [p for p in alive if _alive(p)]
        time.sleep(0.1)
    return alive


@pytest.fixture(scope="module")
def work(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("faults")


@pytest.fixture(scope="module")
def case(work) -> Path:
    return write_case(work)


def reference_sweep(case: Path, out: Path, jobs: int) -> Path:
    """The undisturbed sweep of ``case`` that an interrupted and resumed one must equal."""
    res = cli("sweep", case, "-o", out, "-j", str(jobs), "--quiet")
    assert res.exit_code == 0, res.output
    return out


@pytest.fixture(scope="module")
def reference(work, case) -> Path:
    return reference_sweep(case, work / "reference", 1)


# -- one sweep per directory --------------------------------------------------------------------


def test_second_sweep_refused_readers_wait_sigterm_resumes(work, case, reference):
    out = work / "busy"
    proc = start(case, out, "-j", "1")
    try:
        wait_for_parts(proc, out, 2)
        before = {p.name for p in (out / "parts").iterdir()}
        second = cli("sweep", case, "-o", out, "--resume", "-j", "1")
        assert second.exit_code == 2
        lines = second.stderr.strip().splitlines()
        assert len(lines) == 1 and "a sweep is already running in this directory" in lines[0]
        assert f"pid {proc.pid} on" in lines[0] and "started" in lines[0]
        assert proc.poll() is None  # refused while the first still runs
        for cmd in (["boundary", out], ["export", out, "--csv"], ["plot", out],
                    ["report", out]):
            r = cli(*cmd)
            assert r.exit_code == 2 and "its sweep is still running" in r.stderr, cmd
        assert not (out / "runs.csv").exists() and not (out / "report.html").exists()
        # the refused sweep added no part file of its own (the first one may have)
        assert {p.name for p in (out / "parts").iterdir()} >= before
        workers = descendants(proc.pid)
        proc.send_signal(signal.SIGTERM)
        _, err = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 143
    assert "terminated (SIGTERM)" in err and "--resume" in err and "Traceback" not in err
    assert not wait_gone(workers, 10.0)
    assert not list((out / "parts").glob(".part-*.tmp"))
    res = cli("sweep", case, "-o", out, "--resume", "-j", "2")
    assert res.exit_code == 0, res.output
    assert_same_tables(reference, out)


def test_ctrl_c_stops_the_workers_and_resume_completes(work, case, reference):
    out = work / "ctrlc"
    proc = start(case, out, "-j", "2")
    try:
        wait_for_parts(proc, out, 3)
        workers = descendants(proc.pid)
        assert workers
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 130
    assert "interrupted" in err and "--resume" in err and "Traceback" not in err
    assert not wait_gone(workers, 10.0), "workers still alive 10 s after Ctrl-C"
    res = cli("sweep", case, "-o", out, "--resume", "-j", "1")
    assert res.exit_code == 0, res.output
    assert_same_tables(reference, out)


# -- SIGKILL of the main process: the workers follow it --------------------------------------


@pytest.mark.parametrize("backend", ["loky", "dask"])
def test_workers_exit_after_sigkill_of_the_main_process(work, case, reference, backend):
    if backend == "dask":
        pytest.importorskip("distributed")
    out = work / f"sigkill-{backend}"
    proc = start(case, out, "-j", "2", "--backend", backend)
    try:
        wait_for_parts(proc, out, 2)
        workers = descendants(proc.pid)
        assert len(workers) >= 2
        proc.kill()
        proc.wait(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
    left = wait_gone(workers, 10.0)
    for p in left:  # do not leave them behind for the other tests
        p.kill()
    assert not left, f"{len(left)} worker process(es) alive 10 s after SIGKILL of the sweep"
    assert not (out / "runs.parquet").exists()
    res = cli("sweep", case, "-o", out, "--resume", "-j", "1")
    assert res.exit_code == 0, res.output
    assert_same_tables(reference, out)


# -- a worker lost mid-sweep ------------------------------------------------------------------


def _kill_one_worker(proc: subprocess.Popen, backend: str) -> None:
    kids = descendants(proc.pid)
    if backend == "dask":  # the worker processes are the nannies' children
        kids = [k for k in kids if k.ppid() != proc.pid] or kids
    victims = _not_trackers(kids)
    assert victims
    victims[0].kill()


def test_loky_worker_killed_is_reported_and_resume_completes(work, case, reference):
    out = work / "lost-loky"
    proc = start(case, out, "-j", "2")
    try:
        wait_for_parts(proc, out, 2)
        n_before = len(list((out / "parts").glob("part-*.parquet")))
        _kill_one_worker(proc, "loky")
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 1, err
    lines = err.strip().splitlines()
    assert "a worker process died" in lines[-1] and "KG" in lines[-1] and "--resume" in lines[-1]
    assert "Traceback" not in err
    assert len(list((out / "parts").glob("part-*.parquet"))) >= n_before  # kept
    res = cli("sweep", case, "-o", out, "--resume", "-j", "2")
    assert res.exit_code == 0, res.output
    assert_same_tables(reference, out)


def test_a_pool_broken_before_its_futures_tell_is_a_lost_worker():
    """A worker dies while a finished batch is being collected: loky then refuses the next
    submission itself (``submit`` raises the pool's ``BrokenProcessPool``, the future of the
    dead worker not yet failed). That too is the one-line lost-worker error, naming the
    batches in flight and the one refused — not loky's own message (seen once in CI)."""
    from concurrent.futures import Future

    from joblib.externals.loky.process_executor import BrokenProcessPool

    from shipstab_cli.sweep.backends import LokyExecutor, WorkerLostError

    class Pool:  # the first two submissions run, the third finds the pool broken
        def __init__(self):
            self.n = 0

        def submit(self, fn, spec, item):
            self.n += 1
            if self.n > 2:
                raise BrokenProcessPool("A worker process managed by the executor was "
                                        "unexpectedly terminated.\nDetailed tracebacks ...")
            f = Future()
            if item == 0:
                f.set_result(fn(spec, item))
            return f  # item 1: still running

    ex = LokyExecutor(1)
    ex.jobs, ex._pool = 1, Pool()
    got = []
    with pytest.raises(WorkerLostError) as info:
        for r in ex.map_unordered(lambda spec, item: item * 10, None, range(5)):
            got.append(r)
    assert got == [0]
    assert info.value.reason.startswith("A worker process managed by the executor")
    assert "\n" not in info.value.reason and info.value.in_flight == [1, 2]


def test_dask_worker_killed_costs_only_its_tasks(work, case, reference):
    pytest.importorskip("distributed")
    out = work / "lost-dask"
    proc = start(case, out, "-j", "2", "--backend", "dask")
    try:
        wait_for_parts(proc, out, 2)
        _kill_one_worker(proc, "dask")
        _, err = proc.communicate(timeout=180)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 0, err
    assert_same_tables(reference, out)


# -- write failures -----------------------------------------------------------------------------


@pytest.fixture
def tiny_disk(tmp_path):
    """A 1 MB tmpfs (root only): a real full disk."""
    mnt = tmp_path / "disk"
    mnt.mkdir()
    if os.geteuid() != 0 or shutil.which("mount") is None:
        pytest.skip("a tmpfs needs root")
    r = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=1m", "tmpfs", str(mnt)],
                       capture_output=True)
    if r.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here: {r.stderr.decode().strip()}")
    try:
        yield mnt
    finally:
        subprocess.run(["umount", "-l", str(mnt)], capture_output=True)


def test_full_disk_is_one_line_and_resume_completes(work, case, reference, tiny_disk):
    out = tiny_disk / "out"
    # fill the disk but for ~60 kB: room for a few part files (~15 kB each), not for all
    with open(tiny_disk / "ballast", "wb") as fh:
        fh.write(b"\0" * (964 * 1024))
    res = cli("sweep", case, "-o", out, "-j", "1", "--batch-size", "1", "--quiet")
    assert res.exit_code == 2, res.output
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and "No space left on device" in lines[0]
    assert "cannot write" in lines[0] and "--resume" in lines[0]
    assert "Traceback" not in res.stderr
    assert not [p for p in out.rglob("*.tmp")], "a half-written file was left"
    for part in (out / "parts").glob("part-*.parquet"):  # what was kept is whole
        pq.read_table(part)
    (tiny_disk / "ballast").unlink()
    res = cli("sweep", case, "-o", out, "-j", "1", "--resume")
    assert res.exit_code == 0, res.output
    assert_same_tables(reference, out)


WRITE_SITES = ["part", "runs", "cells", "boundary", "manifest"]
# a full disk at every write site; the other errors (no permission, a read-only or vanished
# directory) at a part file and at the final manifest (they take the same path)
FAULTS = ([(site, errno.ENOSPC) for site in WRITE_SITES]
          + [(site, err) for site in ("part", "manifest")
             for err in (errno.EACCES, errno.EROFS, errno.ENOENT)])


@pytest.mark.parametrize("site, err", FAULTS)
def test_injected_write_failure_at_every_site(work, case, reference, monkeypatch, site, err,
                                              tmp_path):
    from shipstab_cli.results import parquet_io
    from shipstab_cli.sweep import engine, store

    out = tmp_path / "out"
    real_table, real_manifest = parquet_io.write_table_atomic, store.OutputDir.write_manifest
    calls = {"part": 0, "manifest": 0}

    def table(columns, path, metadata):
        name = Path(path).name
        which = "part" if name.startswith("part-") else name.split(".")[0]
        if which == "part":
            calls["part"] += 1
        if which == site and (site != "part" or calls["part"] == 3):
            raise OSError(err, os.strerror(err), str(path))
        return real_table(columns, path, metadata)

    def manifest(self, m):
        calls["manifest"] += 1
        if site == "manifest" and calls["manifest"] == 2:  # the final one
            raise OSError(err, os.strerror(err), str(self.manifest_path))
        return real_manifest(self, m)

    monkeypatch.setattr(store, "write_table_atomic", table)
    monkeypatch.setattr(engine, "write_table_atomic", table)
    monkeypatch.setattr(store.OutputDir, "write_manifest", manifest)
    res = cli("sweep", case, "-o", out, "-j", "1", "--quiet")
    assert res.exit_code == 2, res.output
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1, lines
    assert "cannot write" in lines[0] and os.strerror(err) in lines[0] and "--resume" in lines[0]
    assert "Traceback" not in res.stderr
    monkeypatch.undo()
    res = cli("sweep", case, "-o", out, "-j", "1", "--resume")
    assert res.exit_code == 0, res.output
    assert_same_tables(reference, out)


def test_vanished_directory_mid_sweep(work, case, tmp_path):
    out = tmp_path / "gone"
    proc = start(case, out, "-j", "1")
    try:
        wait_for_parts(proc, out, 2)
        shutil.rmtree(out)
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 2, err
    line = err.strip().splitlines()[-1]
    assert "cannot write" in line and "No such file or directory" in line
    assert "Traceback" not in err


# -- a worker's own BEM processes ---------------------------------------------------------------


def test_a_worker_that_solved_a_database_keeps_no_bem_processes(tmp_path, monkeypatch):
    """A sweep worker that prepared a loading condition with a Capytaine solve in processes
    of its own (SHIPSTAB_BEM_JOBS 2) shuts them down before it returns: loky retires a worker
    that grew by > 300 MB (the first solve and numba's first compile), and a retiring worker
    with idle BEM processes waited on exit for their 300-s timeout and held the other worker
    up (a first `make demo` idle for 3.5 of its 7.5 minutes)."""
    from shipstab_cli.case import load_case
    from shipstab_cli.sweep.backends import LokyExecutor
    from shipstab_cli.sweep.worker import WorkerSpec, warm

    monkeypatch.setenv("SHIPSTAB_CACHE_DIR", str(tmp_path / "cache"))  # a solve, not a load
    monkeypatch.setenv("SHIPSTAB_BEM_JOBS", "2")
    text = BARGE.format(kg="[3.0]", n=1, duration=60).replace(
        "panel_size: 2.5", "panel_size: 5.0").replace("radiation: none", "radiation: capytaine")
    (tmp_path / "barge.yaml").write_text(text)
    case = load_case(tmp_path / "barge.yaml")
    me = psutil.Process(os.getpid())
    before = {p.pid for p in me.children()}  # other tests' pools in this process
    ex = LokyExecutor(2)
    try:
        (res,) = list(ex.map_unordered(warm, WorkerSpec("bem-processes", case), [3.0]))
        assert res.error == ""
        assert list((tmp_path / "cache").rglob("*.nc")), "no database was solved"
        workers = _not_trackers([p for p in me.children() if p.pid not in before])
        assert len(workers) == 2
        left = [c for w in workers for c in w.children(recursive=True) if _alive(c)]
        assert not left, f"{len(left)} BEM process(es) still alive under the workers"
    finally:
        ex.close()
