"""The project's exception types.

Every expected failure raises a :class:`WsortError`; the CLI prints its message as one line and exits
with code 2. Messages name the file, key or option at fault and what was expected.
"""

from __future__ import annotations


def one_line(text: str) -> str:
    """``text`` with every unprintable character (a newline in a key read from a file, ...) escaped."""
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in text)


class WsortError(Exception):
    """Base class of every expected wsort failure (bad input, unreachable target, ...)."""


class ConfigError(WsortError):
    """A configuration or data file is missing, unreadable or invalid.

    Attributes:
        path: The file at fault.
        key: Dotted key inside the file, or ``None`` for the file as a whole.
    """

    def __init__(self, path: object, key: str | None, problem: str) -> None:
        self.path = str(path)
        self.key = key
        where = f"{self.path}: {key}" if key else self.path
        super().__init__(one_line(f"{where}: {problem}"))


class InputError(WsortError):
    """A command-line value or input file (image, video, camera) is invalid."""


class ArgumentError(InputError):
    """A value handed to the library (a scenario or preset name, joint limits) is not acceptable.

    The library never names a command-line option: the message says what was wrong with the value (and, for
    a name, which file lists the valid ones); the CLI prefixes the option that gave it.

    Attributes:
        argument: What the value is: ``"scenario"``, ``"lighting"``, ``"robot"``, ``"velocity"``,
            ``"acceleration"``, ``"image"`` (the path a capture is written to).
    """

    def __init__(self, argument: str, message: str) -> None:
        self.argument = argument
        super().__init__(message)


class UnknownNameError(ArgumentError):
    """A name that is not among the known ones (a scenario, a lighting preset, a robot).

    Attributes:
        name: The unknown name.
        known: The valid names.
        source: The file or folder that lists them.
    """

    def __init__(self, argument: str, name: str, known: list[str], source: object, what: str = "",
                 hint: str = "") -> None:
        self.name = name
        self.known = list(known)
        self.source = str(source)
        super().__init__(argument, f"{self.source}: unknown {what or argument} {name!r}{hint}; "
                                   f"known: {', '.join(known) or 'none'}")


class UnreachableError(WsortError):
    """No inverse-kinematics solution inside the joint limits reaches a target pose.

    Attributes:
        target: Human-readable name of the target, e.g. ``"grasp of red cube at (0.31, 0.15)"``.
    """

    def __init__(self, target: str, detail: str = "") -> None:
        self.target = target
        msg = f"unreachable: {target}"
        super().__init__(f"{msg} ({detail})" if detail else msg)


class PlanningError(WsortError):
    """No collision-free, time-parametrizable path was found."""


class DetectionError(WsortError):
    """Vision could not find what a stage needs (e.g. the calibration cube)."""


class ExecutionError(WsortError):
    """A trajectory cannot be executed from the arm's present state.

    Attributes:
        joint: Name of the offending joint.
        expected: The trajectory's start position [rad].
        actual: The measured position [rad].
    """

    def __init__(self, joint: str, expected: float, actual: float, tolerance: float) -> None:
        self.joint = joint
        self.expected = expected
        self.actual = actual
        super().__init__(f"trajectory starts at {joint} = {expected:.4f} rad but the arm is at {actual:.4f} rad "
                         f"(tolerance {tolerance} rad)")


class TrajectoryRefused(WsortError):
    """A ROS 2 trajectory (file or export) is refused: over the robot's limits, or for joints it does not have.

    Attributes:
        source: The file or run at fault.
    """

    def __init__(self, source: object, problem: str) -> None:
        self.source = str(source)
        super().__init__(f"{self.source}: {problem}")
