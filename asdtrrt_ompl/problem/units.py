"""Units of the problem files: they are written in mm and degrees, the package works in SI."""

from __future__ import annotations

import math

#: One millimetre [m].
MM = 1e-3
#: One degree [rad].
DEG = math.pi / 180.0
