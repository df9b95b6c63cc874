"""iaofc: interval type-2 fuzzy controllers for robot local path planning,
tuned by metaheuristics (IAO, AO, ...), on a native C++ core.

Subpackages: :mod:`iaofc.fuzzy` (the IT2 engine), :mod:`iaofc.optim`
(optimizers), :mod:`iaofc.benchmarks` (F1-F23), :mod:`iaofc.sim` (the Box2D
navigation simulator), :mod:`iaofc.tuning` (controller tuning).
"""
# Lets a development build in <build>/iaofc/_core*.so be found when
# PYTHONPATH=python:<build> (how the sanitizer run and developers test a build).
from pkgutil import extend_path

__path__ = extend_path(__path__, __name__)

__version__ = "0.1.0"
