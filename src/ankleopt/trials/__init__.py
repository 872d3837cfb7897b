"""Trial sets: every cycle of every trial of a study, each a :class:`~ankleopt.gait.GaitCycle`.

:func:`load_trial_set` reads a **manifest** (TOML or CSV: one entry per trial), a **folder**,
a **glob** or a **bundled set** (:data:`BUNDLED_SETS`: ``"schwartz2008"``, the five walking
speeds of Schwartz et al. 2008; ``"subject01"``, the OpenSim example trial) into a
:class:`TrialSet`: every cycle of every trial, both sides where the files hold them, in a
fixed order (the manifest's, then right before left, then the cycles in the record's order),
each with a unique label ``"<trial>/<side>/cycle<k>"``.

A trial whose data cannot be used (a missing file, a bad column, no complete cycle) is a
:class:`TrialError` in :attr:`TrialSet.errors` naming the trial, the file and the cause: it
never stops the other trials, and it is never dropped silently. When no trial loads at all,
:func:`load_trial_set` raises :class:`~ankleopt.errors.GaitDataError` listing every cause.
A manifest that is itself wrong (bad syntax, an unknown key or column, a value out of range,
two trials with one label) is a :class:`ManifestError` before any trial is read: a typo in
a manifest is fixed, not half-run.

Manifest keys (TOML ``[[trials]]`` tables, or CSV columns; ``[defaults]`` in TOML sets any of
them but ``label`` and ``file`` for every trial) are the design file's ``[gait]`` keys with
their units (:data:`ankleopt.design_file.GAIT`: ``file``, ``forces_file``, ``moments_file``,
``side``, ``cycle``, ``samples``, ``cutoff_frequency_Hz``, ``force_threshold_N``,
``body_mass_kg``, ``height_m``, ``floor_height_m`` or ``_mm``, ``pelvis_tilt_rad`` or
``_deg``), plus ``label`` (default: the file's name) and ``speed_m_s`` (the walking speed,
when known). ``side`` may also be ``"both"``: the default for OpenSim files and the bundled
trial; a CSV holds one foot, ``"right"`` unless given (``"both"`` is an error there).
``cycle`` defaults to ``"all"``.
File names are relative to the manifest. See ``docs/trials.md``.

A folder or a glob: each ``.csv`` is a trial (label: its name without ``.csv``), and each
``<name>_IK.mot`` is one with ``<name>_grf.mot`` and ``<name>_ID.sto`` from its folder (label:
``<name>``); an OpenSim file that belongs to no trial is an error of its own. Other files in a
folder are not gait data and are skipped (``README.md``, setup files); a glob that matches
one is an error naming it.
"""

from __future__ import annotations

import glob as globbing
import math
import os
import re
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from ankleopt.errors import AnkleoptError, GaitDataError
from ankleopt.simulation import GaitSource
from ankleopt.trials.manifest import (
    MANIFEST_KEYS,
    MANIFEST_SCHEMA_VERSION,
    read_csv_manifest,
    read_manifest,
    read_toml_manifest,
    scan,
    trial_spec,
)
from ankleopt.trials.sets import (
    ManifestError,
    PathLike,
    TrialCycle,
    TrialError,
    TrialSet,
    TrialSpec,
)

__all__ = [
    "BUNDLED_SETS",
    "BUNDLED_TRIALS_DIRECTORY",
    "MANIFEST_KEYS",
    "MANIFEST_SCHEMA_VERSION",
    "ManifestError",
    "TrialCycle",
    "TrialError",
    "TrialSet",
    "TrialSpec",
    "load_trial_set",
    "read_manifest",
]

#: Folder of the bundled trial sets other than subject01 (one sub-folder per set).
BUNDLED_TRIALS_DIRECTORY = Path(__file__).resolve().parent.parent / "data"

#: The bundled sets by name: a manifest inside the package, or ``None`` for subject01 (the
#: bundled OpenSim trial, ``ankleopt/data/gait``).
BUNDLED_SETS: dict[str, Path | None] = {
    "schwartz2008": BUNDLED_TRIALS_DIRECTORY / "schwartz2008" / "manifest.toml",
    "subject01": None,
}

_GLOB_CHARACTERS = re.compile(r"[*?\[]")


# --------------------------------------------------------------------------------------------
# Loading
# --------------------------------------------------------------------------------------------

_DESIGN_WORDS = (("[subject] body_mass_kg or [gait] body_mass_kg", "body_mass_kg"),
                 ("[subject] height_m or [gait] height_m", "height_m"), ("[gait] ", ""),
                 ("[subject] ", ""))


def _manifest_words(message: str) -> str:
    """A loader's message in the manifest's words (``forces_file``, not ``[gait] forces_file``)."""
    for old, new in _DESIGN_WORDS:
        message = message.replace(old, new)
    return message


def _load_spec(spec: TrialSpec) -> tuple[list[TrialCycle], list[TrialError]]:
    cycles: list[TrialCycle] = []
    errors: list[TrialError] = []
    for side in spec.sides:
        source = GaitSource(**{**_source_arguments(spec.source), "side": side})
        try:
            loaded = source.load_cycles()
        except (AnkleoptError, OSError) as exc:
            errors.append(TrialError(spec.label, spec.file, _manifest_words(str(exc)),
                                     side=side if len(spec.sides) > 1 else None))
            continue
        first = spec.source.cycle if isinstance(spec.source.cycle, int) else 0
        for k, gait in enumerate(loaded, start=first):
            cycles.append(TrialCycle(label=f"{spec.label}/{side}/cycle{k}", trial=spec.label,
                                     side=side, speed=spec.speed, gait=gait, cycle=k,
                                     file=spec.source.path))
    return cycles, errors


def _source_arguments(source: GaitSource) -> dict[str, Any]:
    return {name: getattr(source, name) for name in (
        "path", "forces", "moments", "side", "cycle", "samples", "cutoff_frequency",
        "force_threshold", "body_mass", "height", "floor_height", "pelvis_tilt",
        "fallback_body_mass", "spelling")}


def _specs(source: PathLike, defaults: Mapping[str, Any]
           ) -> tuple[tuple[TrialSpec, ...], tuple[TrialError, ...], str, str]:
    """(the trials, errors found before loading, the source's name, the description)."""
    text = os.fspath(source)
    if isinstance(source, str) and text in BUNDLED_SETS:
        manifest = BUNDLED_SETS[text]
        if manifest is None:
            return (trial_spec({**defaults}, "subject01", "bundled subject01"),), (), text, \
                "OpenSim example subject01 (bundled)"
        specs, description = read_toml_manifest(manifest, defaults)
        return specs, (), text, description
    path = Path(text)
    if path.is_dir():
        specs, errors = scan(path.iterdir(), defaults, strict=False, where=text)
        return specs, errors, text, ""
    if path.is_file():
        if path.suffix.lower() == ".toml":
            specs, description = read_toml_manifest(path, defaults)
            return specs, (), text, description
        if path.suffix.lower() == ".csv":
            return read_csv_manifest(path, defaults), (), text, ""
        raise ManifestError(f"{text}: a trial set is a manifest (.toml or .csv), a folder, a "
                            f"glob or a bundled set ({', '.join(BUNDLED_SETS)})")
    if _GLOB_CHARACTERS.search(text):
        matches = [Path(m) for m in sorted(globbing.glob(text)) if Path(m).is_file()]
        if not matches:
            raise ManifestError(f"{text}: the glob matches no file")
        specs, errors = scan(matches, defaults, strict=True, where=text)
        return specs, errors, text, ""
    raise ManifestError(f"{text}: no such manifest, folder or bundled trial set (bundled: "
                        f"{', '.join(BUNDLED_SETS)}); a glob needs * ? or [")


def load_trial_set(source: PathLike, *, body_mass: float | None = None,
                   height: float | None = None, samples: int | None = None,
                   cutoff_frequency: float | None = None,
                   force_threshold: float | None = None) -> TrialSet:
    """Load every cycle of every trial of a set (see the module docstring).

    Parameters
    ----------
    source : str or path-like
        A manifest (``.toml``, ``.csv``), a folder, a glob (``"data/*.csv"``) or the name
        of a bundled set (:data:`BUNDLED_SETS`: ``"schwartz2008"``, ``"subject01"``).
    body_mass : float, optional
        [kg], for trials whose manifest entry and files state none.
    height : float, optional
        [m], likewise.
    samples : int, optional
        Grid size of every cycle (default the manifest's, else 1000).
    cutoff_frequency : float, optional
        [Hz] low-pass of the angles (default the manifest's, else the loader's 8 Hz).
    force_threshold : float, optional
        [N] vertical-force threshold of the events (default the manifest's, else 20 N).

    Returns
    -------
    TrialSet
        The cycles, and a :class:`TrialError` for every trial (or side) that failed.

    Raises
    ------
    ManifestError
        The source or the manifest itself is wrong (nothing is loaded).
    GaitDataError
        No trial loads: every trial's error, one per line.
    """
    defaults: dict[str, Any] = {}
    for name, value in (("samples", samples), ("cutoff_frequency", cutoff_frequency),
                        ("force_threshold", force_threshold), ("height", height)):
        if value is not None:
            defaults[name] = value
    if body_mass is not None:
        if not (math.isfinite(body_mass) and body_mass > 0):
            raise GaitDataError(f"body_mass must be finite and > 0 kg, got {body_mass}")
        defaults["fallback_body_mass"] = float(body_mass)
    specs, early, name, description = _specs(source, defaults)
    cycles: list[TrialCycle] = []
    errors = list(early)
    for spec in specs:
        found, failed = _load_spec(spec)
        cycles.extend(found)
        errors.extend(failed)
    if not cycles:
        raise GaitDataError(f"{name}: no trial could be loaded: "
                            + "; ".join(str(e) for e in errors))
    return TrialSet(cycles=tuple(cycles), errors=tuple(errors), source=name, trials=specs,
                    description=description)
