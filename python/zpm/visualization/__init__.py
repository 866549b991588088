"""Figures, animations, and plans in 3D: ``zpm.view`` (viser, the ``[viewer]`` extra) and ``zpm.render`` (matplotlib)."""
