"""Flexible foundations: receptance models, coupling and insertion loss.

One protocol and one module per model, as scikit-rf's ``media``:

* :mod:`.base`: the :class:`FoundationModel` protocol, and the receptance of a
  :class:`~vibiso.model.foundation.Foundation` (the model value: points and table or model);
* :mod:`.springs`, :mod:`.plate`, :mod:`.measured`: the models;
* :mod:`.interface`: which isolator stands on which point;
* :mod:`.coupling`: :func:`foundation_response`, the mounted machine;
* :mod:`.insertion`: :func:`insertion_loss`, against the machine bolted down.

The files tables come from are read in :mod:`vibiso.io` (``foundation_csv``,
``foundation_uff``).
"""

from .base import FoundationModel, dynamic_stiffness_at, receptance_at, receptance_model
from .coupling import FoundationResponse, foundation_response
from .insertion import InsertionLoss, bolted_response, insertion_loss, rigid_insertion_loss
from .measured import MeasuredReceptance
from .plate import InfinitePlate, plate_foundation, plate_point_mobility
from .springs import Springs, springs_foundation

__all__ = ["FoundationModel", "receptance_model", "receptance_at", "dynamic_stiffness_at",
           "FoundationResponse", "foundation_response",
           "InsertionLoss", "insertion_loss", "rigid_insertion_loss", "bolted_response",
           "Springs", "springs_foundation", "InfinitePlate", "plate_foundation",
           "plate_point_mobility", "MeasuredReceptance"]
