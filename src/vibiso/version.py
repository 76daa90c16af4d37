"""The installed vibiso's version, for the modules that write it into files
(``vibiso.__version__`` is this, looked up on first use)."""

from __future__ import annotations

__all__ = ["version"]


def version() -> str:
    """The installed distribution's version (read from its metadata only when asked)."""
    from importlib.metadata import PackageNotFoundError
    from importlib.metadata import version as distribution_version

    try:
        return distribution_version("vibiso")
    except PackageNotFoundError:  # running from a source tree without installing
        return "0+unknown"
