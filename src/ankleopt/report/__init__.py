"""Reports: one writer per command (files, figures, self-contained HTML). They compute nothing."""

from ankleopt._lazy import lazy_modules as _lazy_modules

#: The subpackage's modules, reachable as attributes (imported on first use).
__getattr__ = _lazy_modules(__name__, __file__)
