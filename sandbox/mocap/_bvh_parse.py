"""The BVH text reader behind :func:`sandbox.mocap.read_bvh`: the hierarchy token by token,
the motion block in one call of ``numpy.loadtxt`` (and, only when that fails, line by line to
say which line is wrong and what was expected there).

Every error is a ``ValueError`` that starts with the line number.
"""

from __future__ import annotations

import io
import re
import warnings
from dataclasses import dataclass, field

import numpy as np

__all__ = ["CHANNEL_NAMES", "Hierarchy", "channel_name", "parse_bvh"]

#: The six channel names in the one spelling kept (files spell them in any letter case).
CHANNEL_NAMES = ("Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation")
_BY_LOWER = {name.lower(): name for name in CHANNEL_NAMES}
_MOTION = re.compile(r"^[ \t]*MOTION[ \t]*\r?$", re.IGNORECASE | re.MULTILINE)
_FRAMES = re.compile(r"^\s*frames\s*:\s*(\S*)\s*$", re.IGNORECASE)
_FRAME_TIME = re.compile(r"^\s*frame\s+time\s*:\s*(\S*)\s*$", re.IGNORECASE)


def channel_name(name: str) -> str | None:
    """The kept spelling of a channel name read in any letter case, or None if unknown."""
    return _BY_LOWER.get(name.lower()) if isinstance(name, str) else None


@dataclass
class Hierarchy:
    """What the HIERARCHY section declares, joints in file order."""

    joints: list[str] = field(default_factory=list)
    parents: list[int] = field(default_factory=list)
    offsets: list[list[float]] = field(default_factory=list)
    channels: list[tuple[str, ...]] = field(default_factory=list)
    end_sites: list[list[list[float]]] = field(default_factory=list)
    lines: list[int] = field(default_factory=list)  # where each joint was opened


class _Tokens:
    """The header's whitespace-separated tokens with their line numbers, read one by one."""

    def __init__(self, text: str) -> None:
        self.items = [
            (n, tok) for n, line in enumerate(text.splitlines(), 1) for tok in line.split()
        ]
        self.i = 0
        self.last_line = text.count("\n") + 1

    def peek(self) -> str | None:
        return self.items[self.i][1] if self.i < len(self.items) else None

    def line(self) -> int:
        return self.items[self.i][0] if self.i < len(self.items) else self.last_line

    def fail(self, expected: str) -> ValueError:
        tok = self.peek()
        got = "the end of the hierarchy" if tok is None else repr(tok)
        return ValueError(f"line {self.line()}: expected {expected}; got {got}")

    def take(self, expected: str, keyword: str | None = None) -> str:
        tok = self.peek()
        if tok is None or (keyword is not None and tok.upper() != keyword.upper()):
            raise self.fail(expected)
        self.i += 1
        return tok

    def number(self, expected: str) -> float:
        tok = self.peek()
        try:
            value = float(tok) if tok is not None else np.nan
        except ValueError:
            value = np.nan
        if not np.isfinite(value):
            raise self.fail(expected)
        self.i += 1
        return value


def _open_joint(tokens: _Tokens, tree: Hierarchy, kind: str, parent: int, max_joints: int) -> None:
    """Read ``name { OFFSET x y z CHANNELS n ...`` of a ROOT or JOINT (its keyword taken)."""
    line = tokens.line()
    name = tokens.peek()
    if name is None or name == "{":
        raise tokens.fail(f"a name after {kind}")
    tokens.i += 1
    if len(tree.joints) >= max_joints:
        raise ValueError(
            f"line {line}: more than MAX_BVH_JOINTS = {max_joints:,} joints; raise "
            "sandbox.mocap.bvh.MAX_BVH_JOINTS to read this file"
        )
    tokens.take(f"'{{' after {kind} {name}", "{")
    tokens.take(f"OFFSET in joint {name!r}", "OFFSET")
    offset = [tokens.number(f"a number in the OFFSET of joint {name!r}") for _ in range(3)]
    tokens.take(f"CHANNELS in joint {name!r}", "CHANNELS")
    count = tokens.peek()
    if count is None or not count.isdigit():
        raise tokens.fail(f"the number of channels of joint {name!r}")
    tokens.i += 1
    channels = []
    for _ in range(int(count)):
        spelled = channel_name(tokens.peek() or "")
        if spelled is None:
            raise tokens.fail(
                f"{count} channel names for joint {name!r} (Xposition ... Zrotation, any case)"
            )
        channels.append(spelled)
        tokens.i += 1
    tree.joints.append(name)
    tree.parents.append(parent)
    tree.offsets.append(offset)
    tree.channels.append(tuple(channels))
    tree.end_sites.append([])
    tree.lines.append(line)


def _end_site(tokens: _Tokens) -> list[float]:
    """Read ``Site [name] { OFFSET x y z }`` (the keyword End taken)."""
    tokens.take("'Site' after 'End'", "Site")
    if tokens.peek() != "{":
        tokens.i += 1  # an End Site may carry a name
    tokens.take("'{' after End Site", "{")
    tokens.take("OFFSET in an End Site", "OFFSET")
    offset = [tokens.number("a number in the OFFSET of an End Site") for _ in range(3)]
    tokens.take("'}' closing an End Site", "}")
    return offset


def parse_hierarchy(header: str, max_joints: int) -> Hierarchy:
    """The joints declared between HIERARCHY and MOTION (``header`` ends with MOTION)."""
    tokens = _Tokens(header)
    tokens.take("HIERARCHY at the start of a BVH file", "HIERARCHY")
    tree = Hierarchy()
    stack: list[int] = []  # the joints open at this point
    while True:
        tok = (tokens.peek() or "").upper()
        inside = f" inside joint {tree.joints[stack[-1]]!r}" if stack else ""
        if tok in ("ROOT", "JOINT") and (tok == "ROOT") == (not stack):
            tokens.i += 1
            _open_joint(tokens, tree, tok, stack[-1] if stack else -1, max_joints)
            stack.append(len(tree.joints) - 1)
        elif tok == "END" and stack:
            tokens.i += 1
            tree.end_sites[stack[-1]].append(_end_site(tokens))
        elif tok == "}" and stack:
            tokens.i += 1
            stack.pop()
        elif tok == "MOTION" and not stack and tree.joints:
            return tree
        elif stack:
            j = stack[-1]
            raise tokens.fail(f"JOINT, End Site or '}}'{inside} (opened on line {tree.lines[j]})")
        else:
            raise tokens.fail("ROOT" + (" or MOTION" if tree.joints else ""))


def _header_value(line: str, number: int, pattern: re.Pattern[str], what: str) -> str:
    match = pattern.match(line)
    if match is None or not match.group(1):
        raise ValueError(f"line {number}: expected '{what} <value>'; got {line.strip()!r}")
    return match.group(1)


def _diagnose(block: str, first_line: int, n_frames: int, names: list[str]) -> ValueError:
    """Why the motion block did not read as (n_frames, C) finite numbers: the first bad line."""
    C = len(names)
    frame, last = 0, first_line - 1
    for number, line in enumerate(block.splitlines(), first_line):
        values = line.split()
        if not values:
            continue
        last = number
        if len(values) != C:
            return ValueError(
                f"line {number}: expected {C} values in frame {frame} (the channels the "
                f"hierarchy declares); got {len(values)}"
            )
        for k, value in enumerate(values):
            try:
                ok = bool(np.isfinite(float(value)))
            except ValueError:
                ok = False
            if not ok:
                return ValueError(
                    f"line {number}: expected a finite number for {names[k]} in frame "
                    f"{frame}; got {value!r}"
                )
        frame += 1
    return ValueError(
        f"line {first_line - 2}: the header says Frames: {n_frames:,} but {frame:,} frame "
        f"lines follow (lines {first_line} to {last})"
    )


def parse_bvh(text: str, max_joints: int, max_frames: int) -> tuple[Hierarchy, float, np.ndarray]:
    """(hierarchy, frame time, motion (F, C)) of a BVH file's text."""
    found = _MOTION.search(text)
    if found is None:
        parse_hierarchy(text, max_joints)  # reports what is wrong or missing before MOTION
        end = text.count("\n") + 1
        raise ValueError(f"line {end}: expected MOTION; got the end of the file")
    tree = parse_hierarchy(text[: found.end()], max_joints)
    motion_line = text.count("\n", 0, found.start()) + 1
    rest = text[found.end() :].split("\n", 3)[1:]
    while len(rest) < 3:
        rest.append("")
    frames = _header_value(rest[0], motion_line + 1, _FRAMES, "Frames:")
    if not frames.isdigit() or int(frames) < 1:
        raise ValueError(
            f"line {motion_line + 1}: expected a whole number of frames >= 1; got {frames!r}"
        )
    n_frames = int(frames)
    if n_frames > max_frames:
        raise ValueError(
            f"line {motion_line + 1}: Frames: {n_frames:,} exceeds MAX_BVH_FRAMES = "
            f"{max_frames:,}; raise sandbox.mocap.bvh.MAX_BVH_FRAMES to read this file"
        )
    step = _header_value(rest[1], motion_line + 2, _FRAME_TIME, "Frame Time:")
    try:
        frame_time = float(step)
    except ValueError:
        frame_time = np.nan
    if not (np.isfinite(frame_time) and frame_time > 0):
        raise ValueError(f"line {motion_line + 2}: expected a positive Frame Time; got {step!r}")
    names = [f"{j} {c}" for j, chans in zip(tree.joints, tree.channels, strict=True) for c in chans]
    if not names:
        raise ValueError(f"line {tree.lines[0]}: the hierarchy declares no channels")
    block = rest[2]
    try:
        with warnings.catch_warnings():  # an empty block warns; it is reported below
            warnings.simplefilter("ignore", UserWarning)
            motion = np.loadtxt(io.StringIO(block), dtype=float, comments=None, ndmin=2)
    except ValueError:
        motion = np.empty((0, 0))
    if motion.shape != (n_frames, len(names)) or not np.isfinite(motion).all():
        raise _diagnose(block, motion_line + 3, n_frames, names)
    return tree, frame_time, motion
