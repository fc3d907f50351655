"""The league's outcome: the entries ranked, as JSON, Markdown and an HTML page, the hold-out
table and two figures.

The order: entries that meet every constraint on the hold-out plants first, by the objective
(smallest first); then the others, by the objective too. Ties keep the file's order. Every
number is the hold-out plants' (the tuning plants chose the design; they do not score it).

Files written into DIR: ``league.json`` (``entries``, ranked, each with its rank, the
objective's value, feasibility, each constraint's outcome with the plants within it, every
metric's mean/p50/p95/max over the hold-out plants, the design's parameters and where its C is),
``leaderboard.md``, ``leaderboard.html`` (self-contained: the figures embedded),
``holdout.parquet`` (one row per entry × hold-out plant: the objective's metric and the
effort, peak-torque and chattering metrics), ``distributions.png`` and ``pareto.png``.
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Any

from robustarm.resources import json_text
from robustarm.workflows.league.schema import LeagueFile
from robustarm.workflows.tune.objective import METRICS
from robustarm.workflows.tune.schema import TuningFile

FIGURES = ("distributions.png", "pareto.png")


def _value(record: dict[str, Any]) -> float:
    v = record["holdout"]["value"][0]
    return math.inf if v is None else float(v)


def ranked(records: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """The records in the leaderboard's order, each with its ``rank`` (1 is the best)."""
    order = sorted(
        range(len(records)),
        key=lambda i: (not records[i]["holdout"]["feasible"], _value(records[i]), i),
    )
    return [{**records[i], "rank": k + 1} for k, i in enumerate(order)]  # fmt: skip


def _number(v: float | None) -> str:
    return "—" if v is None or not math.isfinite(v) else f"{v:.4g}"


def _rows(board: dict[str, Any]) -> tuple[list[str], list[list[str]]]:
    header = ["rank", "entry", "law", board["objective"], "constraints met", "diverged",
              "p95 control effort", "p95 torque variation", "tuned"]  # fmt: skip
    rows = []
    for e in board["entries"]:
        h = e["holdout"]
        metrics = h["metrics"]
        met = [f"{'yes' if c['met'] else 'no'} ({c['plants_within']}/{h['size']})"
               for c in h["constraints"]]  # fmt: skip
        rows.append([
            str(e["rank"]), e["name"], str(e["controller"]), _number(h["value"][0]),
            "; ".join(met) or "(none)", f"{h['diverged']}/{h['size']}",
            _number(metrics.get("control_effort", {}).get("p95")),
            _number(metrics.get("torque_total_variation", {}).get("p95")),
            (f"{e['trials']['complete']} trials" + ("" if e.get("feasible_trial", True)
                                                     else ", none feasible: the start")
             if e["trials"] else "fixed"),
        ])  # fmt: skip
    return header, rows


def _markdown(board: dict[str, Any]) -> str:
    header, rows = _rows(board)
    lines = [f"# League {board['name']}", "", board["notes"], "",
             f"Objective: {board['objective']}, on {board['holdout']} hold-out plants (the same "
             f"for every entry); each tuned entry had {board['trials']} trials on the same "
             f"{board['samples']} tuning plants (seed {board['seed']}).", "",
             "| " + " | ".join(header) + " |", "|" + "---|" * len(header)]  # fmt: skip
    lines += ["| " + " | ".join(c.replace("|", "\\|") for c in row) + " |" for row in rows]
    lines += ["", "Constraints: " + ("; ".join(board["constraints"]) or "none") + ".", ""]
    for e in board["entries"]:
        c = e["c"] if e["c"].startswith("not ") else ", ".join(
            f"`{e['folder']}/{name}`" for name in e["c"].split(", "))  # fmt: skip
        lines.append(f"- {e['name']}: `{e['folder']}/design.toml`; its C: {c}")
    return "\n".join(lines) + "\n"


def _figures(board: dict[str, Any], out: Path) -> list[str]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    from matplotlib.ticker import NullFormatter

    entries = board["entries"]
    names = [e["name"] for e in entries]
    fig, ax = plt.subplots(figsize=(max(5.0, 1.1 * len(names) + 2), 3.8))
    data = [np.asarray(e["per_plant"]["objective"], dtype=float) for e in entries]
    shown = [d[np.isfinite(d)] if np.isfinite(d).any() else np.array([np.nan]) for d in data]
    ax.boxplot(shown, whis=(5, 95), showfliers=True)
    ax.set_xticks(range(1, len(names) + 1), names, rotation=20, ha="right")
    ax.set_yscale("log")
    ax.set_ylabel(f"{board['metric']} [{METRICS[board['metric']][1]}], per plant")
    ax.set_title(f"{board['name']}: {board['holdout']} hold-out plants (whiskers p5–p95)",
                 fontsize=10)  # fmt: skip
    fig.tight_layout()
    fig.savefig(out / FIGURES[0], dpi=110)
    plt.close(fig)

    fig, axes = plt.subplots(1, 2, figsize=(9.0, 3.8), sharey=True)
    for ax, metric, label in zip(axes, ("control_effort", "torque_total_variation"),
                                 ("p95 control effort ∫‖τ‖² dt [N²·m²·s]",
                                  "p95 torque total variation [N·m] (chattering)"),
                                 strict=True):  # fmt: skip
        for e in entries:
            x = e["holdout"]["metrics"].get(metric, {}).get("p95")
            y = e["holdout"]["value"][0]
            if x is None or y is None:
                continue
            ax.scatter([x], [y], marker="o" if e["holdout"]["feasible"] else "x")
            ax.annotate(e["name"], (x, y), fontsize=8, xytext=(3, 3), textcoords="offset points")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.xaxis.set_minor_formatter(NullFormatter())  # a decade's minor labels overlap
        ax.set_xlabel(label)
    axes[0].set_ylabel(board["label"])
    fig.suptitle("error against effort and chattering (x: breaks a constraint)", fontsize=10)
    fig.tight_layout()
    fig.savefig(out / FIGURES[1], dpi=110)
    plt.close(fig)
    return list(FIGURES)


def _table(board: dict[str, Any], out: Path) -> str:
    import pyarrow as pa  # type: ignore[import-untyped]
    import pyarrow.parquet as pq  # type: ignore[import-untyped]

    columns: dict[str, list[Any]] = {"entry": [], "rank": [], "plant": [], "objective": []}
    metrics = sorted({m for e in board["entries"] for m in e["per_plant"] if m != "objective"})
    columns |= {m: [] for m in metrics}
    for e in board["entries"]:
        per = e["per_plant"]
        for j, value in enumerate(per["objective"]):
            columns["entry"].append(e["name"])
            columns["rank"].append(e["rank"])
            columns["plant"].append(j)
            columns["objective"].append(value)
            for m in metrics:
                columns[m].append(per[m][j] if m in per else None)
    partial = out / f".holdout.parquet.partial-{os.getpid()}"
    pq.write_table(pa.table(columns), partial)
    os.replace(partial, out / "holdout.parquet")
    return "holdout.parquet"


def _html(board: dict[str, Any], out: Path) -> None:
    from robustarm.output.report.html import heading, join, media, paragraph, table, write_page

    header, rows = _rows(board)
    body = join([
        heading(1, f"League {board['name']}"),
        paragraph(board["notes"]),
        paragraph(f"Objective: {board['objective']}, on {board['holdout']} hold-out plants; "
                  f"{board['trials']} trials for each tuned entry on {board['samples']} tuning "
                  f"plants (seed {board['seed']})."),
        table(header, rows),
        paragraph("Constraints: " + ("; ".join(board["constraints"]) or "none") + "."),
        *(media(out / f, f) for f in FIGURES),
    ])  # fmt: skip
    write_page(out / "leaderboard.html", f"League {board['name']}", body, force=True)


def write_board(file: LeagueFile, tuning: TuningFile, records: list[dict[str, Any]], out: Path,
                *, plants: int, holdout: int) -> tuple[dict[str, Any], list[str]]:  # fmt: skip
    """Rank the entries and write the leaderboard's files (``tuning``: any entry's, for the
    shared part; ``plants``, ``holdout``: how many tuning and hold-out plants, every point of
    the campaign counted); the board and the files' names."""
    objective = tuning.objectives[0]
    entries = ranked(records)
    board: dict[str, Any] = {
        "name": file.name,
        "notes": file.notes,
        "objective": objective.statement(),
        "metric": objective.metric,
        "label": f"{objective.statistic} of {objective.metric} [{METRICS[objective.metric][1]}]",
        "constraints": [c.statement() for c in tuning.constraints],
        "samples": plants,
        "holdout": holdout,
        "seed": tuning.seed,
        "trials": tuning.trials,
        "winner": entries[0]["name"],
        "entries": entries,
    }
    written = _figures(board, out)
    written.append(_table(board, out))
    partial = out / f".league.json.partial-{os.getpid()}"
    partial.write_text(json_text(board), encoding="utf-8")
    os.replace(partial, out / "league.json")
    (out / ".leaderboard.md.partial").write_text(_markdown(board), encoding="utf-8")
    os.replace(out / ".leaderboard.md.partial", out / "leaderboard.md")
    _html(board, out)
    return board, [*written, "league.json", "leaderboard.md", "leaderboard.html"]
