"""The hydrodynamic database: A(ω), B(ω), A∞ and wave forces, on disk in Capytaine's layout.

:class:`HydroDatabase` holds, for the rigid-body DOF order (Surge, Sway, Heave, Roll, Pitch,
Yaw) about ``rotation_centre`` (normally G) in earth axes at the mean position
(:mod:`.bem`):

* ``added_mass[k, i, j]`` = A_ij(ω_k) (kg, kg·m, kg·m²) and ``damping[k, i, j]`` = B_ij(ω_k)
  (kg/s, kg·m/s, kg·m²/s): force on DOF i from motion of DOF j, F_i = −A_ij ẍ_j − B_ij ẋ_j.
* ``added_mass_inf`` = A_ij(∞).
* ``diffraction[b, k, i]`` = X^D_i(β_b, ω_k) and ``froude_krylov[b, k, i]`` = X^FK_i: complex
  force (N/m) or moment (N·m/m) per unit wave amplitude.

Phase convention (the time domain's). A wave component of amplitude a, frequency ω,
wavenumber k, heading β and phase φ has the elevation (see :mod:`shipstab_cli.waves`)

    η(x, y, t) = a cos(k s − ω t + φ) = Re(a e^{iφ} e^{i(k s − ωt)}),   s = x cos β + y sin β,

so at the origin η = Re(a e^{i(φ − ωt)}) and the linear force it exerts is

    F_i(t) = Re(a X_i e^{i(φ − ωt)}) = a |X_i| cos(ωt − φ − arg X_i).

This is Capytaine's own convention (time factor e^{−iωt}, incident wave of unit amplitude at
the origin; ``capytaine.bem.airy_waves``), so X is stored exactly as Capytaine returns it.
Headings are the angle from the ship's +x to the direction the waves travel, in degrees here
and in radians (``wave_direction``) in the Capytaine layout; the two definitions coincide.

Files. :meth:`HydroDatabase.save_netcdf` writes Capytaine's ``assemble_dataset`` layout with
complex values separated (``capytaine.io.xarray.separate_complex_values``: a leading
``complex`` dimension ['re', 'im']), NetCDF-4 through h5netcdf; A∞ is the ``omega = inf`` row of
``added_mass``. :meth:`HydroDatabase.from_dataset` reads that, or a plain Capytaine dataset
(what a user gets from ``BEMSolver.fill_dataset`` / ``assemble_dataset`` and
``cpt.export_dataset`` or ``separate_complex_values(ds).to_netcdf``). A user file without an
``omega = inf`` row gets A∞ estimated from Ogilvie's relation (:mod:`.retardation`).

Cache. :func:`get_database` keeps results under ``platformdirs.user_cache_dir("shipstab")/
hydrodb/<sha256>.nc`` (``$SHIPSTAB_CACHE_DIR/hydrodb/`` when that environment variable is
set: :func:`default_cache_dir`); the key hashes everything that changes the answer (mesh to
1e-9 m, frequencies, headings, ρ, g, depth, rotation centre, lid flag, Capytaine version and
this module's layout version; and, when used, the symmetric solve, the BEM frequencies the
database is interpolated from and Capytaine's float32 precision: :func:`cache_key`).
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import tempfile
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import bem as _bem
from .bem import DOFS

CACHE_LAYOUT_VERSION = 1
"""Bumped whenever the cached file layout or the BEM set-up changes meaning."""

_FREQ_KINDS = ("omega", "freq", "period", "wavenumber", "wavelength")


class HydroDatabaseError(ValueError):
    """A dataset that cannot be read as a hydrodynamic database."""


@dataclass
class HydroDatabase:
    """Frequency-domain hydrodynamic coefficients of one mean wetted hull.

    Attributes
    ----------
    omega : (nω,) wave frequencies, rad/s, increasing, finite, > 0.
    added_mass : (nω, 6, 6) A_ij(ω), SI (kg, kg·m, kg·m²).
    damping : (nω, 6, 6) B_ij(ω), SI (kg/s, kg·m/s, kg·m²/s).
    added_mass_inf : (6, 6) A_ij(∞).
    headings_deg : (nβ,) wave headings, degrees (from +x to the direction of travel).
    diffraction : (nβ, nω, 6) complex scattering force per unit wave amplitude, N/m or N·m/m,
        F(t) = Re(a X e^{i(φ − ωt)}) for η(0, 0, t) = Re(a e^{i(φ − ωt)}).
    froude_krylov : (nβ, nω, 6) complex Froude–Krylov force, same convention, or ``None``.
    rho, g, depth : kg/m³, m/s², m (``inf`` for deep water).
    rotation_centre : (3,) centre of the rotational DOF, earth axes at the mean position, m.
    meta : free-form provenance (JSON-serialisable): source, key, Capytaine version, panels,
        solve time, how A∞ was obtained …
    """

    omega: np.ndarray
    added_mass: np.ndarray
    damping: np.ndarray
    added_mass_inf: np.ndarray
    headings_deg: np.ndarray
    diffraction: np.ndarray
    froude_krylov: np.ndarray | None = None
    rho: float = 1025.0
    g: float = 9.81
    depth: float = math.inf
    rotation_centre: np.ndarray = field(default_factory=lambda: np.zeros(3))
    meta: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.omega = np.ascontiguousarray(self.omega, dtype=np.float64)
        self.added_mass = np.ascontiguousarray(self.added_mass, dtype=np.float64)
        self.damping = np.ascontiguousarray(self.damping, dtype=np.float64)
        self.added_mass_inf = np.ascontiguousarray(self.added_mass_inf, dtype=np.float64)
        self.headings_deg = np.ascontiguousarray(np.atleast_1d(self.headings_deg), np.float64)
        self.diffraction = np.ascontiguousarray(self.diffraction, dtype=np.complex128)
        if self.froude_krylov is not None:
            self.froude_krylov = np.ascontiguousarray(self.froude_krylov, dtype=np.complex128)
        self.rotation_centre = np.ascontiguousarray(self.rotation_centre, dtype=np.float64)
        nw, nb = self.omega.size, self.headings_deg.size
        for name, arr, shape in (
            ("added_mass", self.added_mass, (nw, 6, 6)),
            ("damping", self.damping, (nw, 6, 6)),
            ("added_mass_inf", self.added_mass_inf, (6, 6)),
            ("diffraction", self.diffraction, (nb, nw, 6)),
            ("rotation_centre", self.rotation_centre, (3,)),
        ):
            if arr.shape != shape:
                raise HydroDatabaseError(f"{name} has shape {arr.shape}, expected {shape}")
        if self.froude_krylov is not None and self.froude_krylov.shape != (nb, nw, 6):
            raise HydroDatabaseError(f"froude_krylov has shape {self.froude_krylov.shape}")
        if nw and (np.any(np.diff(self.omega) <= 0) or self.omega[0] <= 0):
            raise HydroDatabaseError("omega must be positive and strictly increasing")

    # -- Capytaine layout ------------------------------------------------------------------
    def to_dataset(self):
        """An ``xarray.Dataset`` in Capytaine's ``assemble_dataset`` layout (complex merged).

        ``added_mass``/``radiation_damping`` (omega, influenced_dof, radiating_dof) with the
        ``omega = inf`` row holding A∞ (and zero damping); ``diffraction_force``,
        ``Froude_Krylov_force``, ``excitation_force`` (omega, wave_direction, influenced_dof),
        NaN at ω = ∞; ``wave_direction`` in radians; scalar coords rho, g, water_depth;
        ``rotation_center`` (space_coordinate). ``meta`` goes to the attribute
        ``shipstab_meta`` (JSON).
        """
        import xarray as xr

        omega = np.concatenate([self.omega, [np.inf]])
        am = np.concatenate([self.added_mass, self.added_mass_inf[None]], axis=0)
        bd = np.concatenate([self.damping, np.zeros((1, 6, 6))], axis=0)
        nan_row = np.full((1, self.headings_deg.size, 6), np.nan + 1j * np.nan)
        dif = np.concatenate([np.transpose(self.diffraction, (1, 0, 2)), nan_row], axis=0)
        dims_r = ("omega", "influenced_dof", "radiating_dof")
        dims_d = ("omega", "wave_direction", "influenced_dof")
        data = {
            "added_mass": (dims_r, am),
            "radiation_damping": (dims_r, bd),
            "diffraction_force": (dims_d, dif),
        }
        if self.froude_krylov is not None:
            fk = np.concatenate([np.transpose(self.froude_krylov, (1, 0, 2)), nan_row], axis=0)
            data["Froude_Krylov_force"] = (dims_d, fk)
            data["excitation_force"] = (dims_d, dif + fk)
        ds = xr.Dataset(
            data,
            coords={
                "omega": omega,
                "influenced_dof": list(DOFS),
                "radiating_dof": list(DOFS),
                "wave_direction": np.radians(self.headings_deg),
                "rho": float(self.rho),
                "g": float(self.g),
                "water_depth": float(self.depth),
                "forward_speed": 0.0,
                "space_coordinate": ["x", "y", "z"],
                "rotation_center": ("space_coordinate", self.rotation_centre),
            },
        )
        with np.errstate(divide="ignore"):
            ds.coords["period"] = ("omega", np.where(omega > 0, 2 * np.pi / omega, np.inf))
        ds.attrs["shipstab_meta"] = json.dumps(_jsonable(self.meta))
        ds.attrs["shipstab_layout_version"] = CACHE_LAYOUT_VERSION
        return ds

    @classmethod
    def from_dataset(cls, ds, a_inf_t_max: float = 60.0) -> HydroDatabase:
        """Read a Capytaine-layout dataset (this class's :meth:`to_dataset`, or a plain
        ``assemble_dataset`` / ``fill_dataset`` result, complex values merged or separated).

        Requirements: a frequency dimension (``omega``, or ``freq``/``period``/... with an
        ``omega`` coordinate), ``added_mass`` and ``radiation_damping`` over all six rigid-body
        DOF. ω = 0 rows are dropped; the ω = ∞ row, if any, gives A∞, otherwise A∞ is estimated
        by Ogilvie's relation (``meta["added_mass_inf_source"] = "ogilvie-estimate"``) with the
        kernel computed to ``a_inf_t_max`` s. Diffraction is optional (absent: nβ = 0).
        Extra dimensions (several ρ, g, depths, speeds) must have length 1.
        """
        from capytaine.io.xarray import merge_complex_values

        if "complex" in ds.dims or "complex" in ds.coords:
            ds = merge_complex_values(ds)
        ds = _normalise_frequency_dim(ds)
        for extra in ("rho", "g", "water_depth", "forward_speed", "body"):
            if extra in ds.dims:
                if ds.sizes[extra] != 1:
                    raise HydroDatabaseError(f"dataset has several values of {extra!r}")
                ds = ds.isel({extra: 0})
        if "forward_speed" in ds.coords and float(ds.coords["forward_speed"]) != 0.0:
            raise HydroDatabaseError("only zero forward speed is supported")
        for var in ("added_mass", "radiation_damping"):
            if var not in ds:
                raise HydroDatabaseError(f"dataset has no {var!r}")
        ds = ds.assign_coords(
            radiating_dof=[str(_decode(v)) for v in ds["radiating_dof"].values],
            influenced_dof=[str(_decode(v)) for v in ds["influenced_dof"].values],
        )
        missing = set(DOFS) - set(ds["radiating_dof"].values) | (
            set(DOFS) - set(ds["influenced_dof"].values))
        if missing:
            raise HydroDatabaseError(f"dataset lacks the rigid-body DOF {sorted(missing)}")
        ds = ds.sel(radiating_dof=list(DOFS), influenced_dof=list(DOFS)).sortby("omega")
        omega_all = np.asarray(ds["omega"].values, dtype=np.float64)
        am = ds["added_mass"].transpose("omega", "influenced_dof", "radiating_dof").values
        bd = ds["radiation_damping"].transpose("omega", "influenced_dof", "radiating_dof").values
        finite = np.isfinite(omega_all) & (omega_all > 0)
        inf_rows = np.flatnonzero(np.isinf(omega_all))
        omega = omega_all[finite]
        added, damp = np.real(am[finite]), np.real(bd[finite])
        meta: dict = {}
        if "shipstab_meta" in ds.attrs:
            try:
                meta = json.loads(ds.attrs["shipstab_meta"])
            except (TypeError, ValueError):
                meta = {}
        else:
            meta["source"] = "capytaine-dataset"
            if "capytaine_version" in ds.attrs:
                meta["capytaine_version"] = str(ds.attrs["capytaine_version"])
        if inf_rows.size:
            a_inf = np.real(am[inf_rows[0]])
            meta.setdefault("added_mass_inf_source", "capytaine omega=inf")
        else:
            from .retardation import estimate_added_mass_inf

            a_inf = estimate_added_mass_inf(omega, added, damp, t_max=a_inf_t_max)
            meta["added_mass_inf_source"] = "ogilvie-estimate"
        if "wave_direction" in ds.dims and "diffraction_force" in ds:
            dirs = np.asarray(ds["wave_direction"].values, dtype=np.float64)
            dif = ds["diffraction_force"].transpose("wave_direction", "omega", "influenced_dof")
            diffraction = np.asarray(dif.values)[:, finite, :]
            fk = None
            if "Froude_Krylov_force" in ds:
                fkd = ds["Froude_Krylov_force"].transpose("wave_direction", "omega",
                                                          "influenced_dof")
                fk = np.asarray(fkd.values)[:, finite, :]
        else:
            dirs = np.zeros(0)
            diffraction = np.zeros((0, omega.size, 6), dtype=np.complex128)
            fk = None
        rc = np.zeros(3)
        if "rotation_center" in ds.coords or "rotation_center" in ds:
            rc = np.asarray(ds["rotation_center"].values, dtype=np.float64).reshape(-1)[:3]
        else:
            meta["rotation_centre_source"] = "missing: assumed (0, 0, 0)"

        def scalar(name: str, default: float) -> float:
            if name in ds.coords or name in ds:
                return float(np.asarray(ds[name].values).reshape(-1)[0])
            meta[f"{name}_source"] = f"missing: assumed {default}"
            return default

        return cls(
            omega=omega, added_mass=added, damping=damp, added_mass_inf=a_inf,
            headings_deg=np.degrees(dirs), diffraction=diffraction, froude_krylov=fk,
            rho=scalar("rho", 1025.0), g=scalar("g", 9.81),
            depth=scalar("water_depth", math.inf), rotation_centre=rc, meta=meta,
        )

    # -- files -----------------------------------------------------------------------------
    def save_netcdf(self, path: str | os.PathLike) -> Path:
        """Write the Capytaine-layout dataset (complex values separated) as NetCDF-4 via
        h5netcdf, atomically (temporary file in the same folder, then ``os.replace``)."""
        from capytaine.io.xarray import separate_complex_values

        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        ds = separate_complex_values(self.to_dataset())
        fd, tmp = tempfile.mkstemp(prefix=path.name + ".", suffix=".tmp", dir=path.parent)
        os.close(fd)
        try:
            ds.to_netcdf(tmp, engine="h5netcdf")
            os.replace(tmp, path)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
        return path

    @classmethod
    def load_netcdf(cls, path: str | os.PathLike) -> HydroDatabase:
        """Read a file written by :meth:`save_netcdf` or by Capytaine (NetCDF-4 or -3)."""
        ds = open_dataset(path)
        db = cls.from_dataset(ds)
        db.meta.setdefault("file", str(path))
        return db

    # -- convenience -----------------------------------------------------------------------
    def heading_index(self, heading_deg: float, tol: float = 1e-6) -> int:
        """Index of a tabulated heading (degrees, compared modulo 360)."""
        d = (self.headings_deg - heading_deg + 180.0) % 360.0 - 180.0
        i = int(np.argmin(np.abs(d)))
        if abs(d[i]) > tol:
            raise KeyError(f"heading {heading_deg}° not in the database {self.headings_deg}")
        return i


def open_dataset(path: str | os.PathLike):
    """Open a NetCDF file fully into memory (h5netcdf for NetCDF-4, scipy for NetCDF-3)."""
    import xarray as xr

    path = Path(path)
    with path.open("rb") as fh:
        magic = fh.read(4)
    engine = "scipy" if magic[:3] == b"CDF" else "h5netcdf"
    with xr.open_dataset(path, engine=engine) as ds:
        return ds.load()


def _decode(v):
    return v.decode() if isinstance(v, bytes) else v


def _normalise_frequency_dim(ds):
    """Make ``omega`` the frequency dimension of a Capytaine dataset."""
    if "omega" in ds.dims:
        return ds
    for kind in _FREQ_KINDS:
        if kind in ds.dims:
            if "omega" not in ds.coords:
                raise HydroDatabaseError(f"dataset is indexed by {kind!r} without omega")
            return ds.swap_dims({kind: "omega"})
    if "omega" in ds.coords:  # a single frequency squeezed to a scalar
        return ds.expand_dims("omega")
    raise HydroDatabaseError("dataset has no frequency dimension")


def _jsonable(obj):
    """A JSON-serialisable copy of ``obj`` (numpy scalars/arrays to Python, inf to str)."""
    if isinstance(obj, dict):
        return {str(k): _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _jsonable(obj.tolist())
    if isinstance(obj, np.generic):
        return _jsonable(obj.item())
    if isinstance(obj, float) and not math.isfinite(obj):
        return str(obj)
    if isinstance(obj, (str, int, float, bool)) or obj is None:
        return obj
    return str(obj)


# -- frequencies ---------------------------------------------------------------------------
def default_frequencies(
    length: float, n: int = 40, g: float = 9.81, panel_size: float | None = None
) -> np.ndarray:
    """Equally spaced frequencies (rad/s, shape (n,)) for a ship of waterline length ``length``.

    Range, Froude-scaled with √(g/L):

    * ω_min = 0.5 √(g/L) (0.157 rad/s, T = 40 s at L = 100 m): below the roll resonances of
      ships (T_φ ≈ 8–30 s) and far below heave/pitch (ω ≈ √(2πg/L), λ ≈ L), where B(ω) is
      small and the retardation function's low-frequency part is resolved.
    * ω_max = √(2πg/(L/8)) = √(16π) √(g/L) (2.22 rad/s at L = 100 m), the deep-water wave of
      length L/8: there every mode's radiation damping has decayed to a few per cent of its peak
      (the body is 8 wavelengths long and waves decay as e^{kz} over the draft), which the
      cosine transform of :mod:`.retardation` needs, its tail beyond ω_max being modelled.
    * With ``panel_size`` (m), ω_max is limited so that the wavelength stays ≥ 6 panel sizes
      (Capytaine's check: panel radius, ≈ 0.75 panel size for these meshes, ≤ λ/8).

    Equal spacing suits the cosine transform; Δω = (ω_max − ω_min)/(n − 1).
    """
    if not (length > 0 and n >= 2):
        raise ValueError("length must be > 0 and n >= 2")
    s = math.sqrt(g / length)
    w_min = 0.5 * s
    w_max = math.sqrt(16.0 * math.pi) * s
    if panel_size is not None and panel_size > 0:
        w_max = min(w_max, math.sqrt(2.0 * math.pi * g / (6.0 * panel_size)))
    if w_max <= 2.0 * w_min:
        w_max = 2.0 * w_min
    return np.linspace(w_min, w_max, n)


INTERPOLATION = "cubic-spline-not-a-knot"
"""How a database is interpolated from its BEM frequencies (:func:`interpolated`); part of the
cache key."""

BEM_FREQUENCY_STEP = 2
"""The BEM solves every BEM_FREQUENCY_STEP-th database frequency (and the last one:
:func:`bem_frequencies`); the others are interpolated (:func:`interpolated`).

Interpolation error measured against the solve at all 40 default frequencies, over ω ≥ 0.40
rad/s (relative to the value; A24, B24 to their peak): Ro-Ro (``cases/roro_ntua.yaml``) ≤ 0.3 %
in A22, A33, A44, A24, B22, B33, B44, B24, |X2|, |X3|, |X4| (step 3: 1.8 %, step 4: 39 %);
box barge (``cases/box_barge.yaml``) up to 7.2 % in B44 (where B44 is 3 % of its peak),
3.3 % in A22 and |X4|, ≤ 1 % elsewhere. So not a bound for every hull: a case that needs the
coefficients to better than that solves all frequencies with ``bem_step=1``."""


def bem_frequencies(omegas: np.ndarray, step: int = BEM_FREQUENCY_STEP) -> np.ndarray:
    """The frequencies to solve for a database at ``omegas`` (rad/s, increasing): every
    ``step``-th one from the first, and the last; all of them when ``step`` ≤ 1 or fewer than
    8 would remain (too few for a spline over the retardation function's range)."""
    omegas = np.asarray(omegas, dtype=np.float64)
    if step <= 1:
        return omegas
    idx = list(range(0, omegas.size, step))
    if idx[-1] != omegas.size - 1:
        idx.append(omegas.size - 1)
    return omegas if len(idx) < 8 else omegas[idx]


def interpolated(db: HydroDatabase, omegas: np.ndarray) -> HydroDatabase:
    """The database at ``omegas`` (rad/s, inside db's range) by cubic splines in ω
    (``scipy.interpolate.CubicSpline``, not-a-knot ends: exact for cubics) of every A_ij(ω),
    B_ij(ω) and of the real and imaginary parts of the wave forces; A∞ is unchanged.

    Over the spectra's range the coefficients of ships are smooth in ω (no resonance: the lid
    removes the irregular frequencies); tests/test_bem_speed_accuracy.py bounds the error on
    the Ro-Ro."""
    import copy

    from scipy.interpolate import CubicSpline

    omegas = np.asarray(omegas, dtype=np.float64)
    if omegas[0] < db.omega[0] * (1 - 1e-12) or omegas[-1] > db.omega[-1] * (1 + 1e-12):
        raise ValueError("interpolation only inside the solved frequency range")

    def spline(y: np.ndarray, axis: int) -> np.ndarray:
        return CubicSpline(db.omega, y, axis=axis, bc_type="not-a-knot")(omegas)

    out = copy.copy(db)
    out.omega = omegas.copy()
    out.added_mass = spline(db.added_mass, 0)
    out.damping = spline(db.damping, 0)
    out.diffraction = spline(db.diffraction.real, 1) + 1j * spline(db.diffraction.imag, 1)
    if db.froude_krylov is not None:
        out.froude_krylov = (spline(db.froude_krylov.real, 1)
                             + 1j * spline(db.froude_krylov.imag, 1))
    out.meta = {**db.meta, "bem_omega": [float(w) for w in db.omega]}
    out.__post_init__()
    return out


# -- cache ---------------------------------------------------------------------------------
def default_cache_dir() -> Path:
    """The folder of the database cache: ``$SHIPSTAB_CACHE_DIR/hydrodb`` when the environment
    variable ``SHIPSTAB_CACHE_DIR`` is set and not empty (a CI job points it at a folder it
    keeps between jobs), else ``platformdirs.user_cache_dir("shipstab")/hydrodb``."""
    from ..diskcache import cache_root

    return cache_root("hydrodb")


def cache_key(
    vertices: np.ndarray,
    faces: np.ndarray,
    omegas: np.ndarray,
    headings_deg: np.ndarray,
    rho: float,
    g: float,
    depth: float,
    rotation_centre: np.ndarray,
    lid: bool,
    *,
    symmetric: bool = False,
    bem_omegas: np.ndarray | None = None,
    precision: str = "float64",
) -> str:
    """SHA-256 (hex) of everything that determines a BEM result.

    Vertex coordinates and the rotation centre are rounded to 1e-9 m (integers of nm), so that
    round-off in placing the mesh does not defeat the cache. ``symmetric`` (the mirrored half
    hull of :func:`.bem.run_capytaine`) and ``bem_omegas`` (the frequencies solved, when the
    database's ``omegas`` are interpolated from them: :data:`INTERPOLATION`) change the answer
    and so the key, as does Capytaine's ``precision`` other than float64; the defaults (a full
    float64 solve at ``omegas``) keep the keys of earlier versions.
    """
    from importlib.metadata import version  # not `import capytaine`: 0.8 s of imports

    from .bem import LID_SCHEME

    h = hashlib.sha256()
    h.update(f"shipstab-hydrodb-v{CACHE_LAYOUT_VERSION};capytaine-{version('capytaine')};"
             f"lid={LID_SCHEME if lid else False};".encode())
    nm = np.round(np.asarray(vertices, dtype=np.float64) * 1e9).astype(np.int64)
    h.update(np.ascontiguousarray(nm).tobytes())
    h.update(np.ascontiguousarray(np.asarray(faces, dtype=np.int64)).tobytes())
    h.update(np.ascontiguousarray(np.asarray(omegas, dtype=np.float64)).tobytes())
    h.update(np.ascontiguousarray(np.atleast_1d(np.asarray(headings_deg, np.float64))).tobytes())
    h.update(np.array([rho, g, depth], dtype=np.float64).tobytes())
    rc = np.round(np.asarray(rotation_centre, dtype=np.float64) * 1e9).astype(np.int64)
    h.update(rc.tobytes())
    if symmetric:
        h.update(b";symmetric=xOz")
    if precision != "float64":
        h.update(f";precision={precision}".encode())
    if bem_omegas is not None:
        h.update(f";bem_omegas;{INTERPOLATION};".encode())
        h.update(np.ascontiguousarray(np.asarray(bem_omegas, dtype=np.float64)).tobytes())
    return h.hexdigest()


# The netCDF cache file's fast twin: the same arrays, as a netCDF load gives them, in an .npz
# written at the first load (reading netCDF needs xarray, 0.7 s of imports and decoding at each
# start; an .npz reads in milliseconds). Used only beside its netCDF file and only while it is
# not older than it; anything unreadable falls back to the netCDF.
_NPZ_FIELDS = ("omega", "added_mass", "damping", "added_mass_inf", "headings_deg",
               "diffraction", "rotation_centre")


def _save_npz(db: HydroDatabase, path: Path) -> None:
    import json

    from ..diskcache import save_npz

    arrays = {k: np.asarray(getattr(db, k)) for k in _NPZ_FIELDS}
    if db.froude_krylov is not None:
        arrays["froude_krylov"] = np.asarray(db.froude_krylov)
    arrays["scalars"] = np.array([db.rho, db.g, db.depth], dtype=np.float64)
    arrays["meta"] = np.array(json.dumps(db.meta, default=str))
    save_npz(path, **arrays)


def _load_npz(path: Path, netcdf: Path) -> HydroDatabase | None:
    import json

    try:
        if path.stat().st_mtime < netcdf.stat().st_mtime:
            return None
        with np.load(path) as data:
            arrays = {k: data[k] for k in _NPZ_FIELDS}
            fk = data.get("froude_krylov")
            rho, g, depth = (float(v) for v in data["scalars"])
            meta = json.loads(str(data["meta"]))
    except (OSError, ValueError, KeyError):
        return None
    return HydroDatabase(froude_krylov=fk, rho=rho, g=g, depth=depth, meta=meta, **arrays)


def _stdout_is_tty() -> bool:
    import sys

    return bool(getattr(sys.stdout, "isatty", lambda: False)())


def get_database(
    vertices: np.ndarray,
    faces: np.ndarray,
    omegas: np.ndarray,
    headings_deg: Sequence[float] | np.ndarray,
    rho: float,
    g: float,
    depth: float,
    rotation_centre: np.ndarray,
    use_cache: bool = True,
    cache_dir: str | os.PathLike | None = None,
    progress: bool = True,
    lid: bool = True,
    *,
    bem_omegas: np.ndarray | None = None,
    symmetric: bool = False,
    n_jobs: int | None = None,
    precision: str = "float64",
) -> HydroDatabase:
    """The database of a wetted mesh: from the disk cache, or from a Capytaine run.

    Parameters
    ----------
    vertices, faces : wetted mesh, (n, 3) m and (m, 3) int, earth axes at the mean position.
    omegas : (nω,) rad/s. headings_deg : (nβ,) degrees (from +x to the direction of travel).
    rho, g, depth : kg/m³, m/s², m (inf = deep). rotation_centre : (3,) m, normally G.
    use_cache : read and write ``<cache_dir>/<key>.nc`` (:func:`cache_key`); ``False``
        always recomputes and writes nothing (the CLI's ``--no-cache``).
    cache_dir : default :func:`default_cache_dir`.
    progress : Capytaine's progress bar. lid : irregular-frequency lid (:func:`.bem.lid_mesh`).
    bem_omegas : the frequencies Capytaine solves (rad/s, increasing, spanning ``omegas``);
        the database at ``omegas`` is interpolated from them (:func:`interpolated`).
        ``None``: solve at ``omegas`` themselves.
    symmetric : solve the hull as mirror-symmetric about y = 0 (:func:`.bem.run_capytaine`).
    n_jobs : Capytaine's processes (:func:`.bem.default_bem_jobs` when ``None``); round-off
        only, not part of the key. precision : of Capytaine's matrices (:func:`.bem.run_capytaine`).

    ``meta`` records ``cache`` = "hit" | "miss" | "off", ``cache_file``, ``key`` and, for a
    hit, ``load_seconds``.
    """
    omegas = np.asarray(omegas, dtype=np.float64)
    headings_deg = np.atleast_1d(np.asarray(headings_deg, dtype=np.float64))
    if bem_omegas is not None:
        bem_omegas = np.asarray(bem_omegas, dtype=np.float64)
        if np.array_equal(bem_omegas, omegas):
            bem_omegas = None
        elif (bem_omegas.size < 4 or np.any(np.diff(bem_omegas) <= 0)
              or bem_omegas[0] > omegas[0] * (1 + 1e-12)
              or bem_omegas[-1] < omegas[-1] * (1 - 1e-12)):
            raise ValueError("bem_omegas must be >= 4 increasing frequencies spanning omegas")
    key = cache_key(vertices, faces, omegas, headings_deg, rho, g, depth, rotation_centre, lid,
                    symmetric=symmetric, bem_omegas=bem_omegas, precision=precision)
    folder = Path(cache_dir) if cache_dir is not None else default_cache_dir()
    path = folder / f"{key}.nc"
    if use_cache and path.is_file():
        t0 = time.perf_counter()
        fast = path.with_suffix(".npz")
        db = _load_npz(fast, path)
        if db is None:
            try:
                db = HydroDatabase.load_netcdf(path)
            except Exception:  # a damaged cache file is recomputed, never trusted
                path.unlink(missing_ok=True)
                fast.unlink(missing_ok=True)
            else:
                _save_npz(db, fast)
        if db is not None:
            db.meta.update(cache="hit", cache_file=str(path),
                           load_seconds=time.perf_counter() - t0)
            return db
    if progress:
        import sys

        n_solved = omegas.size if bem_omegas is None else bem_omegas.size
        print(f"shipstab: Capytaine: {len(faces)} panels{' (symmetric)' if symmetric else ''}, "
              f"{n_solved} frequencies + infinity, {headings_deg.size} heading(s); cached "
              f"afterwards in {folder}", file=sys.stderr, flush=True)
    t_solve = time.perf_counter()
    # Capytaine's rich progress bar writes to stdout: only on a terminal, so that piped
    # output (``--json``) stays clean.
    solved = omegas if bem_omegas is None else bem_omegas
    ds = _bem.run_capytaine(vertices, faces, solved, np.radians(headings_deg), rho, g, depth,
                            rotation_centre, lid=lid, progress=progress and _stdout_is_tty(),
                            symmetric=symmetric, n_jobs=n_jobs, precision=precision)
    if progress:
        print(f"shipstab: Capytaine done in {time.perf_counter() - t_solve:.1f} s",
              file=sys.stderr, flush=True)
    db = HydroDatabase.from_dataset(ds)
    if bem_omegas is not None:
        db = interpolated(db, omegas)
    db.meta = {
        "source": "capytaine",
        "capytaine_version": str(ds.attrs.get("capytaine_version", "")),
        "key": key,
        "lid": bool(lid),
        "n_panels": int(ds.attrs.get("shipstab_n_panels", len(faces))),
        "n_lid_panels": int(ds.attrs.get("shipstab_n_lid_panels", 0)),
        "solve_seconds": float(ds.attrs.get("shipstab_solve_seconds", float("nan"))),
        "added_mass_inf_source": "capytaine omega=inf",
        "symmetric": bool(symmetric),
        "precision": str(precision),
        "n_bem_omega": int(solved.size),
        "interpolation": INTERPOLATION if bem_omegas is not None else "none",
        "n_jobs": int(ds.attrs.get("shipstab_n_jobs", 1)),
    }
    if use_cache:
        db.save_netcdf(path)
        db.meta.update(cache="miss", cache_file=str(path))
    else:
        db.meta["cache"] = "off"
    return db


#: Tolerance of :func:`non_passive_frequencies`: smallest eigenvalue of the normalised B(ω)
#: below −PASSIVITY_TOL marks a spurious row (well-resolved rows reach about −1e-4 by
#: round-off of the symmetrisation; an irregular-frequency spike reaches −0.1 … −2).
PASSIVITY_TOL = 0.01


def non_passive_frequencies(db: HydroDatabase, tol: float = PASSIVITY_TOL) -> np.ndarray:
    """Mask (nω,) of the frequencies whose damping matrix is not positive semi-definite.

    A body radiating waves loses energy at every frequency, so the symmetric part of B(ω) is
    positive semi-definite (Newman 1977, §6.17). The test is on D B D with
    D = diag(1/√max_ω|B_ii|), so that surge (kg/s) and roll (kg·m²/s) weigh alike; a row whose
    smallest eigenvalue is below −``tol`` is an artefact of the BEM — in practice an irregular
    frequency the lid did not remove — and would poison the retardation kernels of every mode
    (a single such row at 1.8 rad/s gave the Ro-Ro surge–pitch memory negative damping at the
    heading-spring period and a slow drift instability).
    """
    b = 0.5 * (db.damping + np.transpose(db.damping, (0, 2, 1)))
    diag = np.max(np.abs(np.diagonal(b, axis1=1, axis2=2)), axis=0)
    scale = np.where(diag > 0.0, 1.0 / np.sqrt(np.where(diag > 0.0, diag, 1.0)), 0.0)
    bn = b * np.outer(scale, scale)[None, :, :]
    return np.linalg.eigvalsh(bn)[:, 0] < -tol


def without_frequencies(db: HydroDatabase, drop: np.ndarray) -> HydroDatabase:
    """The database with the rows ``drop`` (mask (nω,)) removed; their ω named in ``meta``."""
    import copy

    drop = np.asarray(drop, dtype=bool)
    if not drop.any():
        return db
    keep = ~drop
    out = copy.copy(db)
    out.omega = db.omega[keep]
    out.added_mass = db.added_mass[keep]
    out.damping = db.damping[keep]
    out.diffraction = db.diffraction[:, keep]
    if db.froude_krylov is not None:
        out.froude_krylov = db.froude_krylov[:, keep]
    out.meta = {**db.meta, "dropped_omega": [float(w) for w in db.omega[drop]]}
    out.__post_init__()
    return out


def moved_to(db: HydroDatabase, centre: np.ndarray) -> HydroDatabase:
    """The same database about another rotation centre (earth axes, m).

    Rigid-body kinematics: with d = P − Q (old centre P, new Q), velocities at P are
    ν_P = T ν_Q, T = [[I, −[d]×], [0, I]], and generalised forces about Q are f_Q = Tᵀ f_P;
    hence A_Q = Tᵀ A_P T, B_Q = Tᵀ B_P T and X_Q = Tᵀ X_P (e.g. Fossen 2011, §7.5). Exact for
    every coefficient of the BEM solution, so one Capytaine run serves all KG of a pose.
    """
    import copy

    d = np.asarray(db.rotation_centre, float) - np.asarray(centre, float)
    skew = np.array([[0.0, -d[2], d[1]], [d[2], 0.0, -d[0]], [-d[1], d[0], 0.0]])
    t = np.eye(6)
    t[:3, 3:] = -skew
    out = copy.copy(db)
    out.added_mass = np.einsum("ji,wjk,kl->wil", t, db.added_mass, t)
    out.damping = np.einsum("ji,wjk,kl->wil", t, db.damping, t)
    out.added_mass_inf = t.T @ db.added_mass_inf @ t
    out.diffraction = np.einsum("ji,bwj->bwi", t, db.diffraction)
    if db.froude_krylov is not None:
        out.froude_krylov = np.einsum("ji,bwj->bwi", t, db.froude_krylov)
    out.rotation_centre = np.asarray(centre, float).copy()
    out.meta = {**db.meta, "moved_from": [float(v) for v in db.rotation_centre]}
    return out


def database_for_ship(
    ship,
    kg: float,
    damaged: bool,
    panel_size: float | None,
    n_omega: int = 40,
    headings_deg: Sequence[float] = (90.0,),
    *,
    hull_mesh=None,
    omegas: np.ndarray | None = None,
    depth: float = math.inf,
    use_cache: bool = True,
    cache_dir: str | os.PathLike | None = None,
    progress: bool = True,
    lid: bool = True,
    bem_step: int = BEM_FREQUENCY_STEP,
    symmetric: bool | None = None,
    precision: str = "float32",
) -> HydroDatabase:
    """Database of a ship at KG ``kg`` (m) in its mean (intact or damaged) equilibrium.

    The pose is ``Hull.equilibrium`` of :meth:`Ship.intact` or :meth:`Ship.damaged` (lost
    buoyancy; the damaged search starts from the intact pose). The BEM body is the outer hull
    below the mean waterline in that pose (the open compartments' floodwater is not part of the
    radiation problem — its effect enters the time domain as mass and free surface, design
    §6.6). ``hull_mesh`` (body axes) replaces ``ship.hull`` for the BEM, e.g. a generated hull
    rebuilt coarser with ``build_hull_mesh(case, errors, panel_size)``; ``panel_size`` (m) is
    that mesh's panel size, used to cap the default frequencies (:func:`default_frequencies`).
    ``omegas`` overrides the frequencies. The rotation centre is G = (0, 0, z_G).

    Speed (issue 17): Capytaine solves every ``bem_step``-th frequency and the last
    (:func:`bem_frequencies`; 1: all), the rest is interpolated (:func:`interpolated`), and
    an upright pose (heel rounded to 0) of a hull whose mesh is mirror-symmetric
    (:func:`.bem.mirror_symmetric`) with G on the centre plane is solved as a symmetric body
    (``symmetric=None``: decided so; ``False`` forces the full mesh), in single precision
    (``precision``: :func:`.bem.run_capytaine`). All three are in the cache key; the earlier
    path is ``bem_step=1, symmetric=False, precision="float64"``.
    """
    from .bem import wetted_mesh

    g_body = ship.g(kg)
    hull = ship.damaged() if damaged else ship.intact()
    start = ship.intact().equilibrium(ship.volume, g_body) if damaged else None
    pose = hull.equilibrium(ship.volume, g_body, start=start)
    mesh = hull_mesh if hull_mesh is not None else ship.hull
    # The BEM body is posed about the baseline point P below G, with heel and trim rounded to
    # 0.05° and P's earth height to 1 cm: KGs whose equilibria agree to that share one wetted
    # mesh, hence one cache entry and one Capytaine run (the coefficients are then moved to G
    # by the rigid-body transform, exactly). The rounding changes the wetted surface by far less
    # than the BEM's own discretisation.
    from ..hydrostatics.kernel import rotation as rotation_about

    p_body = np.array([g_body[0], g_body[1], 0.0])
    rot = rotation_about(pose.phi, pose.theta)
    p_earth_z = float((rot @ (p_body - g_body))[2] + pose.z_g)
    q = math.radians(0.05)
    phi_q, theta_q = round(pose.phi / q) * q, round(pose.theta / q) * q
    zp_q = round(p_earth_z / 0.01) * 0.01
    wm = wetted_mesh(mesh, p_body, zp_q, phi_q, theta_q)
    if omegas is None:
        omegas = default_frequencies(ship.length, n_omega, ship.gravity, panel_size)
    if symmetric is None:
        from .bem import mirror_symmetric

        symmetric = phi_q == 0.0 and abs(float(g_body[1])) <= 1e-9 and mirror_symmetric(mesh)
    # Vertices rounded to 1 µm so that round-off cannot change the cache key.
    verts = np.round(wm.vertices, 6)
    db = get_database(verts, wm.faces, omegas, headings_deg, ship.rho, ship.gravity,
                      depth, np.zeros(3), use_cache=use_cache, cache_dir=cache_dir,
                      progress=progress, lid=lid, bem_omegas=bem_frequencies(omegas, bem_step),
                      symmetric=bool(symmetric), precision=precision)
    g_earth = rotation_about(phi_q, theta_q) @ (g_body - p_body) + np.array([0.0, 0.0, zp_q])
    db = moved_to(db, g_earth)
    # Wave forces are per unit wave at the frame origin (below P); the time domain phases
    # them at G: X_G = X_P e^{−i k Δs}, Δs = G's horizontal offset along each heading.
    from ..waves.realisation import wavenumber

    k = wavenumber(db.omega, depth, ship.gravity)
    for b, beta in enumerate(np.radians(db.headings_deg)):
        ds = g_earth[0] * math.cos(beta) + g_earth[1] * math.sin(beta)
        shift = np.exp(-1j * k * ds)[:, None]
        db.diffraction[b] = db.diffraction[b] * shift
        if db.froude_krylov is not None:
            db.froude_krylov[b] = db.froude_krylov[b] * shift
    # the frame origin is now taken to lie below G, as in the time domain
    db.rotation_centre = np.array([0.0, 0.0, g_earth[2]])
    db.meta.update(kg_m=float(kg), damaged=bool(damaged), heel_deg=math.degrees(pose.phi),
                   trim_deg=math.degrees(pose.theta), z_g_m=float(pose.z_g),
                   panel_size_m=panel_size)
    return db
