"""The names every layer shares: the ground, the six DOFs and the six loads of a body."""

__all__ = ["GROUND", "DOF_NAMES", "LOAD_NAMES"]

#: The name of the rigid foundation in an isolator's ``body_b``.
GROUND = "ground"
#: A body's DOFs, in matrix order: translations then rotations about its CoG.
DOF_NAMES = ("x", "y", "z", "rx", "ry", "rz")
#: A body's generalised loads, in the order of :data:`DOF_NAMES`.
LOAD_NAMES = ("Fx", "Fy", "Fz", "Mx", "My", "Mz")
