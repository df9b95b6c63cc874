"""ParameterSpace: a controller's membership-function parameters as a named, bounded vector."""
from __future__ import annotations

from typing import Any, Iterable, Sequence

import numpy as np

from .._checks import text
from .._tables import markdown_table
from . import inputs as _inputs


def _fmt_num(v: float) -> str:
    return f"{v:.6g}"


def _shape_name(shape: str) -> str:
    return shape[:1].upper() + shape[1:]


def format_params(params: Sequence[float], scale: float, lag_left: float, lag_right: float,
                  type2: bool = True) -> str:
    """The paper's parameter notation, e.g. ``[0.03635 6.94e-18],[1],[0.2 0.2]`` (type-1: the
    upper parameters only)."""
    up = "[" + " ".join(_fmt_num(p) for p in params) + "]"
    if not type2:
        return up
    return f"{up},[{_fmt_num(scale)}],[{_fmt_num(lag_left)} {_fmt_num(lag_right)}]"


def format_mf(shape: str, params: Sequence[float], scale: float, lag_left: float,
              lag_right: float, type2: bool = True) -> str:
    """The paper's notation, e.g. ``Gaussmf [0.03635 6.94e-18],[1],[0.2 0.2]``."""
    return f"{_shape_name(shape)} {format_params(params, scale, lag_left, lag_right, type2)}"


def mf_rows(system: Any) -> list[dict[str, Any]]:
    """Every MF of ``system`` in Table 7 order (inputs first, then outputs; variables and terms in
    index order): variable, term, shape, params, scale, lags, and the paper's notation."""
    fs = _inputs.wrap_system(_inputs.native_system(system))
    type2 = bool(fs.is_type2)
    rows = []
    for kind, variable, mf in fs.mfs():
        rows.append({"variable": variable, "term": mf.name, "shape": mf.shape,
                     "input": kind == "input", "params": list(mf.params), "scale": mf.scale,
                     "lag": list(mf.lag),
                     "text": format_mf(mf.shape, mf.params, mf.scale, mf.lag[0], mf.lag[1], type2)})
    return rows


def table_rows(system: Any) -> list[list[str]]:
    """Rows ``[variable, term, membership function, parameters]`` as in the paper's Table 7."""
    fs = _inputs.wrap_system(_inputs.native_system(system))
    type2 = bool(fs.is_type2)
    return [[variable, mf.name, _shape_name(mf.shape), format_params(mf.params, mf.scale, mf.lag[0], mf.lag[1], type2)]
            for _, variable, mf in fs.mfs()]


def table_markdown(system: Any, title: str | None = None) -> str:
    rows, last = [], None
    for var, term, shape, params in table_rows(system):
        rows.append([var if var != last else "", term, shape, params])
        last = var
    head = f"**{title}**\n\n" if title else ""
    return head + markdown_table(["Fuzzy variable", "Fuzzy subset", "Membership function",
                                  "Function parameters"], rows)


class ParameterSpace:
    """The tunable parameters of a controller (upper MF parameters, lower scale, lower lag).

    ``tune`` selects groups: ``"all"``, ``"upper"``, ``"lower"`` (scale and lag), ``"inputs"``,
    ``"outputs"``, name patterns (``"Steer.*"``), or comma-separated combinations (``"lower,outputs"``).
    ``freeze`` lists name patterns kept at the controller's values. ``radius`` in (0, 1] narrows
    the search box to the controller's value ± radius × the full width (a trust region around the
    designed controller); 0 searches the full bounds. Names look like
    ``DistanceFront.Low.sigma``, ``DistanceFront.Low.scale``, ``DistanceFront.Low.lag``.

    Any vector decodes to a valid controller: values are clipped to ``bounds``, triangle and
    trapezoid feet are sorted, widths stay positive, scale stays in (0, 1] and lag in [0, 1).
    """

    def __init__(self, controller: Any, tune: str | Sequence[str] = "all",
                 freeze: Iterable[str] | str | None = None, split_lag: bool = False,
                 radius: float = 0.0):
        from .._core import tuning as _ct

        if not isinstance(tune, str):
            tune = ",".join(text(t, f"params[{k}]") for k, t in enumerate(tune))
        text(tune, "params")
        if isinstance(freeze, str):
            freeze = [freeze]
        freeze = [text(f, f"freeze[{k}]") for k, f in enumerate(freeze or [])]
        self._controller = controller
        self.tune = tune
        self.freeze = list(freeze or [])
        self.split_lag = bool(split_lag)
        self.radius = float(radius)
        self._native = _ct.ParameterSpace(_inputs.native_system(controller), tune, self.freeze,
                                          self.split_lag, self.radius)

    @property
    def native(self):
        return self._native

    @property
    def names(self) -> list[str]:
        return list(self._native.names)

    @property
    def dim(self) -> int:
        return int(self._native.dim)

    def __len__(self) -> int:
        return self.dim

    @property
    def bounds(self) -> np.ndarray:
        """``(dim, 2)`` array of [lower, upper] per parameter (as ``scipy.optimize`` takes them)."""
        return np.column_stack([self._native.lower, self._native.upper])

    @property
    def hard_bounds(self) -> np.ndarray:
        """The full bounds decoding clips to (equal to ``bounds`` when ``radius`` is 0)."""
        return np.column_stack([self._native.hard_lower, self._native.hard_upper])

    @property
    def lower(self) -> np.ndarray:
        return np.asarray(self._native.lower)

    @property
    def upper(self) -> np.ndarray:
        return np.asarray(self._native.upper)

    @property
    def base(self) -> Any:
        return self._controller

    def encode(self, system: Any = None) -> np.ndarray:
        """The free parameters' values in ``system`` (default: the base controller)."""
        system = self._controller if system is None else system
        return np.asarray(self._native.encode(_inputs.native_system(system)))

    def _vector(self, x: Any) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        if x.ndim != 1 or x.shape[0] != self.dim:
            raise ValueError(f"x must be a vector of length {self.dim} (one value per name), "
                             f"got shape {x.shape}")
        return x

    def decode(self, x: Any) -> Any:
        """A valid controller for any vector ``x`` (out of bounds and NaN included)."""
        return _inputs.wrap_system(self._native.decode(self._vector(x)))

    def repair(self, x: Any) -> np.ndarray:
        """The vector decoding actually uses: clipped and sorted, inside ``bounds``."""
        return np.asarray(self._native.repair(self._vector(x)))

    def as_dict(self, x: Any) -> dict[str, float]:
        return dict(zip(self.names, map(float, self.repair(x))))

    def table(self, x: Any = None) -> list[list[str]]:
        """The decoded controller's MFs in the paper's Table 7 layout (rows of strings)."""
        return table_rows(self._controller if x is None else self.decode(x))

    def table_markdown(self, x: Any = None, title: str | None = None) -> str:
        return table_markdown(self._controller if x is None else self.decode(x), title)

    def __repr__(self) -> str:
        return (f"ParameterSpace(dim={self.dim}, tune={self.tune!r}, freeze={self.freeze!r}, "
                f"split_lag={self.split_lag}, radius={self.radius})")
