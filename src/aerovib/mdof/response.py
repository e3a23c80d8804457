r"""Response of an mdof system M x'' + C x' + K x = f(t): free, harmonic, FRF, time histories.

This module gathers the public names of the response modules, one idea each:
:mod:`~aerovib.mdof.free` (``free``), :mod:`~aerovib.mdof.harmonic` (``harmonic``),
:mod:`~aerovib.mdof.frf` (``frf``), :mod:`~aerovib.mdof.transient` (``time_response``),
:mod:`~aerovib.mdof.forcing` (``forcing``), over :mod:`~aerovib.mdof.receptance` (H(w)),
:mod:`~aerovib.mdof.superposition` (modal superposition in time),
:mod:`~aerovib.mdof.basis` (the modes kept and the static correction) and
:mod:`~aerovib.mdof.dofs` (DOF selections). The methods:

Modal superposition (Rao, *Mechanical Vibrations*, 6th ed., sections 6.12-6.14; Inman,
*Engineering Vibration*, 4th ed., sections 4.4-4.6). With the undamped modes
K phi_r = w_r^2 M phi_r, mass-normalized (Phi^T M Phi = I), x = Phi q uncouples the
equations when the damping is proportional (Phi^T C Phi diagonal, c_r = 2 zeta_r w_r):

.. math::

    \ddot q_r + c_r \dot q_r + \omega_r^2 q_r = \phi_r^T f(t),\qquad
    q_r(0) = \phi_r^T M x_0,\quad \dot q_r(0) = \phi_r^T M v_0 .

* Free response: each q_r in closed form (:func:`aerovib.sdof.free_response`, every damping
  class; a rigid-body mode, w_r = 0, moves as q0 + qd0 t). General (non-proportional)
  damping: the state-space form's matrix exponential (:mod:`aerovib.mdof.statespace`).
* Harmonic steady state: X = (K - w^2 M + i w C)^{-1} F, x_j(t) = |X_j| cos(w t - phase_j)
  for a force F cos(w t) (Rao section 5.6, eq. 5.26 ff.).
* Frequency response (receptance; Ewins, *Modal Testing*, 2nd ed., sections 2.3-2.4):

  .. math::

      H(\omega) = (K - \omega^2 M + i\omega C)^{-1}
               = \sum_{r \le m} \frac{\phi_r \phi_r^T}{\omega_r^2 - \omega^2 + i\omega c_r}
                 + \sum_{r > m} \frac{\phi_r \phi_r^T}{\omega_r^2 - \omega^2 + i\omega c_r}

  by a direct solve per frequency, or by superposition of the m lowest modes plus the
  residual of the truncated ones. Below their frequencies the residual is
  R_0 + omega^2 R_2 + O(omega^4 / omega_r^6): the static correction (residual flexibility)
  R_0 = sum_{r>m} phi_r phi_r^T / omega_r^2 and its first inertia term
  R_2 = sum_{r>m} phi_r phi_r^T / omega_r^4, both found without the truncated modes
  (Craig & Kurdila, *Fundamentals of Structural Dynamics*, 2nd ed., section 14.3):

  .. math::

      F_1 = (K - sM)^{-1} - \sum_{r \le m} \frac{\phi_r \phi_r^T}{\omega_r^2 - s},\quad
      F_2 = (K - sM)^{-1} M (K - sM)^{-1} - \sum_{r \le m}
            \frac{\phi_r \phi_r^T}{(\omega_r^2 - s)^2},\quad
      R_0 = F_1 - s F_2,\ R_2 = F_2

  with s = 0, or s = -omega_1^2 (the lowest elastic mode) when rigid-body modes make K
  singular. The truncated modes' damping is left out. Mobility is i w H, accelerance -w^2 H.
* Time response to arbitrary forces: the modal equations discretized exactly
  (:func:`aerovib.numerics.discretize.second_order_response` with k = w_r^2, c = c_r, so that a
  damped rigid-body mode is exact too; force linear between samples), plus R_0 f(t)
  for the truncated modes (the mode-acceleration correction).
* General (non-proportional) damping: the modal equations stay coupled through the full
  modal damping matrix Phi^T C Phi; their first-order form is discretized exactly as a whole
  (:func:`coupled_modal_response`, :func:`aerovib.numerics.discretize.state_space_response`: a
  well-conditioned block diagonalization, so that critically damped and repeated poles are
  exact too). Dense systems keep every mode (exact); a sparse model keeps the lowest
  ``modes`` (default 20), with the static correction of the others and without their
  damping coupling.
"""

from __future__ import annotations

from typing import Any

from ..lazy import moved
from .basis import COVER as COVER
from .basis import DENSE_MODES as DENSE_MODES
from .basis import MODAL_MAX as MODAL_MAX
from .basis import MODAL_START as MODAL_START
from .basis import ModalBasis as ModalBasis
from .basis import modal_basis as modal_basis
from .basis import residual_flexibility
from .dofs import MAX_NUMBERS as MAX_NUMBERS
from .dofs import SUMMARY_DOFS as SUMMARY_DOFS
from .dofs import Count as Count
from .dofs import DofSelection, dof_indices, dof_values
from .forcing import ForcedResponse, forced_response
from .free import MDOFFreeResponse, free_vibration, modal_free_response
from .frf import FrequencyResponse, frequency_response
from .harmonic import MDOFHarmonicResponse, harmonic_response, harmonic_solve, support_load
from .receptance import BOUND_DOFS as BOUND_DOFS
from .receptance import DIRECT_LIMIT as DIRECT_LIMIT
from .receptance import FRF_TOLERANCE as FRF_TOLERANCE
from .receptance import (
    Receptance,
    receptance,
    receptance_direct,
    receptance_estimated,
    receptance_modal,
    truncation_bound,
)
from .superposition import coupled_modal_response as coupled_modal_response
from .transient import (
    BaseAcceleration,
    ForceHistory,
    MDOFTimeResponse,
    support_motion,
    time_response,
)

__all__ = [
    "BaseAcceleration",
    "DofSelection",
    "ForceHistory",
    "ForcedResponse",
    "FrequencyResponse",
    "MDOFFreeResponse",
    "MDOFHarmonicResponse",
    "MDOFTimeResponse",
    "Receptance",
    "dof_indices",
    "dof_values",
    "forced_response",
    "free_vibration",
    "frequency_response",
    "harmonic_response",
    "harmonic_solve",
    "modal_free_response",
    "receptance",
    "receptance_direct",
    "receptance_estimated",
    "receptance_modal",
    "residual_flexibility",
    "support_load",
    "support_motion",
    "time_response",
    "truncation_bound",
]

DEPRECATED = {
    "HarmonicResponse": "aerovib.mdof:MDOFHarmonicResponse",
    "TimeResponse": "aerovib.mdof:MDOFTimeResponse",
}
"""Old names of the mdof result classes (they shared their names with the sdof ones, which
keep them), kept for one release: ``aerovib.mdof.response.HarmonicResponse`` warns and gives
the new class."""


def __getattr__(name: str) -> Any:
    return moved(__name__, name, DEPRECATED)
