"""Rotor model files (conegen.rotor.model_file) and the matrix export (conegen.rotor.export): every
schema key, every error as one ValueError naming file, table and key, the examples, and
round trips (Python-built == TOML-loaded; exported files read back by SciPy)."""

from __future__ import annotations

import csv
import dataclasses
import math
import os
import threading
import warnings
from pathlib import Path

import numpy as np
import pytest
import scipy.io
import scipy.sparse as sps

from conegen.rotor.export import export_matrices, system_matrices
from conegen.rotor.model import (
    Bearing,
    DistributedUnbalance,
    Disk,
    PointMass,
    Rotor,
    Segment,
    ShaftMaterial,
    Support,
    Unbalance,
)
from conegen.rotor import model_file
from conegen.rotor.model_file import load_rotor, rotor_from_dict
from conegen.units import RPM
from conegen.rotor.system import assemble

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"

# Every key of the schema, once at least.
FULL = """\
[model]
shear = "condensed"
name = "full"

[materials.steel]
E = 2.1e11
G = 8.0e10
rho = 7800
eta_v = 1e-5
eta_h = 0.002

[materials.alloy]
E = 1.1e11
nu = 0.32
rho = 4400.0

[[shaft]]
length = 0.4
outer_diameter = [0.05, 0.07]
inner_diameter = [0.01, 0.02]
material = "steel"
elements = 4
shear_factor = 0.8
axial_load = 1500.0

[[shaft]]
length = 0.6
outer_diameter = 0.07
material = "alloy"
elements = 6

[[disk]]
node = 4
mass = 10.0
polar_inertia = 0.1
diametral_inertia = 0.05

[[point_mass]]
node = 7
mass = 1.5

[[bearing]]
node = 0
kvv = 1e7
kvw = 2e5
kwv = -2e5
kww = 2e7
cvv = 100.0
cvw = 10.0
cwv = -10.0
cww = 200.0

[[bearing]]
node = 10
speed_rpm = [0, 3000, 6000]
kvv = [1e7, 2e7, 4e7]
kww = 3e7
cvv = [100, 200, 300]
cww = [400, 500, 600]

[[seal]]
node = 8
k = 1e5
c = 50

[[support]]
node = 2
fixed = ["v", "w", "B", "Gamma"]

[[unbalance]]
node = 4
magnitude = 1e-4
phase = 90

[[unbalance]]
node = 9
magnitude = 2e-5

[[distributed_unbalance]]
shaft = 1
eccentricity = [1e-5, 3e-5]
phase = [0, 180]

[[distributed_unbalance]]
shaft = 0
eccentricity = 2e-5
"""


def fields(item):
    """The dataclass fields of a model item, label and cache left out, arrays as lists."""
    out = {}
    for f in dataclasses.fields(item):
        if f.name == "label":
            continue
        value = getattr(item, f.name)
        if dataclasses.is_dataclass(value):
            value = fields(value)
        elif isinstance(value, tuple) and value and dataclasses.is_dataclass(value[0]):
            value = [fields(v) for v in value]
        elif isinstance(value, np.ndarray):
            value = value.tolist()
        out[f.name] = value
    return out


def write(tmp_path: Path, text: str, name: str = "rotor.toml") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def test_every_key_of_the_schema(tmp_path):
    rotor = load_rotor(write(tmp_path, FULL))
    assert (rotor.name, rotor.shear, rotor.n_nodes) == ("full", "condensed", 11)
    steel, alloy = rotor.segments[0].material, rotor.segments[1].material
    assert steel == ShaftMaterial("steel", 2.1e11, 8.0e10, 7800.0, 1e-5, 0.002)
    assert alloy == ShaftMaterial.from_nu("alloy", 1.1e11, 0.32, 4400.0)
    first, second = rotor.segments
    assert (first.length, first.outer_diameter, first.inner_diameter, first.elements) == (
        0.4, (0.05, 0.07), (0.01, 0.02), 4)
    assert (first.shear_factor, first.axial_load) == (0.8, 1500.0)
    assert (second.inner_diameter, second.shear_factor, second.axial_load) == ((0.0, 0.0), None, 0.0)
    assert fields(rotor.disks[0]) == fields(Disk(4, 10.0, 0.1, 0.05))
    assert fields(rotor.point_masses[0]) == fields(PointMass(7, 1.5))
    plain, tabulated, seal = rotor.bearings
    np.testing.assert_array_equal(plain.stiffness, [[1e7, 2e5], [-2e5, 2e7]])
    np.testing.assert_array_equal(plain.damping, [[100, 10], [-10, 200]])
    assert plain.speeds is None and plain.kind == "bearing"
    np.testing.assert_allclose(tabulated.speeds, np.array([0, 3000, 6000]) * 2 * math.pi / 60)
    np.testing.assert_array_equal(tabulated.stiffness[:, 0, 0], [1e7, 2e7, 4e7])
    np.testing.assert_array_equal(tabulated.stiffness[:, 1, 1], [3e7] * 3)  # a number: constant
    np.testing.assert_array_equal(tabulated.stiffness[:, 0, 1], [0.0] * 3)  # omitted: 0
    np.testing.assert_array_equal(tabulated.damping[:, 1, 1], [400, 500, 600])
    k, c = tabulated.coefficients(4500 * RPM)  # interpolated in speed
    np.testing.assert_allclose([k[0, 0], c[0, 0]], [3e7, 250.0])
    assert seal.kind == "seal"
    np.testing.assert_array_equal(seal.stiffness, [[1e5, 0], [0, 1e5]])
    np.testing.assert_array_equal(seal.damping, [[50, 0], [0, 50]])
    assert rotor.supports[0].fixed == ("v", "w", "B", "Gamma")
    assert rotor.unbalances[0].phase == pytest.approx(math.pi / 2)  # degrees in the file
    assert (rotor.unbalances[1].magnitude, rotor.unbalances[1].phase) == (2e-5, 0.0)
    spread, constant = rotor.distributed_unbalances
    assert (spread.segment, spread.eccentricity) == (1, (1e-5, 3e-5))
    assert spread.phase == pytest.approx((0.0, math.pi))
    assert (constant.segment, constant.eccentricity, constant.phase) == (0, (2e-5, 2e-5), (0.0, 0.0))
    assert rotor.bearings[1].label == f"{tmp_path / 'rotor.toml'}: [[bearing]] 1"
    assemble(rotor)  # it assembles


def test_defaults_and_rotor_from_dict():
    data = {"materials": {"m": {"E": 2e11, "nu": 0.3, "rho": 7800}},
            "shaft": [{"length": 1, "outer_diameter": 0.05, "material": "m", "elements": 2}]}
    rotor = rotor_from_dict(data)
    assert (rotor.shear, rotor.name, rotor.n_nodes) == ("nodal", "rotor", 3)
    assert rotor.segments[0].label == "<dict>: [[shaft]] 0"
    with pytest.raises(ValueError, match=r"^<dict>: \[\[shaft\]\] 0: missing key 'elements'$"):
        rotor_from_dict({**data, "shaft": [{"length": 1, "outer_diameter": 0.05, "material": "m"}]})


def test_the_name_defaults_to_the_file_stem(tmp_path):
    text = FULL.replace('name = "full"\n', "")
    assert load_rotor(write(tmp_path, text, "my_rotor.toml")).name == "my_rotor"


def python_pinned_shaft() -> Rotor:
    nu = 0.3
    steel = ShaftMaterial.from_nu("steel", 2.11e11, nu, 7810.0)
    shaft = Segment(1.0, 0.05, 0.0, steel, 20, shear_factor=6 * (1 + nu) / (7 + 6 * nu))
    return Rotor((shaft,), supports=(Support(0, ("v", "w")), Support(20, ("v", "w"))),
                 name="pinned uniform shaft")


def test_round_trip_python_built_equals_toml_loaded():
    loaded, built = load_rotor(EXAMPLES / "pinned_shaft.toml"), python_pinned_shaft()
    assert fields(loaded) == fields(built)
    a, b = assemble(loaded), assemble(built)
    for name in ("M", "G", "KE", "KA", "Dv", "KCv"):
        assert (getattr(a, name) != getattr(b, name)).nnz == 0, name
    np.testing.assert_array_equal(a.free, b.free)


def test_round_trip_of_every_item(tmp_path):
    steel = ShaftMaterial("steel", 2.1e11, 8.0e10, 7800.0, 1e-5, 0.002)
    alloy = ShaftMaterial.from_nu("alloy", 1.1e11, 0.32, 4400.0)
    built = Rotor(
        (Segment(0.4, (0.05, 0.07), (0.01, 0.02), steel, 4, 0.8, 1500.0), Segment(0.6, 0.07, 0.0, alloy, 6)),
        disks=(Disk(4, 10.0, 0.1, 0.05),),
        bearings=(Bearing(0, [[1e7, 2e5], [-2e5, 2e7]], [[100, 10], [-10, 200]]),
                  Bearing(10, [[[k, 0], [0, 3e7]] for k in (1e7, 2e7, 4e7)],
                          [[[c, 0], [0, d]] for c, d in ((100, 400), (200, 500), (300, 600))],
                          speeds=np.array([0, 3000, 6000]) * RPM),
                  Bearing(8, np.eye(2) * 1e5, np.eye(2) * 50, kind="seal")),
        point_masses=(PointMass(7, 1.5),), supports=(Support(2, ("v", "w", "B", "Gamma")),),
        unbalances=(Unbalance(4, 1e-4, math.radians(90)), Unbalance(9, 2e-5)),
        distributed_unbalances=(DistributedUnbalance(1, (1e-5, 3e-5), (0.0, math.pi)),
                                DistributedUnbalance(0, (2e-5, 2e-5))),
        shear="condensed", name="full")
    assert fields(load_rotor(write(tmp_path, FULL))) == fields(built)


@pytest.mark.parametrize("name", ["pinned_shaft", "overhung_tapered", "distributed_unbalance",
                                  "internal_damping"])
def test_the_examples_load_and_assemble(name):
    rotor = load_rotor(EXAMPLES / f"{name}.toml")
    system = assemble(rotor)
    assert system.n_dofs == len(system.dofs.rows()) > 0
    assert all(rotor.name for rotor in (rotor,))


def test_the_examples_hold_what_they_say():
    overhung = load_rotor(EXAMPLES / "overhung_tapered.toml")
    assert overhung.length == pytest.approx(1.2)
    assert sum(b.kind == "bearing" for b in overhung.bearings) == 2
    assert any(b.speeds is not None for b in overhung.bearings)
    assert all(b.damping[..., 0, 0].min() > 0 and not np.allclose(b.stiffness[..., 0, 0], b.stiffness[..., 1, 1])
               for b in overhung.bearings if b.kind == "bearing")
    bearing_nodes = [b.node for b in overhung.bearings if b.kind == "bearing"]
    assert max(d.node for d in overhung.disks) > max(bearing_nodes)  # one disk is overhung
    assert overhung.unbalances and overhung.segments[0].inner_diameter[0] > 0
    assert load_rotor(EXAMPLES / "internal_damping.toml").segments[0].material.eta_v > 0
    assert load_rotor(EXAMPLES / "distributed_unbalance.toml").distributed_unbalances


BASE = """\
[materials.steel]
E = 2.11e11
nu = 0.3
rho = 7810.0

[[shaft]]
length = 1.0
outer_diameter = 0.05
material = "steel"
elements = 20

[[bearing]]
node = 0
k = 1e8

[[bearing]]
node = 20
kvv = 1e8
kww = 1e8
"""

# (replace this, by this) in BASE, (None, appended text) or ("", text put first); the expected
# message, after "FILE: ".
ERRORS = [
    ("kww = 1e8\n", "kww = 1e8\nkvx = 1.0\n", "[[bearing]] 1: unknown key 'kvx'"),
    ("length = 1.0\n", "", "[[shaft]] 0: missing key 'length'"),
    ("kvv = 1e8\n", 'kvv = "stiff"\n', "[[bearing]] 1: kvv must be a number, got string 'stiff'"),
    ("kvv = 1e8\n", "kvv = true\n", "[[bearing]] 1: kvv must be a number, got boolean True"),
    ("elements = 20\n", "elements = 20.0\n", "[[shaft]] 0: elements must be an integer, got float 20.0"),
    ("elements = 20\n", "elements = 0\n", "[[shaft]] 0: elements must be >= 1, got 0"),
    ("outer_diameter = 0.05\n", "outer_diameter = 0.05\ninner_diameter = [0.02, 0.06]\n",
     "[[shaft]] 0: inner_diameter (0.06) must be below outer_diameter (0.05) at the right end"),
    ("outer_diameter = 0.05\n", "outer_diameter = [0.05, 0.04, 0.03]\n",
     "[[shaft]] 0: outer_diameter must be a number or [left, right], got an array of 3 values"),
    ("outer_diameter = 0.05\n", "outer_diameter = -0.05\n", "[[shaft]] 0: outer_diameter must be >= 0, got -0.05"),
    ("length = 1.0\n", "length = 0\n", "[[shaft]] 0: length must be > 0, got 0.0"),
    ("node = 20\n", "node = 21\n", "[[bearing]] 1: node 21 is out of range (0..20)"),
    ("node = 20\n", "node = 3.0\n", "[[bearing]] 1: node must be an integer, got float 3.0"),
    ('material = "steel"\n', 'material = "brass"\n',
     "[[shaft]] 0: material 'brass' is not defined in [materials] (defined: 'steel')"),
    ('material = "steel"\n', "material = 1\n", "[[shaft]] 0: material must be a string, got integer 1"),
    ("nu = 0.3\n", "nu = 0.3\nG = 8e10\n", "[materials.steel]: G, nu: exactly one of G and nu is needed, got both"),
    ("nu = 0.3\n", "", "[materials.steel]: G, nu: exactly one of G and nu is needed, got neither"),
    ("nu = 0.3\n", "nu = 0.6\n", "[materials.steel]: nu must lie in (-1, 0.5), got 0.6"),
    ("E = 2.11e11\n", "E = -2.11e11\n", "[materials.steel]: E must be > 0, got -211000000000.0"),
    ("rho = 7810.0\n", "", "[materials.steel]: missing key 'rho'"),
    ("rho = 7810.0\n", "rho = 7810.0\ncolour = 'grey'\n", "[materials.steel]: unknown key 'colour'"),
    ("k = 1e8\n", "k = 1e8\nkvv = 1e8\n", "[[bearing]] 0: k excludes kvv"),
    ("kww = 1e8\n", "", "[[bearing]] 1: missing key 'kww' (or 'k': isotropic)"),
    ("k = 1e8\n", "k = [1e8, 2e8]\n", "[[bearing]] 0: k is an array: tabulated coefficients need speed_rpm"),
    ("k = 1e8\n", "speed_rpm = [0, 1000, 2000]\nk = [1e8, 2e8]\n",
     "[[bearing]] 0: k must have one value per speed_rpm (3), got 2"),
    ("k = 1e8\n", "speed_rpm = [0, 1000, 1000]\nk = 1e8\n",
     "[[bearing]] 0: speeds (rad/s; speed_rpm in a model file): must be strictly increasing"),
    ("k = 1e8\n", "speed_rpm = []\nk = 1e8\n", "[[bearing]] 0: speed_rpm must be a non-empty array of numbers"),
    ("k = 1e8\n", 'speed_rpm = [0, "x"]\nk = 1e8\n', "[[bearing]] 0: speed_rpm must be a number, got string 'x'"),
    ("k = 1e8\n", "k = 1e8\nc = -1.0\nnode = 1\n", "invalid TOML"),  # a key defined twice
    (None, "[[seal]]\nnode = 5\nc = 1.0\n", "[[seal]] 0: missing key 'kvv' (or 'k': isotropic)"),
    (None, "[[support]]\nnode = 0\nfixed = ['v', 'x']\n",
     "[[support]] 0: fixed names an unknown DOF 'x' (allowed: v, w, B, Gamma)"),
    (None, "[[support]]\nnode = 0\nfixed = 'v'\n", "[[support]] 0: fixed must be a non-empty array of strings"),
    (None, "[[support]]\nnode = 0\nfixed = ['v', 'v']\n", "[[support]] 0: fixed names a DOF twice"),
    (None, "[[support]]\nnode = 0\n", "[[support]] 0: missing key 'fixed'"),
    (None, "[[disk]]\nnode = 10\nmass = 2.0\npolar_inertia = 0.1\n", "[[disk]] 0: missing key 'diametral_inertia'"),
    (None, "[[disk]]\nnode = 99\nmass = 2.0\npolar_inertia = 0.1\ndiametral_inertia = 0.05\n",
     "[[disk]] 0: node 99 is out of range (0..20)"),
    (None, "[[disk]]\nnode = 1\nmass = -2.0\npolar_inertia = 0.1\ndiametral_inertia = 0.05\n",
     "[[disk]] 0: mass must be >= 0, got -2.0"),
    (None, "[[point_mass]]\nnode = 1\nmass = 'heavy'\n", "[[point_mass]] 0: mass must be a number, got string 'heavy'"),
    (None, "[[point_mass]]\nnode = -1\nmass = 1.0\n", "[[point_mass]] 0: node -1 is out of range (0..20)"),
    (None, "[[unbalance]]\nnode = 10\n", "[[unbalance]] 0: missing key 'magnitude'"),
    (None, "[[unbalance]]\nnode = 10\nmagnitude = 1e-4\nphase = 'north'\n",
     "[[unbalance]] 0: phase must be a number, got string 'north'"),
    (None, "[[unbalance]]\nnode = 10\nmagnitude = 1e-4\nangle = 3\n", "[[unbalance]] 0: unknown key 'angle'"),
    (None, "[[distributed_unbalance]]\nshaft = 1\neccentricity = 1e-5\n",
     "[[distributed_unbalance]] 0: shaft 1 is out of range: there are 1 [[shaft]] tables (0..0)"),
    (None, "[[distributed_unbalance]]\nshaft = 0\neccentricity = [1e-5, 2e-5, 3e-5]\n",
     "[[distributed_unbalance]] 0: eccentricity must be a number or [left, right]"),
    (None, "[[distributed_unbalance]]\nshaft = 0\neccentricity = 1e-5\nphase = [0, 'x']\n",
     "[[distributed_unbalance]] 0: phase must be a number, got string 'x'"),
    (None, "[model]\nshear = 'full'\n", "[model]: shear must be one of 'nodal', 'condensed', got 'full'"),
    (None, "[model]\nname = 3\n", "[model]: name must be a string, got integer 3"),
    (None, "[model]\nunits = 'SI'\n", "[model]: unknown key 'units'"),
    (None, "[bearings]\nnode = 3\n", "unknown table 'bearings'"),
    ("", "disk = 3\n", "disk must be an array of tables ([[disk]]), got integer"),  # "": at the top
    (None, "[disk]\nnode = 3\n", "disk must be an array of tables ([[disk]]), got table"),
    ("[[shaft]]\nlength = 1.0\nouter_diameter = 0.05\nmaterial = \"steel\"\nelements = 20\n", "",
     "missing [[shaft]]: a model needs at least one shaft segment"),
    ("[materials.steel]\n", "[materials]\nsteel = 3\n", "[materials.steel]: must be a table, got integer 3"),
    ("rho = 7810.0\n", "rho = 7810.0 kg\n", "invalid TOML: "),
    # numbers beyond double precision, and the bounds on elements and node coefficients
    ("rho = 7810.0\n", f"rho = 1{'0' * 400}\n",
     "[materials.steel]: rho must be finite (within double precision, 1.8e308), got integer 1000"),
    (None, f"[[unbalance]]\nnode = 10\nmagnitude = 1e-4\nphase = 1{'0' * 400}\n",
     "[[unbalance]] 0: phase must be finite (within double precision, 1.8e308), got integer 1000"),
    ("node = 20\n", f"node = {10**400}\n", f"[[bearing]] 1: node {str(10**400)[:57]}... is out of range (0..20)"),
    ("elements = 20\n", f"elements = -{10**400}\n", f"[[shaft]] 0: elements must be >= 1, got -{str(10**400)[:56]}..."),
    ("elements = 20\n", f"elements = {10**9}\n",
     "[[shaft]] 0: elements must be at most 200,000 (conegen.rotor.shaft.MAX_ELEMENTS), got 1000000000"),
    ("elements = 20\n", "elements = 150000\n[[shaft]]\nlength = 1.0\nouter_diameter = 0.05\nmaterial = 'steel'\n"
     "elements = 150000\n", "[model]: the segments hold 300,000 elements; a rotor holds at most 200,000"),
    (None, "[[disk]]\nnode = 1\nmass = 1e308\npolar_inertia = 0.1\ndiametral_inertia = 0.05\n",
     "[[disk]] 0: mass must be 0 or of magnitude 1e-250 to 1e+250, got 1e+308"),
    (None, "[[disk]]\nnode = 1\nmass = 1.0\npolar_inertia = 1e-300\ndiametral_inertia = 0.05\n",
     "[[disk]] 0: polar_inertia must be 0 or of magnitude 1e-250 to 1e+250, got 1e-300"),
    (None, "[[point_mass]]\nnode = 1\nmass = 1e251\n", "[[point_mass]] 0: mass must be 0 or of magnitude"),
    (None, "[[unbalance]]\nnode = 10\nmagnitude = 1e300\n",
     "[[unbalance]] 0: magnitude must be 0 or of magnitude 1e-250 to 1e+250, got 1e+300"),
    ("kww = 1e8\n", "kww = 1e8\nkvw = -1e300\n", "[[bearing]] 1: kvw must be 0 or of magnitude 1e-250 to 1e+250, "
                                              "got -1e+300"),
    ("k = 1e8\n", "speed_rpm = [0, 1000]\nk = 1e8\ncww = [1.0, 1e308]\n",
     "[[bearing]] 0: cww[1] must be 0 or of magnitude 1e-250 to 1e+250, got 1e+308"),
    ("rho = 7810.0\n", "rho = 7810.0\neta_v = 1e300\n", "[materials.steel]: eta_v must be 0 or of magnitude"),
    # names are shown with their control characters escaped
    ('[materials.steel]\n', '[materials."st\\u001b[2Jeel"]\ncolour = 1\n', "[materials.st\\x1b[2Jeel]: unknown key"),
]


@pytest.mark.parametrize("old, new, message", ERRORS, ids=[e[2][:50] for e in ERRORS])
def test_errors_name_the_file_the_table_and_the_key(tmp_path, old, new, message):
    if old is None:
        text = BASE + "\n" + new
    elif old == "":
        text = new + BASE
    else:
        assert old in BASE
        text = BASE.replace(old, new, 1)
    path = write(tmp_path, text)
    with pytest.raises(ValueError) as caught:
        load_rotor(path)
    text = str(caught.value)
    assert "\n" not in text
    assert text.startswith(f"{path}: "), text
    assert message in text, text


def test_a_toml_syntax_error_names_the_line(tmp_path):
    path = write(tmp_path, BASE.replace("rho = 7810.0\n", "rho = = 7810.0\n"))
    with pytest.raises(ValueError, match=r"rotor\.toml: invalid TOML: .*line 4"):
        load_rotor(path)


def test_a_missing_or_binary_file(tmp_path):
    with pytest.raises(ValueError, match=r"nowhere\.toml: cannot read the model file"):
        load_rotor(tmp_path / "nowhere.toml")
    binary = tmp_path / "binary.toml"
    binary.write_bytes(b"\xff\xfe\x00")
    with pytest.raises(ValueError, match=r"binary\.toml: not UTF-8 text"):
        load_rotor(binary)


def test_a_byte_order_mark_is_skipped(tmp_path):
    plain = load_rotor(write(tmp_path, BASE, "plain.toml"))
    marked = tmp_path / "marked.toml"
    marked.write_bytes(b"\xef\xbb\xbf" + BASE.encode())
    assert fields(load_rotor(marked)) == {**fields(plain), "name": "marked"}


def test_arrays_nested_too_deeply_name_the_file(tmp_path):
    for value in ("[" * 500 + "]" * 500, "{a = " * 500 + "1" + "}" * 500):
        path = write(tmp_path, BASE + f"\n[model]\nname = {value}\n")
        with pytest.raises(ValueError, match=r"rotor\.toml: invalid TOML: arrays or inline tables nested too deeply"):
            load_rotor(path)


def test_only_a_regular_file_of_bounded_size_is_read(tmp_path, monkeypatch):
    """A device or a folder is refused before reading; a FIFO is refused, not waited on (the
    reading thread is released by a writer if it blocks); a file over MAX_FILE_BYTES is refused."""
    for path, kind in (("/dev/zero", "a device"), (tmp_path, "a folder")):
        with pytest.raises(ValueError, match=f"cannot read the model file: it is {kind}, not a regular file"):
            load_rotor(path)
    fifo = tmp_path / "fifo.toml"
    os.mkfifo(fifo)
    outcome = []

    def read():
        try:
            load_rotor(fifo)
        except ValueError as error:
            outcome.append(str(error))

    reader = threading.Thread(target=read)
    reader.start()
    reader.join(timeout=20)
    blocked = reader.is_alive()
    if blocked:  # the code before the fix: open() waits for a writer
        with open(fifo, "wb"):
            pass
        reader.join()
    assert not blocked and outcome == [f"{fifo}: cannot read the model file: it is a FIFO, not a regular file"]
    monkeypatch.setattr(model_file, "MAX_FILE_BYTES", len(BASE))
    assert load_rotor(write(tmp_path, BASE)).n_nodes == 21
    with pytest.raises(ValueError, match=r"rotor\.toml: the model file is larger than \d+ bytes"):
        load_rotor(write(tmp_path, BASE + "#"))


def test_the_model_name_and_the_file_name_are_escaped(tmp_path):
    path = write(tmp_path, BASE + '[model]\nname = "red \\u001b[31m\\u0007 shaft"\n', "\x1b[2J.toml")
    rotor = load_rotor(path)
    assert rotor.name == "red \\x1b[31m\\x07 shaft"
    marked = write(tmp_path, BASE.replace("[materials.steel]", '[materials."st\\u001beel"]').replace(
        'material = "steel"', 'material = "st\\u001beel"'), "material.toml")
    assert load_rotor(marked).segments[0].material.name == "st\\x1beel"
    with pytest.raises(ValueError) as caught:
        load_rotor(write(tmp_path, BASE.replace("k = 1e8", "k = -1e8 kg"), "\x1b[2J.toml"))
    assert "\x1b" not in str(caught.value) and str(caught.value).startswith(f"{tmp_path}/\\x1b[2J.toml: invalid TOML")


# A model whose every key below stands on a line of its own (the first of its name is replaced).
RANGE_BASE = BASE.replace("elements = 20\n", "elements = 20\nshear_factor = 0.85\naxial_load = 0.0\n", 1).replace(
    "[[bearing]]\nnode = 0\n", "[[shaft]]\nlength = 0.5\nouter_diameter = 0.04\nmaterial = 'steel'\nelements = 3\n"
    "[[distributed_unbalance]]\nshaft = 1\neccentricity = 1e-5\n[[bearing]]\nnode = 0\n", 1)

# The line, and the message after "FILE: " of the element layer's range check, raised when the
# model is assembled: it names the table and the key, not Material.E and an element.
RANGE_ERRORS = {
    "E = 1e308": "[materials.steel]: E = 1e+308 is out of range: the element bending stiffness matrix would "
                 "overflow double precision",
    "rho = 1e-300": "[materials.steel]: rho = 1e-300 is out of range: ",
    "length = 1e308": "[[shaft]] 0: length = 1e+308 (element length 5e+306) is out of range: ",
    "outer_diameter = [0.05, 1e200]": "[[shaft]] 0: outer_diameter = [0.05, 1e+200] is out of range: ",
    "shear_factor = 1e300": "[[shaft]] 0: shear_factor = 1e+300 is out of range: ",
    "axial_load = -1e308": "[[shaft]] 0: axial_load = -1e+308 is out of range: ",
    "eccentricity = [0, 1e300]": "[[distributed_unbalance]] 0: eccentricity = [0.0, 1e+300] is out of range: ",
}


@pytest.mark.parametrize("line", RANGE_ERRORS)
def test_range_errors_name_the_file_the_table_and_the_key(tmp_path, line):
    key = line.split(" = ")[0]
    old = next(row for row in RANGE_BASE.splitlines() if row.startswith(f"{key} = "))
    path = write(tmp_path, RANGE_BASE.replace(old, line, 1))
    assert assemble(load_rotor(write(tmp_path, RANGE_BASE, "valid.toml"))).n_dofs
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # and no RuntimeWarning on the way
        with pytest.raises(ValueError) as caught:
            assemble(load_rotor(path))
    assert str(caught.value).startswith(f"{path}: {RANGE_ERRORS[line]}"), str(caught.value)


@pytest.mark.parametrize("shear", ["condensed", "nodal"])
def test_a_rotor_held_everywhere(tmp_path, shear):
    """Condensed: no free DOF is an error naming the model; nodal: the shear coordinates stay free."""
    clamps = "".join(f"[[support]]\nnode = {n}\nfixed = ['v', 'w', 'B', 'Gamma']\n" for n in range(21))
    path = write(tmp_path, BASE + f"[model]\nshear = '{shear}'\n" + clamps)
    if shear == "nodal":
        assert assemble(load_rotor(path)).free.size == 21 * 4 - 4
        return
    with pytest.raises(ValueError, match=r"^.*rotor\.toml: \[model\]: no free DOF: the supports hold every "
                                         r"translation and rotation of every node"):
        assemble(load_rotor(path))


def _shear_breaks_by_definition(rotor: Rotor) -> set[int]:
    """``Rotor.shear_breaks`` as its docstring defines it, segment joint by segment joint."""
    breaks = {item.node for item in (*rotor.disks, *rotor.bearings, *rotor.point_masses, *rotor.supports)}
    node = 0
    for left, right in zip(rotor.segments[:-1], rotor.segments[1:]):
        node += left.elements
        same = (left.material, left.outer_diameter[1], left.inner_diameter[1], left.shear_factor, left.axial_load)
        if same != (right.material, right.outer_diameter[0], right.inner_diameter[0], right.shear_factor,
                    right.axial_load):
            breaks.add(node)
    return {b for b in breaks if 0 < b < rotor.n_nodes - 1}


def _random_rotor(rng: np.random.Generator, n_segments: int) -> Rotor:
    steels = [ShaftMaterial("steel", 2.1e11, 8.0e10, 7800.0), ShaftMaterial("alloy", 1.1e11, 4.2e10, 4400.0)]
    diameters = rng.choice([0.04, 0.05], size=(n_segments, 2))
    segments = [Segment(0.1, tuple(diameters[i]), 0.0, steels[rng.integers(2)], int(rng.integers(1, 4)),
                        rng.choice([None, 0.8]), float(rng.choice([0.0, 100.0]))) for i in range(n_segments)]
    n_nodes = sum(s.elements for s in segments) + 1
    nodes = rng.integers(0, n_nodes, size=4)
    return Rotor(segments, disks=[Disk(int(nodes[0]), 1.0, 0.01, 0.005)], point_masses=[PointMass(int(nodes[1]), 0.5)],
                 bearings=[Bearing(int(nodes[2]), np.eye(2) * 1e7, np.zeros((2, 2)))],
                 supports=[Support(int(nodes[3]), ("v", "w"))])


def test_shear_breaks_equal_their_definition_on_random_rotors():
    rng = np.random.default_rng(15)
    for _ in range(200):
        rotor = _random_rotor(rng, int(rng.integers(1, 12)))
        assert rotor.shear_breaks == _shear_breaks_by_definition(rotor)


class _CountingSegment(Segment):
    """A Segment that counts the reads of its ``elements`` (a measure of the work done per segment)."""

    reads = 0

    def __getattribute__(self, name):
        if name == "elements":
            type(self).reads += 1
        return super().__getattribute__(name)


def test_shear_breaks_take_linear_work_and_100000_segments_assemble():
    """The reads of the segments' element counts to find the breaks grow linearly with the number of
    segments (they grew as its square: 373 s to assemble 100,000 segments); 100,000 segments of
    alternating diameter (a break at every joint) then assemble."""
    steel = ShaftMaterial("steel", 2.1e11, 8.0e10, 7800.0)

    def rotor(n: int, cls=Segment) -> Rotor:
        segments = [cls(1.0 / n, 0.05 + 0.01 * (i % 2), 0.0, steel, 1) for i in range(n)]
        return Rotor(segments, supports=[Support(0, ("v", "w")), Support(n, ("v", "w"))], shear="condensed")

    reads = []
    for n in (500, 1000):
        model = rotor(n, _CountingSegment)
        _CountingSegment.reads = 0
        assert len(model.shear_breaks) == n - 1
        reads.append(_CountingSegment.reads)
    assert reads[1] <= 2 * reads[0] + 10, reads
    system = assemble(rotor(100_000))
    assert len(system.rotor.shear_breaks) == 99_999 and system.free.size == 4 * 100_001 - 4


def test_the_base_model_is_valid(tmp_path):
    assert load_rotor(write(tmp_path, BASE)).n_nodes == 21


# --- export ------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def overhung():
    return assemble(load_rotor(EXAMPLES / "overhung_tapered.toml"))


def test_the_exported_matrices_are_the_system_s(overhung):
    matrices = system_matrices(overhung)
    assert set(matrices) == {"M", "C", "K", "G", "KC", "KA"}
    Kb, Cb = overhung.bearing_matrices(0.0)
    expected = {"M": overhung.M, "C": Cb + overhung.Dv, "K": overhung.KE + Kb, "G": overhung.G,
                "KC": overhung.KCv, "KA": overhung.KA}
    for name, matrix in expected.items():
        assert abs(matrices[name] - matrix).max() == 0, name
    assert abs(matrices["KA"]).max() > 0  # the overhang's thrust


@pytest.mark.parametrize("fmt", ["npz", "mtx"])
def test_export_files_read_back_with_scipy(tmp_path, overhung, fmt):
    written = export_matrices(overhung, tmp_path / "out", format=fmt)
    names = sorted(p.name for p in written)
    assert names == sorted([f"{n}.{fmt}" for n in ("M", "C", "K", "G", "KC", "KA")] + ["dofs.csv", "free.csv"])
    n = overhung.n_dofs
    for name, matrix in system_matrices(overhung).items():
        path = tmp_path / "out" / f"{name}.{fmt}"
        read = sps.load_npz(path) if fmt == "npz" else sps.csr_matrix(scipy.io.mmread(path))
        assert read.shape == (n, n)
        np.testing.assert_allclose(read.toarray(), matrix.toarray(), rtol=1e-15 if fmt == "npz" else 1e-12,
                                   atol=0)
    with (tmp_path / "out" / "dofs.csv").open(newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert list(rows[0]) == ["index", "node", "dof", "side"]
    assert [(int(r["index"]), int(r["node"]), r["dof"], r["side"]) for r in rows] == [
        (r["index"], r["node"], r["dof"], r["side"]) for r in overhung.dofs.rows()]
    assert [int(r["index"]) for r in rows] == list(range(n))
    assert {r["dof"] for r in rows} == {"v", "w", "B", "Gamma", "beta", "gamma"}
    for r in rows:  # the DOF table agrees with the system's own index
        if r["dof"] in ("v", "w", "B", "Gamma"):
            assert overhung.dofs.index(int(r["node"]), r["dof"]) == int(r["index"])
    with (tmp_path / "out" / "free.csv").open(newline="") as handle:
        free = [int(r["index"]) for r in csv.DictReader(handle)]
    assert free == overhung.free.tolist()


def test_export_of_supports_and_hysteretic_damping(tmp_path):
    pinned = assemble(load_rotor(EXAMPLES / "pinned_shaft.toml"))
    export_matrices(pinned, tmp_path, format="npz")
    with (tmp_path / "free.csv").open(newline="") as handle:
        free = [int(r["index"]) for r in csv.DictReader(handle)]
    assert len(free) == pinned.n_dofs - 4
    assert pinned.dofs.index(0, "v") not in free and pinned.dofs.index(20, "w") not in free
    hysteretic = assemble(load_rotor(write(tmp_path, FULL)))
    assert {"CH", "KCH"} <= set(system_matrices(hysteretic))
    with pytest.raises(ValueError, match="format must be one of npz, mtx"):
        export_matrices(pinned, tmp_path, format="csv")
