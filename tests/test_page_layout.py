"""The replay pages' frame, without a browser: the bar (phase card, time control), the caption, the schedules,
and no meshcat URL printed for a server that only builds a page."""

from types import SimpleNamespace

from meshcat.animation import Animation

from mcwcm.robots.motion_replay import motion_schedule
from mcwcm.robots.playback import BLEND_S, HOLD_S, blank_stage, page_viewer, stance_schedule, write_page


def test_building_a_page_prints_no_meshcat_url(capfd, tmp_path):
    """meshcat prints "You can open the visualizer by visiting ..." per viewer; a page's server stops
    once the page is written, so nothing is printed (`live`, which serves, logs its own URL)."""
    with page_viewer() as vis:
        blank_stage(vis)
        write_page(vis, Animation(), tmp_path / "page.html")
    out, err = capfd.readouterr()
    assert "visualizer" not in out + err and "127.0.0.1" not in out + err, (out, err)


def test_the_bar_and_the_caption_are_escaped_and_frame_the_view(tmp_path):
    page = tmp_path / "page.html"
    with page_viewer() as vis:
        write_page(vis, Animation(), page, caption="a <b> & c", phases=[(0.0, "1: up </script> & over"), (2.0, "2: down")])
    text = page.read_text(encoding="utf-8")
    body = text[text.index('<div id="mcwcm-bar">'):]
    assert body.index('id="mcwcm-phase"') < body.index('id="mcwcm-time"') < body.index('id="mcwcm-caption"')
    assert '<span id="mcwcm-phase">1: up &lt;/script&gt; &amp; over</span>' in body  # the first phase before the script runs
    assert '[[0.0, "1: up <\\/script> & over"], [2.0, "2: down"]]' in body  # the schedule cannot end its script
    assert '<div id="mcwcm-caption">a &lt;b&gt; &amp; c</div>' in body
    assert 'id="mcwcm-play"' in body and "viewer.animator" in body


def test_the_schedules_name_each_phase_when_it_plays():
    results = [SimpleNamespace(phase=SimpleNamespace(name=n)) for n in ("1: stand", "2: lift", "3: step")]
    period = HOLD_S + BLEND_S
    assert stance_schedule(results) == [(0.0, "1: stand (phase 1 of 3)"), (HOLD_S, "phase 1 to 2 of 3"),
                                        (period, "2: lift (phase 2 of 3)"), (period + HOLD_S, "phase 2 to 3 of 3"),
                                        (2 * period, "3: step (phase 3 of 3)")]
    assert motion_schedule([0, 0, 1, 1, 1, 2], ["a", "b", "c"], fps=10.0) == [
        (0.0, "a (phase 1 of 3)"), (0.2, "b (phase 2 of 3)"), (0.5, "c (phase 3 of 3)")]
