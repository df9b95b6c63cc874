"""Deprecated alias of :mod:`iaofc.reproduce.controller` (the paper's figures moved to the reproduction);
removed in the next release."""
from .._moved import forward

__getattr__ = forward("iaofc.fuzzy.report", "iaofc.reproduce.controller")
