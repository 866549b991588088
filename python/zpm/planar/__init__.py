"""Planar floating-base chains: the paper's swimmer (resistive-force drag) and free-floating chains (zero momentum)."""
