"""Row equality bit for bit: every column but run_time_s and worker; floats compared by their
bits, so NaN equals NaN and 0.0 differs from -0.0."""

from __future__ import annotations

import struct
from typing import List, Tuple

IGNORED = ("run_time_s", "worker")


def _key(v):
    if isinstance(v, float):
        return ("f", struct.pack("<d", v))
    return (type(v).__name__, v)


def row_differences(a: dict, b: dict) -> List[Tuple[str, object, object]]:
    """The columns (but IGNORED) where the rows differ: (name, a's value, b's value)."""
    names = sorted((set(a) | set(b)) - set(IGNORED))
    return [(n, a.get(n), b.get(n)) for n in names if _key(a.get(n)) != _key(b.get(n))]


def rows_equal(a: List[dict], b: List[dict]) -> bool:
    return len(a) == len(b) and all(not row_differences(x, y) for x, y in zip(a, b))
