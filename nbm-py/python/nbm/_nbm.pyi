"""Type stubs of the native module ``nbm._nbm``: what ``nbm`` re-exports, and the study that
``nbm.sweep`` runs."""

from os import PathLike
from pathlib import Path
from typing import Any, Literal, Mapping, Optional, Sequence, Union, final

import numpy as np
import numpy.typing as npt
from typing_extensions import TypeAlias

__all__ = ["__version__", "SimulationError", "Model", "Result", "Study", "records_table"]

__version__: str

_ArrayLike: TypeAlias = Union[npt.NDArray[np.float64], Sequence[float]]
# A pandas.DataFrame, or a dict[str, NDArray[float64]] without pandas.
_Table: TypeAlias = Any
_ContactLaw: TypeAlias = Literal["bilateral", "unilateral"]

class SimulationError(RuntimeError):
    """A run or an analysis that failed on the way; ``result`` holds a failed run's records."""

    result: "Result"

@final
class Result:
    """The results of :meth:`Model.simulate`."""

    @property
    def states(self) -> _Table: ...
    @property
    def perturbations(self) -> _Table: ...
    @property
    def summary(self) -> dict[str, Any]: ...
    @property
    def finish(self) -> Optional[dict[str, Any]]: ...
    @property
    def events(self) -> list[dict[str, Any]]: ...
    @property
    def impacts(self) -> list[dict[str, Any]]: ...
    @property
    def stats(self) -> dict[str, int]: ...
    @property
    def coordinates(self) -> list[str]: ...

@final
class Model:
    """A model of an n-BM loaded from its descriptor, every parameter given."""

    @staticmethod
    def from_yaml(text: str, contact: Optional[_ContactLaw] = None, jit: bool = True) -> "Model": ...
    @staticmethod
    def load(
        path: Union[str, "PathLike[str]"], contact: Optional[_ContactLaw] = None, jit: bool = True
    ) -> "Model": ...
    def with_params(self, values: Mapping[str, float]) -> "Model": ...
    @property
    def text(self) -> str: ...
    @property
    def contact(self) -> Optional[_ContactLaw]: ...
    @property
    def jit(self) -> bool: ...
    @property
    def dof(self) -> int: ...
    @property
    def coordinates(self) -> list[str]: ...
    def acceleration(self, t: float, q: _ArrayLike, qd: _ArrayLike) -> npt.NDArray[np.float64]: ...
    def residual(
        self, t: float, q: _ArrayLike, qd: _ArrayLike, qdd: _ArrayLike
    ) -> npt.NDArray[np.float64]: ...
    def matrices(self, t: float, q: _ArrayLike, qd: _ArrayLike) -> dict[str, npt.NDArray[np.float64]]: ...
    def jacobians(
        self, t: float, q: _ArrayLike, qd: _ArrayLike, qdd: _ArrayLike
    ) -> dict[str, npt.NDArray[np.float64]]: ...
    def energy(self, q: _ArrayLike, qd: _ArrayLike) -> float: ...
    def equations(self, format: Literal["text", "latex", "mathematica"] = "text") -> str: ...
    def simulate(
        self,
        rpm: float,
        revs: Optional[float] = None,
        *,
        steady: bool = False,
        method: Literal["dopri5", "gen-alpha", "rk4"] = "dopri5",
        rtol: float = 1e-6,
        atol: Optional[float] = None,
        step: Optional[float] = None,
        rho_inf: Optional[float] = None,
        samples_per_rev: int = 360,
        contact: Optional[_ContactLaw] = None,
        force: bool = False,
    ) -> Result: ...
    def modes(self, rpm: float = 0.0, angle_deg: float = 0.0) -> dict[str, Any]: ...
    def stability(
        self,
        rpm: float,
        *,
        rtol: float = 1e-8,
        steady_tol: float = 1e-4,
        max_revs: int = 400,
        contact: Optional[_ContactLaw] = None,
    ) -> dict[str, Any]: ...

# A variant as a sweep ships it: its index in the grid, its speed (rpm), its overrides by path.
_Variant: TypeAlias = tuple[int, float, list[tuple[str, float]]]
# What a worker needs to rebuild a study: descriptor text, contact override, revs, steady,
# samples per revolution, rtol, the descriptor's folder, its lift tables, and the JIT's choice.
_Spec: TypeAlias = tuple[
    str, Optional[str], float, bool, int, float, Optional[Path], list[tuple[Path, str]], bool
]

@final
class Study:
    """A design study: one descriptor and how each of its variants runs (``nbm.sweep``)."""

    def __new__(
        cls,
        model: Model,
        revs: float,
        steady: bool,
        samples_per_rev: int,
        rtol: float,
        contact: Optional[str] = None,
    ) -> "Study": ...
    @staticmethod
    def from_spec(spec: _Spec) -> "Study": ...
    @property
    def spec(self) -> _Spec: ...
    @property
    def model_hash(self) -> str: ...
    def grid(self, rpm: Sequence[float], params: Sequence[tuple[str, Sequence[float]]]) -> list[_Variant]: ...
    def run(self, variants: Sequence[_Variant]) -> list[bytes]: ...
    def run_local(
        self, variants: Sequence[_Variant], threads: Optional[int] = None, db: Optional[str] = None
    ) -> list[bytes]: ...
    def pending(
        self, db: str, variants: Sequence[_Variant]
    ) -> tuple[list[tuple[int, bytes]], list[_Variant]]: ...
    def keep(self, db: str, records: Sequence[bytes]) -> None: ...

def records_table(records: Sequence[bytes]) -> dict[str, Any]: ...
