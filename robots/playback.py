"""Playback of a scenario in meshcat: scene, robot, contacts, pyramids, CoM, CoM accelerations.

Per phase: the robot in its stance, the contacts with their friction pyramids, the CoM and the
CoM accelerations the phase allows at L̇ = 0.

`replay_page(...)` writes a self-contained HTML page whose animation steps through the phases
(each held `HOLD_S` seconds, then blended into the next): a bar above the 3-D view names the phase
and holds the time control, a caption under it says what is drawn (`write_page`), and the camera
looks from a direction no block of the scene hides the robot from (`aim_view`, `view`).
`live(...)` shows the same in a meshcat viewer (its own server on 127.0.0.1, whose URL it logs)
and steps through the phases in place. meshcat is imported
here, lazily: `import mcwcm` and `import mcwcm.robots` do not need it.

Frames: world frame, metres. The acceleration set is drawn with its origin at the CoM, scaled by
`ACCEL_SCALE` metres per m/s² (gravity then points 0.49 m down from the CoM).
"""

from __future__ import annotations

import contextlib
import io
import json

import numpy as np

from mcwcm.acceleration_set import feasible_accelerations
from mcwcm.exceptions import MissingDependency

from .scenario import PhaseResult
from .scene import Scene
from .view import CAMERA_FOV_DEG, FRAME_FILL, clear_direction, frame_view  # noqa: F401  (CAMERA_FOV_DEG, FRAME_FILL: kept here for scripts)

#: Seconds each phase is held in the page's animation, then seconds of blend into the next.
HOLD_S = 2.0
BLEND_S = 1.0
FPS = 30
#: Metres drawn per m/s² of CoM acceleration, and the truncating box's half-width, m/s².
ACCEL_SCALE = 0.05
ACCEL_BOUND = 15.0
#: Length of a drawn friction-pyramid edge per unit normal force, metres.
PYRAMID_LENGTH = 0.08
#: The page's uniform background (RGB in [0, 1]).
BACKGROUND = (1.0, 1.0, 1.0)
#: The line between the 3-D view and the bar above it, and the caption below (RGB in [0, 1]).
BAR_BORDER = (0.78, 0.78, 0.78)

#: The direction the camera looks from, world frame, when no block is in the way (only its
#: direction counts: the distance is chosen so that the robot and its contacts fill the view, see
#: `frame_view`; `view.clear_direction` turns away from it when a block would hide the robot).
CAMERA_OFFSET = np.array([-1.2, -3.2, 0.9])
#: The robot's meshes reach this far beyond its frames' origins (a forearm, a head), metres.
LINK_PADDING = 0.15

#: What each drawn thing is, for the page's caption.
LEGEND = ("red dots: contact points; orange: friction-pyramid edges (eq. 3); blue ball: CoM; "
          "green: the CoM accelerations the contacts allow at zero angular momentum rate "
          "(a wire box when any acceleration is allowed)")

_COLORS = {"scene": 0xB8B0A0, "contact": 0xD62728, "pyramid": 0xFF7F0E, "com": 0x1F77B4, "accel": 0x2CA02C}


def _meshcat():
    try:
        import meshcat
        import meshcat.geometry as mg
        import meshcat.transformations as mt
    except ImportError as exc:  # pragma: no cover - meshcat is a dependency
        raise MissingDependency("playback needs meshcat: pip install meshcat") from exc
    return meshcat, mg, mt


def _pose(rotation, position) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = rotation, position
    return T


def draw_scene(vis, scene: Scene) -> None:
    """Every block of the scene as a box, under ``scene/``."""
    _, mg, _ = _meshcat()
    for block in scene.blocks:
        node = vis["scene"][block.name]
        node.set_object(mg.Box(list(block.size)), mg.MeshLambertMaterial(color=_COLORS["scene"], opacity=0.6, transparent=True))
        node.set_transform(_pose(block.rotation, block.center))


def draw_phase(vis, result: PhaseResult) -> None:
    """One phase's contacts, pyramids, CoM and acceleration set, under ``phases/<index>/``."""
    _, mg, mt = _meshcat()
    cs, com = result.contact_set, result.stance.com
    node = vis
    points, segments = [], []
    for c in cs:
        points.append(c.position)
        for u in c.force_generators().T:
            segments += [c.position, c.position + PYRAMID_LENGTH * u]
    node["contacts"].set_object(mg.PointsGeometry(np.array(points).T), mg.PointsMaterial(size=0.03, color=_COLORS["contact"]))
    node["pyramids"].set_object(mg.LineSegments(mg.PointsGeometry(np.array(segments).T),
                                                mg.LineBasicMaterial(color=_COLORS["pyramid"], linewidth=2)))
    node["com"].set_object(mg.Sphere(0.04), mg.MeshLambertMaterial(color=_COLORS["com"]))
    node["com"].set_transform(mt.translation_matrix(com))
    accel = feasible_accelerations(result.wcm, bound=ACCEL_BOUND)
    shape = node["accelerations"]
    shape.set_transform(mt.translation_matrix(com))
    V = ACCEL_SCALE * accel.vertices
    if accel.dimension >= 2:
        # any acceleration (no WCM rows): only the truncating box, as a wireframe
        style = {"wireframe": True} if result.wcm.k == 0 else {"opacity": 0.45, "transparent": True}
        shape.set_object(mg.TriangularMeshGeometry(V, accel.triangles), mg.MeshLambertMaterial(color=_COLORS["accel"], **style))
    elif accel.dimension == 1:
        shape.set_object(mg.Line(mg.PointsGeometry(V.T), mg.LineBasicMaterial(color=_COLORS["accel"], linewidth=4)))
    elif accel.dimension == 0:
        shape.set_object(mg.Sphere(0.02), mg.MeshLambertMaterial(color=_COLORS["accel"]))
        shape.set_transform(mt.translation_matrix(com + V[0]))


class RobotDrawing:
    """The robot's visual meshes in a meshcat viewer, placed for any q (Pinocchio's visualizer)."""

    def __init__(self, vis, robot) -> None:
        from pinocchio.visualize import MeshcatVisualizer

        visual_model = robot.visual_model if robot.visual_model is not None else robot.collision_model
        self._viz = MeshcatVisualizer(robot.model, robot.collision_model, visual_model)
        self._viz.initViewer(viewer=vis)
        self._viz.loadViewerModel(rootNodeName="robot")
        self._vis = vis

    def display(self, q, target=None) -> None:
        """Place the meshes for q, in the viewer or (given) in an animation frame."""
        if target is None:
            self._viz.display(q)
            return
        self._viz.viewer = target  # Pinocchio's visualizer only calls viewer[path].set_transform
        try:
            self._viz.display(q)
        finally:
            self._viz.viewer = self._vis


def _viewer():
    """A meshcat viewer on its own server, without meshcat's "You can open the visualizer" lines.

    meshcat prints its URL for every viewer it starts; the pages' viewers serve nothing once the
    page is written, so the line would only point at a server about to stop. `live`, whose viewer
    does serve, logs its URL itself.
    """
    meshcat, _, _ = _meshcat()
    with contextlib.redirect_stdout(io.StringIO()):
        return meshcat.Visualizer()


def blank_stage(vis) -> None:
    """A uniform background, no grid, no axes."""
    vis["/Background"].set_property("top_color", list(BACKGROUND))
    vis["/Background"].set_property("bottom_color", list(BACKGROUND))
    vis["/Grid"].set_property("visible", False)
    vis["/Axes"].set_property("visible", False)


@contextlib.contextmanager
def page_viewer():
    """A meshcat viewer for building a page, deleted and its server stopped on exit."""
    vis = _viewer()
    try:
        yield vis
    finally:
        vis.delete()
        _close(vis)


def write_page(vis, anim, path, caption: str | None = None, phases=None) -> int:
    """Play `anim` in the viewer, write its self-contained page to `path`; the size in bytes.

    The page is a bar, the 3-D view, and the caption: the bar above the view holds the phase
    card (the name of the phase being played) and the time control (play/pause, a slider through
    the animation, the time); the caption, if given, is under the view (plain text, escaped).
    Neither is over the view, so neither can hide the robot.

    Args:
        vis: The viewer, its scene drawn.
        anim: The meshcat `Animation`.
        path: Where to write the page.
        caption: The text under the view, or None.
        phases: ``[(start_s, text), ...]``, in time order: the card shows the last entry started
            (None: no card).
    """
    import html as markup

    vis.set_animation(anim, play=True, repetitions=1000)
    html = vis.static_html()
    schedule = [[float(t), str(text)] for t, text in (phases or [])]
    first = markup.escape(schedule[0][1]) if schedule else ""
    border = "rgb({:.0f}, {:.0f}, {:.0f})".format(*(255 * np.array(BAR_BORDER)))
    parts = [_PAGE_STYLE.replace("BORDER", border), _BAR.format(card=first)]
    if caption:
        parts.append(f'<div id="mcwcm-caption">{markup.escape(caption)}</div>')
    parts.append(_PAGE_SCRIPT.replace("SCHEDULE", json.dumps(schedule).replace("</", "<\\/")))
    html = html.replace("</body>", "".join(parts) + "</body>", 1) if "</body>" in html else html + "".join(parts)
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(html)
    return len(html.encode("utf-8"))


#: The page's layout: the bar, then meshcat's pane (its canvas sized to the pane, not the window),
#: then the caption. meshcat's "Open Controls" sits fixed at the top right, over the bar's end.
_PAGE_STYLE = """<style>
html, body { height: 100%; margin: 0; }
body { display: flex; flex-direction: column; font: 13px sans-serif; color: #222; background: #fff; }
#meshcat-pane { flex: 1 1 auto; min-height: 0; width: 100vw; height: auto !important; overflow: hidden; }
#mcwcm-bar { order: -1; flex: none; display: flex; flex-wrap: wrap; align-items: center; gap: 4px 12px;
             padding: 5px 262px 5px 8px; background: #f3f3f3; border-bottom: 1px solid BORDER; }
#mcwcm-phase { font-weight: bold; }
#mcwcm-controls { display: flex; align-items: center; gap: 8px; flex: 1 1 320px; }
#mcwcm-time { flex: 1 1 auto; max-width: 520px; }
#mcwcm-clock { font-variant-numeric: tabular-nums; white-space: nowrap; }
#mcwcm-caption { order: 1; flex: none; padding: 5px 10px; background: #f3f3f3; border-top: 1px solid BORDER; }
</style>"""
_BAR = ('<div id="mcwcm-bar"><span id="mcwcm-phase">{card}</span><span id="mcwcm-controls">'
        '<button id="mcwcm-play" type="button">pause</button>'
        '<input id="mcwcm-time" type="range" min="0" max="0" step="0.01" value="0" aria-label="time">'
        '<span id="mcwcm-clock"></span></span></div>')
#: Drives the card and the time control from meshcat's animator (`viewer.animator`: its actions'
#: time, `play`, `pause`, `seek`); the animation keeps playing on its own.
_PAGE_SCRIPT = """<script>
(function () {
  var schedule = SCHEDULE;
  var pane = document.getElementById("meshcat-pane");
  if (viewer.set_3d_pane_size) {  // meshcat 0.3 sizes the canvas to the window's height: to the pane's here
    var resize = viewer.set_3d_pane_size.bind(viewer);
    viewer.set_3d_pane_size = function (w, h) {
      resize(w === undefined ? pane.clientWidth : w, h === undefined ? pane.clientHeight : h);
    };
    viewer.set_3d_pane_size();
  }
  var animator = viewer.animator, slider = document.getElementById("mcwcm-time"),
      button = document.getElementById("mcwcm-play"), clock = document.getElementById("mcwcm-clock"),
      card = document.getElementById("mcwcm-phase"), held = false;
  function now() {
    return animator.actions.reduce(function (m, a) { return Math.max(m, a.time); }, 0);
  }
  function update() {
    var t = now(), text = "";
    // the last entry started (1e-9 s: a phase's start reached through a frame count's rounding)
    for (var i = 0; i < schedule.length && schedule[i][0] <= t + 1e-9; i++) { text = schedule[i][1]; }
    slider.max = animator.duration;
    if (!held) { slider.value = t; }
    clock.textContent = t.toFixed(1) + " / " + animator.duration.toFixed(1) + " s";
    if (card.textContent !== text) { card.textContent = text; }
    button.textContent = animator.playing ? "pause" : "play";
  }
  button.onclick = function () { if (animator.playing) { animator.pause(); } else { animator.play(); } update(); };
  slider.oninput = function () { animator.seek(parseFloat(slider.value)); update(); };
  slider.onpointerdown = function () { held = true; };
  window.addEventListener("pointerup", function () { held = false; });
  function show() { update(); requestAnimationFrame(show); }
  show();
})();
</script>"""


def _setup(vis, scene: Scene | None, results: list[PhaseResult], robot, camera_offset=None) -> RobotDrawing | None:
    blank_stage(vis)
    if scene is not None:
        draw_scene(vis, scene)
    for i, r in enumerate(results):
        draw_phase(vis["phases"][str(i)], r)
    # the CoMs, the contacts, and the box that bounds each drawn acceleration set
    corners = ACCEL_SCALE * ACCEL_BOUND * np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)])
    points = [c.position for r in results for c in r.contact_set] + [r.stance.com + k for r in results for k in corners]
    stance_robot = results[0].stance.robot if robot is None else robot
    sights = np.vstack([stance_robot.frame_origins(r.stance.q) for r in results])
    aim_view(vis, scene, np.vstack([np.array(points), padded(sights)]), sights, camera_offset)
    return None if robot is None else RobotDrawing(vis, robot)


def aim_view(vis, scene: Scene | None, framed, sights, camera_offset=None) -> np.ndarray:
    """Aim the page's camera to frame `framed`; returns the direction it looks from (unit, Shape (3,)).

    Args:
        vis: The viewer.
        scene: The scene drawn (its blocks may stand in the way), or None.
        framed: Shape (k, 3), world frame: what the view frames (`frame_view`).
        sights: Shape (n, 3), world frame: the robot's frames' origins, which no block may hide.
        camera_offset: Shape (3,): look from this direction whatever is in the way (a scenario's
            `camera`); None: the direction `view.clear_direction` finds, CAMERA_OFFSET when no
            block hides the robot from it.
    """
    if camera_offset is None:
        direction = clear_direction(() if scene is None else scene.blocks, sights, framed, CAMERA_OFFSET)
    else:
        direction = np.asarray(camera_offset, dtype=float) / np.linalg.norm(camera_offset)
    target, offset = frame_view(framed, direction)
    _aim_camera(vis, target, offset)
    return direction


def padded(points, padding: float = LINK_PADDING) -> np.ndarray:
    """The points and each repeated at +-padding along the world axes: Shape (7 n, 3), the originals first."""
    P = np.asarray(points, dtype=float)
    return np.vstack([P] + [P + padding * s * e for e in np.eye(3) for s in (-1.0, 1.0)])


def robot_points(robot, qs, padding: float = LINK_PADDING) -> np.ndarray:
    """Points that bound the robot at each configuration: its frames' origins, padded. Shape (n, 3), world frame.

    Each origin is repeated at +-padding along the world axes, so that the meshes around a frame
    (a forearm, a head) are inside the points' bounding box.
    """
    return padded(np.vstack([robot.frame_origins(q) for q in qs]), padding)


def stance_schedule(results: list[PhaseResult]) -> list[tuple[float, str]]:
    """The stance page's phase card: ``[(start_s, text), ...]``, each phase held, then its blend."""
    period, n = HOLD_S + BLEND_S, len(results)
    out = []
    for i, r in enumerate(results):
        out.append((period * i, f"{r.phase.name} (phase {i + 1} of {n})"))
        if i + 1 < n:
            out.append((period * i + HOLD_S, f"phase {i + 1} to {i + 2} of {n}"))
    return out


def stance_caption(results: list[PhaseResult]) -> str:
    """What the stance page shows and when: each phase's time window and contacts, and the legend."""
    period = HOLD_S + BLEND_S
    phases = "; ".join(f"{period * i:g}-{period * i + HOLD_S:g} s: phase {i + 1}, {r.phase.name} "
                       f"({len(r.contact_set)} contacts)" for i, r in enumerate(results))
    return f"{phases}. {LEGEND}."


def _aim_camera(vis, target, offset) -> None:
    """Look at `target` (world frame) from `target + offset`.

    meshcat's orbit controls always look at the world origin (this meshcat has no command for their
    target, and a "target" property on the camera is ignored), so the drawing is moved instead: the
    /meshcat root, under which everything is drawn, is shifted by -target, and the eye placed at
    `offset`. The camera sits on a y-up node, where the world's (x, y, z) reads (x, z, -y).
    """
    shift = np.eye(4)
    shift[:3, 3] = -np.asarray(target, dtype=float)
    vis["/meshcat"].set_transform(shift)
    vis["/Cameras/default"].set_transform(np.eye(4))
    vis["/Cameras/default/rotated/<object>"].set_property("position", [float(offset[0]), float(offset[2]), float(-offset[1])])


def replay_page(path, scene: Scene | None, results: list[PhaseResult], robot=None, camera_offset=None) -> int:
    """Write a self-contained HTML page that steps through the phases. Returns its size in bytes.

    Args:
        path: Where to write the page.
        scene: The scene, or None to leave its blocks out.
        results: The phases, solved and analysed.
        robot: The robot to draw (its visual meshes), or None for the scene and markers only.
        camera_offset: Shape (3,): the direction the eye looks from (a scenario's `camera`); None:
            one from which no block of the scene hides the robot (`aim_view`). The distance
            frames the robot and its contacts in every phase.
    """
    from meshcat.animation import Animation

    with page_viewer() as vis:
        drawing = _setup(vis, scene, results, robot, camera_offset)
        anim = Animation(default_framerate=FPS)
        hold, blend = int(HOLD_S * FPS), int(BLEND_S * FPS)
        for i, r in enumerate(results):
            start = i * (hold + blend)
            for frame in (start, start + hold):
                with anim.at_frame(vis, frame) as f:
                    for j in range(len(results)):
                        f["phases"][str(j)].set_property("visible", "boolean", j == i)
                    if drawing is not None:
                        drawing.display(r.stance.q, target=f)
        if drawing is not None:
            drawing.display(results[0].stance.q)
        for j in range(1, len(results)):
            vis["phases"][str(j)].set_property("visible", False)
        return write_page(vis, anim, path, caption=stance_caption(results), phases=stance_schedule(results))


def live(scene: Scene, results: list[PhaseResult], robot, seconds_per_phase: float = HOLD_S, cycles: int | None = 1,
         camera_offset=None, log=print):
    """Show the phases in a meshcat viewer (a browser tab on its URL), one after the other.

    Args:
        scene: The scene.
        results: The phases, solved and analysed.
        robot: The robot (its visual meshes are drawn if it has them).
        seconds_per_phase: How long each phase is shown.
        cycles: How many times to step through the phases; None: until interrupted (Ctrl-C).
        camera_offset: Shape (3,): the direction the eye looks from, or None (as `replay_page`).
        log: Where the viewer's URL and the phase names go.

    Returns:
        The viewer (its server stays up while the object lives), for further use.
    """
    import time

    vis = _viewer()
    log(f"meshcat viewer: {vis.url()}")
    drawing = _setup(vis, scene, results, robot, camera_offset)
    cycle = 0
    while cycles is None or cycle < cycles:
        cycle += 1
        for i, r in enumerate(results):
            for j in range(len(results)):
                vis["phases"][str(j)].set_property("visible", j == i)
            drawing.display(r.stance.q)
            log(f"  phase {r.phase.name}")
            time.sleep(seconds_per_phase)
    return vis


def _close(vis) -> None:
    server = getattr(vis.window, "server_proc", None)
    if server is not None:
        server.kill()
        server.wait()
