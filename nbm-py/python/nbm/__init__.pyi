"""Type stubs of the native module, re-exported by ``nbm``."""

from os import PathLike
from typing import Any, Literal, Mapping, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

__version__: str

ArrayLike = Union[npt.NDArray[np.float64], Sequence[float]]
Table = Any  # a pandas.DataFrame, or a dict[str, NDArray[float64]] without pandas
ContactLaw = Literal["bilateral", "unilateral"]

class SimulationError(RuntimeError):
    """A run or an analysis that failed on the way; ``result`` holds a failed run's records."""

    result: "Result"

class Result:
    """The results of :meth:`Model.simulate`."""

    @property
    def states(self) -> Table: ...
    @property
    def perturbations(self) -> Table: ...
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

class Model:
    """A model of an n-BM loaded from its descriptor, every parameter given."""

    @staticmethod
    def from_yaml(text: str, contact: Optional[ContactLaw] = None) -> "Model": ...
    @staticmethod
    def load(path: Union[str, "PathLike[str]"], contact: Optional[ContactLaw] = None) -> "Model": ...
    def with_params(self, values: Mapping[str, float]) -> "Model": ...
    @property
    def text(self) -> str: ...
    @property
    def contact(self) -> Optional[ContactLaw]: ...
    @property
    def dof(self) -> int: ...
    @property
    def coordinates(self) -> list[str]: ...
    def acceleration(self, t: float, q: ArrayLike, qd: ArrayLike) -> npt.NDArray[np.float64]: ...
    def residual(
        self, t: float, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike
    ) -> npt.NDArray[np.float64]: ...
    def matrices(self, t: float, q: ArrayLike, qd: ArrayLike) -> dict[str, npt.NDArray[np.float64]]: ...
    def jacobians(
        self, t: float, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike
    ) -> dict[str, npt.NDArray[np.float64]]: ...
    def energy(self, q: ArrayLike, qd: ArrayLike) -> float: ...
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
        contact: Optional[ContactLaw] = None,
    ) -> Result: ...
    def modes(self, rpm: float = 0.0, angle_deg: float = 0.0) -> dict[str, Any]: ...
    def stability(
        self,
        rpm: float,
        *,
        rtol: float = 1e-8,
        steady_tol: float = 1e-4,
        max_revs: int = 400,
        contact: Optional[ContactLaw] = None,
    ) -> dict[str, Any]: ...
