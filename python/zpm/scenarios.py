"""Every scene zpm ships, planar and 3D, by constructor and by name.

The planar scenes (the paper's emplacement, random scenes) are
:mod:`zpm.planar.scenarios`; the 3D ones (swimmers, free-floating arms, the
satellite's arm) :mod:`zpm.spatial.scenarios`. Both are offered here.
"""

from __future__ import annotations

from functools import partial
from typing import Callable

# Re-exported: zpm.scenarios is where users find every scene.
from .planar.scenarios import (DATA, EMPLACEMENT_LAYOUTS, MIN_RANDOM_LINKS, RANDOM_MODELS, Scenario, emplacement,
                               obstacle_free, random_scene, small, u_shapes)
from .spatial.scenarios import SpatialScenario, free_floating_arm, satellite_arm, swimmer_3d

NAMED = ("emplacement-1", "emplacement-2", "emplacement-3", "obstacle-free", "small", "satellite-arm",
         "free-floating-arm-N", "swimmer-3d-N")
"""The scenes :func:`by_name` knows; N a joint count (arm) or link count (swimmer)."""


def by_name(name: str, seed: int = 0):
    """The scene called ``name`` (one of :data:`NAMED`), with ``seed`` for the 3D rod scenes' shapes.

    Raises
    ------
    ValueError
        For another name.
    """
    fixed: dict[str, Callable[[], object]] = {"obstacle-free": obstacle_free, "small": small,
                                              "satellite-arm": satellite_arm}
    fixed.update({f"emplacement-{k}": partial(emplacement, k) for k in EMPLACEMENT_LAYOUTS})
    if name in fixed:
        return fixed[name]()
    for prefix, build in (("free-floating-arm-", free_floating_arm), ("swimmer-3d-", swimmer_3d)):
        count = name[len(prefix):] if isinstance(name, str) and name.startswith(prefix) else ""
        if count.isdigit():
            return build(int(count), seed=seed)
    raise ValueError(f"scene must be one of {', '.join(NAMED)}, got {name!r}")
