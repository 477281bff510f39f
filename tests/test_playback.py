"""The replay page, opened in headless Chromium: the robot must be drawn."""

import os
import shutil
import subprocess

import numpy as np
import pytest

from mcwcm.robots import analyze_phase, load_talos, solve_phases, wall_top
from mcwcm.robots.playback import BACKGROUND, replay_page

pytestmark = pytest.mark.slow  # a real browser and Pinocchio

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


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


def _drawn_pixels(image):
    """Pixels that differ from the page's uniform background, outside meshcat's control bar."""
    canvas = image[30:]  # the top 20 px hold the "Open Controls" bar
    return int((np.abs(canvas - np.array(BACKGROUND)).max(axis=2) > 0.02).sum())


def test_page_is_self_contained(first_phase, tmp_path):
    robot, results = first_phase
    page = tmp_path / "replay.html"
    size = replay_page(page, wall_top.scene(), results, robot)
    text = page.read_text(encoding="utf-8")
    assert size == len(text.encode("utf-8")) > 1_000_000  # the meshes are inside
    assert "http://127.0.0.1" not in text.split("<script")[0]  # no server needed to open it


def test_robot_is_drawn_in_a_real_browser(first_phase, tmp_path):
    if CHROMIUM is None:
        if os.environ.get("CI"):  # .ci/run installs it: missing there is a CI defect, not a skip
            pytest.fail("Chromium is missing in CI")
        pytest.skip("Chromium is not installed (apt-get install chromium); .ci/run installs it")
    robot, results = first_phase
    with_robot, without = tmp_path / "with.html", tmp_path / "without.html"
    # the scene's blocks fill the view either way, so the comparison leaves them out
    replay_page(with_robot, None, results, robot)
    replay_page(without, None, results, None)
    drawn_with = _drawn_pixels(_screenshot(with_robot, tmp_path / "with.png", tmp_path / "p1"))
    drawn_without = _drawn_pixels(_screenshot(without, tmp_path / "without.png", tmp_path / "p2"))
    assert drawn_without > 200  # contacts, pyramids, CoM and the acceleration set
    assert drawn_with > drawn_without + 1500, (drawn_with, drawn_without)  # measured: 12164 vs 9590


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
    if CHROMIUM is None:
        if os.environ.get("CI"):
            pytest.fail("Chromium is missing in CI")
        pytest.skip("Chromium is not installed (apt-get install chromium); .ci/run installs it")
    drawn_with = _drawn_pixels(_screenshot(with_robot, tmp_path / "with.png", tmp_path / "p1"))
    drawn_without = _drawn_pixels(_screenshot(without, tmp_path / "without.png", tmp_path / "p2"))
    assert drawn_without > 200  # the CoM paths, the force arrows and the phase card
    assert drawn_with > drawn_without + 1500, (drawn_with, drawn_without)


def _drawn_box(image):
    """(top, bottom, left, right) of the pixels that differ from the background, as fractions of the page."""
    canvas = image[30:-70]  # below the control bar, above the caption
    drawn = np.abs(canvas - np.array(BACKGROUND)).max(axis=2) > 0.02
    rows, cols = np.flatnonzero(drawn.any(axis=1)), np.flatnonzero(drawn.any(axis=0))
    h, w = drawn.shape
    return rows[0] / h, rows[-1] / h, cols[0] / w, cols[-1] / w


@pytest.mark.parametrize("scenario", ["chimney", "wall-top"])
def test_the_stance_pages_frame_the_robot_at_1280_by_800(scenario, chimney_problem, wall_top_problem, tmp_path):
    if CHROMIUM is None:
        if os.environ.get("CI"):
            pytest.fail("Chromium is missing in CI")
        pytest.skip("Chromium is not installed (apt-get install chromium); .ci/run installs it")
    problem, _ = chimney_problem if scenario == "chimney" else wall_top_problem
    robot = load_talos(with_visuals=True)
    page = tmp_path / "stances.html"
    replay_page(page, None, problem.results[:1], robot)  # no scene: its walls would fill the view
    assert "phase 1," in page.read_text(encoding="utf-8") and "friction-pyramid edges" in page.read_text(encoding="utf-8")
    top, bottom, left, right = _drawn_box(_screenshot(page, tmp_path / "s.png", tmp_path / "p", size="1280,800"))
    # inside the page with a margin on every side, and large
    assert top > 0.02 and left > 0.02 and right < 0.98 and bottom < 0.98, (top, bottom, left, right)
    assert bottom - top > 0.3, (top, bottom)
