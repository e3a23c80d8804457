"""Universal files through pyuff (aerovib.io.uff): round trips and units."""

import os

import numpy as np
import pytest

from aerovib.errors import ModelError
from aerovib.io.uff import UffFunction, UffModes, read_uff, write_uff

pyuff = pytest.importorskip("pyuff")


def _modes(rng):
    nodes = np.array([1, 2, 5])
    dofs = np.column_stack([np.repeat(nodes, 3), np.tile([1, 2, 3], 3)])
    return UffModes(
        frequencies_hz=np.array([10.5, 22.25]),
        shapes=rng.standard_normal((9, 2)),
        dofs=dofs,
        modal_masses=np.array([1.0, 2.0]),
        damping_ratios=np.array([0.01, 0.02]),
    )


def test_round_trip_of_nodes_modes_and_frfs(tmp_path):
    rng = np.random.default_rng(7)
    modes = _modes(rng)
    w = 2 * np.pi * np.linspace(0, 200, 51)
    frf = UffFunction(w, (1 + 2j) * np.exp(-w / 100), 4, (2, 3), (1, 3), "accelerance", "H21")
    xyz = rng.standard_normal((3, 3))
    path = write_uff(
        tmp_path / "test.uff",
        node_ids=[1, 2, 5],
        node_coordinates=xyz,
        modes=modes,
        functions=[frf],
    )
    back = read_uff(path)
    assert back.node_ids.tolist() == [1, 2, 5]
    # datasets 15 and 55 are written as E13.5 (6 digits), 58 as binary doubles (pyuff)
    assert back.node_coordinates == pytest.approx(xyz, rel=1e-5, abs=1e-5)
    assert back.modes.frequencies_hz == pytest.approx(modes.frequencies_hz, rel=1e-5)
    assert back.modes.shapes == pytest.approx(modes.shapes, rel=1e-5, abs=1e-5)
    assert back.modes.dofs.tolist() == modes.dofs.tolist()
    assert back.modes.damping_ratios == pytest.approx([0.01, 0.02], rel=1e-5)
    f = back.functions[0]
    assert (f.kind, f.function_name, f.response, f.reference) == (
        "accelerance",
        "frequency response function",
        (2, 3),
        (1, 3),
    )
    assert np.array_equal(f.abscissa, w) and np.array_equal(f.ordinate, frf.ordinate)
    assert "dataset 164" in back.units


@pytest.mark.skipif(not os.path.isdir("/proc/self/fd"), reason="needs /proc/self/fd (Linux)")
def test_no_file_handle_is_left_open(tmp_path):
    # pyuff's binary dataset 58 reopens the file in text mode and leaves that handle to
    # Python: when write_uff and read_uff return, no descriptor of this process names the file
    w = np.linspace(0.0, 100.0, 11)
    frf = UffFunction(w, np.exp(-1j * w), 4, (1, 3), (1, 3), "receptance", "H11")
    path = write_uff(tmp_path / "open.uff", node_ids=[1], node_coordinates=np.zeros((1, 3)),
                     functions=[frf])  # fmt: skip
    read_uff(path)

    def named(fd: str) -> str:
        try:
            return os.readlink(f"/proc/self/fd/{fd}")
        except OSError:  # the descriptor that listed the folder, closed since
            return ""

    held = [fd for fd in os.listdir("/proc/self/fd") if named(fd).startswith(str(tmp_path))]
    assert not held


def test_dataset_164_converts_to_si(tmp_path):
    """A file in mm and N (units code 5 style: length factor 1000 per m, UFF 164): node
    coordinates and an FRF in mm/N come back in m and m/N."""
    path = tmp_path / "mm.uff"
    sets = [
        pyuff.prepare_164(
            units_code=9,
            units_description="mm N",
            temp_mode=1,
            length=1000.0,
            force=1.0,
            temp=1.0,
            temp_offset=273.15,
        ),
        pyuff.prepare_15(
            node_nums=[1], def_cs=[0], disp_cs=[0], color=[1], x=[250.0], y=[0.0], z=[10.0]
        ),
        pyuff.prepare_58(
            func_type=4,
            rsp_node=1,
            rsp_dir=3,
            ref_node=1,
            ref_dir=3,
            rsp_ent_name="a",
            ref_ent_name="a",
            abscissa_spacing=1,
            abscissa_spec_data_type=18,
            ordinate_spec_data_type=8,
            ordinate_len_unit_exp=1,
            orddenom_spec_data_type=13,
            x=np.array([1.0, 2.0]),
            data=np.array([3.0 + 0j, 4.0]),
            binary=0,
        ),
    ]
    pyuff.UFF(str(path)).write_sets(sets, mode="add")
    back = read_uff(path)
    assert back.node_coordinates[0] == pytest.approx([0.25, 0.0, 0.01])
    assert back.functions[0].ordinate == pytest.approx([3e-3, 4e-3])
    assert back.functions[0].kind == "receptance"


def test_not_a_universal_file(tmp_path):
    path = tmp_path / "x.uff"
    path.write_text("hello\n")
    with pytest.raises(ModelError):
        read_uff(path)
    with pytest.raises(ModelError, match="is not a file"):
        read_uff(tmp_path / "missing.uff")


def test_no_half_written_file_on_error(tmp_path, monkeypatch):
    """A writer that fails midway leaves neither the target nor its partial file."""

    def fail_midway(self, sets, mode="add", force_double=True):
        with open(self._filename, "a") as out:
            out.write("    -1\n    15\n")
        raise Exception("Error writing data-set #15")  # pyuff's own kind of error

    monkeypatch.setattr(pyuff.UFF, "write_sets", fail_midway)
    target = tmp_path / "out.uff"
    with pytest.raises(Exception, match="data-set #15"):
        write_uff(target, modes=_modes(np.random.default_rng(0)))
    assert list(tmp_path.iterdir()) == []


def test_mode_sets_through_universal_files(tmp_path):
    """aerovib's mode set as datasets 15 and 55 and back: E13.5 keeps 6 digits (1e-5)."""
    from aerovib.io.modeset import ModeSetData, write_mode_set
    from aerovib.io.uff import read_uff_modes

    rng = np.random.default_rng(11)
    nodes = np.array([3, 7, 9])
    dofs = np.column_stack([np.repeat(nodes, 6), np.tile(np.arange(1, 7), 3)])
    data = ModeSetData(
        grid_ids=nodes,
        coordinates=rng.standard_normal((3, 3)),
        frequencies_hz=np.array([1.5, 7.25, 19.0]),
        shapes=rng.standard_normal((18, 3)),
        dofs=dofs,
        generalized_masses=np.array([1.0, 2.0, 0.5]),
        damping_ratios=np.array([0.01, 0.02, 0.03]),
    )
    back = read_uff_modes(write_mode_set(tmp_path / "modes.unv", data))
    assert back.grid_ids.tolist() == [3, 7, 9]
    assert back.coordinates == pytest.approx(data.coordinates, rel=1e-5, abs=1e-5)
    assert back.frequencies_hz == pytest.approx(data.frequencies_hz, rel=1e-5)
    assert np.array_equal(back.dofs, dofs)
    assert back.shapes == pytest.approx(data.shapes, rel=1e-5, abs=1e-5)
    assert back.generalized_masses == pytest.approx([1.0, 2.0, 0.5], rel=1e-5)
    assert back.damping_ratios == pytest.approx([0.01, 0.02, 0.03], rel=1e-5)
    assert "generalized masses from 0.5 to 2" in back.notes[-1]


def test_a_universal_file_without_modes(tmp_path):
    from aerovib.io.uff import read_uff_modes

    path = write_uff(tmp_path / "nodes.uff", node_ids=[1], node_coordinates=np.zeros((1, 3)))
    with pytest.raises(ModelError, match=r"^nodes\.uff: holds no normal modes \(dataset 55"):
        read_uff_modes(path)
