"""Loading scenarios (format v1) from a file, a JSON string or a dict."""

from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import Any, Union

from . import _core
from ._core import Scenario, ScenarioError

# Installed with the package from the repository's examples/ (see cpp/CMakeLists.txt).
_EXAMPLES = Path(__file__).resolve().parent / "examples"

ScenarioSource = Union[str, "os.PathLike[str]", dict, Scenario]


def examples() -> list[str]:
    """Names of the built-in example scenarios."""
    return sorted(p.stem for p in _EXAMPLES.glob("*.json"))


def example_path(name: str = "three_obstacles") -> Path:
    """Path of a built-in example scenario file."""
    path = _EXAMPLES / f"{name}.json"
    if not path.is_file():
        raise ScenarioError(f"no built-in example named {name!r} (known: {', '.join(examples())})")
    return path


def _reject_non_finite(value: Any, where: str) -> None:
    # JSON has no NaN or infinity; name the field here rather than fail on a literal later.
    if isinstance(value, float) and not math.isfinite(value):
        raise ScenarioError(f"{where or 'document'}: must be a finite number, got {value!r}")
    if isinstance(value, dict):
        for key, item in value.items():
            _reject_non_finite(item, f"{where}.{key}" if where else str(key))
    elif isinstance(value, (list, tuple)):
        for i, item in enumerate(value):
            _reject_non_finite(item, f"{where}[{i}]")


def _to_plain(value: Any) -> Any:
    """numpy arrays and scalars inside a dict become lists and floats."""
    if hasattr(value, "tolist"):
        return value.tolist()
    if isinstance(value, dict):
        return {k: _to_plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_to_plain(v) for v in value]
    return value


def load_scenario(source: ScenarioSource, **planner_options: Any) -> Scenario:
    """Load and validate a scenario.

    ``source`` is a path to a JSON file, a JSON text (starting with ``{``), a dict in scenario
    format v1, or a Scenario (returned as is unless options are given). Keyword arguments
    override the scenario's ``planner`` block. Raises ScenarioError (a ValueError) naming the
    field and the problem.
    """
    if isinstance(source, Scenario):
        if not planner_options:
            return source
        document = json.loads(source.to_json())
    elif isinstance(source, dict):
        document = _to_plain(source)
    elif isinstance(source, (str, os.PathLike)):
        text = os.fspath(source)
        if text.lstrip().startswith("{"):
            if not planner_options:
                return _core.parse_scenario(text)
            try:
                document = json.loads(text)
            except json.JSONDecodeError as e:
                raise ScenarioError(f"scenario: malformed JSON at line {e.lineno}, column {e.colno}: {e.msg}") from None
        else:
            if not planner_options:
                return _core.load_scenario_file(text)
            try:
                document = json.loads(Path(text).read_text(encoding="utf-8"))
            except OSError as e:
                raise ScenarioError(f"{text}: cannot open the file ({e.strerror})") from None
            except (json.JSONDecodeError, UnicodeDecodeError):
                return _core.load_scenario_file(text)  # the C++ parser words the error
    else:
        raise ScenarioError(f"scenario: expected a path, a JSON string, a dict or a Scenario, got {type(source).__name__}")
    if planner_options:
        if not isinstance(document, dict):
            raise ScenarioError("document: expected an object")
        planner = dict(document.get("planner") or {})
        planner.update(_to_plain(planner_options))
        document = {**document, "planner": planner}
    _reject_non_finite(document, "")
    return _core.parse_scenario(json.dumps(document))
