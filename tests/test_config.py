"""Configuration files: the format of the README, every bad input, and a fuzzer."""

from __future__ import annotations

import contextlib
import json
from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import mcwcm
from mcwcm.cli import example_configurations
from mcwcm.config import Configuration, configuration_from_document, load_configuration, parse_configuration

GOOD = """
com: [0.0, 0.0, 0.9]
mass: 90.0
contacts:
  - name: left_hand
    position: [0.3, 0.2, 0.4]
    normal: [0, -1, 0]
    mu: 0.8
    sides: 4
  - name: right_sole
    rectangle: {center: [0, -0.1, 0.0], length: 0.21, width: 0.13}
    normal: [0, 0, 1]
    mu: 0.8
  - name: plate
    polygon: {center: [0, 0, 0], vertices: [[0.1, 0], [0, 0.1], [-0.1, 0]]}
    rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
    mu: 0.5
    sides: 6
"""


def test_good_configuration():
    cfg = parse_configuration(GOOD)
    assert isinstance(cfg, Configuration) and cfg.mass == 90.0 and np.allclose(cfg.com, [0, 0, 0.9])
    names = [c.name for c in cfg.contact_set]
    assert names == ["left_hand", "right_sole[0]", "right_sole[1]", "right_sole[2]", "right_sole[3]", "plate[0]", "plate[1]", "plate[2]"]
    assert cfg.contact_set.contacts[0].sides == 4 and cfg.contact_set.contacts[-1].sides == 6
    assert np.allclose(cfg.contact_set.contacts[0].normal, [0, -1, 0])


def test_json_and_yaml_give_the_same_configuration(tmp_path):
    doc = yaml.safe_load(GOOD)
    (tmp_path / "c.json").write_text(json.dumps(doc))
    (tmp_path / "c.yaml").write_text(GOOD)
    a, b = load_configuration(tmp_path / "c.json"), load_configuration(tmp_path / "c.yaml")
    assert np.allclose(a.contact_set.force_generators(), b.contact_set.force_generators())


def test_every_example_configuration_loads_and_analyses():
    paths = example_configurations()
    assert {p.name for p in paths} >= {"flat_ground.yaml", "incline_45.yaml", "wall_top_hands.yaml", "chimney.yaml"}
    for p in paths:
        cfg = load_configuration(p)
        wcm = cfg.contact_set.wcm(cfg.com)
        assert wcm.com_acceleration_feasible(cfg.mass, [0, 0, 0]), f"{p.name}: cannot stand still"
    assert load_configuration(Path(paths[0]).parent / "chimney.yaml").contact_set.allows_arbitrary_com_acceleration()


def _doc(**changes):
    doc = yaml.safe_load(GOOD)
    for path, value in changes.items():
        target, keys = doc, path.split("__")
        for k in keys[:-1]:
            target = target[int(k)] if k.isdigit() else target[k]
        last = keys[-1]
        if value is DELETE:
            del target[int(last) if last.isdigit() else last]
        else:
            target[int(last) if last.isdigit() else last] = value
    return doc


DELETE = object()

BAD_DOCUMENTS = [
    (_doc(colour="red"), "the top level has an unknown key 'colour'"),
    (_doc(contacts__0__friction=0.5), "contacts[0] has an unknown key 'friction'"),
    (_doc(contacts=DELETE), "contacts is missing"),
    (_doc(contacts="floor"), "contacts must be a list"),
    (_doc(contacts=[]), "contacts must hold at least one contact"),
    (_doc(contacts__1__mu=-0.5), "contacts[1].mu must be > 0, got -0.5"),
    (_doc(contacts__1__mu=0), "contacts[1].mu must be > 0, got 0.0"),
    (_doc(contacts__1__mu="high"), "contacts[1].mu must be a number, got 'high'"),
    (_doc(contacts__1__mu=True), "contacts[1].mu must be a number, got True"),
    (_doc(contacts__1__mu=float("nan")), "contacts[1].mu must be finite"),
    (_doc(contacts__1__mu=DELETE), "contacts[1].mu is missing"),
    (_doc(contacts__0__sides=2), "contacts[0].sides must be >= 3, got 2"),
    (_doc(contacts__0__sides=4.5), "contacts[0].sides must be a whole number"),
    (_doc(contacts__0__position=[0, 1]), "contacts[0].position must have shape (3,)"),
    (_doc(contacts__0__position=[0, float("inf"), 1]), "contacts[0].position must be finite"),
    (_doc(contacts__0__position=["a", 0, 0]), "contacts[0].position must be numbers"),
    (_doc(contacts__0__position=DELETE), "contacts[0] needs exactly one of position, rectangle, polygon; got none"),
    (_doc(contacts__0__rectangle={"center": [0, 0, 0], "length": 1, "width": 1}), "needs exactly one of position, rectangle, polygon"),
    (_doc(contacts__0__normal=[0, 0, 0]), "contacts[0].normal must be a non-zero vector"),
    (_doc(contacts__0__normal=DELETE), "contacts[0] needs exactly one of normal, rotation; got none"),
    (_doc(contacts__0__rotation=np.eye(3).tolist()), "contacts[0] needs exactly one of normal, rotation"),
    (_doc(contacts__2__rotation=[[1, 0, 0], [0, 1, 0], [0, 0, 2]]), "contacts[2].rotation must be orthonormal"),
    (_doc(contacts__2__rotation=[[1, 0, 0], [0, 1, 0]]), "contacts[2].rotation must have shape (3, 3)"),
    (_doc(contacts__1__rectangle__length=-0.2), "contacts[1].rectangle.length must be > 0, got -0.2"),
    (_doc(contacts__1__rectangle__width=DELETE), "contacts[1].rectangle.width is missing"),
    (_doc(contacts__1__rectangle__height=1.0), "contacts[1].rectangle has an unknown key 'height'"),
    (_doc(contacts__1__rectangle=[1, 2]), "contacts[1].rectangle must be a mapping"),
    (_doc(contacts__2__polygon__vertices=[[0, 0], [1, 0], [0.2, 0.2], [0, 1]]), "contacts[2].polygon.vertices must be a convex polygon"),
    (_doc(contacts__2__polygon__center=DELETE), "contacts[2].polygon.center is missing"),
    (_doc(contacts__0="floor"), "contacts[0] must be a mapping"),
    (_doc(contacts__0__name=7), "contacts[0].name must be a string"),
    (_doc(com=[0, 0]), "com must have shape (3,)"),
    (_doc(com=[0, float("nan"), 0]), "com must be finite"),
    (_doc(mass=0), "mass must be > 0"),
    (_doc(mass="heavy"), "mass must be a number"),
    (_doc(name=3), "name must be a string"),
    ([1, 2, 3], "the top level must be a mapping"),
    ({1: 2}, "the top level has an unknown key 1"),
]


@pytest.mark.parametrize("doc,message", BAD_DOCUMENTS, ids=[m[:40] for _, m in BAD_DOCUMENTS])
def test_bad_document_names_the_field(doc, message):
    with pytest.raises(mcwcm.ConfigError) as err:
        configuration_from_document(doc)
    assert message in str(err.value)


@pytest.mark.parametrize(
    "text,message",
    [
        ("", "the file is empty"),
        ("contacts: [\n  - {mu: 0.5\n", "not valid YAML"),
        ("contacts:\n  - mu: .nan\n    position: [0, 0, 0]\n    normal: [0, 0, 1]\n", "contacts[0].mu must be finite"),
        ("contacts:\n  - mu: .inf\n    position: [0, 0, 0]\n    normal: [0, 0, 1]\n", "contacts[0].mu must be finite"),
        ("mass: 1\nmass: 2\ncontacts: []\n", "duplicate key 'mass'"),
        ("just a string", "the top level must be a mapping"),
        ("!!python/object:os.system {}", "not valid YAML"),
    ],
)
def test_bad_yaml_text(text, message):
    with pytest.raises(mcwcm.ConfigError) as err:
        parse_configuration(text)
    assert message in str(err.value)


def test_bad_json_text():
    with pytest.raises(mcwcm.ConfigError, match="not valid JSON"):
        parse_configuration('{"contacts": [', json_format=True)


def test_missing_unreadable_and_binary_files(tmp_path):
    with pytest.raises(mcwcm.ConfigError, match="no such file"):
        load_configuration(tmp_path / "nope.yaml")
    with pytest.raises(mcwcm.ConfigError, match="cannot be read"):
        load_configuration(tmp_path)
    (tmp_path / "b.yaml").write_bytes(b"\xff\xfe\x00garbage")
    with pytest.raises(mcwcm.ConfigError, match="cannot be read"):
        load_configuration(tmp_path / "b.yaml")


def _only_config_errors(doc):
    try:
        cfg = configuration_from_document(doc)
    except mcwcm.ConfigError:
        return
    assert isinstance(cfg, Configuration) and len(cfg.contact_set) > 0
    cfg.contact_set.wcm(np.zeros(3) if cfg.com is None else cfg.com)


scalars = st.one_of(st.none(), st.booleans(), st.integers(-5, 20), st.floats(allow_nan=True, allow_infinity=True),
                    st.text(max_size=5))
vectors = st.lists(st.one_of(st.floats(-2, 2), st.integers(-2, 2), scalars), min_size=0, max_size=4)
values = st.one_of(scalars, vectors, st.lists(vectors, max_size=4))
contact_entries = st.dictionaries(
    st.sampled_from(["name", "position", "normal", "rotation", "mu", "sides", "rectangle", "polygon", "bogus"]),
    st.one_of(values, st.dictionaries(st.sampled_from(["center", "length", "width", "vertices", "x"]), values, max_size=4)),
    max_size=6,
)
documents = st.one_of(
    values,
    st.dictionaries(st.sampled_from(["com", "mass", "contacts", "name", "extra"]),
                    st.one_of(values, st.lists(st.one_of(contact_entries, values), max_size=4)), max_size=5),
)


@settings(max_examples=400, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(documents)
def test_fuzzed_documents_give_config_error_or_a_valid_result(doc):
    _only_config_errors(doc)


@settings(max_examples=200, deadline=None)
@given(st.lists(st.sampled_from(["contacts:", "\n", "  - ", "mu: ", "0.5", "-1", "[", "]", "{", "}", ",", ":", ".nan",
                                 "position: [0, 0, 0]", "normal: [0, 0, 1]", "&a", "*a", "!!", "'", "\t"]), max_size=25))
def test_fuzzed_yaml_text_gives_config_error_or_a_valid_result(parts):
    with contextlib.suppress(mcwcm.ConfigError):
        parse_configuration("".join(parts))


@settings(max_examples=150, deadline=None)
@given(st.floats(-2, 2), st.floats(-2, 2), st.floats(0.01, 2), st.integers(3, 10))
def test_fuzzed_valid_documents_load(nx, ny, mu, sides):
    doc = {"contacts": [{"position": [0, 0, 0], "normal": [nx, ny, 1.0], "mu": mu, "sides": sides}]}
    cfg = configuration_from_document(doc)
    assert cfg.contact_set.contacts[0].sides == sides
