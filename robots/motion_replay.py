"""A simulated motion as a self-contained meshcat page: robot, contact forces, CoM path, phases.

The page plays the run at its own speed: the robot as simulated (a frame every
`simulation.FRAME_EVERY` steps), an arrow per surface in contact showing the force on the robot
(`FORCE_SCALE` metres per newton, from the surface's origin), the simulated CoM path (blue) and
the planned one (green); the bar above the view names the running phase and holds the time
control (`playback.write_page`). meshcat is imported lazily, as in `playback`.
"""

from __future__ import annotations

import numpy as np

from .playback import RobotDrawing, _meshcat, _pose, aim_view, blank_stage, draw_scene, padded, page_viewer, write_page

#: Arrow length per newton of contact force, metres (the robot's weight is 0.9 m).
FORCE_SCALE = 1e-3
ARROW_RADIUS = 0.012
_COLORS = {"force": 0xD62728, "com": 0x1F77B4, "planned": 0x2CA02C}
#: How many of the motion's frames bound the robot when the camera is framed (every frame would
#: cost a forward kinematics each; the motion is smooth between them).
MOTION_SAMPLES = 40
#: What each drawn thing is, for the page's caption (the bar above the view names the phase).
MOTION_LEGEND = ("The bar above names the phase being played. Red arrows: each contact surface's "
                 "force (1 mm per N, from the surface's centre); blue line: the simulated CoM path; green line: "
                 "the planned one.")


def _arrow_pose(origin: np.ndarray, force: np.ndarray) -> np.ndarray:
    """The transform of a unit cylinder (meshcat's: along y, centred) into the force's arrow."""
    length = max(float(np.linalg.norm(force)) * FORCE_SCALE, 1e-6)
    d = force / np.linalg.norm(force) if np.linalg.norm(force) > 0 else np.array([0.0, 0.0, 1.0])
    y = np.array([0.0, 1.0, 0.0])
    axis = np.cross(y, d)
    s, c = np.linalg.norm(axis), float(y @ d)
    if s < 1e-12:
        R = np.eye(3) if c > 0 else np.diag([1.0, -1.0, -1.0])
    else:
        k = axis / s
        K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
        R = np.eye(3) + s * K + (1 - c) * K @ K
    T = _pose(R, origin + d * length / 2)
    T[:3, 1] *= length
    return T


def motion_page(path, scene, robot, frames, phase_of_frame, phase_names, com, com_planned, camera_offset, fps: float) -> int:
    """Write the page; returns its size in bytes.

    Args:
        path: Where to write it.
        scene: The `Scene` (its blocks are drawn), or None.
        robot: The robot (its visual meshes if loaded, else its collision meshes), or None to draw
            everything but the robot.
        frames: Per frame, (q Shape (nq,), {surface: (origin Shape (3,), force Shape (3,))}), world frame.
        phase_of_frame: Per frame, the phase index.
        phase_names: The phases' names.
        com: Shape (T, 3): the simulated CoM path.
        com_planned: Shape (T, 3): the planned one.
        camera_offset: Shape (3,): the direction the eye looks from (a scenario's `camera`), or
            None: one from which no block hides the robot (`playback.aim_view`). The distance
            frames the robot, its contacts and both CoM paths over the whole motion.
        fps: Frames per second of the motion (the page plays it in real time).
    """
    from meshcat.animation import Animation

    _, mg, _ = _meshcat()
    with page_viewer() as vis:
        blank_stage(vis)
        if scene is not None:
            draw_scene(vis, scene)
        vis["com"]["simulated"].set_object(mg.Line(mg.PointsGeometry(np.asarray(com).T),
                                                   mg.LineBasicMaterial(color=_COLORS["com"], linewidth=3)))
        vis["com"]["planned"].set_object(mg.Line(mg.PointsGeometry(np.asarray(com_planned).T),
                                                 mg.LineBasicMaterial(color=_COLORS["planned"], linewidth=2)))
        points = [np.asarray(com), np.asarray(com_planned)] + [np.array(list(o for o, _ in forces.values())).reshape(-1, 3)
                                                              for _, forces in frames]
        sampled = [q for q, _ in frames[:: max(1, len(frames) // MOTION_SAMPLES)]]
        sights = np.zeros((0, 3))
        if robot is not None:
            sights = np.vstack([robot.frame_origins(q) for q in sampled])
            points.append(padded(sights))
        aim_view(vis, scene, np.vstack(points), sights, camera_offset)
        surfaces = sorted({s for _, forces in frames for s in forces})
        for s in surfaces:
            vis["forces"][s].set_object(mg.Cylinder(1.0, ARROW_RADIUS), mg.MeshLambertMaterial(color=_COLORS["force"]))
        drawing = None if robot is None else RobotDrawing(vis, robot)
        anim = Animation(default_framerate=fps)
        for i, ((q, forces), _) in enumerate(zip(frames, phase_of_frame, strict=True)):  # strict: a phase per frame
            with anim.at_frame(vis, i) as f:
                if drawing is not None:
                    drawing.display(q, target=f)
                for s in surfaces:
                    f["forces"][s].set_property("visible", "boolean", s in forces)
                    if s in forces:
                        f["forces"][s].set_transform(_arrow_pose(*forces[s]))
        if drawing is not None:
            drawing.display(frames[0][0])
        return write_page(vis, anim, path, caption=MOTION_LEGEND, phases=motion_schedule(phase_of_frame, phase_names, fps))


def motion_schedule(phase_of_frame, phase_names, fps: float) -> list[tuple[float, str]]:
    """The motion page's phase card: ``[(start_s, text), ...]``, an entry where the phase changes."""
    out, n = [], len(phase_names)
    for i, k in enumerate(phase_of_frame):
        if i == 0 or k != phase_of_frame[i - 1]:
            out.append((i / fps, f"{phase_names[k]} (phase {k + 1} of {n})"))
    return out
