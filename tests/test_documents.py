"""Reading YAML 1.2 and JSON strictly (mcwcm.documents), with properties over the kinds of bad text.

Each property is stated for every generated text: the reader returns plain values, or raises a
ConfigError with one line; nothing else escapes, and nothing takes long.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import mcwcm
from mcwcm import documents
from mcwcm.config import parse_configuration
from mcwcm.documents import parse_document, read_text
from mcwcm.limits import MAX_DOCUMENT_DEPTH, MAX_DOCUMENT_VALUES, MAX_FILE_BYTES

POINT = "contacts:\n  - {{position: [0, 0, 0], normal: [0, 0, 1], mu: {mu}, sides: {sides}}}\n"
FAST = settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def _read_or_config_error(text: str, json_format: bool = False):
    try:
        return parse_document(text, json_format)
    except mcwcm.ConfigError as exc:
        assert "\n" not in str(exc), str(exc)
        return exc


# --- numbers as YAML 1.2 and JSON read them -------------------------------------------------------

SPELLINGS = {
    "1e-3": 0.001, "1E3": 1000.0, "-2.5e+2": -250.0, ".5": 0.5, "5.": 5.0, "+1": 1, "-0": 0, "010": 10, "0o17": 15,
    "0x1F": 31, "1:30": "1:30", "190:20:30": "190:20:30", "1_000": "1_000", "yes": "yes", "no": "no", "on": "on",
    "off": "off", "y": "y", "true": True, "False": False, "~": None, "null": None, "2001-12-14": "2001-12-14",
    "0b101": "0b101", "inf": "inf", "nan": "nan", "Infinity": "Infinity",
}


@pytest.mark.parametrize("text,value", SPELLINGS.items(), ids=list(SPELLINGS))
def test_yaml_numbers_follow_yaml_1_2(text, value):
    got = parse_document(f"x: {text}")["x"]
    assert got == value and type(got) is type(value)


@pytest.mark.parametrize("text,sign", [(".inf", 1), (".Inf", 1), (".INF", 1), ("+.inf", 1), ("-.inf", -1), ("-.Inf", -1)])
def test_yaml_infinities(text, sign):
    assert parse_document(f"x: {text}")["x"] == sign * math.inf


@pytest.mark.parametrize("text", [".nan", ".NaN", ".NAN"])
def test_yaml_nans_are_floats_and_fields_refuse_them(text):
    assert math.isnan(parse_document(f"x: {text}")["x"])
    with pytest.raises(mcwcm.ConfigError, match=r"contacts\[0\]\.mu must be finite"):
        parse_configuration(POINT.format(mu=text, sides=4))


def test_spellings_reach_the_fields_as_numbers_or_as_named_errors():
    assert parse_configuration(POINT.format(mu="1e-3", sides="010")).contact_set.contacts[0].sides == 10
    assert parse_configuration(POINT.format(mu="1e-3", sides=4)).contact_set.contacts[0].mu == 0.001
    with pytest.raises(mcwcm.ConfigError, match=r"contacts\[0\]\.sides must be a whole number, got '1:30'"):
        parse_configuration(POINT.format(mu=0.5, sides="1:30"))
    with pytest.raises(mcwcm.ConfigError, match=r"contacts\[0\]\.mu must be a number, got 'yes'"):
        parse_configuration(POINT.format(mu="yes", sides=4))


@FAST
@given(st.floats(allow_nan=False, allow_infinity=False))
def test_every_float_reads_back_exactly_in_both_formats(x):
    for spelling in (repr(x), f"{x:e}", f"{x:.17g}"):
        if spelling in ("inf", "-inf"):
            continue
        assert parse_document(f"x: {spelling}")["x"] == float(spelling)
        assert parse_document(f'{{"x": {spelling}}}', json_format=True)["x"] == float(spelling)


@FAST
@given(st.integers(300, 6000), st.sampled_from(["mass", "mu", "sides", "position", "com"]), st.booleans(), st.booleans())
def test_huge_integers_are_refused_by_their_field(digits, field, negative, as_json):
    literal = ("-" if negative else "") + "9" * digits  # beyond float, and past 4300 digits beyond Python's int parser
    entry = {"position": "[0, 0, 0]", "normal": "[0, 0, 1]", "mu": "0.5"}
    top = ""
    if field == "mass":
        top = f'"mass": {literal}, '
    elif field == "com":
        top = f'"com": [0, {literal}, 0], '
    else:
        entry[field] = f"[{literal}, 0, 0]" if field == "position" else literal
    text = "{" + top + '"contacts": [{' + ", ".join(f'"{k}": {v}' for k, v in entry.items()) + "}]}"
    with pytest.raises(mcwcm.ConfigError) as err:
        parse_configuration(text if as_json else text.replace('"', ""), json_format=as_json)
    assert str(err.value).startswith((field, "contacts[0]." + field)), str(err.value)


# --- keys -------------------------------------------------------------------------------------------

@FAST
@given(st.lists(st.sampled_from(["a", "b", "c", "mu", "com"]), min_size=2, max_size=6), st.integers(0, 3), st.booleans())
def test_duplicate_keys_are_errors_in_both_formats(keys, depth, as_json):
    if len(set(keys)) == len(keys):
        keys = [*keys, keys[0]]
    inner = ", ".join(f'"{k}": {i}' for i, k in enumerate(keys))
    text = "{" + inner + "}"
    for _ in range(depth):
        text = '{"outer": ' + text + "}" if as_json else "{outer: " + text + "}"
    with pytest.raises(mcwcm.ConfigError, match="duplicate key"):
        parse_document(text, json_format=as_json)


@FAST
@given(st.sampled_from(["? [1, 2]\n: 3", "? {a: 1}\n: 3", "{[1, 2]: 3}", "{? [a]: 1}", "x:\n  ? [1]\n  : 2"]),
       st.text(alphabet="abc xyz:", max_size=20))
def test_non_scalar_keys_are_refused(key_text, comment):
    got = _read_or_config_error(key_text + "\n# " + comment)
    assert isinstance(got, mcwcm.ConfigError) and "mapping key must be a plain name" in str(got)


def test_merge_keys_work_and_explicit_keys_win():
    doc = parse_document("base: &b {mu: 0.5, sides: 4}\nthis: {<<: *b, mu: 0.8}\nmany: {<<: [*b, {x: 1}]}")
    assert doc["this"] == {"mu": 0.8, "sides": 4} and doc["many"] == {"mu": 0.5, "sides": 4, "x": 1}
    cfg = parse_configuration("contacts:\n  - &c {position: [0, 0, 0], normal: [0, 0, 1], mu: 0.5}\n  - {<<: *c, position: [1, 0, 0]}\n")
    assert [c.position[0] for c in cfg.contact_set] == [0.0, 1.0]
    with pytest.raises(mcwcm.ConfigError, match="not valid YAML"):
        parse_document("a: {<<: 5}")


# --- size, aliases, nesting ------------------------------------------------------------------------

@FAST
@given(st.integers(1, 9), st.integers(2, 9))
def test_alias_nesting_is_counted_before_it_is_built(levels, fan_out):
    lines = ["a0: &a0 [0, 0, 0]"] + [f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * fan_out) + "]" for i in range(1, levels)]
    expanded = sum(3 * fan_out**i + (fan_out**i - 1) // (fan_out - 1) for i in range(levels))  # about; only its size matters
    got = _read_or_config_error("\n".join(lines) + "\n")
    if expanded > 2 * MAX_DOCUMENT_VALUES:
        assert isinstance(got, mcwcm.ConfigError) and "expands to more than" in str(got)
    elif not isinstance(got, mcwcm.ConfigError):
        assert len(got) == levels


def test_self_reference_is_refused():
    assert "refers to itself" in str(_read_or_config_error("a: &a [1, *a]"))


@FAST
@given(st.integers(1, 3 * MAX_DOCUMENT_DEPTH), st.sampled_from(["flow", "block", "json"]))
def test_deep_nesting_is_refused_past_the_limit(depth, style):
    if style == "flow":
        text = "x: " + "[" * depth + "1" + "]" * depth
    elif style == "block":
        text = "x:\n" + "".join("  " * i + "-\n" for i in range(depth)) + "  " * depth + "1\n"
    else:
        text = '{"x": ' + "[" * depth + "1" + "]" * depth + "}"
    got = _read_or_config_error(text, json_format=style == "json")
    too_deep = depth + 2 > MAX_DOCUMENT_DEPTH  # the mapping, `depth` lists and the number
    assert isinstance(got, mcwcm.ConfigError) == too_deep, got
    if too_deep:
        assert "nested more deeply" in str(got)


def test_very_deep_nesting_never_recurses_out():
    for text, json_format in [("[" * 100_000, False), ("[" * 100_000 + "]" * 100_000, True), ("- " * 5000, False)]:
        assert isinstance(_read_or_config_error(text, json_format), mcwcm.ConfigError)


def test_files_are_read_only_up_to_the_limit(tmp_path):
    with pytest.raises(mcwcm.ConfigError, match="larger than 16 MiB"):
        read_text("/dev/zero")
    big = tmp_path / "big.yaml"
    big.write_bytes(b"#" * (MAX_FILE_BYTES + 1))
    with pytest.raises(mcwcm.ConfigError, match="larger than 16 MiB"):
        read_text(big)
    with pytest.raises(mcwcm.ConfigError, match=r"no such file"):
        read_text(tmp_path / "a\nb.yaml")


@pytest.mark.skipif(not yaml.__with_libyaml__, reason="PyYAML was built without libyaml")
def test_libyaml_parses_when_it_is_there():
    assert issubclass(documents._Yaml12Loader, yaml.CSafeLoader)
    text = "contacts:\n" + "".join(f"  - {{position: [{i}, 0, 0], normal: [0, 0, 1], mu: 0.5}}\n" for i in range(20_000))
    assert len(parse_document(text)["contacts"]) == 20_000


@pytest.mark.parametrize("tag", ["!!python/object/apply:os.system ['true']", "!!set {a, b}", "!!binary aGVsbG8=", "!custom 1"])
def test_tags_outside_plain_data_are_refused(tag):
    got = _read_or_config_error(f"x: {tag}")
    assert isinstance(got, mcwcm.ConfigError) and "is not allowed" in str(got)


@settings(max_examples=300, deadline=None)
@given(st.lists(st.sampled_from([*"[]{}:,-?&*!|>'\"#%@`\n\t ab01.e+", "<<", ".inf", ".nan", "0x", "0o"]), max_size=60).map("".join))
def test_any_text_is_values_or_one_config_error(text):
    got = _read_or_config_error(text)
    assert isinstance(got, (mcwcm.ConfigError, dict, list, str, int, float, bool, type(None))), type(got)


def test_a_document_of_the_largest_allowed_size_still_loads_quickly_enough_to_check():
    n = min(MAX_DOCUMENT_VALUES // 4, 200_000)
    doc = parse_document(json.dumps({"x": list(range(n))}), json_format=True)
    assert len(doc["x"]) == n and isinstance(np.asarray(doc["x"]).sum(), np.integer)


def test_a_large_text_with_too_many_values_is_refused_by_counting_events(monkeypatch):
    built = []
    monkeypatch.setattr(documents, "_check_nodes", lambda node: built.append(node))
    line = "  - {position: [0.1, 0.2, 0.3], normal: [0, 0, 1], mu: 0.5}\n"
    text = "contacts:\n" + line * (MAX_DOCUMENT_VALUES // 8)
    assert len(text) > documents._EVENT_COUNT_BYTES
    with pytest.raises(mcwcm.ConfigError, match="more than 1,000,000 values"):
        parse_document(text)
    assert not built, "the node graph was composed before the count refused it"
