"""Deprecated alias of :mod:`iaofc.reproduce.navigation` (the paper's figures moved to the reproduction);
removed in the next release."""
from .._moved import forward

__getattr__ = forward("iaofc.sim.report", "iaofc.reproduce.navigation")
