"""Robots as data: every description file loads, names the shared surfaces, and measures them from its meshes.

Parametrised over every robot the project knows (`robot_names`): a third robot's file is tested
by adding it. Talos's surfaces are pinned to the values they had when they were measured in code,
so that moving Talos to its description changed none of its figures.
"""

import io
import json
import re
import tokenize
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from conftest import assert_close

from mcwcm.cli import main
from mcwcm.exceptions import ConfigError, UnknownName
from mcwcm.robots.description import SHARED_SURFACES, read_description
from mcwcm.robots.mesh_vertices import mesh_vertices
from mcwcm.robots.robots import DEFAULT_ROBOT, description, load_robot, robot_names, robot_summary
from mcwcm.robots.scenario_file import scenario_from_document

ROOT = Path(__file__).resolve().parent.parent
ROBOTS = robot_names()

#: Talos's surfaces as measured in code before its description existed: (position in the frame,
#: first corner).
TALOS_SURFACES = {
    "left_sole": ([-0.005455356091260903, 0.0034269578754901886, -0.0003977649211883705], [0.09755684807896611, 0.05871209874749184, 0]),
    "left_sole_front": ([0.09926608763635157, 0.003734104335308075, 0.0027876395434141047], [0.05228300392627716, 0, 0]),
    "left_hand": ([-0.057047534734010696, -0.0001312419772148167, -0.0301082287915051], [0.016088965814560652, 0.03625497594475746, 0]),
    "right_sole": ([-0.005455356091260903, -0.0034269578754901886, -0.0003977649211883705], [0.09755684807896611, 0.05871209874749184, 0]),
    "right_sole_front": ([0.09926608763635157, -0.003734104335308075, 0.0027876395434141047], [0.05228300392627716, 0, 0]),
    "right_hand": ([0.050638481974601746, 0.0004945890977978706, -0.028802234446629882], [0.024802234256640077, 0.049820044018328194, 0]),
}


def test_talos_and_g1_are_known_and_every_description_names_the_shared_surfaces():
    assert {"talos", "g1"} <= set(ROBOTS) and DEFAULT_ROBOT in ROBOTS
    for name in ROBOTS:
        d = description(name)
        assert d.name == name and set(SHARED_SURFACES) <= set(d.surface_names), name
    with pytest.raises(UnknownName, match=r"robot must be one of \[.*'g1'.*'talos'.*\], got 'atlas'"):
        description("atlas")


@pytest.mark.slow  # Pinocchio loads each robot
@pytest.mark.parametrize("name", ROBOTS)
def test_each_surface_is_the_face_its_meshes_lead_with(name):
    """In the reference posture, no vertex of a surface's links lies beyond its plane, and its corners
    span the vertices within the face's band (so the face is the mesh's own, not a guess)."""
    robot = load_robot(name)
    spec = {s.name: s for s in description(name).surfaces}
    m, d = robot.model, robot.model.createData()
    pin.framesForwardKinematics(m, d, robot.q_reference)
    for surface in robot.surfaces.values():
        M = d.oMf[m.getFrameId(surface.name)]  # the surface frame (z: outward normal)
        links = spec[surface.name].links
        chosen = [o for o in robot.collision_model.geometryObjects if hasattr(o.geometry, "vertices")
                  and any(re.fullmatch(p.replace("*", ".*"), m.frames[o.parentFrame].name) for p in links)]
        assert chosen, surface.name
        placed = [(M.actInv(d.oMi[o.parentJoint] * o.placement), np.asarray(o.geometry.vertices())) for o in chosen]
        local = np.concatenate([V @ P.rotation.T + P.translation for P, V in placed])
        assert local[:, 2].max() <= 1e-12, (surface.name, local[:, 2].max())  # m: nothing beyond the plane
        face = local[local[:, 2] > -spec[surface.name].band]
        corners = surface.corners
        assert_close(corners[:, 0].max(), face[:, 0].max(), atol=1e-12, what=f"{surface.name} x extent")
        assert_close(corners[:, 0].min(), face[:, 0].min(), atol=1e-12, what=f"{surface.name} x extent")
        if len(corners) == 4:  # a rectangle: its y extent too
            assert_close(corners[:, 1].max(), face[:, 1].max(), atol=1e-12, what=f"{surface.name} y extent")


@pytest.mark.slow
def test_talos_surfaces_are_the_ones_measured_in_code_before():
    talos = load_robot("talos")
    assert list(talos.surfaces) == list(TALOS_SURFACES)
    for name, (position, corner) in TALOS_SURFACES.items():
        assert_close(talos.surface(name).position_local, position, atol=1e-15, what=name)
        assert_close(talos.surface(name).corners[0], corner, atol=1e-15, what=name)
    assert talos.root_link == "base_link" and talos.acceleration_limit == 60.0


@pytest.mark.slow
def test_g1_is_the_urdf_s_robot():
    g1 = load_robot("g1")
    assert (g1.nq, g1.nv) == (36, 35)
    assert_close(g1.mass, 33.34114202, atol=1e-8, what="G1 mass (kg)")
    assert g1.root_link == "pelvis"
    assert_close(g1.joint_bounds.effort.min(), 5.0, atol=0, what="the wrists' smallest effort limit (N m)")
    # the reference stands: both soles level at z = 0 within a millimetre
    for side in ("left_sole", "right_sole"):
        corners = g1.surface_corners(g1.q_reference, side)
        assert np.abs(corners[:, 2]).max() < 1e-3, (side, corners[:, 2])


@pytest.mark.slow
def test_mcwcm_robots_json_lists_each_robot_with_its_figures(capsys):
    assert main(["robots", "--json"]) == 0
    listed = {r["name"]: r for r in json.loads(capsys.readouterr().out)["robots"]}
    assert set(listed) == set(ROBOTS)
    for name, r in listed.items():
        assert set(r) >= {"name", "dof", "mass_kg", "height_m", "surfaces"}
        assert set(SHARED_SURFACES) <= set(r["surfaces"])
        robot = load_robot(name)
        assert r["dof"] == robot.nv - 6 and r["mass_kg"] == pytest.approx(robot.mass, rel=1e-12)
        assert r["surface_sizes_m"] == {n: list(sf.size) for n, sf in robot.surfaces.items()}
    assert 1.6 < listed["talos"]["height_m"] < 1.8 and 1.2 < listed["g1"]["height_m"] < 1.4  # m: the robots' published heights
    assert main(["robots"]) == 0
    assert "g1" in capsys.readouterr().out
    assert robot_summary("g1")["dof"] == 29


@pytest.mark.slow
def test_every_robot_s_collision_vertices_cover_its_contact_links():
    """The stance IK keeps links out of the scene through their vertices: the surfaces' own links have some."""
    for name in ROBOTS:
        robot = load_robot(name)
        owners = set(mesh_vertices(robot).owner.tolist())
        for s in robot.surfaces.values():
            assert robot.model.frames[robot.frame_id(s.frame)].parentJoint in owners, (name, s.name)


def _write(tmp_path, text, name="bot"):
    path = tmp_path / f"{name}.yaml"
    path.write_text(text)
    return path


GOOD = """name: bot
urdf: robots/x.urdf
reference: {base: [0, 0, 1]}
surfaces:
""" + "".join(f"  - {{name: {s}, frame: f, links: [f], normal: [0, 0, -1], x_axis: [1, 0, 0]}}\n" for s in SHARED_SURFACES)


@pytest.mark.parametrize("change, message", [
    (("name: bot", "name: other"), r"name must be the file's name \('bot'\)"),
    (("reference: {base: [0, 0, 1]}", "reference: {}"), r"reference must give srdf and configuration, or base"),
    (("reference: {base: [0, 0, 1]}", "reference: {base: [0, 1]}"), r"reference\.base"),
    (("normal: [0, 0, -1], x_axis", "normal: [0, 0, 0], x_axis"), r"surfaces\[0\]\.normal must be a non-zero direction"),
    (("x_axis: [1, 0, 0]}", "x_axis: [1, 0, 0], shape: disc}"), r"surfaces\[0\]\.shape must be one of rectangle, edge"),
    (("x_axis: [1, 0, 0]}", "x_axis: [1, 0, 0], band: 0.5}"), r"surfaces\[0\]\.band"),
    (("  - {name: right_hand", "  - {name: nose"), r"surfaces must include left_sole, right_sole, left_hand, right_hand; missing"),
    (("  - {name: right_hand", "  - {name: left_hand"), r"missing right_hand"),
    (("urdf: robots/x.urdf", "urdf: robots/x.urdf\ncolour: red"), r"the top level has an unknown key 'colour'"),
])
def test_a_bad_description_is_one_line_naming_the_field(tmp_path, change, message):
    assert read_description(_write(tmp_path, GOOD)).surface_names == SHARED_SURFACES
    path = _write(tmp_path, GOOD.replace(*change, 1))
    with pytest.raises(ConfigError, match=message) as caught:
        read_description(path)
    assert "\n" not in str(caught.value) and str(path) in str(caught.value)


def test_a_scenario_file_names_its_robot_and_its_surfaces_are_that_robot_s():
    ground = {"name": "ground", "center": [0, 0, -0.1], "size": [4, 4, 0.2], "surfaces": {"ground": "+z"}}
    doc = {"name": "s", "robot": "g1", "blocks": [ground],
           "phases": [{"name": "stand", "contacts": [{"surface": "left_sole", "on": "ground", "at": [0, 0.1]},
                                                      {"surface": "right_sole", "on": "ground", "at": [0, -0.1]}]}]}
    assert scenario_from_document(doc).robot == "g1"
    assert scenario_from_document({**doc, "robot": DEFAULT_ROBOT}).robot == DEFAULT_ROBOT
    assert scenario_from_document({k: v for k, v in doc.items() if k != "robot"}).robot == DEFAULT_ROBOT
    with pytest.raises(ConfigError, match=r"robot must be one of g1, talos, got 'atlas'"):
        scenario_from_document({**doc, "robot": "atlas"})
    doc["phases"][0]["contacts"][0]["surface"] = "left_sole_front"  # Talos has it, G1 does not
    with pytest.raises(ConfigError, match=r"phases\[0\]\.contacts\[0\]\.surface must be one of the robot's surfaces \(left_sole, "):
        scenario_from_document(doc)
    assert scenario_from_document({**doc, "robot": "talos"}).robot == "talos"


#: Code shared by every robot; the Talos-only modules (its shorthand loader and the paper's two
#: scenarios on Talos, which say so with `robot="talos"`) are not.
TALOS_ONLY = {"robots/talos.py", "robots/chimney.py", "robots/wall_top.py"}
#: The two uses that stay: the default robot (DESIGN: ``robot:`` defaults to talos), and the
#: package exporting the shorthand.
ALLOWED = {("robots/robots.py", '"talos"'), ("robots/__init__.py", "talos"), ("robots/__init__.py", "load_talos"),
           ("robots/__init__.py", '"load_talos"')}
#: What a Talos constant looks like: its name, or a name of its model's links, joints or postures.
TALOS_NAMES = re.compile(r"talos|leg_(left|right)_|arm_(left|right)_|gripper_(left|right)|torso_[12]_|base_link|half_sitting|_sole_link",
                         re.IGNORECASE)


def _constants(path: Path):
    """(line, text) of every identifier and every one-word string literal of a module (not its prose)."""
    for t in tokenize.generate_tokens(io.StringIO(path.read_text()).readline):
        if t.type == tokenize.NAME or (t.type == tokenize.STRING and not re.search(r"\s", t.string)):
            yield t.start[0], t.string


def test_no_talos_constant_is_left_in_shared_code():
    found = []
    for folder in ("mcwcm", "robots", "controllers"):
        for path in sorted((ROOT / folder).rglob("*.py")):
            rel = path.relative_to(ROOT).as_posix()
            if rel in TALOS_ONLY:
                continue
            for line, text in _constants(path):
                if TALOS_NAMES.search(text) and (rel, text) not in ALLOWED:
                    found.append(f"{rel}:{line}: {text}")
    assert not found, found
    # and the scan sees them where they are
    assert any(TALOS_NAMES.search(text) for _, text in _constants(ROOT / "robots" / "chimney.py"))


@pytest.mark.slow
@pytest.mark.parametrize("change, message", [
    ({"frame": "nose_link"}, r"surfaces\[0\]\.frame: g1 has no frame 'nose_link'"),
    ({"links": ("nose_link",)}, r"surfaces\[0\]: surface frame 'left_ankle_roll_link': no mesh of the links \['nose_link'\]"),
    ({"x_axis": (0.0, 0.0, 2.0)}, r"surfaces\[0\]: surface 'left_sole': x_axis must not be parallel to normal"),
])
def test_a_description_the_urdf_contradicts_is_refused_naming_the_field(change, message):
    from dataclasses import replace

    from mcwcm.robots.model_files import build_robot

    g1 = description("g1")
    bad = replace(g1, surfaces=(replace(g1.surfaces[0], **change), *g1.surfaces[1:]))
    with pytest.raises(ConfigError, match=message) as caught:
        build_robot(bad)
    assert str(caught.value).startswith(g1.path) and "\n" not in str(caught.value)
    with pytest.raises(ConfigError, match=r"reference\.joints: g1 has no revolute joint 'elbow'"):
        build_robot(replace(g1, joints=(("elbow", 0.1),)))


@pytest.mark.parametrize("name", ["talos", "g1"])
def test_the_vertices_near_the_scene_are_exactly_those_the_full_depth_needs(name):
    """`MeshVertices.near` skips meshes by their bounding spheres: on random poses in and around a
    scene with rotated blocks, the vertices it lists get `depth_within`'s depths bit for bit, and
    every vertex it leaves out has depth -band there (and some are left out, some listed)."""
    from mcwcm.robots.scene import Block, Scene, rotation_about_y, wall_top_scene

    robot = load_robot(name)
    vertices = mesh_vertices(robot)
    wall = wall_top_scene(wall_x=0.3)
    tilted = Block("tilted", [0.2, -0.3, 0.6], rotation_about_y(0.7) @ pin.rpy.rpyToMatrix(0.3, 0.0, 0.5), [0.3, 0.1, 0.5])
    scene = Scene("test", [*wall.blocks, tilted], list(wall.surfaces.values()))
    rng = np.random.default_rng(11)
    listed = skipped = 0
    for _ in range(12):
        q = pin.randomConfiguration(robot.model)
        q[:3] = rng.uniform([-0.2, -0.4, 0.3], [0.4, 0.4, 1.0])
        pin.forwardKinematics(robot.model, robot.data, q)
        points, _ = vertices.world(robot.data)
        for band in (0.005, 0.05, 0.3):
            depth, out = scene.depth_within(points, band)
            found = vertices.near(robot.data, scene, band)
            assert np.all(np.diff(found.index) > 0)
            assert np.array_equal(found.points, points[found.index])
            assert np.array_equal(found.depth, depth[found.index]) and np.array_equal(found.out, out[found.index])
            left = np.setdiff1d(np.arange(len(points)), found.index)
            assert np.all(depth[left] == -band) and np.all(out[left] == 0.0)
            listed, skipped = listed + len(found.index), skipped + len(left)
    assert listed > 0 and skipped > 0
