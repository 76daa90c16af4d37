"""Reading and writing models: the TOML model file and its schema."""

from .foundation_file import load_foundation
from .model_file import load, load_dict

__all__ = ["load", "load_dict", "load_foundation"]
