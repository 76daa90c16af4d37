"""Flexible foundations: receptance models, coupling and insertion loss.

One protocol and one module per model, as scikit-rf's ``media``:

* :mod:`.base`: the :class:`FoundationModel` protocol and the :class:`Foundation` container;
* :mod:`.springs`, :mod:`.plate`, :mod:`.measured`: the models;
* :mod:`.interface`: which isolator stands on which point;
* :mod:`.coupling`: :func:`foundation_response`, the mounted machine;
* :mod:`.insertion`: :func:`insertion_loss`, against the machine bolted down.

The files tables come from are read in :mod:`vibiso.io` (``foundation_csv``,
``foundation_uff``).
"""

from .base import POINT_DOFS, Foundation, FoundationModel
from .coupling import FoundationResponse, foundation_response
from .insertion import InsertionLoss, bolted_response, insertion_loss, rigid_insertion_loss
from .measured import MeasuredReceptance
from .plate import InfinitePlate, plate_point_mobility
from .springs import Springs

__all__ = ["Foundation", "FoundationModel", "FoundationResponse", "foundation_response",
           "InsertionLoss", "insertion_loss", "rigid_insertion_loss", "bolted_response",
           "Springs", "InfinitePlate", "plate_point_mobility", "MeasuredReceptance",
           "POINT_DOFS"]
