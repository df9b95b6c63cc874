"""Interval type-2 fuzzy engine"""

from collections.abc import Sequence
from typing import Annotated

import numpy
from numpy.typing import NDArray


class ShapeInfo:
    """
    One MF shape as the engine knows it (kShapeTable in iaofc/fuzzy/shape_info.hpp).
    """

    @property
    def name(self) -> str:
        """MATLAB's name."""

    @property
    def num_params(self) -> int | None:
        """Parameter count; None for linear (num_inputs + 1)."""

    @property
    def param_names(self) -> list[str]:
        """Parameter names in MATLAB's order (linear: none)."""

    @property
    def roles(self) -> list[str]:
        """Per parameter: 'position', 'width', 'exponent' or 'slope'."""

    @property
    def ordered_feet(self) -> int:
        """The first ordered_feet parameters must be non-decreasing (0: none)."""

    @property
    def sugeno(self) -> bool:
        """A Sugeno consequent (constant, linear): no lower MF."""

    @property
    def default_lag(self) -> float:
        """
        The lower-MF lag a type-2 system gives it when none is given (MATLAB's default).
        """

    def __repr__(self) -> str: ...

def shapes() -> list[ShapeInfo]:
    """Every MF shape, in the order of MATLAB's documentation."""

class Membership:
    """An MF (read-only copy): shape, upper parameters, lower scale and lag."""

    @property
    def shape(self) -> str: ...

    @property
    def params(self) -> list[float]:
        """Upper MF parameters, MATLAB's order."""

    @property
    def scale(self) -> float:
        """Peak of the lower MF."""

    @property
    def lag_left(self) -> float: ...

    @property
    def lag_right(self) -> float: ...

class Term:
    """A named MF of a variable (read-only copy)."""

    @property
    def name(self) -> str: ...

    @property
    def mf(self) -> Membership: ...

class Variable:
    """An input or output (read-only copy): name, range and terms."""

    @property
    def name(self) -> str: ...

    @property
    def min(self) -> float: ...

    @property
    def max(self) -> float: ...

    @property
    def terms(self) -> list[Term]:
        """The terms in index order (1-based in rules)."""

class Rule:
    """MATLAB's rule row (read-only copy)."""

    @property
    def antecedents(self) -> list[int]:
        """1-based term index per input, 0 = don't care, < 0 = NOT."""

    @property
    def consequents(self) -> list[int]:
        """1-based term index per output, 0 = none."""

    @property
    def weight(self) -> float: ...

    @property
    def connective(self) -> int:
        """1 = AND, 2 = OR."""

class Workspace:
    """Per-thread scratch memory for FuzzySystem evaluation."""

class FuzzySystem:
    """Native Mamdani/Sugeno IT2 or type-1 fuzzy system."""

    def __init__(self, name: str, type: str = 'mamdani', type2: bool = True) -> None: ...

    def copy(self) -> FuzzySystem: ...

    @property
    def name(self) -> str: ...

    @name.setter
    def name(self, arg: str, /) -> None: ...

    @property
    def type(self) -> str: ...

    @property
    def is_type2(self) -> bool: ...

    @property
    def num_inputs(self) -> int: ...

    @property
    def num_outputs(self) -> int: ...

    @property
    def num_rules(self) -> int: ...

    @property
    def and_method(self) -> str: ...

    @and_method.setter
    def and_method(self, arg: str, /) -> None: ...

    @property
    def or_method(self) -> str: ...

    @or_method.setter
    def or_method(self, arg: str, /) -> None: ...

    @property
    def imp_method(self) -> str: ...

    @imp_method.setter
    def imp_method(self, arg: str, /) -> None: ...

    @property
    def agg_method(self) -> str: ...

    @agg_method.setter
    def agg_method(self, arg: str, /) -> None: ...

    @property
    def type_reduction(self) -> str: ...

    @type_reduction.setter
    def type_reduction(self, arg: str, /) -> None: ...

    @property
    def defuzz_method(self) -> str: ...

    @defuzz_method.setter
    def defuzz_method(self, arg: str, /) -> None: ...

    @property
    def num_points(self) -> int: ...

    @num_points.setter
    def num_points(self, arg: int, /) -> None: ...

    def add_input(self, name: str, min: float, max: float) -> int: ...

    def add_output(self, name: str, min: float, max: float) -> int: ...

    def add_term(self, kind: str, variable: int, name: str, shape: str, params: Sequence[float], scale: float, lag_left: float, lag_right: float, allow_duplicate_name: bool = False) -> int: ...

    def set_mf(self, kind: str, variable: int, term: int, shape: str, params: Sequence[float], scale: float, lag_left: float, lag_right: float) -> None: ...

    def set_range(self, kind: str, variable: int, min: float, max: float) -> None: ...

    def add_rule(self, antecedents: Sequence[int], consequents: Sequence[int], weight: float = 1.0, connective: int = 1) -> None: ...

    def clear_rules(self) -> None: ...

    def find(self, kind: str, name: str) -> int:
        """Index of the variable called name, -1 if none."""

    def find_term(self, kind: str, index: int, name: str) -> int:
        """Index of the variable's MF called name, -1 if none."""

    def variable(self, kind: str, index: int) -> Variable:
        """A copy of one input or output."""

    def variable_name(self, kind: str, index: int) -> str:
        """The name of one input or output (without copying its terms)."""

    def rules(self) -> list[Rule]:
        """A copy of the rules."""

    def grid(self, output: int) -> list[float]: ...

    def membership(self, kind: str, variable: int, term: int, x: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C', device='cpu', writable=False)], upper: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C', device='cpu')], lower: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C', device='cpu')]) -> None: ...

    def make_workspace(self) -> Workspace: ...

    def evaluate_row(self, x: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C', device='cpu', writable=False)], workspace: Workspace, method: str, y_lower: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C', device='cpu')], y_upper: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C', device='cpu')]) -> None: ...

    def evaluate_first(self, x: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C', device='cpu', writable=False)], workspace: Workspace, method: str) -> tuple[float, float]:
        """(y_l, y_r) of the first output; method '' = the system's"""

    def evaluate_batch(self, x: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C', device='cpu', writable=False)], y_lower: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C', device='cpu')], y_upper: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C', device='cpu')], method: str, num_threads: int = 0) -> None: ...

    def trace(self, x: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C', device='cpu', writable=False)], method: str) -> tuple[list[float], list[float], list[tuple[float, float, bool, list[float], list[float]]]]:
        """
        (firing_lower, firing_upper, [(y_l, y_r, no_rule_fired, agg_lower, agg_upper)])
        """

    def to_type1(self) -> FuzzySystem: ...

    def to_fis(self) -> str: ...

def parse_fis(text: str) -> FuzzySystem:
    """Parse MATLAB .fis text (ValueError with the line number)."""

def read_fis(path: str) -> FuzzySystem:
    """Read a MATLAB .fis file (ValueError with the line number)."""

def parse_fis_bytes(data: bytes, source: str) -> FuzzySystem:
    """
    Parse the bytes of a .fis file (checked to be UTF-8); errors start with source.
    """

def paper_controller(table: int) -> FuzzySystem:
    """The paper's controller, Table 1 or 7."""

MAX_NUM_POINTS: int = 1000000

MAX_BATCH_THREADS: int = 1024

def max_threads() -> int:
    """Threads a native batch uses by default."""
