"""The cantilever wing: its finite-element structure, and the p-k sweep on strip theory.

1. Structure. A stepped wing with a tip store, its lowest coupled bending-torsion modes from
   finite elements. The baseline is what a user writes: the same elements (Hermite bending,
   quadratic torsion, 5-point Gauss) assembled element by element in a Python loop into dense
   matrices, then ``scipy.linalg.eigh`` on the lowest modes. Accuracy against the exact
   frequencies of the stepped beam (transfer matrices, tests/aero/test_wing_fe.py) and, for
   scale, the same wing's assumed modes (Rayleigh-Ritz, smooth shapes: 1/n convergence).
2. Flutter. A p-k sweep of the Goland wing on its coupled FE modes with Theodorsen strips.
   The baseline integrates strip theory afresh at every iteration (vectorized over the strips
   with numpy, C(k) from ``scipy.special.hankel2``), for each speed and each mode, with one
   ``scipy.linalg.eig`` per iteration and the root kept by MAC; aerovib splits Q(k) once into
   k-independent matrices and solves all speeds and modes as stacked arrays.
"""

import functools
import math
import sys
from pathlib import Path

import numpy as np
import scipy.linalg
from bench_flutter import TOLERANCE, pk_loop
from run import Row, best_of
from scipy.special import hankel2

from aerovib.aero import Wing
from aerovib.aero.sweeps import pk_sweep
from aerovib.continuous.bending_torsion import GAUSS_POINTS, _element_rows

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "aero"))
from test_wing_fe import GOLAND, STEPPED, STORE, exact_frequencies, stepped_pieces


def loop_assembly(wing: Wing, count: int) -> np.ndarray:
    """The user's finite-element code: one element at a time, dense matrices, eigh."""
    nodes = wing.nodes * wing.semispan
    n = 4 * (nodes.size - 1) + 3
    K, M = np.zeros((n, n)), np.zeros((n, n))
    x, weights = np.polynomial.legendre.leggauss(GAUSS_POINTS)
    for e in range(nodes.size - 1):
        h = nodes[e + 1] - nodes[e]
        for xg, wg in zip(x, weights, strict=True):
            s = (xg + 1) / 2
            p = wing.section(np.array([nodes[e] + h * s]))
            w, w2, t, t1 = (r[0] for r in _element_rows(np.array([s]), np.array([h])))
            c = wg * h / 2
            dofs = slice(4 * e, 4 * e + 7)
            M[dofs, dofs] += c * (
                p["mass"][0] * np.outer(w, w)
                + p["static_moment"][0] * (np.outer(w, t) + np.outer(t, w))
                + p["inertia"][0] * np.outer(t, t)
            )
            K[dofs, dofs] += c * (
                p["bending_stiffness"][0] * np.outer(w2, w2)
                + p["torsional_stiffness"][0] * np.outer(t1, t1)
            )
    for pm in wing.point_masses or ():
        node = int(np.argmin(np.abs(nodes - pm.position * wing.semispan)))
        i, j = 4 * node, 4 * node + 2
        M[i, i] += pm.mass
        M[i, j] += pm.mass * pm.offset
        M[j, i] += pm.mass * pm.offset
        M[j, j] += pm.inertia + pm.mass * pm.offset**2
    w2 = scipy.linalg.eigh(K[3:, 3:], M[3:, 3:], eigvals_only=True, subset_by_index=[0, count - 1])
    return np.sqrt(w2)


def structure_rows(quick: bool) -> list[Row]:
    elements = 100 if quick else 400
    count = 5
    masses = [(8.0, STORE["mass"], STORE["offset"], STORE["inertia"])]

    def ours() -> np.ndarray:
        wing = Wing(
            **STEPPED,
            structure="finite_elements",
            modes=count,
            elements=elements,
            point_masses=[STORE],
        )
        return wing.basis.frequencies_rad_s

    t_ours, w = best_of(ours)
    wing = Wing(
        **STEPPED, structure="finite_elements", modes=count, elements=elements, point_masses=[STORE]
    )
    t_base, w_base = best_of(lambda: loop_assembly(wing, count), repeat=1)
    exact = exact_frequencies(w, stepped_pieces(), masses)
    err = np.max(np.abs(w / exact - 1))
    err_base = np.max(np.abs(w_base / exact - 1))
    t_ritz, ritz = best_of(
        lambda: Wing(**STEPPED, modes=(16, 16), point_masses=[STORE]).properties(), repeat=1
    )
    err_ritz = np.max(np.abs(ritz.natural_frequencies_rad_s[:count] / exact - 1))
    return [
        Row(
            f"stepped wing + tip store, {elements} FE, lowest {count} coupled modes",
            t_ours,
            "element loop, dense eigh",
            t_base,
            f"vs exact: {err:.0e} (loop {err_base:.0e})",
        ),
        Row(
            f"same wing, {elements} FE against assumed modes",
            t_ours,
            "assumed modes 16+16 (Rayleigh-Ritz)",
            t_ritz,
            f"vs exact: FE {err:.0e}, Ritz {err_ritz:.0e}",
        ),
    ]


def strip_loads(wing: Wing, u: float, w: float) -> np.ndarray:
    """Generalized aerodynamic forces at speed u and frequency w, integrated over the strips:
    each strip's Theodorsen loads (H&P eq. 5.311-5.312, as in bench_flutter) for unit h and
    unit theta, projected on the coordinates."""
    s = wing.strips
    rho, b, a = wing.air_density, s.chord / 2, s.a
    kk = w * b / u
    h1, h0 = hankel2(1, kk), hankel2(0, kk)
    c = h1 / (h1 + 1j * h0)
    q = np.empty((s.y.size, 2, 2), complex)
    for col, (h, th) in enumerate([(1.0, 0.0), (0.0, 1.0)]):
        hd, thd, hdd, thdd = 1j * w * h, 1j * w * th, -w * w * h, -w * w * th
        lift = 2 * math.pi * rho * u * b * c * (hd + u * th + b * (0.5 - a) * thd)
        lift = lift + math.pi * rho * b * b * (hdd + u * thd - b * a * thdd)
        m4 = -math.pi * rho * b**3 * (hdd / 2 + u * thd + b * (1 / 8 - a / 2) * thdd)
        q[:, 0, col], q[:, 1, col] = -lift, m4 + b * (0.5 + a) * lift
    t = np.stack([s.w, s.theta], axis=1)  # (G, 2, n)
    return np.einsum("g,gai,gab,gbj->ij", s.weight, t, q, t)


def loop_pk(wing: Wing, speeds: np.ndarray) -> np.ndarray:
    m, k = wing.mass_matrix, wing.stiffness_matrix
    loads = functools.partial(strip_loads, wing)
    return pk_loop(m, k, loads, wing.reference_semichord, speeds, np.ones(m.shape[0]))


def flutter_rows(quick: bool) -> list[Row]:
    points = 20 if quick else 100
    wing = Wing(**GOLAND, structure="finite_elements", modes=6)
    system = wing.aeroelastic_system(apparent_mass=True)
    speeds = np.linspace(20.0, 180.0, points)
    t_ours, ours = best_of(lambda: pk_sweep(system, speeds, tolerance=TOLERANCE))
    t_base, base = best_of(lambda: loop_pk(wing, speeds), repeat=1)
    # each oscillatory root of ours against the nearest root of the baseline at its speed
    # (the two track modes differently where roots cross or turn aperiodic)
    scale = np.max(np.abs(base))
    distance = np.min(np.abs(ours.roots[:, :, None] - base[:, None, :]), axis=2)
    periodic = np.abs(ours.roots.imag) > 1e-3 * scale
    error = np.max(distance[periodic]) / scale
    return [
        Row(
            f"wing p-k sweep, {points} speeds x 6 FE modes, Theodorsen strips",
            t_ours,
            "per-speed, per-mode loop, Q(k) re-integrated",
            t_base,
            f"roots agree to {error:.0e} of max |s|",
        )
    ]


def run(quick: bool = False) -> list[Row]:
    return structure_rows(quick) + flutter_rows(quick)
