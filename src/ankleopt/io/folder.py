"""Transactional output folders: a command's results appear complete, or not at all.

:func:`output_folder` gives a command a fresh sibling folder ``.<name>.partial`` to write
into, and moves it over ``<name>`` only when the command has finished. After any error or
interruption the output folder holds exactly what it held before: the previous complete
results, or nothing. The folder is checked before any work starts (a file in the way, a parent
that cannot be created or written, a folder holding files ankleopt did not write), so a bad
``--out`` fails at once.

Every folder written this way carries a marker file, :data:`MARKER`, so that a later run may
replace it; a non-empty folder without the marker is replaced only when every entry in it is a
name ankleopt writes (:data:`OUTPUT_NAMES`: results of an earlier version), never when it
holds anything else (it may hold the user's own files).
"""

from __future__ import annotations

import fnmatch
import json
import os
import shutil
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from ankleopt.errors import AnkleoptError

#: Marker file of a folder written by ankleopt (JSON: what wrote it).
MARKER = ".ankleopt-output"

#: The names ankleopt's commands write (``fnmatch`` patterns). A folder without the marker
#: whose every entry matches one of them is results of an earlier version, and may be replaced.
OUTPUT_NAMES = (
    "report.html", "summary.json", "curves.csv", "stiffness_scan.*", "fig6_link_angles.*",
    "fig7_*.*", "fig8_*.*", "fig9_*.*", "motor_*.*", "timeseries.csv", "resolved_design.json",
    "actuator.*", "best_design.toml", "pareto.*", "comparison.*", "optimization.json",
    "codesign.json", "checkpoints", "kinematics.csv", "kinematics_methods.*", "mechanism.*",
    "gait_cycle*.*", "transmission.*",
)


class OutputFolderError(AnkleoptError, OSError):
    """An output folder that cannot be used: not creatable, not writable, not ours."""


def partial_folder(out: str | os.PathLike[str]) -> Path:
    """The sibling folder an unfinished run writes into: ``<parent>/.<name>.partial``."""
    out = Path(out)
    return out.parent / f".{out.name}.partial"


def _describe(error: OSError) -> str:
    return error.strerror or str(error)


def _ours(folder: Path) -> bool:
    """Whether ``folder`` holds results of ankleopt: its marker, or only names it writes."""
    if (folder / MARKER).is_file():
        return True
    return all(any(fnmatch.fnmatchcase(entry.name, pattern) for pattern in OUTPUT_NAMES)
               for entry in folder.iterdir())


def check_output_folder(out: str | os.PathLike[str]) -> Path:
    """Refuse, with one line, an output folder that cannot receive results.

    Raises
    ------
    OutputFolderError
        When ``out`` is a file, sits under a file, cannot be created or written, or is a
        non-empty folder that ankleopt did not write.
    """
    out = Path(os.path.abspath(out))
    here = Path.cwd().resolve()
    if out.resolve() == here or out.resolve() in here.parents:
        raise OutputFolderError(f"--out {out} is the current folder or one above it; "
                                f"choose a sub-folder, e.g. --out results")
    if out.exists() and not out.is_dir():
        raise OutputFolderError(f"--out {out} is a file, not a folder; choose a folder")
    if out.is_dir() and any(out.iterdir()) and not _ours(out):
        raise OutputFolderError(
            f"--out {out} is a folder that ankleopt did not write (it holds other files); "
            f"choose a new or empty folder, or one written by ankleopt")
    blocking = next((p for p in out.parents if p.exists() and not p.is_dir()), None)
    if blocking is not None:
        raise OutputFolderError(f"--out {out}: {blocking} is a file, not a folder")
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputFolderError(f"--out {out}: cannot create its parent folder "
                                f"{out.parent}: {_describe(exc)}") from None
    return out


@contextmanager
def output_folder(out: str | os.PathLike[str], *, command: str = "",
                  keep_on_interrupt: bool = False,
                  reuse_partial: bool = False) -> Iterator[Path]:
    """Write a command's results into a fresh folder, then move it over ``out``.

    Parameters
    ----------
    out : path
        The output folder (``--out``).
    command : str
        The command line, recorded in the marker file.
    keep_on_interrupt : bool
        On Ctrl-C keep the unfinished folder (``.<name>.partial``) for a later ``--resume``;
        otherwise it is removed. On any other error it is removed.
    reuse_partial : bool
        Continue in an existing ``.<name>.partial`` (``--resume``) instead of starting empty.

    Yields
    ------
    Path
        The folder to write into.

    Raises
    ------
    OutputFolderError
        Before any work, when ``out`` cannot receive results (see
        :func:`check_output_folder`).
    """
    out = check_output_folder(out)
    work = partial_folder(out)
    try:
        if work.exists() and not reuse_partial:
            shutil.rmtree(work)
        work.mkdir(exist_ok=True)
        probe = work / ".write-test"
        probe.write_bytes(b"")
        probe.unlink()
    except OSError as exc:
        raise OutputFolderError(f"--out {out}: cannot write in {out.parent}: "
                                f"{_describe(exc)}") from None
    try:
        yield work
        (work / MARKER).write_text(json.dumps({"written_by": "ankleopt", "command": command})
                                   + "\n", encoding="utf-8")
    except KeyboardInterrupt:
        if not keep_on_interrupt:
            shutil.rmtree(work, ignore_errors=True)
        raise
    except BaseException:
        shutil.rmtree(work, ignore_errors=True)
        raise
    _replace(work, out)


def _replace(work: Path, out: Path) -> None:
    """Move ``work`` over ``out``; the previous ``out`` is removed only once ``work`` is there.
    """
    old = out.parent / f".{out.name}.old-{os.getpid()}"
    try:
        if out.exists():
            os.replace(out, old)
        os.replace(work, out)
    except OSError as exc:
        if old.exists() and not out.exists():
            os.replace(old, out)
        raise OutputFolderError(f"--out {out}: cannot move the results into place: "
                                f"{_describe(exc)}") from None
    shutil.rmtree(old, ignore_errors=True)


__all__ = ["MARKER", "OutputFolderError", "check_output_folder", "output_folder",
           "partial_folder"]
