"""A package's modules reachable as its attributes, each imported on first use."""

from __future__ import annotations

import importlib
from collections.abc import Callable
from pathlib import Path
from types import ModuleType


def lazy_modules(package: str, init_file: str) -> Callable[[str], ModuleType]:
    """A module ``__getattr__`` (PEP 562) for the package ``package`` whose ``__init__.py`` is
    ``init_file``: its modules and subpackages (not those starting with ``_``) become its
    attributes, imported when first asked for (the report modules pull in matplotlib, which
    ``import ankleopt`` and ``ankleopt --help`` do not need)."""
    folder = Path(init_file).parent
    names = frozenset(p.stem for p in folder.iterdir()
                      if not p.name.startswith("_")
                      and (p.suffix == ".py" or (p / "__init__.py").exists()))

    def __getattr__(name: str) -> ModuleType:
        if name in names:
            return importlib.import_module(f"{package}.{name}")
        raise AttributeError(f"module {package!r} has no attribute {name!r}")

    return __getattr__
