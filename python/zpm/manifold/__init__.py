"""The zero-perturbation manifold on any robot: the robot and scene interfaces, steering, exact connections,
brackets and base integration (the core's ``zpm/manifold``)."""
