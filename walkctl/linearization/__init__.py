"""Feedback linearization: Spong's collocated form (3.16)-(3.17) and the order-3
coordinates xi of section 3.1.3."""

from .acrobot_xi import AcrobotLinearization
from .collocated import collocated_linearization

__all__ = ["AcrobotLinearization", "collocated_linearization"]
