"""Shared by the test modules: import the package from this source tree."""

import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
PYDIR = os.path.dirname(HERE)
ROOT = os.path.dirname(os.path.dirname(PYDIR))
if PYDIR not in sys.path:
    sys.path.insert(0, PYDIR)

MOSTRA = list(zip("# m o1 s t r a #".split(),
                  [0.3000, 0.3632, 0.4614, 0.5400, 0.6237, 0.6606, 0.7324, 1.1324]))
MAMMA = list(zip("# m a1 m m a #".split(),
                 [0.3000, 0.3505, 0.4658, 0.5166, 0.5645, 0.6240, 1.0240]))
GOOD_MORNING = list(zip("pau g uh d m ao r n ax ng pau".split(),
                        [0.2200, 0.3020, 0.3890, 0.4279, 0.5069, 0.6665, 0.7344, 0.7846,
                         0.8352, 0.9173, 1.1373]))


def durations(ends):
    """(symbol, end time) -> (symbol, duration)."""
    out, prev = [], 0.0
    for sym, end in ends:
        out.append((sym, end - prev))
        prev = end
    return out
