"""Sparse linear solves of the continuum step, arranged so the factorisations are cheap.

A step of :mod:`.solver` solves three systems on the active cells of a fixed grid:

* the solid stress system (``2 n`` unknowns, nonsymmetric: the cross-derivative terms of the full
  viscous tensor), whose pattern changes where the free surface moves -- by default segregated
  (``SolverOptions.segregated_stress``): u' and v' on one SPD face-Laplacian matrix, two right-hand
  sides on one factorisation (:meth:`SymmetricPatternSolver.solve` with ``b`` of shape ``(n, 2)``),
  the cross terms lagged; the coupled system (Johnson-Jackson wall, ``stress_solve = "coupled"``)
  goes to :class:`NonsymmetricSolver`;
* the pressure-increment Poisson equation and the implicit solid-pressure diffusion (``n``
  unknowns each, symmetric positive definite, one pattern for the whole run: every open face).

Both direct, never iterative: the matrices couple a quasi-static bed (viscosities of 1e5 Pa s and
more) to air, a contrast that leaves Krylov methods with simple preconditioners hundreds of
iterations, while the fill-in of a 2D grid in a nested-dissection order is small.

* :class:`SymmetricPatternSolver` (SPD systems): the pattern is fixed when the grid is, so the
  symbolic analysis is done once and each step only refactorises the numbers. The values are
  scattered into a fixed upper-triangular CSC structure (:meth:`SymmetricPatternSolver.values`),
  and the LDL^T
  factorisation is QDLDL's (Stellato, Banjac, Goulart, Bemporad & Boyd 2020, OSQP; AMD ordering),
  refactorised with ``update``. If QDLDL is missing or a pivot vanishes, SuperLU (scipy) solves.
* :class:`TiledSubsetSolver` (SPD systems that couple only the bed's cells): the same, on the
  tiles of the grid that hold a coupled cell, the rest of the unknowns solved as decoupled.
* :func:`nested_dissection_order` + :class:`NonsymmetricSolver`: SuperLU on the matrix permuted
  once into a geometric nested-dissection order of the cells (recursive bisection of the grid
  along its longer side, the separator numbered last), each cell's ``u'`` and ``v'`` unknowns
  together; SuperLU then factorises in that order (``permc_spec = "NATURAL"``) with threshold
  partial pivoting. About 3x less time than SuperLU's COLAMD on the 77 x 77 drum grid.

Every factorisation depends only on the matrix of the step, so a run resumed from a checkpoint
follows the uninterrupted run bit for bit.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numba import njit

try:  # optional at import time; a dependency of the package (pyproject)
    import qdldl as _qdldl
except ImportError:  # pragma: no cover - exercised only without the wheel
    _qdldl = None


def nested_dissection_order(cell_i: np.ndarray, cell_j: np.ndarray, leaf: int = 8) -> np.ndarray:
    """A nested-dissection permutation of cells given by their integer grid coordinates: the
    cells are split by the grid line through the median of the longer extent, each half ordered
    recursively, the separator line last. Returns ``perm`` with ``perm[k]`` the cell numbered k."""
    cell_i = np.asarray(cell_i, dtype=np.int64)
    cell_j = np.asarray(cell_j, dtype=np.int64)
    order: list[np.ndarray] = []
    stack = [(np.arange(cell_i.size), False)]
    # iterative post-order: (cells, expanded); a node is emitted after its two halves
    while stack:
        ids, expanded = stack.pop()
        if expanded or ids.size <= leaf:
            order.append(ids)
            continue
        ci, cj = cell_i[ids], cell_j[ids]
        key = ci if np.ptp(ci) >= np.ptp(cj) else cj
        mid = int(np.median(key))
        sep, left, right = ids[key == mid], ids[key < mid], ids[key > mid]
        # popped in reverse: left, then right, then the separator
        stack.append((sep, True))
        stack.append((right, False))
        stack.append((left, False))
    return np.concatenate(order) if order else np.zeros(0, dtype=np.int64)


class SymmetricPatternSolver:
    """Repeated solves of SPD systems ``A x = b`` that share one sparsity pattern.

    ``rows, cols`` are the COO coordinates of the triplets an assembly kernel emits (their order
    and count fixed for the run, both ``(i, j)`` and ``(j, i)`` present with equal values), ``n`` the
    unknowns; the diagonal is always in the pattern. :meth:`values` sums triplet values (and a
    diagonal) into the data array of the fixed upper-triangular CSC structure; :meth:`solve`
    factorises it (numerically only, after the first time) and solves.
    """

    def __init__(self, rows: np.ndarray, cols: np.ndarray, n: int):
        self.n = int(n)
        rows = np.asarray(rows, np.int64)
        cols = np.asarray(cols, np.int64)
        self._upper = rows <= cols
        self._upper_idx = np.nonzero(self._upper)[0]   # the triplets kept, in their order
        r = np.concatenate([rows[self._upper], np.arange(self.n)])
        c = np.concatenate([cols[self._upper], np.arange(self.n)])
        key = c * self.n + r                          # column-major: CSC order
        uniq, slot = np.unique(key, return_inverse=True)
        self._slot = slot.astype(np.int64)
        self._ntrip = r.size - self.n
        self.nnz = uniq.size
        self.indices = (uniq % self.n).astype(np.int64)
        self.indptr = np.searchsorted(uniq // self.n, np.arange(self.n + 1)).astype(np.int64)
        self._diag_slot = self._slot[self._ntrip:]
        self._factor = None
        self.factorisations = 0
        self.fallbacks = 0

    def values(self, vals: np.ndarray, diagonal: np.ndarray | float = 0.0) -> np.ndarray:
        """The upper-triangle CSC data of the triplet values ``vals`` plus ``diagonal``."""
        return self.values_at(vals, self._upper_idx, diagonal)

    def values_at(self, vals: np.ndarray, source: np.ndarray, diagonal: np.ndarray | float = 0.0) -> np.ndarray:
        """:meth:`values` of the triplet values ``vals[source]``, ``source`` the positions in ``vals``
        of this pattern's upper-triangle triplets in their order (``_upper_idx`` when ``vals`` are
        this pattern's own triplets; a subset's positions in a larger array otherwise)."""
        diag = np.asarray(diagonal, dtype=float)
        if diag.ndim == 0:
            diag = np.full(self.n, float(diag))
        return scatter_upper(self._slot, source, np.asarray(vals, dtype=float), diag, self.nnz)

    def diagonal_slots(self) -> np.ndarray:
        """Positions of the diagonal entries in the data array."""
        return self._diag_slot

    def to_csc(self, data: np.ndarray) -> sp.csc_matrix:
        """The full symmetric matrix of an upper-triangle data array."""
        U = sp.csc_matrix((data, self.indices, self.indptr), shape=(self.n, self.n))
        return (U + U.T - sp.diags(U.diagonal())).tocsc()

    def solve(self, data: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Solve ``A x = b`` for the data array of a matrix from :meth:`values`; ``b`` of shape
        ``(n,)``, or ``(n, k)`` for ``k`` right-hand sides on one factorisation."""
        b = np.asarray(b, dtype=float)
        if b.ndim == 2:
            return self._solve_columns(data, b)
        if _qdldl is not None:
            # QDLDL reads the CSC arrays of the upper triangle (no scipy conversion per step)
            upper = _CSC(self.indptr, self.indices, np.ascontiguousarray(data, dtype=float), (self.n, self.n))
            try:
                if self._factor is None:
                    self._factor = _qdldl.Solver(upper, upper=True)
                else:
                    self._factor.update(upper, upper=True)
                self.factorisations += 1
                x = self._factor.solve(np.ascontiguousarray(b, dtype=float))
                if np.isfinite(x).all():
                    return x
            except ValueError:  # a vanishing pivot: not quasi-definite after all
                self._factor = None
        self.fallbacks += 1
        return spla.splu(self.to_csc(data), permc_spec="MMD_AT_PLUS_A").solve(np.asarray(b, dtype=float))

    def _solve_columns(self, data: np.ndarray, B: np.ndarray) -> np.ndarray:
        """The columns of ``B``, the first through :meth:`solve` (which factorises), the others
        on the factorisation it left (or SuperLU's, if it fell back)."""
        X = np.empty_like(B)
        if B.shape[1] == 0:
            return X
        fallbacks = self.fallbacks
        X[:, 0] = self.solve(data, np.ascontiguousarray(B[:, 0]))
        if self.fallbacks == fallbacks:
            for k in range(1, B.shape[1]):
                X[:, k] = self._factor.solve(np.ascontiguousarray(B[:, k]))
            if np.isfinite(X).all():
                return X
        lu = spla.splu(self.to_csc(data), permc_spec="MMD_AT_PLUS_A")
        for k in range(B.shape[1]):
            X[:, k] = lu.solve(np.ascontiguousarray(B[:, k]))
        return X


class TiledSubsetSolver:
    """SPD systems on a fixed pattern whose off-diagonal entries vanish outside a slowly moving set
    of unknowns (the bed: the implicit solid-pressure diffusion and the granular-temperature
    conduction couple only cells holding solids). The unknowns are grouped into tiles
    (``tile_row``, ``tile_col``: the tile of each unknown, e.g. 8 x 8 grid cells); a solve
    factorises only the tiles that hold an unknown with a nonzero off-diagonal entry, with a
    :class:`SymmetricPatternSolver` for that tile set (numerical refactorisation only; a symbolic
    analysis for a new set; the ``cache_size`` most recently used sets are kept, so a set that
    flickers between a few states costs one analysis each). Every other unknown is decoupled,
    ``b_i / a_ii``. The tile set is a function of the matrix alone and a kept solver gives what a
    new one would, so a resumed run factorises as the uninterrupted one.

    Same calling convention as :class:`SymmetricPatternSolver`:
    ``solve(values(vals, diagonal), b)`` with ``vals`` the triplet values of ``rows, cols``, ``b``
    of shape ``(n,)`` or ``(n, k)``."""

    def __init__(self, rows: np.ndarray, cols: np.ndarray, n: int, tile_row: np.ndarray, tile_col: np.ndarray,
                 cache_size: int = 8):
        self.n = int(n)
        self.cache_size = int(cache_size)
        self.rows = np.asarray(rows, np.int64)
        self.cols = np.asarray(cols, np.int64)
        self.tile_row = np.asarray(tile_row, np.int64)
        self.tile_col = np.asarray(tile_col, np.int64)
        self._shape = (int(self.tile_row.max(initial=-1)) + 1, int(self.tile_col.max(initial=-1)) + 1)
        self._off = np.nonzero(self.rows != self.cols)[0]   # off-diagonal triplets
        self._off_row = self.tile_row[self.rows[self._off]]
        self._off_col = self.tile_col[self.rows[self._off]]
        self._on = np.nonzero(self.rows == self.cols)[0]
        self._cache: dict = {}   # tile set -> (members, triplets, solver), most recently used last
        self.rebuilds = 0

    def values(self, vals: np.ndarray, diagonal: np.ndarray | float = 0.0):
        """The matrix of the triplet values ``vals`` plus ``diagonal`` (held as given)."""
        return (np.asarray(vals, dtype=float), np.broadcast_to(np.asarray(diagonal, dtype=float), (self.n,)))

    def solve(self, data, b: np.ndarray) -> np.ndarray:
        vals, diag = data
        b = np.asarray(b, dtype=float)
        dsum, tiles, coupled = tile_pattern(self.rows, self._on, self._off, self._off_row, self._off_col,
                                            np.asarray(vals, dtype=float), np.ascontiguousarray(diag, dtype=float),
                                            self._shape[0], self._shape[1])
        x = b / (dsum[:, None] if b.ndim == 2 else dsum)
        if not coupled:
            return x
        key = tiles.tobytes()
        entry = self._cache.pop(key, None)
        if entry is None:
            inside = tiles[self.tile_row, self.tile_col]
            local = np.full(self.n, -1, dtype=np.int64)
            members = np.nonzero(inside)[0]
            local[members] = np.arange(members.size)
            sel = np.nonzero(inside[self.rows] & inside[self.cols])[0]
            sub = SymmetricPatternSolver(local[self.rows[sel]], local[self.cols[sel]], members.size)
            entry = (members, sel[sub._upper_idx], sub)   # positions in vals of sub's upper triplets
            self.rebuilds += 1
            if len(self._cache) >= self.cache_size:
                self._cache.pop(next(iter(self._cache)))   # the least recently used
        self._cache[key] = entry
        members, source, sub = entry
        x[members] = sub.solve(sub.values_at(vals, source, diag[members]), b[members])
        return x


class _CSC:
    """The attributes of a CSC matrix that QDLDL reads."""

    __slots__ = ("indptr", "indices", "data", "shape", "nnz")

    def __init__(self, indptr, indices, data, shape):
        self.indptr, self.indices, self.data, self.shape = indptr, indices, data, shape
        self.nnz = data.size


class NonsymmetricSolver:
    """Direct solves of a nonsymmetric system whose unknowns are permuted once into ``perm``
    (:func:`nested_dissection_order`); SuperLU with the natural order of the permuted matrix and
    threshold partial pivoting (``diag_pivot_thresh``)."""

    def __init__(self, perm: np.ndarray, diag_pivot_thresh: float = 0.01):
        self.perm = np.asarray(perm, dtype=np.int64)
        self.inverse = np.empty_like(self.perm)
        self.inverse[self.perm] = np.arange(self.perm.size)
        self.diag_pivot_thresh = float(diag_pivot_thresh)

    def solve_coo(self, rows: np.ndarray, cols: np.ndarray, vals: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Solve the system of COO triplets (duplicates summed) for ``b``. Unknowns that appear in
        no off-diagonal entry (cells without solid stress: empty ones, most of the drum) are
        decoupled, ``x_i = b_i / a_ii``; SuperLU factorises the rest, in the nested-dissection order
        restricted to them."""
        n = self.perm.size
        rows = np.asarray(rows, dtype=np.int64)
        cols = np.asarray(cols, dtype=np.int64)
        vals = np.asarray(vals, dtype=float)
        b = np.asarray(b, dtype=float)
        off = (rows != cols) & (vals != 0.0)
        coupled = np.zeros(n, dtype=bool)
        coupled[rows[off]] = True
        coupled[cols[off]] = True
        x = np.empty(n)
        free = ~coupled
        if free.any():
            on = rows == cols
            diag = np.bincount(rows[on], weights=vals[on], minlength=n)
            x[free] = b[free] / diag[free]
        order = self.perm[coupled[self.perm]]
        if order.size:
            local = np.full(n, -1, dtype=np.int64)
            local[order] = np.arange(order.size)
            # an entry of a coupled row has a coupled column too
            indptr, indices, data = coo_block_to_csc(rows, cols, vals, local, order.size)
            A = sp.csc_matrix((data, indices, indptr), shape=(order.size, order.size))
            A.has_canonical_format = True  # sorted, duplicates summed (coo_block_to_csc)
            lu = spla.splu(A, permc_spec="NATURAL", diag_pivot_thresh=self.diag_pivot_thresh)
            x[order] = lu.solve(b[order])
        return x


@njit(cache=True)
def scatter_upper(slot, source, vals, diag, nnz):
    """The data array of :class:`SymmetricPatternSolver`: ``vals[source[k]]`` summed into
    ``slot[k]``, then ``diag[i]`` into ``slot[len(source) + i]`` (the order of ``np.bincount`` over
    the concatenated weights, so the sums are the same to the last bit)."""
    out = np.zeros(nnz)
    m = source.size
    for k in range(m):
        out[slot[k]] += vals[source[k]]
    for i in range(diag.size):
        out[slot[m + i]] += diag[i]
    return out


@njit(cache=True)
def tile_pattern(rows, on, off, off_row, off_col, vals, diag, tiles_y, tiles_x):
    """For :class:`TiledSubsetSolver`: the row sums ``diag + sum of the diagonal triplets`` (in
    triplet order), the tiles holding a nonzero off-diagonal triplet, and whether there is one."""
    n = diag.size
    acc = np.zeros(n)
    for k in range(on.size):
        t = on[k]
        acc[rows[t]] += vals[t]
    dsum = np.empty(n)
    for i in range(n):
        dsum[i] = diag[i] + acc[i]
    tiles = np.zeros((tiles_y, tiles_x), dtype=np.bool_)
    coupled = False
    for k in range(off.size):
        if vals[off[k]] != 0.0:
            tiles[off_row[k], off_col[k]] = True
            coupled = True
    return dsum, tiles, coupled


@njit(cache=True)
def coo_matvec(rows, cols, vals, x, n):
    """``y = A x`` for the ``n x n`` matrix of COO triplets (duplicates summed)."""
    y = np.zeros(n)
    for k in range(rows.size):
        y[rows[k]] += vals[k] * x[cols[k]]
    return y


@njit(cache=True)
def coo_block_to_csc(rows, cols, vals, local, m):
    """The canonical CSC arrays ``(indptr, indices, data)`` (int32 indices, rows sorted within each
    column, duplicates summed) of the ``m x m`` block of the COO triplets whose row and column have
    ``local >= 0``, renumbered by ``local``. Two counting passes and no sort: the triplets are
    bucketed by row, then the buckets are read in row order into their columns (so each column's
    rows arrive sorted, duplicates adjacent), then duplicates are summed."""
    # pass 1: bucket by row
    rcount = np.zeros(m + 1, dtype=np.int64)
    ccount = np.zeros(m + 1, dtype=np.int64)
    for k in range(rows.size):
        r = local[rows[k]]
        c = local[cols[k]]
        if r >= 0 and c >= 0:
            rcount[r + 1] += 1
            ccount[c + 1] += 1
    for q in range(m):
        rcount[q + 1] += rcount[q]
        ccount[q + 1] += ccount[q]
    nnz = rcount[m]
    rpos = rcount[:m].copy()
    bc = np.empty(nnz, dtype=np.int64)
    bv = np.empty(nnz)
    for k in range(rows.size):
        r = local[rows[k]]
        c = local[cols[k]]
        if r >= 0 and c >= 0:
            bc[rpos[r]] = c
            bv[rpos[r]] = vals[k]
            rpos[r] += 1
    # pass 2: rows in increasing order into their columns
    cpos = ccount[:m].copy()
    ri = np.empty(nnz, dtype=np.int32)
    rv = np.empty(nnz)
    for r in range(m):
        for a in range(rcount[r], rcount[r + 1]):
            c = bc[a]
            ri[cpos[c]] = r
            rv[cpos[c]] = bv[a]
            cpos[c] += 1
    # sum adjacent duplicates, compacting in place
    indptr = np.zeros(m + 1, dtype=np.int32)
    out = 0
    for c in range(m):
        a, hi = ccount[c], ccount[c + 1]
        while a < hi:
            r, v = ri[a], rv[a]
            a += 1
            while a < hi and ri[a] == r:
                v += rv[a]
                a += 1
            ri[out] = r
            rv[out] = v
            out += 1
        indptr[c + 1] = out
    return indptr, ri[:out].copy(), rv[:out].copy()
