"""The lifting surface on any structural modes (aerovib.aero.modal_lifting_surface) and the
mode-set files (aerovib.io.modeset): the infinite plate spline against planes and the
plate's own shapes (Harder & Desmarais, J. Aircraft 9(2), 1972), the NPZ and CSV layouts,
their one-line errors, the convergence with the boxes, and Yates's flutter-speed index
(AGARD R-765, 1988)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from aerovib.aero.modal_lifting_surface import (
    LiftingSurface,
    cone_mass_ratio,
    flutter_speed_index,
    plate_mode_set,
    plate_planform,
)
from aerovib.errors import ModelError
from aerovib.io.modeset import ModeSetData, read_csv_modes, read_mode_set, write_npz
from aerovib.mdof.modeset import ModeSet
from aerovib.plates import Plate

K = [0.0, 0.1, 0.2, 0.4, 0.7, 1.0]
PLATE = dict(
    root_chord=0.3, tip_chord=0.2, span=0.5, sweep="20 deg", root="clamped",
    thickness=0.002, youngs_modulus=70e9, poissons_ratio=0.3, density=2700,
)  # fmt: skip


@pytest.fixture(scope="module")
def plate():
    return Plate(**PLATE)


@pytest.fixture(scope="module")
def surface(plate):
    return LiftingSurface(plate=plate, mode_count=4, plate_divisions=6, chordwise_panels=4,
                          spanwise_panels=6, reduced_frequencies=K, air_density=1.0)  # fmt: skip


def _plane_set(tmp_path):
    rng = np.random.default_rng(1)
    xy = rng.uniform([0, 0], [0.4, 0.5], size=(30, 2))
    z = np.column_stack([0.01 + 0.2 * xy[:, 0] - 0.1 * xy[:, 1], 0.3 * xy[:, 1] + 0 * xy[:, 0]])
    ids = np.arange(101, 131)
    data = ModeSetData(
        grid_ids=ids, coordinates=np.column_stack([xy, np.zeros(30)]),
        frequencies_hz=np.array([5.0, 20.0]), shapes=z,
        dofs=np.column_stack([ids, np.full(30, 3)]),
    )  # fmt: skip
    return write_npz(data, tmp_path / "plane.npz")


def test_spline_is_exact_on_planes(tmp_path, plate):
    """Two 'modes' that are planes z = a + b x + c y on a scattered grid reach the boxes
    exactly: z at the force and collocation points and the slope -dz/dx = -b."""
    path = _plane_set(tmp_path)
    s = LiftingSurface(modes=path, planform=plate_planform(plate, 3, 4), reduced_frequencies=K)
    p = s.boxes.panels()
    for pts, key in ((p.force_points, "z_force"), (p.collocation_points, "z")):
        exact = np.column_stack([0.01 + 0.2 * pts[:, 0] - 0.1 * pts[:, 1], 0.3 * pts[:, 1]])
        assert np.abs(s._maps[key] - exact).max() < 1e-12
    assert np.abs(s._maps["slope"] - [-0.2, 0.0]).max() < 1e-12


def test_spline_reproduces_the_plate_shapes(plate):
    """The plate's first three mode shapes from the 77 vertices of an 8-division mesh, by
    the spline, at the 281 vertices of a 16-division mesh (the plate's own shapes there):
    within 2 % of each shape's largest value (seen: 0.3, 0.9, 1.6 %)."""
    from aerovib.aero.splines import infinite_plate_spline

    coarse, fine = plate_mode_set(plate, 3, 8), plate_mode_set(plate, 3, 16)
    fit = infinite_plate_spline(coarse.coordinates, fine.coordinates, coarse.shapes).displacement
    fit *= np.sign((fit * fine.shapes).sum(axis=0))  # each mode's sign is its mesh's
    error = np.abs(fit - fine.shapes).max(axis=0) / np.abs(fine.shapes).max(axis=0)
    assert np.all(error < 0.02), error


def test_npz_round_trip_gives_the_same_flutter_speed(tmp_path, surface):
    """The plate's modes written to NPZ and read back: the same flutter point, exactly."""
    data = plate_mode_set(surface.plate, 4, 6)
    path = write_npz(data, tmp_path / "plate.npz")
    filed = LiftingSurface(modes=path, planform=surface.boxes, reduced_frequencies=K,
                           air_density=1.0)  # fmt: skip
    settings = dict(speed_min=5.0, speed_max=150.0, points=41)
    a, b = surface.flutter(**settings), filed.flutter(**settings)
    assert a.flutter_speed is not None
    assert a.flutter_speed == b.flutter_speed
    assert a.flutter_frequency_rad_s == b.flutter_frequency_rad_s


def test_csv_layout_reads_as_the_npz(tmp_path):
    path = _plane_set(tmp_path)
    npz = read_mode_set(path)
    rows = ["grid, x, y, z, mode 1 (5 Hz), mode 2 (20 Hz)"]
    for g, (x, y, z), (a, b) in zip(npz.grid_ids, npz.coordinates, npz.shapes, strict=True):
        rows.append(", ".join(repr(float(v)) for v in (g, x, y, z, a, b)))
    rows.append("0, 0, 0, 0, 2.0, 4.0")
    csv = tmp_path / "plane.csv"
    csv.write_text("\n".join(rows) + "\n")
    back = read_csv_modes(csv)
    assert np.array_equal(back.shapes, npz.shapes)
    assert np.array_equal(back.grid_ids, npz.grid_ids)
    assert back.frequencies_hz.tolist() == [5.0, 20.0]
    assert back.generalized_masses.tolist() == [2.0, 4.0]
    modes = ModeSet.from_data(back)
    assert np.allclose(modes.shapes[:, 1], npz.shapes[:, 1] / 2.0, rtol=1e-15)


def test_csv_rows_of_one_grid_must_agree(tmp_path):
    """A grid on several rows (one per component) keeps one position and one lumped mass:
    a row that differs is refused, naming the column and the grid."""
    head = "grid, x, y, z, component, mass, mode 1 (5 Hz)\n"
    rows = ["1, 0, 0, 0, 3, 2.0, 1.0", "1, 0, 0, 0, 5, 2.0, 0.1", "2, 1, 0, 0, 3, 1.0, 0.5"]
    good = tmp_path / "good.csv"
    good.write_text(head + "\n".join(rows) + "\n")
    back = read_csv_modes(good)
    assert back.grid_ids.tolist() == [1, 2] and back.grid_masses.tolist() == [2.0, 1.0]
    for column, row in (("x", "1, 0.5, 0, 0, 5, 2.0, 0.1"), ("mass", "1, 0, 0, 0, 5, 3.0, 0.1")):
        bad = tmp_path / f"{column}.csv"
        bad.write_text(head + "\n".join([rows[0], row, rows[2]]) + "\n")
        with pytest.raises(ModelError, match=rf"'{column}' differs between the rows of grid 1"):
            read_csv_modes(bad)


def test_units_convert_lengths_and_generalized_masses(tmp_path):
    d = read_mode_set(_plane_set(tmp_path))
    data = ModeSetData(**{**d.__dict__, "generalized_masses": np.array([1.0, 2.0])})
    path = write_npz(data, tmp_path / "inch.npz")
    inch = read_mode_set(path, units="in-lbf-s")
    assert np.allclose(inch.coordinates, d.coordinates * 0.0254, rtol=1e-15)
    slinch = 4.4482216152605 / 0.0254  # kg per lbf s^2/in
    assert inch.generalized_masses == pytest.approx([slinch * 0.0254**2, 2 * slinch * 0.0254**2])


@pytest.mark.parametrize(
    ("change", "words"),
    [
        ({"drop": "shapes"}, "'shapes' is missing"),
        ({"shapes": np.ones((30, 3))}, "'shapes' must have one column per frequency"),
        ({"grid_ids": np.r_[np.arange(101, 130), 101]}, "'grid_ids' must be one or more unique"),
        ({"dofs": np.column_stack([np.arange(1, 31), np.full(30, 3)])}, "'dofs' names grid 1"),
        ({"frequencies_hz": np.array([20.0, 5.0])}, "'frequencies_hz' must be one or more"),
        ({"coordinates": np.ones((30, 2))}, "'coordinates' must be (30, 3)"),
        ({"extra": np.ones(3)}, "'extra' is not an array of the layout"),
    ],
)
def test_bad_npz_files_get_one_line(tmp_path, change, words):
    base = dict(np.load(_plane_set(tmp_path)))
    drop = change.pop("drop", None)
    base.pop(drop, None)
    base.update(change)
    path = tmp_path / "bad.npz"
    np.savez(path, **base)
    with pytest.raises(ModelError) as info:
        read_mode_set(path)
    message = str(info.value)
    assert "\n" not in message and "bad.npz" in message and words in message, message


def test_bad_files_in_a_model_name_the_key(tmp_path, plate):
    path = tmp_path / "modes.txt"
    path.write_text("x")
    with pytest.raises(ModelError, match=r"modes: modes.txt: 'modes' must be a file of"):
        LiftingSurface(modes=path, planform=plate_planform(plate))
    csv = tmp_path / "m.csv"
    csv.write_text("grid, x, y, z, mode 1\n1, 0, 0, 0, 1\n")
    with pytest.raises(ModelError, match=r"m.csv: 'mode 1' must end with its frequency"):
        LiftingSurface(modes=csv, planform=plate_planform(plate))
    with pytest.raises(ModelError, match="units"):
        read_mode_set(_plane_set(tmp_path), units="furlong")
    with pytest.raises(ModelError, match="planform"):
        LiftingSurface(modes=_plane_set(tmp_path))


def test_analysis_mach_equals_the_system_at_that_mach(surface):
    """flutter(mach=..., air_density=...) rebuilds the AICs: the system given that Mach."""
    settings = dict(speed_min=5.0, speed_max=150.0, points=41)
    a = surface.flutter(mach=0.5, air_density=0.5, **settings)
    b = surface.at_mach(0.5).at_air_density(0.5).flutter(**settings)
    assert a.mach == 0.5 and a.flutter_speed == b.flutter_speed
    with pytest.raises(ModelError, match="mach"):
        surface.flutter(mach=0.97, **settings)


def test_flutter_converges_with_the_boxes(plate):
    """The flutter speed on 3 x 4, 4 x 6 and 6 x 9 boxes: the differences shrink, and the
    result's error estimate (3/4 of the boxes) bounds the change to the finest."""
    speeds = []
    for c, s in ((3, 4), (4, 6), (6, 9)):
        m = LiftingSurface(plate=plate, mode_count=3, plate_divisions=6, chordwise_panels=c,
                           spanwise_panels=s, reduced_frequencies=K, air_density=1.0)  # fmt: skip
        r = m.flutter(speed_min=5.0, speed_max=150.0, points=41)
        speeds.append((r.flutter_speed, r.flutter_speed_error_estimate))
    (u1, _), (u2, e2), (u3, _) = speeds
    assert abs(u3 - u2) < abs(u2 - u1)
    assert abs(u3 - u2) <= e2


def test_yates_flutter_speed_index():
    """Yates, AGARD R-765, weakened model 3 in air at M = 0.499: U_F = 565.8 ft/s,
    b_s = 0.9165 ft, omega_alpha = 239.3 rad/s, mu = 33.465 give the index 0.4459 (to the
    rounding of the table's inputs, 239.3 and 565.8 to four digits: 3.5e-4 relative); the same panel mass at rho = 0.404e-3 slug/ft^3 gives mu = 68.753
    (the table's, to its five digits)."""
    ft = 0.3048
    assert flutter_speed_index(565.8 * ft, 0.9165 * ft, 239.3, 33.465) == pytest.approx(
        0.4459, abs=2e-4
    )
    rho = 0.830e-3 * 515.37882
    volume = math.pi * 2.5 * ft * ((1.833 * ft) ** 2 + 1.833 * 1.208 * ft**2 + (1.208 * ft) ** 2)
    mass = 33.465 * rho * volume / 12
    mu = cone_mass_ratio(mass, 0.404e-3 * 515.37882, 1.833 * ft, 1.208 * ft, 2.5 * ft)
    assert mu == pytest.approx(68.753, abs=5e-3)


def test_altitude_gives_the_standard_density(plate):
    from aerovib.aero.atmosphere import isa

    s = LiftingSurface(plate=plate, altitude="3000 m", mode_count=2, plate_divisions=4)
    assert s.air_density == float(isa(3000.0).rho)
    assert s.at_mach(0.3).air_density == s.air_density
    assert s.at_air_density(0.5).altitude is None
    with pytest.raises(ModelError, match="air_density: give air_density or altitude"):
        LiftingSurface(plate=plate, altitude="3000 m", air_density=1.0)


def test_mode_set_normalizes_and_counts_rigid_modes():
    """phi / sqrt(phi^T M phi) from the file's generalized masses (Craig & Kurdila 2006,
    section 10.2): unit modal mass, K = diag(omega^2); a 0 Hz mode is rigid (stiffness 0)."""
    ids = np.arange(1, 5)
    data = ModeSetData(
        grid_ids=ids, coordinates=np.column_stack([ids, ids, 0 * ids]).astype(float),
        frequencies_hz=np.array([0.0, 2.0, 5.0]), shapes=np.arange(12.0).reshape(4, 3) + 1,
        dofs=np.column_stack([ids, np.full(4, 3)]), generalized_masses=np.array([4.0, 9.0, 16.0]),
    )  # fmt: skip
    modes = ModeSet.from_data(data, count=2)
    assert modes.rigid_body_modes == 1 and modes.count == 2
    assert np.array_equal(modes.shapes, data.shapes[:, :2] / [2.0, 3.0])
    assert np.allclose(np.diag(modes.stiffness_matrix()), [0.0, (4 * np.pi) ** 2], rtol=1e-15)
    with pytest.raises(ModelError, match="asks 4 modes; the file has 3"):
        ModeSet.from_data(data, count=4)


def test_divergence_falls_with_forward_sweep():
    """Forward sweep lowers the divergence pressure and sweep back removes it (bending
    washes the swept-back wing out: Diederich & Budiansky, NACA TN 1680, 1948; Bisplinghoff,
    Ashley & Halfman, Aeroelasticity, 1955, section 8-4). Rectangular plates, 20 deg."""
    pressures = []
    for sweep in ("-20 deg", "0 deg", "20 deg"):
        p = Plate(**{**PLATE, "tip_chord": 0.3, "sweep": sweep})
        s = LiftingSurface(plate=p, mode_count=4, plate_divisions=6, chordwise_panels=4,
                           spanwise_panels=6, reduced_frequencies=K, air_density=1.0)  # fmt: skip
        pressures.append(s.divergence().divergence_dynamic_pressure)
    forward, straight, back = pressures
    assert forward < straight and back is None


def test_mode_set_example_is_the_inline_plate(shipped_example, surface):
    """examples/plate_wing_modes.toml (the plate's modes in an NPZ, a planform table) gives
    the inline plate's flutter point. The NPZ's modes were solved once, on one machine; the
    inline plate's are solved here, and BLAS kernels differ between CPUs in the last bits
    (6e-13 relative seen in the flutter speed between an Intel and an AMD EPYC machine), so
    the two agree to 1e-10, not bit for bit."""
    filed = shipped_example("plate_wing_modes").analyses[0].result
    inline = surface.flutter(speed_min=5.0, speed_max=150.0, points=41)
    assert filed.flutter_speed == pytest.approx(inline.flutter_speed, rel=1e-10)
    assert filed.flutter_frequency_rad_s == pytest.approx(inline.flutter_frequency_rad_s, rel=1e-10)
