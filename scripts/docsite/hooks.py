"""MkDocs hooks (``hooks:`` in mkdocs.yml): the generated pages and the figures robustarm draws.

When the site is built, robustarm itself writes

- the command-line reference, from ``robustarm.cli.build_parser()``;
- the experiment- and campaign-file references, from the schema dataclasses;
- the Python API pages, one per package ``__all__`` (rendered by mkdocstrings);
- the study's figures, drawn by :func:`robustarm.workflows.reproduce.draw_figure`, the function
  ``robustarm reproduce`` draws them with (warm: about 8 s for the dozen on 2 cores), and the
  output of ``robustarm derive two_link``.

A page names a figure as ``![...](figures/fig3_10.png)`` under ``study/``; the figures drawn are
those of :data:`FIGURES`, and a page that names another fails the strict build.
"""

from __future__ import annotations

import contextlib
import io
import os
import sys
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[2]
for entry in (ROOT / "src", ROOT / "scripts"):  # the worktree's code, installed or not
    if str(entry) not in sys.path:
        sys.path.insert(0, str(entry))

from docsite.api_reference import api_pages  # noqa: E402
from docsite.cli_reference import cli_reference  # noqa: E402
from docsite.schema_reference import (  # noqa: E402
    campaign_file_reference,
    experiment_file_reference,
)

# The seed's figures the study pages show (robustarm reproduce --list names them all).
FIGURES = (
    "fig3_2",
    "fig3_3",
    "fig3_5",
    "fig3_7",
    "fig3_10",
    "fig3_11",
    "fig3_14",
    "fig3_15",
    "fig3_16",
    "fig3_17",
    "fig3_18",
    "fig3_19",
    "fig4_5",
    "fig4_7",
)
DPI = 80  # the site's figures: about 30–100 kB each


def _figures() -> dict[str, bytes]:
    os.environ.setdefault("MPLBACKEND", "Agg")
    os.environ.setdefault("TQDM_DISABLE", "1")
    from robustarm.workflows.reproduce import draw_figure

    runs: dict[str, Any] = {}
    out = {}
    for name in FIGURES:
        fig, _ = draw_figure(name, runs)
        buffer = io.BytesIO()
        fig.savefig(buffer, format="png", dpi=DPI)
        out[f"study/figures/{name}.png"] = buffer.getvalue()
        import matplotlib.pyplot as plt

        plt.close(fig)
    return out


def _command_output(argv: list[str]) -> str:
    from robustarm.cli import main

    buffer = io.StringIO()
    with contextlib.redirect_stdout(buffer):
        main(argv)
    return buffer.getvalue()


def _derive_page() -> str:
    text = _command_output(["derive", "two_link"])
    return (
        "# `robustarm derive two_link`, as the site was built\n\n"
        "The seed's two-link arm with its motors (§2.2), derived by the Lagrange formulation "
        "with sympy; the same model robustarm simulates in closed form "
        "([Chapter 2: models](models.md)).\n\n```text\n" + text + "```\n"
    )


def generated_pages() -> dict[str, str]:
    """Page path → Markdown of every generated page (the tests read these too)."""
    from robustarm.cli import build_parser

    return {
        "reference/cli.md": cli_reference(build_parser()),
        "reference/experiment-file.md": experiment_file_reference(),
        "reference/campaign-file.md": campaign_file_reference(),
        **api_pages(),
    }


def on_config(config: Any) -> Any:
    """Put the generated API pages under Reference › Python API."""
    pages = sorted(p for p in api_pages() if p != "reference/api/index.md")
    for section in config["nav"]:
        if isinstance(section, dict) and "Reference" in section:
            for i, item in enumerate(section["Reference"]):
                if isinstance(item, dict) and "Python API" in item:
                    section["Reference"][i] = {"Python API": ["reference/api/index.md", *pages]}
    return config


def on_files(files: Any, config: Any) -> Any:
    from mkdocs.structure.files import File

    generated: dict[str, str | bytes] = {
        **generated_pages(),
        "study/derive.md": _derive_page(),
        **_figures(),
    }
    for path, content in generated.items():
        existing = files.get_file_from_path(path)
        if existing is not None:
            files.remove(existing)
        files.append(File.generated(config, path, content=content))
    return files
