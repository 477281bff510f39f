"""The exceptions of mcwcm: one base class, one subclass per kind of failure."""


class McwcmError(Exception):
    """Base class of every error that mcwcm raises on purpose."""


class InvalidArgument(McwcmError, ValueError):
    """An argument of a function or constructor is malformed (the base of the kinds below).

    Used directly for arguments that are neither contacts, robot configurations nor wrenches: a
    planner's knot count, a controller's formulation, a bound.
    """


class InvalidContact(InvalidArgument):
    """A contact, a contact set or a contact-building argument is malformed.

    The message names the field and shows the value, e.g.
    ``contacts[2].mu must be > 0, got -0.5``.
    """


class InvalidConfiguration(InvalidArgument):
    """A robot configuration q (or velocity v) is malformed.

    Its shape, a non-finite entry, a base quaternion off unit norm, a joint outside its limits.
    The message names the coordinate and its joint, e.g.
    ``q[10] (leg_left_4_joint) must be within [-0.0349, 2.618], got 3``.
    """


class InvalidWrench(InvalidArgument):
    """A wrench, point, mass or acceleration given to a query is malformed."""


class ConfigError(McwcmError, ValueError):
    """A configuration file is missing, unreadable or does not follow the format."""


class SolverError(McwcmError, RuntimeError):
    """A numerical solver (Qhull, an LP) failed or returned an answer that does not check out.

    Attributes:
        solver: Which solver failed, e.g. ``"qhull"`` or ``"highs"``.
        status: The solver's own status code or message, for the caller to act on.
    """

    def __init__(self, message: str, *, solver: str, status: object = None) -> None:
        super().__init__(message)
        self.solver = solver
        self.status = status


class MissingDependency(McwcmError, ImportError):
    """An optional dependency is not installed; the message says how to install it."""


class UnknownName(McwcmError, KeyError):
    """A frame, robot surface, scene surface, scenario or phase name that does not exist.

    The message lists the names that do exist.
    """

    def __str__(self) -> str:
        # KeyError quotes its argument; a name error reads better as a plain sentence
        return str(self.args[0]) if self.args else ""


class UnreachableStance(McwcmError, RuntimeError):
    """Inverse kinematics found no configuration that puts the robot on the requested contacts.

    Attributes:
        position_residual: Largest contact position error at the best configuration found, metres.
        rotation_residual: Largest contact orientation error there, radians.
        penetration: Deepest penetration of the robot into the scene there, metres (0 if none).
        q: The best configuration found (for inspection), or None.
    """

    def __init__(self, message: str, *, position_residual: float, rotation_residual: float, penetration: float = 0.0, q=None) -> None:
        super().__init__(message)
        self.q = q
        self.position_residual = position_residual
        self.rotation_residual = rotation_residual
        self.penetration = penetration


class UnreachableComTarget(UnreachableStance):
    """The contacts were met, but no configuration on them puts the CoM on its `com_target`.

    Attributes:
        target: Shape (2,) or (3,): the wanted CoM (x-y, or x-y-z), world frame, metres.
        closest: Shape (3,): the CoM of the nearest stance found, world frame, metres.
        distance: |closest - target| over the target's coordinates, metres.
    """

    def __init__(self, message: str, *, target, closest, distance: float, q=None) -> None:
        super().__init__(message, position_residual=0.0, rotation_residual=0.0, q=q)
        self.target = target
        self.closest = closest
        self.distance = distance
