"""Sliding-mode (variable-structure) control from Python.

NumPy arrays in and out: matrices are float64 2-D arrays, poles complex128 1-D arrays.
Every refusal of the toolkit raises a subclass of :class:`vs.VsError` named after the Rust
error type it comes from (:class:`vs.DesignError`, :class:`vs.PlantError`,
:class:`vs.ControlError`, :class:`vs.SimError`; :class:`vs.DescriptionError` for loop and
campaign documents), with the same message; its ``kind``
attribute names the variant (``"Uncontrollable"``, ``"InvalidParameter"``, ...). A value of a
document that a library layer refuses raises that layer's class (a law the control layer
refuses: :class:`vs.ControlError`), with the document's message naming the key.
"""

import json as _json

from . import _vs
from ._vs import *  # noqa: F401,F403

__all__ = [name for name in dir(_vs) if not name.startswith("_")]


def _plain(value):
    """The JSON form of what `json` cannot write itself: NumPy arrays and scalars."""
    tolist = getattr(value, "tolist", None)
    if callable(tolist):
        return tolist()
    raise TypeError(f"{type(value).__name__} cannot be written into a description")


def _document(description):
    return _json.dumps(description, default=_plain, allow_nan=False)


def simulate(loop):
    """Runs the closed loop described by `loop`, a dict with the keys of the `vs simulate`
    command's loop file (`plant`, `surface`, `law`, `actuator`, `disturbances`,
    `initial_state`, `horizon`, `step`, `decimation`, `metrics`); matrices as nested lists
    or NumPy arrays. Returns a :class:`vs.Simulation` with the run's metrics and trace.
    A document the description refuses raises :class:`vs.DescriptionError` naming the key; a
    value a library layer refuses, that layer's class (:class:`vs.ControlError`, ...).
    """
    return _vs._simulate_json(_document(loop))


def campaign(description, *, shard=None, threads=None):
    """Runs the campaign described by `description`, a dict with the keys of the
    `vs campaign` command's file (`runs`, `seed`, `parameters`, `loop`), whole or only
    `shard=(i, n)` (or ``"i/n"``): the contiguous runs ⌊i R/n⌋ .. ⌊(i+1) R/n⌋, each drawn
    from the generator of its index in the whole campaign. `threads` worker threads
    (rayon's default when None). Returns a :class:`vs.CampaignResult`; write a shard with
    its ``write(path)`` and combine shard files with :func:`vs.merge_campaign`.
    """
    if isinstance(shard, str):
        index, sep, count = shard.partition("/")
        if not sep:
            raise ValueError(f"shard {shard!r} is not of the form 'i/n'")
        shard = (int(index), int(count))
    return _vs._campaign_json(_document(description), shard, threads)


__all__ += ["simulate", "campaign"]
