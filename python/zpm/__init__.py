"""zpm: motion planning on zero-perturbation manifolds for floating-base robots."""

from importlib.metadata import PackageNotFoundError, version

from .collision import CollisionWorld
from .integration import DEFAULT_MAX_STEP, integrate_base
from .models import COMPONENTS, ChainModel, CustomChain, FreeFloatingChain, ViscousChain

try:
    __version__ = version("zpm")
except PackageNotFoundError:  # running from a source tree
    __version__ = "0.0.0+unknown"

__all__ = [
    "COMPONENTS",
    "ChainModel",
    "CollisionWorld",
    "CustomChain",
    "DEFAULT_MAX_STEP",
    "FreeFloatingChain",
    "ViscousChain",
    "integrate_base",
    "__version__",
]
