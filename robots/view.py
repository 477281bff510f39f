"""Where a replay page's camera looks from: the framing, and a direction no block hides the robot from.

`frame_view(points, direction)` puts the eye on a direction, at the distance where the points
fill the view. `clear_direction(blocks, sights, framed, preferred)` chooses that direction for a
scene: of the directions around the robot (`AZIMUTH_STEP_DEG`, `ELEVATIONS_DEG`), the one
nearest `preferred` from which no block stands between the eye and any of the robot's points
(or, when every direction has some hidden, one that hides the fewest). The scene's blocks are
drawn translucent, so a block in front of the robot greys out whatever is behind it.

Frames: world frame, metres. Plain numpy (no meshcat, no Pinocchio).
"""

from __future__ import annotations

import numpy as np

#: meshcat's camera: three.js's perspective camera with a 75 degree vertical field of view (the
#: page is wider than tall at 1280 x 800, so the height is what limits the view).
CAMERA_FOV_DEG = 75.0
#: The framed points' bounding sphere fills this share of the view's height (the box inside it leaves a margin).
FRAME_FILL = 1.0

#: The directions tried: every `AZIMUTH_STEP_DEG` degrees around the vertical, at each of these
#: elevations above the horizontal (degrees): from nearly level (a humanoid seen from the side)
#: to a steep look over a wall. Steeper than 60 degrees the robot is seen from above its head.
AZIMUTH_STEP_DEG = 15.0
ELEVATIONS_DEG = (5.0, 15.0, 30.0, 45.0, 60.0)
#: How far a sight line must pass from a block, metres: the sights are the robot's frames' origins,
#: and its meshes reach a few centimetres around them (a shin, a forearm), so a line that grazes a
#: block would leave the mesh beside it hidden.
SIGHT_CLEARANCE = 0.05
#: A sight line that enters a block within this distance of the robot's point is not hidden by it:
#: the point rests on that block's face (a sole's frame on the ground, a palm's on a rail), up to
#: the stance's residual (below a millimetre) and the half-thickness of a contact's frame offset.
CONTACT_ALLOWANCE = 0.02


def frame_view(points, direction) -> tuple[np.ndarray, np.ndarray]:
    """(target, offset): where the camera looks and its eye relative to that, to frame `points`.

    The target is the centre of the points' bounding box; the eye looks from `direction` at the
    distance where the box's bounding sphere fills FRAME_FILL of the view's height.

    Args:
        points: Shape (n, 3), world frame, metres.
        direction: Shape (3,): where the eye is, seen from the target (any length).
    """
    P = np.asarray(points, dtype=float)
    lo, hi = P.min(axis=0), P.max(axis=0)
    radius = max(0.5 * float(np.linalg.norm(hi - lo)), 0.1)
    d = np.asarray(direction, dtype=float)
    distance = radius / (FRAME_FILL * np.sin(np.radians(CAMERA_FOV_DEG) / 2.0))
    return 0.5 * (lo + hi), distance * d / np.linalg.norm(d)


def hidden_points(blocks, eye, points, allowance: float = CONTACT_ALLOWANCE, clearance: float = 0.0) -> np.ndarray:
    """Which points a block hides from the eye: Shape (n,) of bool.

    A point is hidden when the segment from the eye to it passes through the inside of a block,
    grown by `clearance` on every side, before its last `allowance` metres (the eye inside a block
    hides every point). A segment that only touches a face or an edge does not pass through it.

    Args:
        blocks: The scene's `Block`s (centre, rotation, size).
        eye: Shape (3,), world frame.
        points: Shape (n, 3), world frame.
        allowance: Metres of each segment, at the point's end, where a block does not count.
        clearance: Metres added to each block's half-size along each of its axes.
    """
    eye = np.asarray(eye, dtype=float)
    P = np.asarray(points, dtype=float).reshape(-1, 3)
    span = P - eye
    length = np.linalg.norm(span, axis=1)
    end = np.where(length > allowance, 1.0 - allowance / np.where(length > 0, length, 1.0), 0.0)
    hidden = np.zeros(len(P), dtype=bool)
    for block in blocks:
        half = 0.5 * np.asarray(block.size, dtype=float) + clearance
        origin = (eye - block.center) @ block.rotation  # the eye in the block's axes, Shape (3,)
        d = span @ block.rotation  # the segments in the block's axes, Shape (n, 3)
        inside = np.abs(origin) < half  # per axis: the eye strictly between the two faces
        moving = d != 0.0
        safe = np.where(moving, d, 1.0)
        t1, t2 = (-half - origin) / safe, (half - origin) / safe
        # a segment parallel to a pair of faces stays between them (all of it) or outside (none of it)
        near = np.where(moving, np.minimum(t1, t2), np.where(inside, -np.inf, np.inf))
        far = np.where(moving, np.maximum(t1, t2), np.where(inside, np.inf, -np.inf))
        entry, leave = near.max(axis=1), far.min(axis=1)
        hidden |= (entry < leave) & (entry < end) & (leave > 0.0)
    return hidden


def candidate_directions(preferred) -> np.ndarray:
    """The directions `clear_direction` tries, `preferred` first: Shape (m, 3), unit vectors."""
    p = np.asarray(preferred, dtype=float)
    rows = [p / np.linalg.norm(p)]
    for elevation in np.radians(ELEVATIONS_DEG):
        for azimuth in np.radians(np.arange(0.0, 360.0, AZIMUTH_STEP_DEG)):
            rows.append([np.cos(elevation) * np.cos(azimuth), np.cos(elevation) * np.sin(azimuth), np.sin(elevation)])
    return np.array(rows)


def clear_direction(blocks, sights, framed, preferred) -> np.ndarray:
    """The direction to look from so that no block hides the robot: Shape (3,), a unit vector.

    Each candidate (`candidate_directions`) places the eye as `frame_view` does; the one that hides
    the fewest of `sights` (`hidden_points`, each block grown by SIGHT_CLEARANCE) wins; of those,
    the one whose elevation is nearest `preferred`'s, then the one nearest in azimuth (`preferred`
    itself when it hides none). The eye thus goes round
    the robot at the height asked before it looks down over a block. Without blocks, `preferred`.

    Args:
        blocks: The scene's `Block`s.
        sights: Shape (n, 3), world frame: points inside the robot that must be seen (its frames'
            origins in every phase drawn).
        framed: Shape (k, 3), world frame: the points the view frames (`frame_view`).
        preferred: Shape (3,): the direction wanted when nothing is in the way (any length).
    """
    candidates = candidate_directions(preferred)
    if not len(blocks):
        return candidates[0]
    counts = []
    for d in candidates:
        target, offset = frame_view(framed, d)
        counts.append(int(hidden_points(blocks, target + offset, sights, clearance=SIGHT_CLEARANCE).sum()))
    elevation = np.arcsin(np.clip(candidates[:, 2], -1.0, 1.0))
    heading = np.arctan2(candidates[:, 1], candidates[:, 0])
    turn = np.abs(np.angle(np.exp(1j * (heading - heading[0]))))  # in [0, pi]: the azimuth between the two
    best = min(range(len(candidates)), key=lambda i: (counts[i], abs(elevation[i] - elevation[0]), turn[i], i))
    return candidates[best]
