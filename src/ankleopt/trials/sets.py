"""What a trial set holds: its cycles, its errors, its trials' declarations."""

from __future__ import annotations

import os
from dataclasses import dataclass, replace
from typing import Literal

from ankleopt.errors import DesignError
from ankleopt.gait import GaitCycle
from ankleopt.simulation import GaitSource

__all__ = ["ManifestError", "PathLike", "Side", "TrialCycle", "TrialError", "TrialSet",
           "TrialSpec"]

Side = Literal["right", "left"]
PathLike = str | os.PathLike[str]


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

    def gait_source(self, label: str) -> GaitSource:
        """The gait source that loads cycle ``label`` alone (its trial's files and options,
        that side and that cycle): a design with it simulates exactly that cycle, and a
        design file with it is self-contained.

        Raises
        ------
        KeyError
            An unknown label, or a set that does not record its trials' sources.
        """
        cycle = self.cycle(label)
        for spec in self.trials:
            if spec.label == cycle.trial:
                return replace(spec.source, side=cycle.side, cycle=cycle.cycle)
        raise KeyError(f"the set {self.source} does not record the source of trial "
                       f"{cycle.trial!r}")
