"""Capytaine's Green function with its tabulation computed on several cores (issue 17).

Capytaine's ``Delhommeau`` Green function interpolates the wave part of the deep-water Green
function in a table of integrals over a grid of (r, z) points (Delhommeau 1987; Capytaine's
``delhommeau_integrals.construct_tabulation``, 676 × 372 points of 1001 integration points
each by default). Capytaine computes it once per machine and version on one core (18–20 s for
float32 on the 2-core CI machine) and keeps it in its cache directory
(``tabulation_<settings>.npz``): it is a large part of a user's first BEM solve. Every (r, z)
point is an independent integral, so the table is computed here in interleaved slices of r, one
per process, with Capytaine's own routine, and reassembled: the same array bit for bit as
Capytaine's whole-grid call (``tests/test_green_tabulation.py``; also checked against the file
Capytaine wrote itself), saved atomically under the name Capytaine loads it from (11 s on 2
cores). Nothing else of Capytaine is changed.

The table belongs to the installed Capytaine, so ``make setup`` computes it with the rest of
the installation (``python -m shipstab_cli.hydrodynamics.green_tabulation``: the precision the
BEM path uses, float32) into :func:`installed_dir`, inside the environment; a solve loads it
from there when it is there, otherwise from (or into) Capytaine's own cache directory. So the
first BEM solve on a machine set up with ``make`` does not compute it, and a cleared user cache
does not lose it.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
import tempfile
from pathlib import Path
from typing import Any


def tabulation_settings() -> dict[str, Any]:
    """Capytaine's default tabulation settings (``Delhommeau``'s keyword defaults)."""
    from capytaine.green_functions.delhommeau import _default_parameters as d

    return {k: d[k] for k in ("tabulation_nr", "tabulation_rmax", "tabulation_nz",
                              "tabulation_zmin", "tabulation_nb_integration_points",
                              "tabulation_grid_shape")}


def tabulation_path(precision: str, settings: dict[str, Any],
                    cache_dir: str | os.PathLike[str] | None = None) -> Path:
    """The file Capytaine loads the tabulation of ``settings`` from (its
    ``Delhommeau._create_or_load_tabulation`` naming), in ``cache_dir`` (default Capytaine's
    cache directory, ``$XDG_CACHE_HOME/capytaine/<version>``)."""
    if cache_dir is None:
        from capytaine.green_functions.delhommeau import cache_directory

        cache_dir = cache_directory()
    s = settings
    name = (f"tabulation_{precision}_{s['tabulation_grid_shape']}_{int(s['tabulation_nr'])}_"
            f"{float(s['tabulation_rmax'])}_{int(s['tabulation_nz'])}_"
            f"{float(s['tabulation_zmin'])}_{int(s['tabulation_nb_integration_points'])}.npz")
    return Path(cache_dir) / name


def _fortran(precision: str):
    return importlib.import_module(f"capytaine.green_functions.Delhommeau_{precision}")


def tabulation_grid(precision: str, settings: dict[str, Any]):
    """(r_range (n_r,), z_range (n_z,)) of the tabulation, Capytaine's spacing."""
    fc = _fortran(precision)
    grid = {"legacy": fc.constants.legacy_grid,
            "scaled_nemoh3": fc.constants.scaled_nemoh3_grid}[settings["tabulation_grid_shape"]]
    di = fc.delhommeau_integrals
    r = di.default_r_spacing(settings["tabulation_nr"], float(settings["tabulation_rmax"]), grid)
    z = di.default_z_spacing(settings["tabulation_nz"], float(settings["tabulation_zmin"]), grid)
    return r, z


def tabulation_slice(precision: str, r_range, z_range, n_points: int):
    """Capytaine's tabulated integrals at the points r_range × z_range: (n_r, n_z, 5)."""
    return _fortran(precision).delhommeau_integrals.construct_tabulation(r_range, z_range,
                                                                         int(n_points))


def compute_tabulation(precision: str, settings: dict[str, Any], jobs: int):
    """(r_range, z_range, values) of the tabulation, values computed in ``jobs`` processes
    (joblib's loky when ``jobs`` > 1), each taking every ``jobs``-th r (the integrals cost more
    at small r: 6.7 s for the first quarter of the default grid, 3.8 s for the last; interleaved,
    the processes' shares are equal). Every point is computed as Capytaine computes it, so the
    reassembled array equals Capytaine's own."""
    import numpy as np

    r, z = tabulation_grid(precision, settings)
    n_pts = int(settings["tabulation_nb_integration_points"])
    jobs = max(1, min(int(jobs), r.size))
    if jobs == 1:
        return r, z, tabulation_slice(precision, r, z, n_pts)
    import joblib

    # one thread per process, as the BEM solve's (``bem.solve_in_processes``): the same loky
    # workers then go on to the solve, with Capytaine imported
    with joblib.parallel_config(backend="loky", inner_max_num_threads=1):
        parts = joblib.Parallel(n_jobs=jobs)(
            joblib.delayed(tabulation_slice)(precision, r[i::jobs], z, n_pts)
            for i in range(jobs))
    values = np.empty((r.size, *parts[0].shape[1:]), dtype=parts[0].dtype)
    for i, part in enumerate(parts):
        values[i::jobs] = part
    return r, z, values


def ensure_tabulation(precision: str = "float64", jobs: int = 1,
                      cache_dir: str | os.PathLike[str] | None = None,
                      settings: dict[str, Any] | None = None) -> bool:
    """Put the tabulation of ``settings`` (default Capytaine's) in Capytaine's cache unless it
    is there, computed in ``jobs`` processes; returns whether it was computed. Written to a
    temporary file and renamed (another process computing it at the same time only replaces
    one complete file with another equal one)."""
    import numpy as np

    settings = tabulation_settings() if settings is None else settings
    path = tabulation_path(precision, settings, cache_dir)
    if path.exists():
        return False
    r, z, values = compute_tabulation(precision, settings, jobs)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=path.stem + ".", suffix=".tmp.npz", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            np.savez_compressed(fh, r_range=r, z_range=z, values=values)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # as Capytaine's own file (mkstemp makes it 0600)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return True


def installed_dir() -> Path | None:
    """The directory of the installed tabulation: ``SHIPSTAB_TABULATION_DIR`` when set (an
    empty value: none), else ``<sys.prefix>/share/shipstab/capytaine-<version>`` (the
    environment shipstab runs in; per Capytaine version, as Capytaine's own cache)."""
    env = os.environ.get("SHIPSTAB_TABULATION_DIR")
    if env is not None:
        return Path(env) if env.strip() else None
    from capytaine import __version__

    return Path(sys.prefix) / "share" / "shipstab" / f"capytaine-{__version__}"


def green_function(precision: str = "float64", jobs: int = 1):
    """Capytaine's ``Delhommeau`` Green function (default settings, ``precision``), with its
    tabulation from :func:`installed_dir` when the table is there, else from Capytaine's cache
    directory — computed there first in ``jobs`` processes when it is missing (``jobs`` 1:
    by Capytaine itself)."""
    import capytaine as cpt
    from capytaine.green_functions.delhommeau import cache_directory

    settings = tabulation_settings()
    inst = installed_dir()
    if inst is not None and tabulation_path(precision, settings, inst).is_file():
        try:
            return cpt.Delhommeau(floating_point_precision=precision,
                                  tabulation_cache_dir=str(inst), **settings)
        except Exception:  # a damaged installed file: the user cache's table instead
            pass
    cache_dir = cache_directory()  # at call time (Delhommeau's default is fixed at import)
    if jobs > 1:
        ensure_tabulation(precision, jobs, cache_dir, settings)
    return cpt.Delhommeau(floating_point_precision=precision, tabulation_cache_dir=cache_dir,
                          **settings)


def main(argv: list[str] | None = None) -> int:
    """``python -m shipstab_cli.hydrodynamics.green_tabulation``: put the tabulation into
    :func:`installed_dir` (``make setup``); prints what it did."""
    import time

    from .bem import default_bem_jobs

    ap = argparse.ArgumentParser(description="Compute Capytaine's Green-function tabulation "
                                 "for this installation.")
    ap.add_argument("--precision", action="append", choices=("float32", "float64"),
                    help="table precision (repeatable; default float32, the BEM path's)")
    ap.add_argument("--jobs", type=int, default=None, help="processes (default: the cores)")
    ap.add_argument("--dir", type=Path, default=None, help="target (default: installed_dir())")
    args = ap.parse_args(argv)
    target = args.dir if args.dir is not None else installed_dir()
    if target is None:
        print("SHIPSTAB_TABULATION_DIR is empty: no installed tabulation", file=sys.stderr)
        return 2
    jobs = default_bem_jobs() if args.jobs is None else max(1, args.jobs)
    for precision in args.precision or ["float32"]:
        t0 = time.perf_counter()
        try:
            done = ensure_tabulation(precision, jobs, target)
        except OSError as exc:
            print(f"shipstab: cannot write the Green-function tabulation into {target}: {exc}"
                  " (--dir or SHIPSTAB_TABULATION_DIR choose another place)", file=sys.stderr)
            return 2
        path = tabulation_path(precision, tabulation_settings(), target)
        what = (f"computed in {time.perf_counter() - t0:.1f} s ({jobs} processes)" if done
                else "present")
        print(f"shipstab: Capytaine's {precision} Green-function tabulation {what}: {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
