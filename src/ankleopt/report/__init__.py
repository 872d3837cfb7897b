"""Reports: one writer per command (files, figures, self-contained HTML). They compute nothing."""


import importlib as _importlib
from pathlib import Path as _Path
from typing import Any as _Any

#: The subpackage's modules, reachable as attributes (imported on first use: figures pull in
#: matplotlib, which ``import ankleopt`` and ``ankleopt --help`` do not need).
_MODULES = frozenset(p.stem for p in _Path(__file__).parent.iterdir()
                     if (p.suffix == ".py" and not p.name.startswith("_"))
                     or (p / "__init__.py").exists())


def __getattr__(name: str) -> _Any:
    if name in _MODULES:
        return _importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
