"""p-k flutter sweep of 1,000 speeds: aerovib's stacked solver against a per-speed, per-mode loop.

The baseline is what a user writes: for each speed, for each mode, iterate k = Im(s) b / U
(same tolerance) with Theodorsen's C(k) from ``scipy.special.hankel2``, H&P's form of the
loads, one ``scipy.linalg.eig`` per iteration, the root kept by MAC with the previous speed.
"""

import math

import numpy as np
import scipy.linalg
from run import Row, best_of
from scipy.special import hankel2

from aerovib.aero import TypicalSection, pk_sweep

TOLERANCE = 1e-10


def pk_loop(mass, stiffness, loads, b: float, speeds: np.ndarray, scales: np.ndarray):
    """The user's p-k loop: per speed, per mode, iterate k = |Im s| b / U with the loads
    ``loads(u, w)`` (generalized forces of unit coordinates at frequency w), one
    ``scipy.linalg.eig`` per iteration, the root kept by MAC with the previous speed's."""
    n = mass.shape[0]
    w2, phi = scipy.linalg.eigh(stiffness, mass)
    omega, shapes = list(np.sqrt(w2)), [phi[:, j] / scales for j in range(n)]
    roots = np.empty((speeds.size, n), complex)
    for i, u in enumerate(speeds):
        for j in range(n):
            kk = max(omega[j] * b / u, 1e-6)
            for _ in range(100):
                w = kk * u / b
                q_mat = loads(u, w)
                keff = stiffness - q_mat.real
                ceff = -q_mat.imag / w
                state = np.block(
                    [
                        [np.zeros((n, n)), np.eye(n)],
                        [-np.linalg.solve(mass, keff), -np.linalg.solve(mass, ceff)],
                    ]
                )
                lam, vec = scipy.linalg.eig(state)
                best, pick = -1.0, 0
                for p in range(2 * n):
                    if lam[p].imag < 0:
                        continue
                    x = vec[:n, p] / scales
                    mac = abs(np.vdot(shapes[j], x)) ** 2 / (
                        np.vdot(x, x).real * np.vdot(shapes[j], shapes[j]).real
                    )
                    if mac > best:
                        best, pick = mac, p
                s = lam[pick]
                k_new = abs(s.imag) * b / u
                done = abs(k_new - kk) <= TOLERANCE * max(k_new, 1e-6)
                kk = max(k_new, 1e-6)
                if done:
                    break
            roots[i, j] = s
            omega[j], shapes[j] = abs(s.imag), vec[:n, pick] / scales
    return roots


def baseline(section: TypicalSection, speeds: np.ndarray) -> np.ndarray:
    b, a, rho = section.b, section.a, section.air_density

    def loads(u: float, w: float) -> np.ndarray:
        """H&P: L and M_EA for unit h and unit theta at frequency w."""
        kk = w * b / u
        h1, h0 = hankel2(1, kk), hankel2(0, kk)
        c = h1 / (h1 + 1j * h0)
        q_mat = np.empty((2, 2), complex)
        for col, (h, th) in enumerate([(1.0, 0.0), (0.0, 1.0)]):
            hd, thd, hdd, thdd = 1j * w * h, 1j * w * th, -w * w * h, -w * w * th
            lift = 2 * math.pi * rho * u * b * c * (hd + u * th + b * (0.5 - a) * thd)
            lift += math.pi * rho * b * b * (hdd + u * thd - b * a * thdd)
            m4 = -math.pi * rho * b**3 * (hdd / 2 + u * thd + b * (1 / 8 - a / 2) * thdd)
            q_mat[:, col] = [-lift, m4 + b * (0.5 + a) * lift]
        return q_mat

    m, k = section.mass_matrix, section.stiffness_matrix
    return pk_loop(m, k, loads, b, speeds, np.array([b, 1.0]))


def run(quick: bool = False) -> list[Row]:
    n = 200 if quick else 1000
    section = TypicalSection(
        semichord=1, a=-0.2, x_theta=0.1, mu=20, r2=0.24, sigma=0.4, omega_theta=1
    )
    system = section.aeroelastic_system()
    speeds = np.linspace(0.05, 2.5, n)  # below divergence, through flutter (U/(b w) = 2.18)

    t_ours, ours = best_of(lambda: pk_sweep(system, speeds, tolerance=TOLERANCE))
    t_base, base = best_of(lambda: baseline(section, speeds), repeat=1)
    # aperiodic roots (Im s = 0) differ by O(1e-6): aerovib takes Q_R at k = 0 there
    periodic = np.abs(base.imag) > 1e-3 * np.max(np.abs(base))
    error = np.max(np.abs(ours.roots - base)[periodic] / np.abs(base[periodic]))
    return [
        Row(
            f"p-k sweep, {n:,} speeds x 2 modes, Theodorsen",
            t_ours,
            "per-speed, per-mode loop (scipy eig)",
            t_base,
            f"oscillatory roots agree to {error:.0e}",
        )
    ]
