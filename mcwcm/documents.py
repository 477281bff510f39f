"""Reading YAML and JSON documents strictly, in bounded time and memory.

Every configuration and scenario file goes through `read_document`. What it guarantees:

* **Numbers as JSON and YAML 1.2 read them**: ``1e-3`` is a float, ``010`` is ten, ``1:30`` and
  ``yes`` are strings, ``0o17`` and ``0x1F`` are integers, ``.inf`` and ``.nan`` are floats (the
  fields that need finite numbers then say so). PyYAML's YAML 1.1 rules (sexagesimal numbers,
  octal ``010``, ``yes``/``no`` booleans, timestamps) are not used.
* **Keys**: a duplicate key is an error in both formats; a key must be a scalar (``? [1, 2]`` is
  refused); merge keys (``<<: *base``) work as in YAML, the explicit keys winning.
* **Bounds**: a file over MAX_FILE_BYTES is refused after reading that much (so ``/dev/zero``
  ends), and a document whose values, counted with every alias expanded, exceed
  MAX_DOCUMENT_VALUES or nest deeper than MAX_DOCUMENT_DEPTH is refused before it is built.
* **Speed**: libyaml's parser is used when PyYAML has it (the same rules: only the parser is in
  C, resolution and construction are the ones below).

Every failure is a ConfigError with one line naming the file and, where known, the line.
"""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import ClassVar

import yaml

from .exceptions import ConfigError
from .limits import MAX_DOCUMENT_DEPTH, MAX_DOCUMENT_VALUES, MAX_FILE_BYTES
from .validation import one_line, show, shown_path

#: Texts longer than this are first counted event by event, stopping at MAX_DOCUMENT_VALUES: libyaml
#: composes the whole node graph before the count below can see it, which for a 15 MB file of
#: 200,000 contacts takes 27 s, while counting its first million events takes 0.75 s. Smaller texts
#: hold too few values for the difference to matter.
_EVENT_COUNT_BYTES = 1024 * 1024

#: Python refuses to convert integers of more than 4300 digits to or from text; longer integer
#: literals are read as floats (so they overflow to inf, which every numeric field refuses).
_MAX_INT_DIGITS = 4000

_BaseLoader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)

_INT = re.compile(r"^(?:[-+]?[0-9]+|0o[0-7]+|0x[0-9a-fA-F]+)$")
_FLOAT = re.compile(r"^(?:[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN))$")
_BOOL = re.compile(r"^(?:true|True|TRUE|false|False|FALSE)$")
_NULL = re.compile(r"^(?:~|null|Null|NULL|)$")
_MERGE = re.compile(r"^(?:<<)$")


class _Yaml12Loader(_BaseLoader):
    """A safe loader with the YAML 1.2 core schema, strict keys and merge keys."""

    yaml_implicit_resolvers: ClassVar[dict] = {}  # filled below: none of the YAML 1.1 resolvers is inherited


def _add_resolvers() -> None:
    first_chars = {
        "tag:yaml.org,2002:bool": (_BOOL, "tTfF"),
        "tag:yaml.org,2002:null": (_NULL, ["~", "n", "N", ""]),
        "tag:yaml.org,2002:int": (_INT, "-+0123456789"),
        "tag:yaml.org,2002:float": (_FLOAT, "-+0123456789."),
        "tag:yaml.org,2002:merge": (_MERGE, "<"),
    }
    for tag, (regexp, first) in first_chars.items():
        _Yaml12Loader.add_implicit_resolver(tag, regexp, list(first))


def _construct_int(loader, node) -> int | float:
    text = loader.construct_scalar(node)
    if text.startswith("0o"):
        return int(text[2:], 8)
    if text.startswith("0x"):
        return int(text[2:], 16)
    digits = text.lstrip("+-")
    return int(text, 10) if len(digits) <= _MAX_INT_DIGITS else float(text)


def _construct_float(loader, node) -> float:
    text = loader.construct_scalar(node)
    lowered = text.lower()
    if lowered.endswith(".inf"):
        return float("-inf") if text.startswith("-") else float("inf")
    if lowered == ".nan":
        return float("nan")
    return float(text)


def _construct_mapping(loader, node) -> dict:
    seen = set()
    for key_node, _ in node.value:
        if not isinstance(key_node, yaml.ScalarNode):
            kind = "sequence" if isinstance(key_node, yaml.SequenceNode) else "mapping"
            raise ConfigError(f"a mapping key must be a plain name, got a {kind} (line {key_node.start_mark.line + 1})")
        if key_node.tag == "tag:yaml.org,2002:merge":
            continue
        key = loader.construct_object(key_node)
        if key in seen:
            raise ConfigError(f"duplicate key {one_line(repr(key), 60)} (line {key_node.start_mark.line + 1})")
        seen.add(key)
    loader.flatten_mapping(node)  # merge keys: the merged pairs first, so explicit keys win
    return {loader.construct_object(k): loader.construct_object(v) for k, v in node.value}


def _construct_sequence(loader, node) -> list:
    return [loader.construct_object(child) for child in node.value]


def _refuse_tag(loader, tag, node):
    raise ConfigError(f"not valid YAML here: the tag {one_line(tag, 60)} is not allowed (line {node.start_mark.line + 1})")


_add_resolvers()
_Yaml12Loader.yaml_constructors = dict(yaml.SafeLoader.yaml_constructors)
_Yaml12Loader.yaml_multi_constructors = {}
_Yaml12Loader.add_constructor("tag:yaml.org,2002:int", _construct_int)
_Yaml12Loader.add_constructor("tag:yaml.org,2002:float", _construct_float)
_Yaml12Loader.add_constructor("tag:yaml.org,2002:map", _construct_mapping)
_Yaml12Loader.add_constructor("tag:yaml.org,2002:seq", _construct_sequence)
for _tag in ("timestamp", "binary", "set", "omap", "pairs"):
    _Yaml12Loader.yaml_constructors.pop(f"tag:yaml.org,2002:{_tag}", None)
_Yaml12Loader.add_constructor(None, lambda loader, node: _refuse_tag(loader, node.tag, node))


def check_mapping(value: object, allowed: set[str], field: str) -> None:
    """Raise unless `value` is a mapping whose keys are all in `allowed` (the message names `field`)."""
    if not isinstance(value, dict):
        raise ConfigError(f"{field} must be a mapping, got {type(value).__name__}")
    for key in value:
        if not isinstance(key, str) or key not in allowed:
            raise ConfigError(f"{field} has an unknown key {show(key)} (allowed: {', '.join(sorted(allowed))})")


def read_text(path) -> str:
    """A file's text, refusing files over MAX_FILE_BYTES after reading no more than that.

    Raises:
        ConfigError: missing, not a file, unreadable, not UTF-8, or too large.
    """
    p = Path(path)
    name = shown_path(p)
    try:
        with open(p, "rb") as f:
            data = f.read(MAX_FILE_BYTES + 1)
    except FileNotFoundError:
        raise ConfigError(f"{name}: no such file") from None
    except IsADirectoryError:
        raise ConfigError(f"{name}: cannot be read (it is a folder)") from None
    except OSError as exc:
        raise ConfigError(f"{name}: cannot be read ({exc.__class__.__name__}: {one_line(exc.strerror or exc, 80)})") from None
    if len(data) > MAX_FILE_BYTES:
        raise ConfigError(f"{name}: larger than {MAX_FILE_BYTES // (1024 * 1024)} MiB, the most mcwcm reads (see mcwcm.limits)")
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise ConfigError(f"{name}: cannot be read (not UTF-8 text: byte {exc.start} is 0x{data[exc.start]:02x})") from None


def read_document(path) -> object:
    """Parse a file (``.json`` as JSON, anything else as YAML) into plain Python values."""
    p = Path(path)
    return parse_document(read_text(p), json_format=p.suffix.lower() == ".json", source=shown_path(p))


def parse_document(text: str, json_format: bool = False, source: str = "<string>") -> object:
    """Parse YAML 1.2 or JSON text into plain Python values (dicts, lists, str, int, float, bool, None)."""
    if len(text) > MAX_FILE_BYTES:
        raise ConfigError(f"{source}: larger than {MAX_FILE_BYTES // (1024 * 1024)} MiB, the most mcwcm reads")
    try:
        return _parse_json(text) if json_format else _parse_yaml(text)
    except ConfigError as exc:
        raise ConfigError(f"{source}: {exc}") from None
    except json.JSONDecodeError as exc:
        raise ConfigError(f"{source}: not valid JSON: {exc.msg} (line {exc.lineno}, column {exc.colno})") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" (line {mark.line + 1}, column {mark.column + 1})" if mark is not None else ""
        problem = getattr(exc, "problem", None) or str(exc)
        raise ConfigError(f"{source}: not valid YAML: {one_line(problem, 100)}{where}") from None
    except RecursionError:
        raise ConfigError(f"{source}: nested more deeply than {MAX_DOCUMENT_DEPTH} levels") from None
    except (ValueError, OverflowError) as exc:  # a literal Python cannot convert (e.g. an overlong number)
        raise ConfigError(f"{source}: unreadable value: {one_line(exc, 100)}") from None


def _parse_json(text: str) -> object:
    def pairs(items: list) -> dict:
        out = {}
        for key, value in items:
            if key in out:
                raise ConfigError(f"duplicate key {one_line(repr(key), 60)}")
            out[key] = value
        return out

    def integer(digits: str) -> int | float:
        return int(digits) if len(digits) <= _MAX_INT_DIGITS else float(digits)

    doc = json.loads(text, object_pairs_hook=pairs, parse_int=integer)
    _check_size(doc)
    return doc


def _parse_yaml(text: str) -> object:
    if len(text) > _EVENT_COUNT_BYTES:
        _count_events(text)
    loader = _Yaml12Loader(text)
    try:
        node = loader.get_single_node()
        if node is None:
            return None
        _check_nodes(node)
        return loader.construct_document(node)
    finally:
        loader.dispose()


def _count_events(text: str) -> None:
    """Refuse a text with more than MAX_DOCUMENT_VALUES values, counting the parser's events (no nodes built)."""
    loader = _Yaml12Loader(text)
    count = 0
    try:
        while loader.check_event():
            if isinstance(loader.get_event(), _NODE_EVENTS):
                count += 1
                if count > MAX_DOCUMENT_VALUES:
                    raise ConfigError(f"the document has more than {MAX_DOCUMENT_VALUES:,} values")
    finally:
        loader.dispose()


_NODE_EVENTS = (yaml.ScalarEvent, yaml.SequenceStartEvent, yaml.MappingStartEvent, yaml.AliasEvent)


def _check_nodes(root) -> None:
    """Refuse a node graph that expands to too many values, nests too deeply or refers to itself.

    Aliases make the graph a DAG (or a cycle): each node's expanded size and depth are computed
    once (memoised by identity), so the check costs one visit per distinct node.
    """
    sizes: dict[int, tuple[int, int]] = {}
    active: set[int] = set()
    stack = [(root, False)]
    while stack:
        node, done = stack.pop()
        key = id(node)
        children = _children(node)
        if not done:
            if key in sizes:
                continue
            if key in active:
                raise ConfigError(f"a value refers to itself through an alias (line {node.start_mark.line + 1})")
            active.add(key)
            stack.append((node, True))
            stack.extend((child, False) for child in children if id(child) not in sizes)
            continue
        active.discard(key)
        size = 1 + sum(sizes[id(c)][0] for c in children)
        depth = 1 + max((sizes[id(c)][1] for c in children), default=0)
        if size > MAX_DOCUMENT_VALUES:
            raise ConfigError(f"the document expands to more than {MAX_DOCUMENT_VALUES:,} values (aliases counted each time they are used)")
        if depth > MAX_DOCUMENT_DEPTH:
            raise ConfigError(f"nested more deeply than {MAX_DOCUMENT_DEPTH} levels (line {node.start_mark.line + 1})")
        sizes[key] = (size, depth)


def _children(node) -> list:
    if isinstance(node, yaml.SequenceNode):
        return list(node.value)
    if isinstance(node, yaml.MappingNode):
        return [n for pair in node.value for n in pair]
    return []


def _check_size(doc: object) -> None:
    """The JSON counterpart of `_check_nodes` (JSON has no aliases: a plain walk)."""
    count, stack = 0, [(doc, 1)]
    while stack:
        value, depth = stack.pop()
        count += 1
        if depth > MAX_DOCUMENT_DEPTH:
            raise ConfigError(f"nested more deeply than {MAX_DOCUMENT_DEPTH} levels")
        if count > MAX_DOCUMENT_VALUES:
            raise ConfigError(f"the document has more than {MAX_DOCUMENT_VALUES:,} values")
        if isinstance(value, dict):
            stack.extend((v, depth + 1) for v in value.values())
        elif isinstance(value, list):
            stack.extend((v, depth + 1) for v in value)
