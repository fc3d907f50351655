"""The array types every layer shares: float arrays with the shapes given in each docstring,
and the integer and boolean arrays that index them."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.floating[Any]]
Index = NDArray[np.intp]
"""Integer positions into an array's axis (what fancy indexing takes)."""
Mask = NDArray[np.bool_]
"""A boolean selection along an array's axis."""

__all__ = ["Array", "Index", "Mask"]
