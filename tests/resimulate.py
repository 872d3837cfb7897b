"""Test helper: re-simulate a command's ``best_design.toml`` as a user would."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from click.testing import CliRunner

from ankleopt.cli import main


def resimulated_summary(out: Path, folder: Path) -> dict[str, Any]:
    """``ankleopt simulate --design OUT/best_design.toml --out FOLDER``: it must succeed; its
    ``summary.json``."""
    sim = CliRunner().invoke(main, ["simulate", "--design", str(out / "best_design.toml"),
                                    "--out", str(folder)])
    assert sim.exit_code == 0, sim.output
    return json.loads((folder / "summary.json").read_text())
