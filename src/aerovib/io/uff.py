r"""Universal file format (UFF/UNV) test data, read and written through pyuff.

The universal file is the modal-test standard (SDRC I-DEAS; dataset definitions at the
University of Cincinnati SDRL, https://www.ceas3.uc.edu/sdrluff/). aerovib reads and writes:

- dataset 151 (header) and 164 (units: the factors that convert the file's units to SI);
- dataset 15 and 2411 (nodes: ids and coordinates);
- dataset 55 (data at nodes: normal modes with their frequency, modal mass and damping);
- dataset 58 (function at nodal DOF: time responses, spectra, FRFs, coherence).

The readers return plain arrays in SI (:class:`UffFile`): physics packages build systems and
FRFs from them. Units: values are divided by dataset 164's factors raised to the powers that
each dataset 58 record gives for its ordinate (length and force exponents); with no dataset
164 the values are taken as SI and :attr:`UffFile.units` says so.

pyuff is the ``uff`` extra (``pip install aerovib[uff]``), imported when a file is read.
pyuff writes dataset 55 with 6 significant digits (format E13.5): a round trip keeps modes
to 1e-5 relative. Functions are written as dataset 58b (binary doubles), exact to the bit,
with the abscissa evenly spaced (its minimum and increment, E13.5) only when that is exact,
else as (x, y) pairs.
"""

from __future__ import annotations

import contextlib
import os
import warnings
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import ModelError
from .files import MAX_DATA_BYTES

__all__ = [
    "FUNCTION_TYPES",
    "UffFile",
    "UffFunction",
    "UffModes",
    "read_uff",
    "read_uff_modes",
    "write_uff",
    "write_uff_modes",
]

FUNCTION_TYPES = {
    0: "general",
    1: "time response",
    2: "auto spectrum",
    3: "cross spectrum",
    4: "frequency response function",
    5: "transmissibility",
    6: "coherence",
    7: "auto correlation",
    8: "cross correlation",
    9: "power spectral density",
    10: "energy spectral density",
    11: "probability density function",
    12: "spectrum",
    13: "cumulative frequency distribution",
    14: "peaks valley",
    15: "stress/cycles",
    16: "strain/cycles",
    17: "orbit",
    18: "mode indicator function",
    19: "force pattern",
    20: "partial power",
    21: "partial coherence",
    22: "eigenvalue",
    23: "eigenvector",
    24: "shock response spectrum",
    25: "finite impulse response filter",
    26: "multiple coherence",
    27: "order function",
}
"""Dataset 58 record 6 field 1, the function type."""

_RESPONSE_TYPES = {8: "receptance", 11: "mobility", 12: "accelerance"}
_RESPONSE_TYPE_OF = {kind: code for code, kind in _RESPONSE_TYPES.items()}
"""Dataset 58 ordinate specific data type (displacement, velocity, acceleration) over an
excitation force (13): the FRF's kind."""


@dataclass(frozen=True)
class UffFunction:
    """One dataset 58 record: ``ordinate`` against ``abscissa``, both SI.

    ``abscissa`` is in s for time functions and rad/s for spectra and FRFs (the file's Hz
    times 2 pi). ``response`` and ``reference`` are ``(node, direction)``, direction 1-6 for
    +x, +y, +z, +rx, +ry, +rz and negative for the opposite sense (0: scalar).
    """

    abscissa: np.ndarray
    ordinate: np.ndarray
    function_type: int
    response: tuple[int, int]
    reference: tuple[int, int]
    kind: str | None = None
    description: str = ""

    @property
    def function_name(self) -> str:
        """The function type by its UFF name (``"frequency response function"``)."""
        return FUNCTION_TYPES.get(self.function_type, f"type {self.function_type}")


@dataclass(frozen=True)
class UffModes:
    """Normal modes from dataset 55 records: one column of ``shapes`` per mode.

    ``dofs[i] = (node, direction)`` labels row ``i`` of ``shapes`` (directions 1-3 or 1-6);
    ``modal_masses`` and ``damping_ratios`` are as the file gives them (0 when it gives
    none).
    """

    frequencies_hz: np.ndarray
    shapes: np.ndarray
    dofs: np.ndarray
    modal_masses: np.ndarray
    damping_ratios: np.ndarray


@dataclass(frozen=True)
class UffFile:
    """The datasets of a universal file that aerovib uses, in SI."""

    node_ids: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))
    node_coordinates: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    modes: UffModes | None = None
    functions: tuple[UffFunction, ...] = ()
    units: str = "SI (no dataset 164: values taken as SI)"
    title: str = ""
    length_factor: float = 1.0
    force_factor: float = 1.0


def _pyuff() -> Any:
    try:
        import pyuff
    except ImportError:
        raise ModelError(
            "reading universal files needs pyuff: pip install 'aerovib[uff]'"
        ) from None
    return pyuff


@contextlib.contextmanager
def _pyuff_file_handles() -> Iterator[None]:
    """pyuff 2.5 leaves the text handle that its binary (58b) writes reopen unclosed: it
    closes when pyuff's function returns (the last reference goes, in CPython), with a
    ResourceWarning, silenced here. (A full ``gc.collect()`` here cost about 0.13 s in a
    process holding many objects, as a test worker does, and found no file to close.)"""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ResourceWarning)
        yield


def read_uff(path: str | os.PathLike[str]) -> UffFile:
    """Read datasets 15/2411, 55, 58, 151 and 164 of a universal file.

    Raises
    ------
    ModelError
        One line: not a universal file, a dataset pyuff cannot parse, or a file over
        :data:`~aerovib.io.files.MAX_DATA_BYTES`; modes in dataset 55 that disagree in their
        nodes.
    """
    pyuff = _pyuff()
    path = Path(path)
    try:
        if not path.is_file():
            raise ModelError("is not a file")
        if path.stat().st_size > MAX_DATA_BYTES:
            raise ModelError(f"is larger than {MAX_DATA_BYTES:,} bytes (the limit)")
    except OSError as error:
        raise ModelError(f"cannot be read ({error.strerror or error})") from None
    try:
        with _pyuff_file_handles():
            sets = pyuff.UFF(str(path)).read_sets()
    except Exception as error:  # pyuff raises bare Exceptions with its own texts
        raise ModelError(f"is not a universal file that pyuff can read ({error})") from None
    if isinstance(sets, dict):
        sets = [sets]
    if not sets:
        raise ModelError("holds no dataset")
    by_type: dict[int, list[dict]] = {}
    for s in sets:
        by_type.setdefault(int(s["type"]), []).append(s)
    length, force, units = 1.0, 1.0, UffFile.units
    if 164 in by_type:
        u = by_type[164][0]
        length, force = float(u["length"]), float(u["force"])
        units = f"SI (converted from dataset 164: {str(u.get('units_description', '')).strip()})"
    ids, xyz = _nodes(by_type, length)
    title = str(by_type[151][0].get("model_name", "")).strip() if 151 in by_type else ""
    return UffFile(
        node_ids=ids,
        node_coordinates=xyz,
        modes=_modes(by_type.get(55, []), length, force),
        functions=tuple(_function(s, length, force) for s in by_type.get(58, [])),
        units=units,
        title=title,
        length_factor=length,
        force_factor=force,
    )


def _nodes(by_type: dict[int, list[dict]], length: float) -> tuple[np.ndarray, np.ndarray]:
    ids, xyz = [], []
    for s in by_type.get(15, []) + by_type.get(2411, []):
        ids.append(np.asarray(s["node_nums"], dtype=int).ravel())
        xyz.append(np.column_stack([np.ravel(s[k]) for k in "xyz"]) / length)
    if not ids:
        return UffFile().node_ids, UffFile().node_coordinates
    return np.concatenate(ids), np.concatenate(xyz)


def _modes(sets: list[dict], length: float, force: float) -> UffModes | None:
    modes = [s for s in sets if int(s.get("analysis_type", 0)) == 2]
    if not modes:
        return None
    nodes = np.asarray(modes[0]["node_nums"], dtype=int)
    n_dir = 6 if all(f"r{d}" in modes[0] for d in range(4, 7)) else 3
    columns = []
    for s in modes:
        if not np.array_equal(np.asarray(s["node_nums"], dtype=int), nodes):
            raise ModelError(
                f"dataset 55 mode {s.get('mode_n', '?')}: its nodes differ from the first mode's"
            )
        columns.append(np.column_stack([np.real(s[f"r{d}"]) for d in range(1, n_dir + 1)]).ravel())
    dofs = np.column_stack([np.repeat(nodes, n_dir), np.tile(np.arange(1, n_dir + 1), nodes.size)])
    return UffModes(
        frequencies_hz=np.array([float(s["freq"]) for s in modes]),
        shapes=np.column_stack(columns),
        dofs=dofs,
        modal_masses=np.array([float(s.get("modal_m", 0.0)) for s in modes]),
        damping_ratios=np.array([float(s.get("modal_damp_vis", 0.0)) for s in modes]),
    )


def _function(s: dict, length: float, force: float) -> UffFunction:
    kind = None
    if int(s.get("orddenom_spec_data_type", 0)) == 13:
        kind = _RESPONSE_TYPES.get(int(s.get("ordinate_spec_data_type", 0)))
    exp_l = int(s.get("ordinate_len_unit_exp", 0)) - int(s.get("orddenom_len_unit_exp", 0))
    exp_f = int(s.get("ordinate_force_unit_exp", 0)) - int(s.get("orddenom_force_unit_exp", 0))
    x = np.asarray(s["x"], dtype=float)
    if int(s.get("abscissa_spec_data_type", 0)) == 18:  # frequency: Hz in the file
        x = 2 * np.pi * x
    return UffFunction(
        abscissa=x,
        ordinate=np.asarray(s["data"]) / (length**exp_l * force**exp_f),
        function_type=int(s["func_type"]),
        response=(int(s["rsp_node"]), int(s["rsp_dir"])),
        reference=(int(s["ref_node"]), int(s["ref_dir"])),
        kind=kind,
        description=str(s.get("id1", "")).strip(),
    )


def write_uff(
    path: str | os.PathLike[str],
    *,
    node_ids: np.ndarray | None = None,
    node_coordinates: np.ndarray | None = None,
    modes: UffModes | None = None,
    functions: tuple[UffFunction, ...] | list[UffFunction] = (),
    title: str = "aerovib",
) -> Path:
    """Write a universal file in SI (datasets 151, 164, 15, 55 in ASCII, 58 in binary 58b).

    A file of that name is replaced. The file is written beside its final name and moved
    into place, so that no half-written file is left on an error.
    """
    pyuff = _pyuff()
    path = Path(path)
    sets: list[dict] = [
        pyuff.prepare_151(
            model_name=title[:80],
            description="written by aerovib",
            db_app="aerovib",
            program="aerovib",
        ),
        pyuff.prepare_164(
            units_code=1,
            units_description="SI",
            temp_mode=1,
            length=1.0,
            force=1.0,
            temp=1.0,
            temp_offset=273.15,
        ),
    ]
    if node_ids is not None and node_coordinates is not None:
        xyz = np.asarray(node_coordinates, dtype=float)
        n = len(node_ids)
        sets.append(
            pyuff.prepare_15(
                node_nums=np.asarray(node_ids, dtype=int),
                def_cs=np.zeros(n, int),
                disp_cs=np.zeros(n, int),
                color=np.ones(n, int),
                x=xyz[:, 0],
                y=xyz[:, 1],
                z=xyz[:, 2],
            )
        )
    if modes is not None:
        sets.extend(_mode_sets(pyuff, modes))
    for f in functions:
        frequency = f.function_type != 1
        x = f.abscissa / (2 * np.pi) if frequency else f.abscissa
        step = np.diff(x)
        # even spacing stores only min and increment, as E13.5: exact for a round increment
        even = x.size > 1 and np.all(step == step[0]) and float(f"{step[0]:.5e}") == step[0]
        sets.append(
            pyuff.prepare_58(
                func_type=f.function_type,
                id1=(f.description or "aerovib")[:80],
                rsp_node=f.response[0],
                rsp_dir=f.response[1],
                rsp_ent_name="aerovib",
                ref_node=f.reference[0],
                ref_dir=f.reference[1],
                ref_ent_name="aerovib",
                abscissa_spacing=1 if even else 0,
                abscissa_spec_data_type=18 if frequency else 17,
                ordinate_spec_data_type=_RESPONSE_TYPE_OF.get(f.kind, 0),
                orddenom_spec_data_type=13 if f.kind else 0,
                x=x,
                data=np.asarray(f.ordinate),
                binary=1,
            )
        )
    partial = path.with_name(path.name + ".partial")
    partial.unlink(missing_ok=True)
    try:
        with _pyuff_file_handles():
            pyuff.UFF(str(partial)).write_sets(sets, mode="add")
        os.replace(partial, path)
    finally:
        partial.unlink(missing_ok=True)
    return path


def _mode_sets(pyuff: Any, modes: UffModes) -> list[dict]:
    dofs = np.asarray(modes.dofs, dtype=int)
    nodes = np.unique(dofs[:, 0])
    n_dir = 6 if dofs[:, 1].max() > 3 else 3
    out = []
    for j, f in enumerate(modes.frequencies_hz):
        grid = np.zeros((nodes.size, n_dir))
        grid[np.searchsorted(nodes, dofs[:, 0]), dofs[:, 1] - 1] = modes.shapes[:, j]
        out.append(
            pyuff.prepare_55(
                model_type=1,
                analysis_type=2,
                data_ch=3 if n_dir == 6 else 2,
                spec_data_type=8,
                load_case=1,
                mode_n=j + 1,
                freq=float(f),
                modal_m=float(modes.modal_masses[j]),
                modal_damp_vis=float(modes.damping_ratios[j]),
                modal_damp_his=0.0,
                node_nums=nodes,
                **{f"r{d + 1}": grid[:, d] for d in range(n_dir)},
            )
        )
    return out


def read_uff_modes(path: str | os.PathLike[str], *, tolerance: float = 1e-4) -> Any:
    """A universal file's nodes (dataset 15 or 2411) and modes (dataset 55) as a mode set.

    The shapes' translations are converted to SI by dataset 164's length factor, the modal
    masses by its length and force factors (kg m^2 per unit modal coordinate, as
    :mod:`aerovib.io.modecheck` defines them); a modal mass of 0 (none given) makes
    ``generalized_masses`` None, and damping ratios all 0 make ``damping_ratios`` None. The
    checks of :func:`~aerovib.io.modecheck.check_mode_set` follow (E13.5: 6 digits).

    Raises
    ------
    ModelError
        A file with no dataset 55 modes, or the problems the checks find.
    """
    from .modecheck import check_mode_set
    from .modeset import ModeSetData

    path = Path(path)
    try:
        found = read_uff(path)
    except ModelError as error:
        raise ModelError(str(error), file=path.name) from None
    if found.modes is None:
        raise ModelError("holds no normal modes (dataset 55, analysis type 2)", file=path.name)
    m = found.modes
    translation = (m.dofs[:, 1] >= 1) & (m.dofs[:, 1] <= 3)
    shapes = m.shapes * np.where(translation, 1.0 / found.length_factor, 1.0)[:, None]
    masses = np.asarray(m.modal_masses, dtype=float)
    gm = None if not np.any(masses) else masses / (found.length_factor * found.force_factor)
    damping = None if not np.any(m.damping_ratios) else np.asarray(m.damping_ratios)
    ids, xyz = found.node_ids, found.node_coordinates
    if ids.size == 0:
        ids = np.unique(m.dofs[:, 0])
        xyz = np.full((ids.size, 3), np.nan)
    data = ModeSetData(
        grid_ids=ids,
        coordinates=xyz,
        frequencies_hz=np.asarray(m.frequencies_hz, dtype=float),
        shapes=shapes,
        dofs=np.asarray(m.dofs, dtype=int),
        generalized_masses=gm,
        damping_ratios=damping,
        source=f"{path.name} (universal file 55, {found.units})",
        notes=() if found.node_ids.size else ("no dataset 15 or 2411: no node coordinates",),
    )
    return check_mode_set(data, file=path.name, tolerance=tolerance, precision=5e-6)


def write_uff_modes(path: str | os.PathLike[str], data: Any, *, title: str = "aerovib") -> Path:
    """Write a mode set as a universal file: dataset 15 (its grids) and 55 (its modes), SI.

    Grids without coordinates (NaN) are written at the origin. The file is written whole
    or not at all (:func:`write_uff`).
    """
    xyz = np.nan_to_num(np.asarray(data.coordinates, dtype=float))
    n = data.frequencies_hz.size
    gm = data.generalized_masses if data.generalized_masses is not None else np.zeros(n)
    zeta = data.damping_ratios if data.damping_ratios is not None else np.zeros(n)
    dofs = np.asarray(data.dofs, dtype=int)
    if np.any(dofs[:, 1] == 0):
        raise ModelError("scalar points (component 0) have no place in a universal file")
    modes = UffModes(
        frequencies_hz=np.asarray(data.frequencies_hz, dtype=float),
        shapes=np.asarray(data.shapes, dtype=float),
        dofs=dofs,
        modal_masses=np.asarray(gm, dtype=float),
        damping_ratios=np.asarray(zeta, dtype=float),
    )
    return write_uff(path, node_ids=data.grid_ids, node_coordinates=xyz, modes=modes, title=title)
