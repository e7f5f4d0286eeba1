"""The largest recovered push per direction for each onset time, from a push sweep's rows.

A case is recovered when it ran without error and did not fall. For each onset time t_0 and
direction θ, the value is the largest impulse (N·s) among the recovered cases, and the smallest
impulse among the cases that fell is shown beside it when it is smaller (a non-monotone
boundary); "—" when no case at that point recovered. With the physical limits of
:mod:`mcdcm_sweep.capture`, each onset also gets J_max (N·s, the largest impulse the stance at
the onset absorbs without a new contact) and the ratio largest recovered / J_max.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Dict, List, Optional, Tuple

if TYPE_CHECKING:
    from .capture import Limits


def push_rows(rows: List[dict]) -> List[dict]:
    """The rows of cases with a push."""
    return [r for r in rows if math.isfinite(r["push_impulse_Ns"])]


def largest_recovered(rows: List[dict]) -> Dict[Tuple[float, float], dict]:
    """{(onset s, direction rad): {"recovered": max recovered impulse or NaN, "fell": min
    impulse that fell or NaN, "errors": n}}."""
    out: Dict[Tuple[float, float], dict] = {}
    for r in push_rows(rows):
        key = (r["push_onset_s"], r["push_direction_rad"])
        e = out.setdefault(key, {"recovered": math.nan, "fell": math.nan, "errors": 0})
        j = r["push_impulse_Ns"]
        if r["error"]:
            e["errors"] += 1
        elif r["fallen"]:
            e["fell"] = j if math.isnan(e["fell"]) else min(e["fell"], j)
        else:
            e["recovered"] = j if math.isnan(e["recovered"]) else max(e["recovered"], j)
    return out


def ratio(recovered: float, j_max: float) -> float:
    """largest recovered / J_max; NaN when either is missing or J_max is 0."""
    if math.isnan(recovered) or math.isnan(j_max) or j_max <= 0:
        return math.nan
    return recovered / j_max


def _cell(e: dict) -> str:
    c = "—" if math.isnan(e["recovered"]) else f"{e['recovered']:g}"
    if not math.isnan(e["fell"]) and (math.isnan(e["recovered"]) or e["fell"] < e["recovered"]):
        c += f" (fell at {e['fell']:g})"
    if e["errors"]:
        c += f" ({e['errors']} errors)"
    return c


def markdown_table(rows: List[dict], limits: Optional["Limits"] = None) -> str:
    """Rows: directions (deg); columns: per onset time (s), the largest recovered impulse
    (N·s) and, with `limits` (:class:`mcdcm_sweep.capture.Limits`), J_max (N·s) and the ratio
    recovered / J_max ("n/a" where J_max is not known, the reason below the table)."""
    table = largest_recovered(rows)
    if not table:
        return "(no push cases)\n"
    onsets = sorted({k[0] for k in table})
    dirs = sorted({k[1] for k in table})
    if limits is None:
        head = "| direction (deg) | " + " | ".join(f"onset {t:g} s" for t in onsets) + " |"
        sep = "|---:|" + "---:|" * len(onsets)
    else:
        head = "| direction (deg) | " + " | ".join(f"onset {t:g} s | J_max | ratio" for t in onsets) + " |"
        sep = "|---:|" + "---:|" * (3 * len(onsets))
    lines = [head, sep]
    for d in dirs:
        cells = []
        for t in onsets:
            e = table.get((t, d))
            cells.append("" if e is None else _cell(e))
            if limits is None:
                continue
            j = limits.get(t, d)
            cells.append("n/a" if math.isnan(j) else f"{j:.1f}")
            r = ratio(e["recovered"], j) if e is not None else math.nan
            cells.append("n/a" if math.isnan(j) else ("—" if math.isnan(r) else f"{r:.2f}"))
        lines.append(f"| {math.degrees(d):g} | " + " | ".join(cells) + " |")
    text = "\n".join(lines) + "\n\nLargest recovered push impulse (N·s) per direction and onset time.\n"
    if limits is not None and limits.note:
        text += limits.note + "\n"
    return text
