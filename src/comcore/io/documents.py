"""Reading YAML and JSON documents strictly: a duplicated key is an error, not a silent overwrite."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import yaml

from comcore.errors import InputError

__all__ = ["read_document", "parse_document"]


class _StrictLoader(yaml.SafeLoader):
    """SafeLoader that refuses duplicate mapping keys."""


def _construct_mapping(loader: _StrictLoader, node: yaml.MappingNode, deep: bool = False) -> dict[Any, Any]:
    seen: set[Any] = set()
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=deep)  # type: ignore[no-untyped-call]
        if key in seen:
            raise yaml.constructor.ConstructorError(None, None, f"duplicate key {key!r}", key_node.start_mark)
        seen.add(key)
    return loader.construct_mapping(node, deep=deep)  # type: ignore[no-untyped-call]


_StrictLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)


def _reject_duplicates(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for k, v in pairs:
        if k in out:
            raise ValueError(f"duplicate key {k!r}")
        out[k] = v
    return out


_TOO_DEEP = "nested too deeply to read (lists or mappings inside one another hundreds of levels deep)"


def parse_document(text: str, source: str, *, as_json: bool, error: type[InputError] = InputError) -> Any:
    """Parse ``text`` as JSON (``as_json``) or YAML; raise ``error`` naming ``source``."""
    if not text.strip():
        raise error(source, None, "the file is empty")
    if as_json:
        try:
            return json.loads(text, object_pairs_hook=_reject_duplicates)
        except ValueError as exc:
            raise error(source, None, f"not valid JSON: {exc}") from None
        except RecursionError:
            raise error(source, None, _TOO_DEEP) from None
    try:
        return yaml.load(text, Loader=_StrictLoader)  # noqa: S506 - a SafeLoader subclass
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" (line {mark.line + 1}, column {mark.column + 1})" if mark else ""
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise error(source, None, f"not valid YAML: {problem}{where}") from None
    except RecursionError:
        raise error(source, None, _TOO_DEEP) from None


def read_document(path: str | Path, *, error: type[InputError] = InputError) -> Any:
    """Read a ``.json`` file as JSON and anything else as YAML."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise error(str(p), None, "no such file") from None
    except IsADirectoryError:
        raise error(str(p), None, "is a directory, not a file") from None
    except UnicodeDecodeError:
        raise error(str(p), None, "not a text file (UTF-8 expected)") from None
    except OSError as exc:
        raise error(str(p), None, f"cannot be read: {exc.strerror}") from None
    return parse_document(text, str(p), as_json=p.suffix.lower() == ".json", error=error)
