"""The largest recovered push per direction for each onset time, from a push sweep's rows.

A case is recovered when it ran without error and did not fall. For each onset time t_0 and
direction θ, the value is the largest impulse (N·s) among the recovered cases, and the smallest
impulse among the cases that fell is shown beside it when it is smaller (a non-monotone
boundary); "—" when no case at that point recovered.
"""

from __future__ import annotations

import math
from typing import Dict, List, Tuple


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


def markdown_table(rows: List[dict]) -> str:
    """Rows: directions (deg); columns: onset times (s); cells: the largest recovered impulse
    (N·s)."""
    table = largest_recovered(rows)
    if not table:
        return "(no push cases)\n"
    onsets = sorted({k[0] for k in table})
    dirs = sorted({k[1] for k in table})
    head = "| direction (deg) | " + " | ".join(f"onset {t:g} s" for t in onsets) + " |"
    sep = "|---:|" + "---:|" * len(onsets)
    lines = [head, sep]
    for d in dirs:
        cells = []
        for t in onsets:
            e = table.get((t, d))
            if e is None:
                cells.append("")
                continue
            c = "—" if math.isnan(e["recovered"]) else f"{e['recovered']:g}"
            if not math.isnan(e["fell"]) and (math.isnan(e["recovered"]) or e["fell"] < e["recovered"]):
                c += f" (fell at {e['fell']:g})"
            if e["errors"]:
                c += f" ({e['errors']} errors)"
            cells.append(c)
        lines.append(f"| {math.degrees(d):g} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n\nLargest recovered push impulse (N·s) per direction and onset time.\n"
