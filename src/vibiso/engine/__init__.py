"""The engine: assembly, the element layer, the solver dispatch and the modes."""
