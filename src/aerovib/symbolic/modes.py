"""The modes of a lagrange system: its linearization handed to the mdof modal analysis."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Annotated, Any

from pydantic import Field

from ..errors import Problem
from ..mdof import ModalResult, modal_analysis
from ..mdof.modal import count_problems
from ..schema import analysis
from ..units import quantity
from .system import LagrangeSystem

__all__ = ["lagrange_modes"]


def _modes_problems(system: LagrangeSystem, settings: Mapping[str, Any]) -> list[Problem]:
    """At most as many modes as coordinates."""
    return count_problems(settings["count"], len(system.coordinates))


@analysis(check=_modes_problems)
def lagrange_modes(
    system: LagrangeSystem,
    *,
    count: Annotated[int, Field(ge=1)] | None = None,
    near: quantity("frequency", "nonnegative") | None = None,
) -> ModalResult:
    """Modes of the linearized system, by the mdof modal analysis (same keys and results).

    The linearization M x'' + C x' + K x = 0 about the equilibrium is handed to
    :func:`aerovib.mdof.modal_analysis` as an :class:`aerovib.mdof.MDOF`: natural
    frequencies, mass-normalized mode shapes, damping ratios (modal or complex modes),
    modal masses and the orthogonality check.

    Parameters
    ----------
    count : int, optional
        Number of modes (default all).
    near : float or str [rad/s], optional
        Find the ``count`` modes nearest this frequency instead of the lowest.

    Returns
    -------
    ModalResult
        As the mdof ``modes`` analysis (docs/model-reference.md).

    Raises
    ------
    AnalysisError
        No linearization, or one that is not a symmetric system with M > 0 and K >= 0 (an
        unstable equilibrium has no natural frequencies: see the system's ``poles``).
    """
    return modal_analysis.function(system.linearized(), count=count, near=near)
