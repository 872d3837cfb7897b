"""Manifests (TOML, CSV), folders and globs: the trials a source declares, no data read.

The keys, their units and the errors: the package docstring (:mod:`ankleopt.trials`) and
``docs/trials.md``.
"""

from __future__ import annotations

import csv
import re
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any, Literal, cast

from pydantic import Field, create_model

from ankleopt.design_file import GAIT
from ankleopt.errors import AnkleoptError, DesignError
from ankleopt.io.toml import ALTERNATIVE_UNITS, Section, read_toml, section_model, validate_section
from ankleopt.simulation import GaitSource
from ankleopt.trials.sets import ManifestError, PathLike, Side, TrialError, TrialSpec

__all__ = ["MANIFEST_KEYS", "MANIFEST_SCHEMA_VERSION", "read_manifest"]

#: Version of the TOML manifest (``schema_version = 1``; a CSV manifest has none).
MANIFEST_SCHEMA_VERSION = 1

_OPENSIM_SUFFIXES = (".mot", ".sto")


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


def trial_spec(options: Mapping[str, Any], label: str, where: str) -> TrialSpec:
    """A trial from merged options (defaults, then the trial's own)."""
    arguments = {k: v for k, v in options.items() if k not in ("label", "speed", "side")}
    arguments.setdefault("cycle", "all")
    path = arguments.get("path")
    opensim = path is None or Path(path).suffix.lower() in _OPENSIM_SUFFIXES
    side = options.get("side") or ("both" if opensim else "right")
    if side == "both" and not opensim:
        raise ManifestError(f"{where}: side = 'both' for {Path(path or '').name}: a CSV holds "
                            f"one foot; give side = 'right' or 'left' (one trial per foot)")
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


def read_toml_manifest(path: Path, defaults: Mapping[str, Any]) -> tuple[tuple[TrialSpec, ...],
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
        specs.append(trial_spec(options, own.get("label") or _default_label(own["path"]), where))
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


def read_csv_manifest(path: Path, defaults: Mapping[str, Any]) -> tuple[TrialSpec, ...]:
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
        label = own.get("label") or _default_label(own["path"])
        specs.append(trial_spec({**defaults, **own}, label, where))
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
        return read_toml_manifest(path, defaults or {})[0]
    if path.suffix.lower() == ".csv":
        return read_csv_manifest(path, defaults or {})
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


def scan(files: Iterable[Path], defaults: Mapping[str, Any], *, strict: bool, where: str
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
        specs.append(trial_spec({**defaults, "path": str(ik), "forces": str(forces),
                            "moments": str(moments)}, label, str(ik)))
    for f in files:
        if f in claimed:
            continue
        suffix = f.suffix.lower()
        if suffix == ".csv":
            specs.append(trial_spec({**defaults, "path": str(f)}, f.stem, str(f)))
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


