"""Optional dependencies (the package's extras): one clear error when one is missing.

``import hgaplan`` imports none of them; a feature that needs one imports it through
``require``, which names the extra to install instead of a bare ModuleNotFoundError.
"""

from __future__ import annotations

import importlib
import sys
from types import ModuleType


class MissingExtra(ModuleNotFoundError):
    """An optional dependency of a hgaplan feature is not installed; the message says which
    extra brings it (``pip install hgaplan[plot]``). A ModuleNotFoundError, so code that
    catches ImportError keeps working."""


def require(module: str, extra: str, feature: str, note: str = "") -> ModuleType:
    """``importlib.import_module(module)``, or MissingExtra naming ``feature``, the missing
    module and ``pip install hgaplan[extra]`` (plus ``note``, e.g. about wheels)."""
    try:
        return importlib.import_module(module)
    except ImportError as e:
        missing = getattr(e, "name", None) or module
        python = f"Python {sys.version_info.major}.{sys.version_info.minor}"
        text = (f"{feature} needs {missing!s}, which is not installed for this {python}: "
                f"pip install 'hgaplan[{extra}]'")
        if note:
            text += f" ({note})"
        raise MissingExtra(text, name=missing) from e


__all__ = ["MissingExtra", "require"]
