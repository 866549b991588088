"""Three-dimensional floating-base robots (trees of rigid bodies, from arrays or URDF) and their scenes."""
