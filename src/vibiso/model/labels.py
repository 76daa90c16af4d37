"""The names every layer shares, and the one parser and index of labels.

A DOF label is ``"<body>.<dof>"`` (:data:`DOF_NAMES`), a load label
``"<body>.<load>"`` (:data:`LOAD_NAMES`); a point's or a part's label has the
same shape.  :func:`split_label` is the one place that splits one, and
:func:`label_index` (or :func:`pick`, which lets ``None`` pick the only label)
the one place that finds one in a result's labels.
"""

from __future__ import annotations

from collections.abc import Sequence

from ..errors import AnalysisError, did_you_mean

__all__ = ["GROUND", "DOF_NAMES", "LOAD_NAMES", "split_label", "label_index", "pick",
           "load_index"]

#: The name of the rigid foundation in an isolator's ``body_b``.
GROUND = "ground"
#: A body's DOFs, in matrix order: translations then rotations about its CoG.
DOF_NAMES = ("x", "y", "z", "rx", "ry", "rz")
#: A body's generalised loads, in the order of :data:`DOF_NAMES`.
LOAD_NAMES = ("Fx", "Fy", "Fz", "Mx", "My", "Mz")


def split_label(label: str) -> tuple[str, str]:
    """``(body, name)`` of ``"<body>.<name>"``: split at the last dot, so a body's name may
    hold dots and a label without one is ``("", label)``."""
    body, _, name = label.rpartition(".")
    return body, name


def label_index(labels: Sequence[str], label: str, what: str, *,
                allowed: str | None = None) -> int:
    """The position of ``label`` in ``labels``; an AnalysisError naming ``what`` if absent.

    The message ends with the known labels, or with ``allowed`` when given (for a
    long list, say what a label looks like instead).
    """
    try:
        return list(labels).index(label)
    except ValueError:
        tail = allowed if allowed is not None else f"known: {', '.join(labels)}"
        raise AnalysisError(f'unknown {what} "{label}"{did_you_mean(label, labels)}; '
                            f"{tail}") from None


def pick(labels: Sequence[str], label: str | None, what: str) -> int:
    """The position of ``label`` in ``labels``, as :func:`label_index`; ``None`` picks the
    only one."""
    if label is None:
        if len(labels) == 1:
            return 0
        raise AnalysisError(f"name the {what}: one of {', '.join(labels)}")
    return label_index(labels, label, what)


def load_index(bodies: Sequence[str], label: str) -> int:
    """The row of a unit load ``"<body>.Fx|Fy|Fz|Mx|My|Mz"`` in the generalised load vector
    of the bodies ``bodies`` (in model order); an AnalysisError if it names no load."""
    body, load = split_label(label)
    if body not in bodies or load not in LOAD_NAMES:
        known = [f"{b}.{name}" for b in bodies for name in LOAD_NAMES]
        raise AnalysisError(
            f'unknown input "{label}"{did_you_mean(label, known)}: an input is '
            f"<body>.Fx|Fy|Fz|Mx|My|Mz with a body of {', '.join(bodies)}")
    return 6 * list(bodies).index(body) + LOAD_NAMES.index(load)
