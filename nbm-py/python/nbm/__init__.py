"""nbm: the elasto-dynamics of multi-body branched cam systems (n-BM), from Python.

A descriptor (docs/model.md) loaded as a :class:`Model` gives the equations of motion
``Mj(q) q̈ + Mb(q, q̇) q̇ + Mc(q) q = Feq`` on NumPy arrays, runs them from the rigid rotation
(:meth:`Model.simulate`), and gives their modes and the Floquet stability of the steady motion,
with the numbers of the ``nbm`` command-line tool. :func:`sweep` runs a grid of variants (speeds ×
parameter overrides) on every core or on a Dask cluster, into a table and a design database.
"""

from ._nbm import Model, Result, SimulationError, __version__
from ._sweep import sweep

__all__ = ["Model", "Result", "SimulationError", "__version__", "sweep"]
