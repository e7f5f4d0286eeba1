"""The figures of a sweep's results (PNG, matplotlib's Agg backend):

- ``push_recovery_map.png``: per onset time a polar panel, angle the push direction θ, radius
  the impulse (N·s); a green dot recovered, a red cross fell, a grey square an error; a green
  line through the largest recovered push of each direction and a dashed black one through
  J_max (``mcdcm capture``, :mod:`mcdcm_sweep.capture`; on the same ring scale, linear between
  rings, clipped at the outer edge), the panel's title giving the smallest ratio recovered /
  J_max; without J_max the figure says why;
- ``montecarlo_histograms.png``: over the cases without a push (the Monte-Carlo over model
  errors), histograms of com_rms_m, com_max_m, final_com_error_m (mm), max_tilt_rad (deg on
  the axis, for reading), foot_slip_m and hand_slip_m (mm), titled with the fall rate.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import List, Optional

from .recovery import largest_recovered, push_rows, ratio

PUSH_MAP = "push_recovery_map.png"
HISTOGRAMS = "montecarlo_histograms.png"


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _ring_radius(impulses: List[float], j: float, rmax: float) -> float:
    """The radius of impulse `j` (N·s) on the map's ring scale: ring k + 1 at the k-th of the
    sweep's sorted `impulses`, linear between rings (and from radius 0 at 0 N·s), extrapolated
    past the last ring, clipped at `rmax`."""
    pts = [(v, k + 1.0) for k, v in enumerate(impulses)]
    if pts[0][0] > 0:
        pts.insert(0, (0.0, 0.0))
    if j <= pts[0][0] or len(pts) == 1:
        return min(rmax, pts[0][1])
    for (x0, r0), (x1, r1) in zip(pts, pts[1:]):
        if j <= x1:
            return r0 + (j - x0) / (x1 - x0) * (r1 - r0)
    (x0, r0), (x1, r1) = pts[-2], pts[-1]
    return min(rmax, r1 + (j - x1) / (x1 - x0) * (r1 - r0))


def plot_push_map(rows: List[dict], path: Path, limits=None) -> bool:
    """Draws the push map of `rows` to `path`, with J_max from `limits`
    (:class:`mcdcm_sweep.capture.Limits`, None: not drawn) beside the largest recovered push."""
    rows = push_rows(rows)
    if not rows:
        return False
    plt = _plt()
    onsets = sorted({r["push_onset_s"] for r in rows})
    n = len(onsets)
    cols = min(n, 4)
    nrows = math.ceil(n / cols)
    fig = plt.figure(figsize=(4.2 * cols, 4.4 * nrows))
    # Rings at the sweep's impulses, evenly spaced (a ring per value, so small impulses stay
    # readable beside large ones), labelled in N s.
    impulses = sorted({r["push_impulse_Ns"] for r in rows})
    ring = {v: k + 1 for k, v in enumerate(impulses)}
    rmax = len(impulses) + 0.6
    for i, t in enumerate(onsets):
        ax = fig.add_subplot(nrows, cols, i + 1, projection="polar")
        sel = [r for r in rows if r["push_onset_s"] == t]
        for label, pick, style in (
            ("recovered", lambda r: not r["error"] and not r["fallen"], dict(marker="o", color="tab:green", s=18)),
            ("fell", lambda r: not r["error"] and r["fallen"], dict(marker="x", color="tab:red", s=24)),
            ("error", lambda r: bool(r["error"]), dict(marker="s", color="grey", s=18)),
        ):
            pts = [r for r in sel if pick(r)]
            if pts:
                ax.scatter([r["push_direction_rad"] for r in pts], [ring[r["push_impulse_Ns"]] for r in pts], label=label, **style)
        title = f"onset {t:g} s"
        if limits is not None:
            best = largest_recovered(sel)
            dirs = sorted({k[1] for k in best})
            closed = dirs + dirs[:1]
            rec = [best[(t, d)]["recovered"] for d in closed]
            ax.plot(closed, [0.0 if math.isnan(j) else _ring_radius(impulses, j, rmax) for j in rec], color="tab:green", lw=1, label="largest recovered")
            jm = [limits.get(t, d) for d in closed]
            if not any(math.isnan(j) for j in jm):
                ax.plot(closed, [_ring_radius(impulses, j, rmax) for j in jm], color="black", ls="--", lw=1.2, label="J_max (mcdcm capture)")
                ratios = [ratio(r, j) for r, j in zip(rec[:-1], jm[:-1])]
                known = [q for q in ratios if not math.isnan(q)]
                if known:
                    title += f"\nrecovered / J_max >= {min(known):.2f}"
        ax.set_ylim(0, rmax)
        ax.set_yticks([ring[v] for v in impulses])
        ax.set_yticklabels([f"{v:g}" for v in impulses], fontsize=7)
        ax.set_title(title, pad=14)
    # One legend for every panel: the kinds of point any panel shows.
    handles = {}
    for ax in fig.axes:
        for h, label in zip(*ax.get_legend_handles_labels()):
            handles.setdefault(label, h)
    fig.legend(list(handles.values()), list(handles), loc="lower center", ncol=len(handles), fontsize=9)
    fig.suptitle("Push recovery: direction (degrees from +x towards +y) x impulse (N s, one ring per impulse)")
    if limits is not None and not limits.values:
        fig.text(0.5, 0.035, limits.note, ha="center", fontsize=8, color="dimgrey")
    fig.tight_layout(rect=(0, 0.06, 1, 0.94))
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return True


def plot_histograms(rows: List[dict], path: Path) -> bool:
    mc = [r for r in rows if not math.isfinite(r["push_impulse_Ns"])]
    if not mc:
        return False
    plt = _plt()
    ok = [r for r in mc if not r["error"]]
    falls = sum(bool(r["fallen"]) for r in ok)
    panels = [
        ("com_rms_m", "CoM RMS |x - x_d| (mm)", 1e3),
        ("com_max_m", "CoM max |x - x_d| (mm)", 1e3),
        ("final_com_error_m", "final |x - x_d| (mm)", 1e3),
        ("max_tilt_rad", "max torso tilt (deg)", 180 / math.pi),
        ("foot_slip_m", "max foot slip (mm)", 1e3),
        ("hand_slip_m", "max hand slip (mm)", 1e3),
    ]
    fig, axes = plt.subplots(2, 3, figsize=(12, 6.5))
    for ax, (col, label, scale) in zip(axes.flat, panels):
        vals = [r[col] * scale for r in ok if math.isfinite(r[col])]
        ax.hist(vals, bins=30, color="tab:blue")
        ax.set_xlabel(label)
        ax.set_ylabel("cases")
    errors = len(mc) - len(ok)
    rate = f"{falls}/{len(ok)} = {100 * falls / len(ok):.1f} %" if ok else "n/a"
    fig.suptitle(f"Monte-Carlo over model errors: {len(mc)} cases, fell {rate}, {errors} errors")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return True


def plot_dir(out_dir) -> List[Path]:
    """Draws the figures of DIR/results.parquet into DIR; returns the files written."""
    from .table import read_table

    out = Path(out_dir)
    from .capture import limits

    rows, meta = read_table(out)
    written = []
    if plot_push_map(rows, out / PUSH_MAP, limits(rows, meta) if push_rows(rows) else None):
        written.append(out / PUSH_MAP)
    if plot_histograms(rows, out / HISTOGRAMS):
        written.append(out / HISTOGRAMS)
    return written
