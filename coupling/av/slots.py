"""Per-AV arrays indexed by the fleet's permanent AV slot (``FleetState.slots``), grown on demand.

The AV models that keep memory per AV (sensing, actuation, the AEB) hold it here.
"""

from __future__ import annotations

import numpy as np


class SlotArrays:
    """Named arrays of one row per AV slot (first axis), grown on demand, never shrunk.

    Args:
        shapes: per name, ``(shape of one row, dtype, fill value of new rows)``.
    """

    def __init__(self, shapes: dict[str, tuple[tuple[int, ...], object, object]]) -> None:
        self._spec = shapes
        self.capacity = 0
        self.arrays: dict[str, np.ndarray] = {}
        self.grow(64)

    def grow(self, need: int) -> None:
        """Make room for slots ``0 .. need - 1``."""
        if need <= self.capacity:
            return
        cap = max(need, 2 * self.capacity)
        for name, (tail, dtype, fill) in self._spec.items():
            new = np.full((cap, *tail), fill, dtype=dtype)
            if self.capacity:
                new[: self.capacity] = self.arrays[name]
            self.arrays[name] = new
        self.capacity = cap

    def fit(self, slots: np.ndarray) -> None:
        """Make room for every slot in ``slots``."""
        if len(slots):
            self.grow(int(slots.max()) + 1)
