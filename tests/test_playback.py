"""The replay page, opened in headless Chromium: the robot must be drawn, and seen."""

import html
import json
import os
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
from conftest import G1_STEP_UP

from mcwcm.robots import analyze_phase, load_talos, solve_phases, wall_top
from mcwcm.robots.playback import BACKGROUND, BAR_BORDER, BLEND_S, CAMERA_OFFSET, HOLD_S, replay_page
from mcwcm.robots.scenarios import scenario

pytestmark = pytest.mark.slow  # a real browser and Pinocchio

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


def _require_chromium():
    """Skip without Chromium, except in CI (.ci/run installs it: missing there is a CI defect)."""
    if CHROMIUM is None:
        if os.environ.get("CI"):
            pytest.fail("Chromium is missing in CI")
        pytest.skip("Chromium is not installed (apt-get install chromium); .ci/run installs it")


@pytest.fixture(scope="module")
def first_phase():
    robot = load_talos(with_visuals=True)
    phases = wall_top.phases()[:1]
    stances = solve_phases(robot, wall_top.scene(), phases)
    return robot, [analyze_phase(p, s) for p, s in zip(phases, stances, strict=True)]


#: Seconds Chromium may take to render a page and write its screenshot before the test calls it
#: hung: a stance page of 15 MB of meshes took 99-107 s with the other core running the suite's
#: other worker, and 180 s was once not enough there. A guard against a hang, not a timing check.
CHROMIUM_TIMEOUT = 600


def _screenshot(page, png, profile, size="800,600"):
    """Chromium's screenshot of the page after 5 s of virtual time (the animation's first phase)."""
    subprocess.run(
        [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run", "--disable-background-networking",
         "--disable-component-update", "--disable-sync", f"--user-data-dir={profile}", f"--window-size={size}",
         "--virtual-time-budget=5000", f"--screenshot={png}", page.as_uri()],
        check=True, capture_output=True, timeout=CHROMIUM_TIMEOUT,
    )
    import matplotlib.image

    return matplotlib.image.imread(png)[..., :3]


def _view(image):
    """The screenshot's 3-D view: the rows between the bar's border above it and the caption's below."""
    borders = np.flatnonzero((np.abs(image - np.array(BAR_BORDER)).max(axis=2) < 0.02).mean(axis=1) > 0.9)
    assert len(borders) >= 2, "the page has no bar and caption around its view"
    return image[borders[0] + 1: borders[-1]]


def _drawn_pixels(image):
    """Pixels of the 3-D view that differ from the page's uniform background."""
    return int((np.abs(_view(image) - np.array(BACKGROUND)).max(axis=2) > 0.02).sum())


def test_page_is_self_contained(first_phase, tmp_path):
    robot, results = first_phase
    page = tmp_path / "replay.html"
    size = replay_page(page, wall_top.scene(), results, robot)
    text = page.read_text(encoding="utf-8")
    assert size == len(text.encode("utf-8")) > 1_000_000  # the meshes are inside
    assert "http://127.0.0.1" not in text.split("<script")[0]  # no server needed to open it


def test_robot_is_drawn_in_a_real_browser(first_phase, tmp_path):
    _require_chromium()
    robot, results = first_phase
    with_robot, without = tmp_path / "with.html", tmp_path / "without.html"
    # the scene's blocks fill the view either way, so the comparison leaves them out
    replay_page(with_robot, None, results, robot)
    replay_page(without, None, results, None)
    drawn_with = _drawn_pixels(_screenshot(with_robot, tmp_path / "with.png", tmp_path / "p1"))
    drawn_without = _drawn_pixels(_screenshot(without, tmp_path / "without.png", tmp_path / "p2"))
    assert drawn_without > 200  # contacts, pyramids, CoM and the acceleration set
    assert drawn_with > drawn_without + 1500, (drawn_with, drawn_without)  # measured: 15622 vs 12709 (the view under the bar)


def _motion_pages(run, tmp_path):
    """The first 0.5 s of a closed-loop run as a page with the robot and one without (no scene:
    its walls would fill the view)."""
    from mcwcm.robots.chimney import CAMERA_OFFSET
    from mcwcm.robots.motion_replay import motion_page

    log = run.log
    frames = [(q, forces) for _, q, forces in log.frames[:25]]
    args = (frames, [0] * len(frames), log.phase_names, log.com, log.com_reference, CAMERA_OFFSET, 50.0)
    with_robot, without = tmp_path / "motion.html", tmp_path / "motion-no-robot.html"
    size = motion_page(with_robot, None, run.problem.results[0].stance.robot, *args)
    motion_page(without, None, None, *args)
    return with_robot, without, size


def test_motion_page_is_self_contained_and_draws_the_robot(chimney_run, tmp_path):
    with_robot, without, size = _motion_pages(chimney_run, tmp_path)
    text = with_robot.read_text(encoding="utf-8")
    assert size == len(text.encode("utf-8")) > 1_000_000
    assert "http://127.0.0.1" not in text.split("<script")[0]
    _require_chromium()
    drawn_with = _drawn_pixels(_screenshot(with_robot, tmp_path / "with.png", tmp_path / "p1"))
    drawn_without = _drawn_pixels(_screenshot(without, tmp_path / "without.png", tmp_path / "p2"))
    assert drawn_without > 200  # the CoM paths, the force arrows and the phase card
    assert drawn_with > drawn_without + 1500, (drawn_with, drawn_without)


def _drawn_box(image):
    """(top, bottom, left, right) of the pixels that differ from the background, as fractions of the page."""
    drawn = np.abs(_view(image) - np.array(BACKGROUND)).max(axis=2) > 0.02
    rows, cols = np.flatnonzero(drawn.any(axis=1)), np.flatnonzero(drawn.any(axis=0))
    h, w = drawn.shape
    return rows[0] / h, rows[-1] / h, cols[0] / w, cols[-1] / w


@pytest.mark.parametrize("scenario", ["chimney", "wall-top"])
def test_the_stance_pages_frame_the_robot_at_1280_by_800(scenario, chimney_problem, wall_top_problem, tmp_path):
    _require_chromium()
    problem, _ = chimney_problem if scenario == "chimney" else wall_top_problem
    robot = load_talos(with_visuals=True)
    page = tmp_path / "stances.html"
    replay_page(page, None, problem.results[:1], robot)  # no scene: its walls would fill the view
    assert "phase 1," in page.read_text(encoding="utf-8") and "friction-pyramid edges" in page.read_text(encoding="utf-8")
    top, bottom, left, right = _drawn_box(_screenshot(page, tmp_path / "s.png", tmp_path / "p", size="1280,800"))
    # inside the page with a margin on every side, and large
    assert top > 0.02 and left > 0.02 and right < 0.98 and bottom < 0.98, (top, bottom, left, right)
    assert bottom - top > 0.3, (top, bottom)


# ---- a scene not shipped: Talos steps onto a platform holding a side rail -----------------------

DATA = Path(__file__).parent / "data"
#: The share of the robot's mesh vertices a block may hide from the default camera: the hand on
#: the rail (its fingers reach round the rail's edge) hides itself, nothing else. Measured 0 to
#: 0.0013; from the old fixed camera (CAMERA_OFFSET) the rail hid 0.27-0.31 (the legs).
HIDDEN_MAX = 0.01


def _probe(page, times, tmp_path, size="1280,800"):
    """What the page itself shows at `times` (s): tests/data/page_probe.js run in headless Chromium."""
    script = (DATA / "page_probe.js").read_text(encoding="utf-8")
    script = script.replace("PROBE_TIMES", json.dumps(list(times))).replace("PROBE_ALLOWANCE", "0.02")
    probed = tmp_path / f"{page.stem}-probed.html"
    probed.write_text(page.read_text(encoding="utf-8").replace("</body>", f"<script>{script}</script></body>", 1), encoding="utf-8")
    out = subprocess.run(
        [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run", "--disable-background-networking",
         "--disable-component-update", "--disable-sync", f"--user-data-dir={tmp_path / 'probe-profile'}",
         f"--window-size={size}", "--virtual-time-budget=60000", "--dump-dom", probed.as_uri()],
        check=True, capture_output=True, timeout=CHROMIUM_TIMEOUT, text=True,
    ).stdout
    found = re.findall(r'<pre id="mcwcm-probe">(.*?)</pre>', out, re.S)
    assert found, "the probe wrote nothing"
    result = json.loads(html.unescape(found[-1]))
    assert "error" not in result, result["error"]
    return result


def _overlap(a, b):
    """The area two screen boxes (left, top, right, bottom) share, px²."""
    return max(0.0, min(a[2], b[2]) - max(a[0], b[0])) * max(0.0, min(a[3], b[3]) - max(a[1], b[1]))


def _solved(path):
    from mcwcm.robots.report import solve_scenario

    chosen = scenario(str(path))
    robot, scene, results = solve_scenario(chosen, with_visuals=True)
    return chosen, robot, scene, results


@pytest.fixture(scope="module")
def platform_rail():
    return _solved(DATA / "platform_rail.yaml")


@pytest.fixture(scope="module", params=["talos", "g1"])
def new_scene(request, platform_rail):
    """A scene no camera was chosen for, on each robot: Talos's platform and rail, G1's step-up."""
    return platform_rail if request.param == "talos" else _solved(G1_STEP_UP)


def _held(results):
    """A time inside each phase's hold in the stance page's animation, s."""
    return [(HOLD_S + BLEND_S) * i + HOLD_S / 2 for i in range(len(results))]


def test_a_new_scene_shows_the_robot_unhidden_its_phase_card_off_it_and_a_time_control(new_scene, tmp_path):
    """A platform-and-rail scene (no `camera` key), on Talos and on G1: from the page's own three.js scene, no block
    hides the robot in any phase, the phase card names the phase and is nowhere on the robot, and
    the time control is on top, spans the animation and drives it."""
    _require_chromium()
    chosen, robot, scene, results = new_scene
    assert chosen.camera_offset is None  # the page chooses its camera
    page = tmp_path / "platform.html"
    replay_page(page, scene, results, robot, chosen.camera_offset)
    probe = _probe(page, _held(results), tmp_path)
    assert probe["meshes"] > 20 and probe["blocks"] == 3, probe
    control = probe["control"]
    assert control["on_top"] and control["was_playing"] and control["paused"], control
    assert control["max"] == pytest.approx(len(results) * HOLD_S + (len(results) - 1) * BLEND_S)
    for r, seen in zip(results, probe["times"], strict=True):
        assert seen["vertices"] > 5000
        assert seen["hidden"] <= HIDDEN_MAX, (r.phase.name, seen["hidden"])
        assert r.phase.name in seen["card"], seen["card"]
        robot_box, canvas = seen["robot_box"], seen["canvas_box"]
        assert _overlap(seen["card_box"], robot_box) == 0.0 and _overlap(control["box"], robot_box) == 0.0, seen
        assert seen["card_box"][3] <= canvas[1] and control["box"][3] <= canvas[1]  # above the view, not over it
        assert canvas[0] <= robot_box[0] < robot_box[2] <= canvas[2] and canvas[1] <= robot_box[1] < robot_box[3] <= canvas[3]


def test_the_probe_sees_the_rail_hide_the_legs_from_the_old_camera(platform_rail, tmp_path):
    """The check above can fail: from the fixed camera pages had before (CAMERA_OFFSET, the robot's
    right), the rail stands between the eye and the legs."""
    _require_chromium()
    _, robot, scene, results = platform_rail
    page = tmp_path / "old-camera.html"
    replay_page(page, scene, results, robot, CAMERA_OFFSET)
    seen = _probe(page, _held(results)[:1], tmp_path)["times"][0]
    assert seen["hidden"] > 0.2, seen["hidden"]  # measured 0.31
