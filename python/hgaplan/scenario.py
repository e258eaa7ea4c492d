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


#: Nesting accepted in a dict source, as in the C++ parser (format v1 needs 4 levels).
_MAX_DEPTH = 32


def _plain(value: Any, where: str, depth: int = 0) -> Any:
    """A JSON-ready copy of a dict source: numpy arrays and scalars become lists and numbers, and
    what JSON cannot hold (NaN, infinity, sets, objects, deep nesting) is a ScenarioError that
    names the field, rather than a TypeError or RecursionError from json.dumps."""
    place = where or "document"
    if depth > _MAX_DEPTH:
        raise ScenarioError(f"{place}: nesting deeper than {_MAX_DEPTH} levels")
    if hasattr(value, "tolist") and not isinstance(value, (str, bytes)):
        value = value.tolist()
    if isinstance(value, float) and not math.isfinite(value):
        raise ScenarioError(f"{place}: must be a finite number, got {value!r}")
    if value is None or isinstance(value, (bool, int, float)):
        return value
    if isinstance(value, str):
        return _text(value, place)
    if isinstance(value, dict):
        out = {}
        for key, item in value.items():
            if not isinstance(key, str):
                raise ScenarioError(f"{place}: keys must be strings, got {type(key).__name__} {key!r}")
            name = _text(key, place)
            out[name] = _plain(item, f"{where}.{name}" if where else name, depth + 1)
        return out
    if isinstance(value, (list, tuple)):
        return [_plain(item, f"{where}[{i}]", depth + 1) for i, item in enumerate(value)]
    raise ScenarioError(f"{place}: {type(value).__name__} is not a JSON value")


def _text(text: str, where: str) -> str:
    """Text that can cross into C++ as UTF-8 (a str with lone surrogates cannot)."""
    try:
        text.encode("utf-8")
    except UnicodeEncodeError as e:
        raise ScenarioError(f"{where}: text is not valid Unicode ({e.reason} at position {e.start})") from None
    return text


def _shown_path(path: str) -> str:
    # A file name need not be valid Unicode: show undecodable bytes escaped.
    return os.fsencode(path).decode("utf-8", "backslashreplace")


def _read_file(path: str) -> bytes:
    if "\x00" in path:
        raise ScenarioError(f"{_shown_path(path)!r}: cannot open the file (the path has a NUL character)")
    try:
        return Path(path).read_bytes()
    except OSError as e:
        raise ScenarioError(f"{_shown_path(path)}: cannot open the file ({e.strerror})") from None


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
        document = source
    elif isinstance(source, (str, bytes, os.PathLike)):
        text = os.fspath(source)
        if isinstance(text, bytes):
            text = os.fsdecode(text)
        path = None if text.lstrip().startswith("{") else text
        data = _read_file(path) if path is not None else _text(text, "scenario").encode("utf-8")
        try:
            if not planner_options:
                return _core.parse_scenario(data)
            try:
                document = json.loads(data)
            except (json.JSONDecodeError, UnicodeDecodeError):
                return _core.parse_scenario(data)  # raises, worded by the C++ parser
        except ScenarioError as e:
            if path is None:
                raise
            raise ScenarioError(f"{_shown_path(path)}: {e}") from None
    else:
        raise ScenarioError(f"scenario: expected a path, a JSON string, a dict or a Scenario, got {type(source).__name__}")
    if planner_options:
        if not isinstance(document, dict):
            raise ScenarioError("document: expected an object")
        planner = document.get("planner") or {}
        if not isinstance(planner, dict):
            raise ScenarioError("planner: expected an object")
        document = {**document, "planner": {**planner, **planner_options}}
    return _core.parse_scenario(json.dumps(_plain(document, "")))
