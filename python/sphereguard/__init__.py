"""Sphere-based collision detection and clearance queries with a proven safety buffer.

Lengths in metres, angles in radians, points in the world frame (docs/python.md). The compiled
extension `sphereguard._sphereguard` holds everything; this package re-exports its public names and
ships the type stubs (__init__.pyi, py.typed).
"""
from . import _sphereguard
from ._sphereguard import *  # noqa: F401,F403
from ._sphereguard import __version__

__all__ = sorted(name for name in dir(_sphereguard) if not name.startswith("_"))
