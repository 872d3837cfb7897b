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
trial; a CSV holds one foot, ``"right"`` unless given. ``cycle`` defaults to ``"all"``.
File names are relative to the manifest. See ``docs/trials.md``.

A folder or a glob: each ``.csv`` is a trial (label: its name without ``.csv``), and each
``<name>_IK.mot`` is one with ``<name>_grf.mot`` and ``<name>_ID.sto`` from its folder (label:
``<name>``); an OpenSim file that belongs to no trial is an error of its own. Other files in a
folder are not gait data and are skipped (``README.md``, setup files); a glob that matches
one is an error naming it.
"""

from __future__ import annotations

import csv
import glob as globbing
import math
import os
import re
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal, cast

from pydantic import Field, create_model

from ankleopt.design_file import GAIT
from ankleopt.errors import AnkleoptError, DesignError, GaitDataError
from ankleopt.gait import GaitCycle
from ankleopt.io.toml import ALTERNATIVE_UNITS, Section, read_toml, section_model, validate_section
from ankleopt.simulation import GaitSource

__all__ = [
    "BUNDLED_SETS",
    "BUNDLED_TRIALS_DIRECTORY",
    "MANIFEST_SCHEMA_VERSION",
    "ManifestError",
    "TrialCycle",
    "TrialError",
    "TrialSet",
    "TrialSpec",
    "load_trial_set",
    "read_manifest",
]

Side = Literal["right", "left"]
PathLike = str | os.PathLike[str]

#: Version of the TOML manifest (``schema_version = 1``; a CSV manifest has none).
MANIFEST_SCHEMA_VERSION = 1

#: Folder of the bundled trial sets other than subject01 (one sub-folder per set).
BUNDLED_TRIALS_DIRECTORY = Path(__file__).resolve().parent / "data"

#: The bundled sets by name: a manifest inside the package, or ``None`` for subject01 (the
#: bundled OpenSim trial, ``ankleopt/data/gait``).
BUNDLED_SETS: dict[str, Path | None] = {
    "schwartz2008": BUNDLED_TRIALS_DIRECTORY / "schwartz2008" / "manifest.toml",
    "subject01": None,
}

_OPENSIM_SUFFIXES = (".mot", ".sto")
_GLOB_CHARACTERS = re.compile(r"[*?\[]")


class ManifestError(DesignError):
    """A manifest that cannot be read: syntax, an unknown key or column, a value out of range,
    a duplicate label, a source that is neither a file, a folder, a glob nor a bundled set."""


# --------------------------------------------------------------------------------------------
# What a trial set holds
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class TrialCycle:
    """One cycle of one trial.

    Attributes
    ----------
    label : str
        Unique in its set: ``"<trial>/<side>/cycle<k>"``.
    trial : str
        The trial's label.
    side : {"right", "left"}
        The leg.
    speed : float or None
        Walking speed [m/s], when the manifest states it.
    gait : GaitCycle
        The cycle.
    cycle : int
        Its number in the trial's record (from 0).
    file : str or None
        The trial's main file (None: the bundled subject01).
    """

    label: str
    trial: str
    side: Side
    speed: float | None
    gait: GaitCycle
    cycle: int = 0
    file: str | None = None


@dataclass(frozen=True)
class TrialError:
    """A trial (or one side of it) whose data could not be used.

    Attributes
    ----------
    trial : str
        The trial's label.
    file : str
        The file named as the cause (the trial's main file, or ``"(bundled)"``).
    message : str
        What is wrong, one line (the loader's error: it names the file, column and row).
    side : str or None
        The side that failed, when only one did.
    """

    trial: str
    file: str
    message: str
    side: str | None = None

    def __str__(self) -> str:
        where = self.trial if self.side is None else f"{self.trial}/{self.side}"
        return f"{where}: {self.message}"


@dataclass(frozen=True)
class TrialSpec:
    """One trial as a manifest, folder or bundled set describes it: its gait source(s).

    Attributes
    ----------
    label : str
        Unique in its set.
    source : GaitSource
        The files and options (its ``side`` is the first of :attr:`sides`).
    sides : tuple of {"right", "left"}
        The sides to load.
    speed : float or None
        [m/s].
    where : str
        Where it is declared (``manifest.toml: [[trials]] #2``), for messages.
    """

    label: str
    source: GaitSource
    sides: tuple[Side, ...]
    speed: float | None = None
    where: str = ""

    @property
    def file(self) -> str:
        """The main file, as errors name it."""
        return self.source.path if self.source.path is not None else "(bundled subject01)"


@dataclass(frozen=True)
class TrialSet:
    """Every cycle of a set of trials, and every trial that could not be used.

    Attributes
    ----------
    cycles : tuple of TrialCycle
        In order: trials as declared, right before left, cycles in record order.
    errors : tuple of TrialError
        One per trial (or side) that failed, in the same order.
    source : str
        What was loaded (the manifest, folder or glob as given, or the bundled set's name).
    trials : tuple of TrialSpec
        The trials declared.
    description : str
        The manifest's ``description`` (empty if none).
    """

    cycles: tuple[TrialCycle, ...]
    errors: tuple[TrialError, ...]
    source: str
    trials: tuple[TrialSpec, ...] = ()
    description: str = ""

    def __len__(self) -> int:
        return len(self.cycles)

    @property
    def labels(self) -> tuple[str, ...]:
        """The cycles' labels, in order."""
        return tuple(c.label for c in self.cycles)

    def cycle(self, label: str) -> TrialCycle:
        """The cycle labelled ``label``.

        Raises
        ------
        KeyError
            Naming the labels there are.
        """
        for c in self.cycles:
            if c.label == label:
                return c
        raise KeyError(f"no cycle {label!r} in {self.source}; cycles: {', '.join(self.labels)}")


# --------------------------------------------------------------------------------------------
# The manifest's schema: the [gait] keys, each optional, plus label and speed
# --------------------------------------------------------------------------------------------

_GAIT_FIELDS = section_model(GAIT).model_fields
_PATH_KEYS = tuple(p.key for p in GAIT.params if p.path)
_TEXT_KEYS = ("label", *_PATH_KEYS, "side")


def _trial_fields(*, with_label: bool) -> dict[str, Any]:
    fields: dict[str, Any] = {}
    for p in GAIT.params:
        assert isinstance(p.key, str)  # no point keys in [gait]
        if p.key == "file" and not with_label:
            continue
        kind: Any = _GAIT_FIELDS[p.key].annotation
        if p.key == "side":
            kind = Literal["right", "left", "both"]
        fields[p.key] = (kind | None, Field(None, ge=p.ge, gt=p.gt, le=p.le,
                                            description=f"[{p.unit}] GaitSource.{p.field}"))
    fields["speed_m_s"] = (float | None, Field(None, gt=0, le=20,
                                               description="[m/s] walking speed"))
    if with_label:
        fields["label"] = (str | None, Field(None, min_length=1))
    return fields


TrialSection = create_model("TrialSection", __base__=Section, **_trial_fields(with_label=True))
DefaultsSection = create_model("DefaultsSection", __base__=Section,
                               **_trial_fields(with_label=False))
ManifestFile = create_model(
    "ManifestFile", __base__=Section, schema_version=(int, ...),
    description=(str, ""), defaults=(DefaultsSection, Field(default_factory=DefaultsSection)),
    trials=(list[TrialSection], ...))

#: Every key a trial accepts (SI spelling), and the alternative spellings the units allow.
MANIFEST_KEYS: tuple[str, ...] = tuple(TrialSection.model_fields)


def _accepted(key: str) -> bool:
    if key in TrialSection.model_fields:
        return True
    return any(key.endswith(suffix) and key[: -len(suffix)] + si in TrialSection.model_fields
               for suffix, (si, _) in ALTERNATIVE_UNITS.items())


def _options(section: Any, base: Path) -> dict[str, Any]:
    """The GaitSource arguments a validated trial (or defaults) section gives, paths resolved;
    ``label``, ``speed`` and ``side`` (which may be "both") under their own names."""
    out: dict[str, Any] = {}
    for p in GAIT.params:
        assert isinstance(p.key, str)
        value = getattr(section, p.key, None)
        if value is None:
            continue
        if p.path:
            path = Path(value)
            value = str(path if path.is_absolute() else (base / path).resolve())
        out[p.field] = value
    if section.speed_m_s is not None:
        out["speed"] = section.speed_m_s
    if getattr(section, "label", None) is not None:
        out["label"] = section.label
    return out


def _spec(options: Mapping[str, Any], label: str, where: str) -> TrialSpec:
    """A trial from merged options (defaults, then the trial's own)."""
    arguments = {k: v for k, v in options.items() if k not in ("label", "speed", "side")}
    arguments.setdefault("cycle", "all")
    path = arguments.get("path")
    opensim = path is None or Path(path).suffix.lower() in _OPENSIM_SUFFIXES
    side = options.get("side") or ("both" if opensim else "right")
    sides: tuple[Side, ...] = ("right", "left") if side == "both" else (cast(Side, side),)
    try:
        source = GaitSource(side=sides[0], spelling="design", **arguments)
    except AnkleoptError as exc:
        raise ManifestError(f"{where}: {exc}") from None
    return TrialSpec(label=label, source=source, sides=sides, speed=options.get("speed"),
                     where=where)


def _unique(specs: list[TrialSpec], where: str) -> tuple[TrialSpec, ...]:
    seen: dict[str, str] = {}
    for s in specs:
        if s.label in seen:
            raise ManifestError(f"{where}: trial label {s.label!r} is used twice ({seen[s.label]}"
                                f" and {s.where}); labels must be unique")
        if "/" in s.label:
            raise ManifestError(f"{s.where}: label = {s.label!r} must not contain '/' (cycle "
                                f"labels are '<trial>/<side>/cycle<k>')")
        seen[s.label] = s.where
    if not specs:
        raise ManifestError(f"{where}: declares no trial")
    return tuple(specs)


def _default_label(path: str | None) -> str:
    if path is None:
        return "subject01"
    name = Path(path).name
    stem = Path(path).stem
    return stem[:-3] if stem.lower().endswith("_ik") and name.lower().endswith(".mot") else stem


def _read_toml_manifest(path: Path, defaults: Mapping[str, Any]) -> tuple[tuple[TrialSpec, ...],
                                                                          str]:
    data = read_toml(path)
    version = data.get("schema_version")
    if version is None:
        raise ManifestError(f"{path}: missing 'schema_version' (this ankleopt reads "
                            f"schema_version = {MANIFEST_SCHEMA_VERSION})")
    if version != MANIFEST_SCHEMA_VERSION or type(version) is not int:
        raise ManifestError(f"{path}: schema_version = {version!r} is not supported; this "
                            f"ankleopt reads schema_version = {MANIFEST_SCHEMA_VERSION}")
    try:
        manifest: Any = validate_section(ManifestFile, data, str(path))
    except DesignError as exc:
        raise ManifestError(str(exc)) from None
    common = {**defaults, **_options(manifest.defaults, path.parent)}
    specs = []
    for i, trial in enumerate(manifest.trials):
        where = f"{path}: [[trials]] #{i + 1}"
        own = _options(trial, path.parent)
        if "path" not in own:
            raise ManifestError(f"{where}: file is required (the trial's gait data, relative "
                                f"to the manifest)")
        options = {**common, **own}
        specs.append(_spec(options, own.get("label") or _default_label(own["path"]), where))
    return _unique(specs, str(path)), manifest.description


_INTEGER = re.compile(r"[+-]?\d+")


def _cell(key: str, text: str) -> Any:
    """A CSV cell as the TOML value it stands for: text for labels, files and sides."""
    if key in _TEXT_KEYS:
        return text
    if _INTEGER.fullmatch(text):
        return int(text)
    try:
        return float(text)
    except ValueError:
        return text


def _read_csv_manifest(path: Path, defaults: Mapping[str, Any]) -> tuple[TrialSpec, ...]:
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ManifestError(f"{path}: no such file") from None
    except UnicodeDecodeError:
        raise ManifestError(f"{path}: not UTF-8 text; save the manifest as UTF-8") from None
    except OSError as exc:
        raise ManifestError(f"{path}: cannot be read: {exc.strerror or exc}") from None
    lines = [(n, line) for n, line in enumerate(text.splitlines(), 1)
             if line.strip() and not line.lstrip().startswith("#")]
    if not lines:
        raise ManifestError(f"{path}: empty manifest (a header row with 'file', then one row "
                            f"per trial)")
    rows = list(csv.reader([line for _, line in lines]))
    header = [h.strip() for h in rows[0]]
    for column in header:
        if not _accepted(column):
            raise ManifestError(f"{path}: column '{column}': unknown column (check the "
                                f"spelling and the unit suffix); columns: "
                                f"{', '.join(MANIFEST_KEYS)} (lengths also _mm, angles _deg)")
    if len(set(header)) != len(header):
        raise ManifestError(f"{path}: a column appears twice in the header {header}")
    if "file" not in header:
        raise ManifestError(f"{path}: no 'file' column: a manifest names each trial's gait "
                            f"data file (header e.g. 'label,file,body_mass_kg,speed_m_s')")
    specs = []
    for (line, _), row in zip(lines[1:], rows[1:], strict=True):
        where = f"{path}: line {line}"
        if len(row) != len(header):
            raise ManifestError(f"{where}: {len(row)} cells, the header has {len(header)}")
        data = {k: _cell(k, v.strip()) for k, v in zip(header, row, strict=True) if v.strip()}
        try:
            section = validate_section(TrialSection, data, where)
        except DesignError as exc:
            raise ManifestError(str(exc)) from None
        own = _options(section, path.parent)
        if "path" not in own:
            raise ManifestError(f"{where}: file is empty (the trial's gait data, relative to "
                                f"the manifest)")
        specs.append(_spec({**defaults, **own}, own.get("label") or _default_label(own["path"]),
                           where))
    return _unique(specs, str(path))


def read_manifest(path: PathLike, *, defaults: Mapping[str, Any] | None = None
                  ) -> tuple[TrialSpec, ...]:
    """The trials a TOML or CSV manifest declares (no data read yet).

    Parameters
    ----------
    path : path-like
        ``.toml`` (``schema_version = 1``, ``[defaults]``, ``[[trials]]``) or ``.csv``
        (header row of keys, one row per trial; ``#`` lines are comments).
    defaults : mapping, optional
        :class:`~ankleopt.simulation.GaitSource` arguments for every trial, under the
        manifest's own (e.g. ``{"samples": 500}``).

    Raises
    ------
    ManifestError
        Naming the file, the trial (table number or line), the key and the value.
    """
    path = Path(path)
    if path.suffix.lower() == ".toml":
        return _read_toml_manifest(path, defaults or {})[0]
    if path.suffix.lower() == ".csv":
        return _read_csv_manifest(path, defaults or {})
    raise ManifestError(f"{path}: a manifest is a .toml or a .csv file")


# --------------------------------------------------------------------------------------------
# Folders and globs
# --------------------------------------------------------------------------------------------


def _partner(ik: Path, ending: str) -> Path | None:
    prefix = ik.name[: -len("_ik.mot")]
    wanted = (prefix + ending).lower()
    for candidate in sorted(ik.parent.iterdir()):
        if candidate.name.lower() == wanted:
            return candidate
    return None


def _scan(files: Iterable[Path], defaults: Mapping[str, Any], *, strict: bool, where: str
          ) -> tuple[tuple[TrialSpec, ...], tuple[TrialError, ...]]:
    """Trials among ``files``: each CSV, each IK ``.mot`` with its GRF and ID files."""
    files = sorted(set(files))
    specs: list[TrialSpec] = []
    errors: list[TrialError] = []
    claimed: set[Path] = set()
    iks = [f for f in files if f.name.lower().endswith("_ik.mot")]
    for ik in iks:
        forces, moments = _partner(ik, "_grf.mot"), _partner(ik, "_id.sto")
        label = _default_label(str(ik))
        claimed.update(p for p in (ik, forces, moments) if p is not None)
        missing = [name for name, p in (("_grf.mot", forces), ("_ID.sto", moments)) if p is None]
        if missing:
            errors.append(TrialError(label, str(ik), f"{ik}: no "
                                     f"{' and no '.join(label + m for m in missing)} next to it"
                                     f" (an OpenSim trial is <name>_IK.mot, <name>_grf.mot and "
                                     f"<name>_ID.sto)"))
            continue
        specs.append(_spec({**defaults, "path": str(ik), "forces": str(forces),
                            "moments": str(moments)}, label, str(ik)))
    for f in files:
        if f in claimed:
            continue
        suffix = f.suffix.lower()
        if suffix == ".csv":
            specs.append(_spec({**defaults, "path": str(f)}, f.stem, str(f)))
        elif suffix in _OPENSIM_SUFFIXES:
            errors.append(TrialError(f.stem, str(f), f"{f}: an OpenSim file that belongs to no "
                                     f"trial (an OpenSim trial is <name>_IK.mot with "
                                     f"<name>_grf.mot and <name>_ID.sto)"))
        elif strict:
            errors.append(TrialError(f.stem, str(f), f"{f}: not gait data (a trial is a .csv, "
                                     f"or an OpenSim <name>_IK.mot with its _grf.mot and "
                                     f"_ID.sto)"))
    labels: dict[str, int] = {}
    for s in specs:
        labels[s.label] = labels.get(s.label, 0) + 1
    specs = [s if labels[s.label] == 1 else TrialSpec(
        label=Path(s.file).name, source=s.source, sides=s.sides, speed=s.speed, where=s.where)
        for s in specs]
    if not specs and not errors:
        raise ManifestError(f"{where}: holds no gait data (.csv, or <name>_IK.mot with "
                            f"<name>_grf.mot and <name>_ID.sto)")
    return tuple(specs), tuple(errors)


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
            return (_spec({**defaults}, "subject01", "bundled subject01"),), (), text, \
                "OpenSim example subject01 (bundled)"
        specs, description = _read_toml_manifest(manifest, defaults)
        return specs, (), text, description
    path = Path(text)
    if path.is_dir():
        specs, errors = _scan(path.iterdir(), defaults, strict=False, where=text)
        return specs, errors, text, ""
    if path.is_file():
        if path.suffix.lower() == ".toml":
            specs, description = _read_toml_manifest(path, defaults)
            return specs, (), text, description
        if path.suffix.lower() == ".csv":
            return _read_csv_manifest(path, defaults), (), text, ""
        raise ManifestError(f"{text}: a trial set is a manifest (.toml or .csv), a folder, a "
                            f"glob or a bundled set ({', '.join(BUNDLED_SETS)})")
    if _GLOB_CHARACTERS.search(text):
        matches = [Path(m) for m in sorted(globbing.glob(text)) if Path(m).is_file()]
        if not matches:
            raise ManifestError(f"{text}: the glob matches no file")
        specs, errors = _scan(matches, defaults, strict=True, where=text)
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
