"""iaofc native core (fuzzy engine, optimizers, simulator, tuning)"""

from iaofc._core import (
    fuzzy as fuzzy,
    optim as optim,
    sim as sim,
    tuning as tuning
)
