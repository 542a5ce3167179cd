"""Parameter grids of a study: product axes or jointly varied parameters, and their chunks.

A study's grid is described in the config either by ``axes`` (a Cartesian product: one
dimension per parameter, named after it) or by ``vary`` + ``values`` (parameters set
together to each value, as in the paper's Table 2: one dimension, named after the first
varied parameter, with every varied parameter as a coordinate along it).

The grid's points are numbered in C order over its dimensions (the last axis fastest).  A
chunk is a range ``[start, stop)`` of that numbering, so a job is identified by two integers
and the study's grid description, never by the grid's values: planning costs the same for
ten points and for ten million.  :meth:`Grid.slabs` turns a range into at most
``2 * ndim - 1`` rectangular blocks, which is how a chunk is written into the merged file.
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass

import numpy as np

from flexarm.physics.modal import PARAMETERS

__all__ = [
    "AUTO_JOBS_PER_MODEL",
    "AUTO_MIN_POINTS",
    "Grid",
    "axis_size",
    "axis_values",
    "chunk_bounds",
    "grid_of",
    "points_per_job",
]

#: ``points_per_job: auto`` splits a study into at most this many jobs per model ...
AUTO_JOBS_PER_MODEL = 64
#: ... of at least this many points (a job costs ~2 s of start-up).
AUTO_MIN_POINTS = 1000


def axis_size(spec):
    """Number of values of an axis spec (a list, or ``{start, stop, num}``) without building it."""
    if isinstance(spec, dict):
        return int(spec["num"])
    return len(spec)


def _round12(values):
    """Values rounded to 12 significant digits, so that a linspace value such as
    0.1 + 2 * 0.1 is stored as 0.3 and ``ds.sel(x=0.3)`` finds it."""
    values = np.asarray(values, dtype=float)
    out = values.copy()
    nz = np.isfinite(values) & (values != 0)
    mag = np.floor(np.log10(np.abs(values[nz])))
    scale = 10.0 ** (11 - mag)
    out[nz] = np.round(values[nz] * scale) / scale
    return out


def axis_values(spec):
    """The values of an axis spec as a float array (linspace rounded to 12 digits)."""
    if isinstance(spec, dict):
        return _round12(np.linspace(float(spec["start"]), float(spec["stop"]), int(spec["num"])))
    return np.asarray([float(x) for x in spec], dtype=float)


@dataclass(frozen=True)
class Grid:
    """The grid of one study.

    Attributes
    ----------
    dims : tuple of str
        Dimension names, in order (C order: the last varies fastest).
    specs : tuple
        Value spec of each dimension (list or ``{start, stop, num}``).
    coords : dict
        Varied parameter -> name of the dimension it lies along.
    fixed : dict
        Value of every parameter not varied (1 unless set).
    """

    dims: tuple
    specs: tuple
    coords: dict
    fixed: dict

    @property
    def shape(self):
        return tuple(axis_size(s) for s in self.specs)

    @property
    def size(self):
        return math.prod(self.shape)

    def axis(self, dim):
        """Values along one dimension."""
        return axis_values(self.specs[self.dims.index(dim)])

    def parameters(self, start=0, stop=None):
        """Parameter arrays (all five) over the points ``start <= i < stop`` (C order)."""
        stop = self.size if stop is None else stop
        flat = np.arange(start, stop)
        index = np.unravel_index(flat, self.shape) if self.size else [flat] * len(self.dims)
        out = {}
        for p in PARAMETERS:
            if p in self.coords:
                k = self.dims.index(self.coords[p])
                out[p] = self.axis(self.coords[p])[index[k]]
            else:
                out[p] = np.full(flat.shape, float(self.fixed[p]))
        return out

    def slabs(self, start, stop):
        """Rectangular blocks covering the points ``start <= i < stop``.

        Returns a list of ``(offset, block)`` pairs: ``block`` is a tuple of slices (one per
        dimension) and ``offset`` the position, within the range, of the block's first point.
        The blocks, in order, cover the range in C order.
        """
        return [(lo - start, blk) for lo, blk in _slabs(self.shape, start, stop)]

    def spec_hash(self):
        """Short hash of the grid's description (dims, specs, coords, fixed)."""
        text = json.dumps([self.dims, self.specs, self.coords, self.fixed], sort_keys=True,
                          default=float)
        return hashlib.sha256(text.encode()).hexdigest()[:16]


def _slabs(shape, start, stop):
    """(first flat index, tuple of slices) blocks covering [start, stop) of a C-order grid."""
    if start >= stop:
        return []
    if len(shape) == 1:
        return [(start, (slice(start, stop),))]
    inner = math.prod(shape[1:])
    i0, r0 = divmod(start, inner)
    i1, r1 = divmod(stop, inner)

    def row(i, lo, hi):
        return [(i * inner + a, (slice(i, i + 1),) + b) for a, b in _slabs(shape[1:], lo, hi)]

    if i0 == i1:  # inside one row
        return row(i0, r0, r1)
    out = []
    if r0:  # a partial first row
        out += row(i0, r0, inner)
        i0 += 1
    if i1 > i0:  # whole rows
        out.append((i0 * inner, (slice(i0, i1),) + tuple(slice(0, n) for n in shape[1:])))
    if r1:  # a partial last row
        out += row(i1, 0, r1)
    return out


def grid_of(study):
    """The :class:`Grid` of a checked study (or figure) config entry."""
    fixed = {p: float(study.get("fixed", {}).get(p, 1.0)) for p in PARAMETERS}
    if study.get("axes"):
        dims = tuple(study["axes"])
        specs = tuple(study["axes"][d] for d in dims)
        coords = {d: d for d in dims}
    else:
        vary = list(study["vary"])
        dims = (vary[0],)
        specs = (study["values"],)
        coords = {p: vary[0] for p in vary}
    for p in coords:
        fixed.pop(p)
    return Grid(dims=dims, specs=specs, coords=coords, fixed=fixed)


def points_per_job(setting, size):
    """Points per job: an integer setting, or ``"auto"``: ceil(size / 64), at least 1000."""
    if setting in (None, "auto", 0):
        return max(AUTO_MIN_POINTS, -(-size // AUTO_JOBS_PER_MODEL))
    return int(setting)


def chunk_bounds(size, per):
    """Chunk ranges [(start, stop), ...] of a grid of ``size`` points, ``per`` points each."""
    return [(i, min(i + per, size)) for i in range(0, size, per)]
