"""Radiation memory in the time loop: the state-space model of the fluid memory (design §6.4).

Cummins' convolution of the retardation functions with the body velocities,
F_mem(t) = −∫₀ᵗ K(t − τ) ν(τ) dτ (Cummins 1962), is replaced by n_r states x_r (the slice
y[12:12 + n_r] of the kernel's state) with

    ẋ_r = A x_r + B ν,        F_mem = −C x_r

(Pérez & Fossen 2008; the fits of :mod:`shipstab_cli.hydrodynamics.retardation`): A (n_r, n_r),
B (n_r, 6), C (6, n_r), body axes, ν = y[6:12], F in N and N·m.

The fits come in real modal form (1×1 blocks and 2×2 blocks [[σ, ω], [−ω, σ]] on A's
diagonal; each state driven by a velocity or two and read by one force), so A, B and C are
almost all zeros (the Ro-Ro's 128 states: 246 of A's 16 384 entries). They are kept row by row
(compressed sparse rows, :func:`memory_model`) and the time loop visits the stored entries
only: per stage O(nnz) instead of the dense O(n_r²) products (~60 µs per step of the Ro-Ro at
128 states). Each row's stored entries are summed in the dense loop's order, and the entries
left out are exact zeros, whose products only ever added ±0 to a sum: the same values bit for
bit, for any A (a dense one too).
"""

from __future__ import annotations

import numba as nb
import numpy as np

from .. import _jitcache  # noqa: F401  (numba's cache: stamped by every kernel source)


def _csr(m: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Compressed sparse rows of the dense (r, c) matrix m: (row pointers (r + 1,) int64,
    column indices (nnz,) int64 ascending within each row, values (nnz,) float64)."""
    m = np.asarray(m, dtype=np.float64)
    rows, cols = np.nonzero(m)  # row-major: columns ascending within a row
    ptr = np.zeros(m.shape[0] + 1, dtype=np.int64)
    np.add.at(ptr, rows + 1, 1)
    return (np.cumsum(ptr).astype(np.int64), np.ascontiguousarray(cols, dtype=np.int64),
            np.ascontiguousarray(m[rows, cols], dtype=np.float64))


def memory_model(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> tuple:
    """The kernel's memory tuple of the state-space model (A (n_r, n_r), B (n_r, 6),
    C (6, n_r)): (A's rows, B's rows, C's rows), each a :func:`_csr` triple. n_r = 0: no
    memory."""
    a = np.asarray(a, dtype=np.float64)
    n = a.shape[0] if a.ndim == 2 else 0
    a = a.reshape(n, n)
    b = np.asarray(b, dtype=np.float64).reshape(n, 6)
    c = np.asarray(c, dtype=np.float64).reshape(6, n)
    return _csr(a) + _csr(b) + _csr(c)


def n_memory(mem: tuple) -> int:
    """Number of memory states n_r of a :func:`memory_model` tuple."""
    return int(mem[0].shape[0] - 1)


@nb.njit(cache=True, inline="always", error_model="numpy")
def memory_forces(mem, y, fb) -> None:
    """fb (6,) −= C x_r, x_r = y[12:12 + n_r] (body axes, N and N·m)."""
    c_ptr, c_col, c_val = mem[6], mem[7], mem[8]
    for i in range(6):
        acc = 0.0
        for e in range(c_ptr[i], c_ptr[i + 1]):
            acc += c_val[e] * y[12 + c_col[e]]
        fb[i] -= acc


@nb.njit(cache=True, inline="always", error_model="numpy")
def memory_rates(mem, y, dy) -> None:
    """dy[12:12 + n_r] ← ẋ_r = A x_r + B ν (ν = y[6:12])."""
    a_ptr, a_col, a_val, b_ptr, b_col, b_val = mem[0], mem[1], mem[2], mem[3], mem[4], mem[5]
    for i in range(a_ptr.shape[0] - 1):
        acc = 0.0
        for e in range(a_ptr[i], a_ptr[i + 1]):
            acc += a_val[e] * y[12 + a_col[e]]
        for e in range(b_ptr[i], b_ptr[i + 1]):
            acc += b_val[e] * y[6 + b_col[e]]
        dy[12 + i] = acc
