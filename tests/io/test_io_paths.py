"""Data files a model file names are confined to its folder (issue 22.5)."""

from __future__ import annotations

import pytest

import aerovib
from aerovib.errors import ModelError
from aerovib.model.loader import loads

SECRET = "root:$6$Gq2hL0kP$u1/very.secret.hash:19000:0:99999:7:::\n"

IDENTIFY = """
[system]
kind = "sdof"
mass = 1
stiffness = 1
[[analysis]]
kind = "identify"
type = "decay"
data = "{data}"
"""

FORCING = """
[system]
kind = "sdof"
mass = 1
stiffness = 100
[[analysis]]
kind = "forcing"
duration = "0.2 s"
force = {{ file = "{data}" }}
"""

MATRIX = """
[system]
kind = "mdof"
mass_matrix = {{ file = "{data}" }}
stiffness_matrix = [[2, -1], [-1, 1]]
"""

RESPONSE = """
[system]
kind = "mdof"
masses = [1, 1]
springs = [{{ between = [0, "ground"], stiffness = 1 }}, {{ between = [0, 1], stiffness = 1 }}]
[[analysis]]
kind = "time_response"
duration = "1 s"
force = [{{ dof = 0, csv = "{data}" }}]
"""


@pytest.fixture
def places(tmp_path, monkeypatch):
    """A model folder, a secret outside it (and a home with a .bashrc), a link inside."""
    model_dir, outside = tmp_path / "models" / "deep", tmp_path / "secrets"
    model_dir.mkdir(parents=True)
    outside.mkdir()
    (outside / "shadow").write_text(SECRET)
    (outside / "force.csv").write_text("time,value\n0,1\n0.1,1\n")
    home = tmp_path / "home"
    home.mkdir()
    (home / ".bashrc").write_text("export SECRET_TOKEN=abc123\n")
    monkeypatch.setenv("HOME", str(home))
    (model_dir / "link.csv").symlink_to(outside / "shadow")
    (model_dir / "inside.csv").write_text("time,value\n0,1\n0.1,1\n")
    return model_dir, outside


def leaks(text):
    return any(s in text for s in ("$6$", "very.secret", "SECRET_TOKEN", "abc123", "99999"))


def refused(template, data, model_dir):
    with pytest.raises(ModelError) as info:
        loads(template.format(data=data), source=str(model_dir / "m.toml"))
    text = str(info.value)
    assert "is outside the model file's folder" in text
    assert "--allow-path DIR" in text and "allow_paths=[DIR]" in text
    assert not leaks(text)
    return text


@pytest.mark.parametrize("template", [IDENTIFY, FORCING, MATRIX])
def test_outside_paths_are_refused(places, template):
    model_dir, outside = places
    for data in (
        str(outside / "shadow"),
        "../../secrets/shadow",
        "~/.bashrc",
        "link.csv",
    ):
        refused(template, data, model_dir)


def test_a_link_out_is_named_as_one(places):
    model_dir, outside = places
    text = refused(IDENTIFY, "link.csv", model_dir)
    assert f"(a link to {outside / 'shadow'})" in text


def test_the_time_response_csv_is_confined_too(places):
    model_dir, outside = places
    refused(RESPONSE, str(outside / "force.csv"), model_dir)
    model = loads(RESPONSE.format(data="inside.csv"), source=str(model_dir / "m.toml"))
    assert model.analyses[0].settings["force"][0]["csv"].name == "inside.csv"


def test_allow_paths_opens_a_folder_and_nothing_else(places):
    model_dir, outside = places
    source = str(model_dir / "m.toml")
    text = FORCING.format(data=str(outside / "force.csv"))
    model = loads(text, source=source, allow_paths=[outside])
    assert model.allow_paths == (str(outside.resolve()),)
    assert aerovib.run(model).analyses[0].result.time.size > 1
    # the folder opened is that one only; an error in its file still shows no content
    with pytest.raises(ModelError) as info:
        loads(FORCING.format(data=str(outside / "shadow")), source=source, allow_paths=[outside])
    assert not leaks(str(info.value))
    with pytest.raises(ModelError, match="is outside the model file's folder"):
        loads(text, source=source, allow_paths=[model_dir / "elsewhere"])


def test_load_takes_allow_paths(places):
    model_dir, outside = places
    path = model_dir / "m.toml"
    path.write_text(FORCING.format(data=str(outside / "force.csv")))
    with pytest.raises(ModelError, match="outside"):
        aerovib.load(path)
    assert aerovib.load(path, allow_paths=[str(outside)]).analyses[0].kind == "forcing"


def test_python_paths_are_the_programmers_own(places):
    """Without a model file (Python keywords) there is no folder to confine to."""
    _, outside = places
    from aerovib.sdof import SDOF, forced_response

    r = forced_response(SDOF(mass=1, stiffness=100), force={"file": str(outside / "force.csv")},
                        duration=0.2)  # fmt: skip
    assert r.time.size > 1
