"""Loading a case: a built-in name or a TOML file, defaults filled in, dotted ``--set
section.key=value`` overrides applied, every value checked against ``schema.SCHEMA`` and the
physical checks of ``checks.py``; a bad value raises ``CaseError`` with one line naming the
field, the value and the limit.

Built-in cases are the TOML files of the top-level ``cases/`` folder, which the package
carries as ``taichi_sph.cases`` (pyproject.toml maps it), so an installed wheel has them too.
"""

from __future__ import annotations

import math
import sys
from importlib import resources
from pathlib import Path

from .checks import check_physics
from .schema import SCHEMA, CaseError, Key, defaults

if sys.version_info >= (3, 11):
    import tomllib
else:  # Python 3.10
    import tomli as tomllib


def read_toml(path) -> dict:
    """A TOML file as a dict."""
    return tomllib.loads(Path(path).read_text())


def builtin_cases() -> dict[str, Path]:
    """The built-in cases, by name."""
    folder = resources.files("taichi_sph.cases")
    return {p.name[:-5]: Path(str(p)) for p in folder.iterdir() if p.name.endswith(".toml")}


def resolve_case_path(name_or_path: str) -> Path:
    """A built-in case name (``cases/NAME.toml``) or a path to a TOML file."""
    p = Path(name_or_path)
    if p.suffix == ".toml" or p.exists():
        if not p.is_file():
            raise CaseError(f"case file '{name_or_path}' does not exist")
        return p
    cases = builtin_cases()
    if name_or_path not in cases:
        known = ", ".join(sorted(cases))
        raise CaseError(f"unknown case '{name_or_path}' (built-in cases: {known})")
    return cases[name_or_path]


def _parse_value(text: str):
    """A --set value in TOML syntax (numbers, booleans, lists, quoted strings), else a string."""
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text


def apply_override(cfg: dict, assignment: str) -> None:
    """Apply one ``section.key=value`` override in place."""
    if "=" not in assignment:
        raise CaseError(f"--set '{assignment}': expected section.key=value")
    dotted, text = assignment.split("=", 1)
    parts = dotted.strip().split(".")
    if len(parts) != 2:
        raise CaseError(f"--set '{dotted}': expected section.key (e.g. numerics.dx)")
    section, key = parts
    if section not in SCHEMA or key not in SCHEMA[section]:
        raise CaseError(f"--set '{dotted}': unknown field")
    cfg.setdefault(section, {})[key] = _parse_value(text.strip())


def _check_list(field: str, value, key: Key) -> list:
    """A list key's value: a list of numbers (as floats) or, for items=str, of strings."""
    if key.items is str:
        if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
            raise CaseError(f"field '{field}' = {value!r}: must be a list of names "
                            f"(strings, e.g. [\"g1\", \"g2\"])")
        return list(value)
    if not isinstance(value, list) or not all(
            isinstance(v, (int, float)) and not isinstance(v, bool) for v in value):
        raise CaseError(f"field '{field}' = {value!r}: must be a list of numbers")
    return [float(v) for v in value]


def _check_type(field: str, value, key: Key):
    if key.type is float and isinstance(value, int) and not isinstance(value, bool):
        value = float(value)
    if key.type is list:
        return _check_list(field, value, key)
    if not isinstance(value, key.type) or (key.type is not bool and isinstance(value, bool)):
        raise CaseError(f"field '{field}' = {value!r}: must be of type {key.type.__name__}")
    if key.type in (float, int):
        if not math.isfinite(value):
            raise CaseError(f"field '{field}' = {value!r}: must be a finite number")
        if key.positive and value <= 0:
            raise CaseError(f"field '{field}' = {value!r}: must be > 0 {key.unit}".rstrip())
        if key.lo is not None and value < key.lo:
            raise CaseError(f"field '{field}' = {value!r}: must be >= {key.lo:g} {key.unit}"
                            .rstrip())
        if key.hi is not None and value > key.hi:
            raise CaseError(f"field '{field}' = {value!r}: must be <= {key.hi:g} {key.unit}"
                            .rstrip())
    if key.choices and value not in key.choices:
        raise CaseError(f"field '{field}' = {value!r}: must be one of "
                        f"{', '.join(map(str, key.choices))}")
    return value


def validate(raw: dict) -> dict:
    """Fill defaults into ``raw``, check every key's type and range; return the full config."""
    cfg = defaults()
    for section, values in raw.items():
        if section not in SCHEMA:
            raise CaseError(f"unknown section [{section}] (known: {', '.join(SCHEMA)})")
        if not isinstance(values, dict):
            raise CaseError(f"section [{section}] must be a table")
        for key, value in values.items():
            if key not in SCHEMA[section]:
                raise CaseError(f"unknown field '{section}.{key}'")
            cfg[section][key] = _check_type(f"{section}.{key}", value, SCHEMA[section][key])
    check_physics(cfg)
    return cfg


def load_case(name_or_path: str, overrides: list[str] = ()) -> dict:
    """Read a case file, apply ``--set`` overrides, validate; return the full config."""
    path = resolve_case_path(name_or_path)
    raw = _read_raw(path)
    for assignment in overrides:
        apply_override(raw, assignment)
    raw.setdefault("case", {}).setdefault("name", path.stem)
    return validate(raw)


def _read_raw(path: Path, seen: tuple = ()) -> dict:
    """A case file's tables; a file that says ``extends = "NAME"`` (a built-in case or a path)
    starts from that case's tables and changes only the keys it gives (a preset, such as a
    finer resolution of a built-in case, that repeats nothing)."""
    path = path.resolve()
    if path in seen:
        raise CaseError(f"case file '{path}' extends itself (through {seen[-1].name})")
    try:
        raw = tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as err:
        raise CaseError(f"case file '{path}' is not valid TOML: {err}") from None
    base = raw.pop("extends", None)
    if base is None:
        return raw
    if not isinstance(base, str):
        raise CaseError(f"field 'extends' = {base!r} in '{path}': must be a case name or path")
    if base not in builtin_cases() and not Path(base).is_absolute():
        base = str(path.parent / base)  # a path relative to the file that names it
    merged = _read_raw(resolve_case_path(base), seen + (path,))
    merged.get("case", {}).pop("name", None)  # the preset is a case of its own
    for section, values in raw.items():
        if isinstance(values, dict) and isinstance(merged.get(section), dict):
            merged[section].update(values)
        else:
            merged[section] = values
    return merged
