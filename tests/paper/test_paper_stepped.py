"""Example 2 of Greenhill, Bickford & Nelson (1985): stepped cylinders versus one cone
(Figs 5-7, 9, 10; Table 2 reconstructed), ``conegen.paper.stepped``.

Pins the conclusions: the 0-deg cone equals its cylinders; the stepped cylinders converge
(midpoint rule, ~1/n^2) to the exact tapered Timoshenko cantilever, which the single cubic
conical element only approximates, so Ksc/Kc tends to Kexact/Kc and not to 1.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from scipy.integrate import quad

from conegen.analysis import modes
from conegen.element import Cone, Material, element_matrices
from conegen.rotor.model import Rotor, Segment, ShaftMaterial, Support
from conegen.paper import stepped as st
from conegen.rotor.system import assemble

TERMS = st.TERMS
#: Round-off of a 2 x 2 Guyan reduction of <= 64 elements, relative (measured: < 1e-12).
ROUND_OFF = 1e-11


@pytest.fixture(scope="module")
def default() -> st.SteppedResult:
    return st.stepped_comparison()


@pytest.fixture(scope="module")
def by_length() -> tuple[st.SteppedResult, ...]:
    return st.stepped_lengths()


def _plane(cones: Cone, k, *, condense: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """XY-plane element blocks: (v_i, Gamma_i, v_j, Gamma_j), plus (beta_i, beta_j) when not condensed."""
    m = element_matrices(cones, Material(st.E, st.G, st.RHO, k), condense_shear=condense,
                         names=("KB", "KS", "MT", "MR"))
    dofs = [0, 3, 4, 7] if condense else [0, 3, 4, 7, 8, 10]
    pick = np.ix_(range(cones.n), dofs, dofs)
    return (m["KB"] + m["KS"])[pick], (m["MT"] + m["MR"])[pick]


def _cone_chain(angle: float, length: float, m: int) -> Cone:
    r, R = st.cone_radii(angle, np.linspace(0.0, length, m + 1))
    return Cone(r[:-1], R[:-1], r[1:], R[1:], length / m)


def _guyan(K: np.ndarray, M: np.ndarray, master: list[int]) -> tuple[np.ndarray, np.ndarray]:
    slave = [i for i in range(K.shape[0]) if i not in master]
    T = np.zeros((K.shape[0], len(master)))
    T[master, range(len(master))] = 1.0
    T[slave] = -np.linalg.solve(K[np.ix_(slave, slave)], K[np.ix_(slave, master)])
    return T.T @ K @ T, T.T @ M @ T


def _terms3(K: np.ndarray) -> np.ndarray:
    return np.array([K[0, 0], K[0, 1], K[1, 1]])


# --------------------------------------------------------------------------- Table 2, rules

def test_table2_reconstruction_keeps_the_stated_normal_thickness_and_fixed_end_mean_radius():
    for row in st.cone_table(0.1):
        cos = math.cos(math.radians(row.angle_deg))
        assert (row.ro_fixed - row.ri_fixed) * cos == pytest.approx(0.01, rel=1e-14)
        assert (row.ro_free - row.ri_free) * cos == pytest.approx(0.01, rel=1e-14)
        assert (row.ro_fixed + row.ri_fixed) / 2 == pytest.approx(0.02, rel=1e-14)
        mean_free = 0.02 + 0.1 * math.tan(math.radians(row.angle_deg))
        assert (row.ro_free + row.ri_free) / 2 == pytest.approx(mean_free, rel=1e-14)
        assert row.area_free == pytest.approx(2 * math.pi * mean_free * row.radial_thickness, rel=1e-13)
        assert row.inertia_fixed == pytest.approx(math.pi / 4 * (row.ro_fixed ** 4 - row.ri_fixed ** 4), rel=1e-14)
    text = st.table_markdown(0.1)
    assert "reconstructed" in text and text.count("\n| ") == 1 + len(st.ANGLES_DEG)


def test_mean_section_cylinders_have_the_subelements_mean_area_and_inertia():
    angle, length, n = 45.0, 0.1, 3
    r, R = st.cylinder_radii(angle, length, n, "mean_section")
    for k in range(n):
        a, b = k * length / n, (k + 1) * length / n
        def mean(power: int, factor: float, a: float = a, b: float = b) -> float:
            def section(x: float) -> float:
                r_x, R_x = st.cone_radii(angle, x)
                return factor * (R_x ** power - r_x ** power)
            return quad(section, a, b, epsabs=0.0, epsrel=1e-13)[0] / (b - a)

        area, inertia = mean(2, math.pi), mean(4, math.pi / 4)
        assert math.pi * (R[k] ** 2 - r[k] ** 2) == pytest.approx(area, rel=1e-12)
        assert math.pi / 4 * (R[k] ** 4 - r[k] ** 4) == pytest.approx(inertia, rel=1e-12)
    midpoint = st.cylinder_radii(angle, length, n)
    assert np.allclose(midpoint, st.cone_radii(angle, (np.arange(n) + 0.5) * length / n), rtol=1e-15)
    with pytest.raises(ValueError, match="rule"):
        st.cylinder_radii(angle, length, n, "volume")


# --------------------------------------------------------------------------- model checks

def test_bending_planes_decouple_at_zero_speed():
    """The reduction to the XY plane (v, Gamma) is exact: no 8-DOF entry couples it to XZ."""
    m = element_matrices(_cone_chain(60.0, 0.1, 2), Material(st.E, st.G, st.RHO, 0.6), condense_shear=True,
                         names=("KB", "KS", "MT", "MR"))
    xy, xz = [0, 3, 4, 7], [1, 2, 5, 6]
    for name in ("KB", "KS", "MT", "MR"):
        assert np.all(m[name][:, xy][:, :, xz] == 0.0)


def test_single_element_free_end_is_the_same_from_the_12_dof_form(default):
    """Clamping v_i, Gamma_i of the 12-DOF element and condensing beta_i, beta_j gives
    Nelson's 8-DOF free-end stiffness (static condensation is exact)."""
    for a, angle in enumerate(default.angles_deg):
        r, R = st.cone_radii(angle, [0.0, 0.1])
        k = st.shear_factor(*st.cone_radii(angle, 0.05))
        K, M = _plane(Cone(r[0], R[0], r[1], R[1], 0.1), k, condense=False)
        free = [2, 3, 4, 5]  # v_j, Gamma_j, beta_i, beta_j
        K12, _ = _guyan(K[0][np.ix_(free, free)], M[0][np.ix_(free, free)], [0, 1])
        np.testing.assert_allclose(_terms3(K12), default.cone[a, :3], rtol=ROUND_OFF)


def test_stepped_free_end_and_frequencies_agree_with_the_rotor_layer(default):
    """The same models through conegen.rotor.model / rotor.system.assemble (12-DOF nodal shear, a shear
    break at every step) and analysis.modes (condensed, every node kept)."""
    steel = ShaftMaterial.from_nu("steel", st.E, st.NU, st.RHO)
    angle, n = 45.0, 5
    a = default.angles_deg.index(angle)
    r, R = st.cylinder_radii(angle, 0.1, n)
    segments = tuple(Segment(0.1 / n, 2 * R[k], 2 * r[k], steel, 1) for k in range(n))
    clamp = (Support(0, ("v", "w", "B", "Gamma")),)
    nodal = assemble(Rotor(segments, supports=clamp, shear="nodal"))
    K, M = (nodal.reduce(x).toarray() for x in (nodal.KE, nodal.M))
    free = list(nodal.free)
    master = [free.index(nodal.dofs.index(n, kind)) for kind in ("v", "Gamma")]
    K2, _ = _guyan(K, M, master)
    np.testing.assert_allclose(_terms3(K2), default.stepped[a, n - 1, :3], rtol=1e-10)
    condensed = assemble(Rotor(segments, supports=clamp, shear="condensed"))
    f = modes(condensed, 0.0, k=4, solver="dense").frequency_hz
    # each planar frequency twice (the two planes); eigen-solver agreement 1e-9
    np.testing.assert_allclose(f[::2], default.stepped_nodes[a, n - 1], rtol=1e-9)
    np.testing.assert_allclose(f[1::2], default.stepped_nodes[a, n - 1], rtol=1e-9)


# --------------------------------------------------------------------------- conclusions

def test_zero_degree_cone_equals_its_stepped_cylinders(by_length):
    """At 0 deg the conical element is the cylinder, which holds the exact static solution:
    every term (stiffness, Guyan mass, frequencies; one element or all nodes kept) is 1."""
    for result in by_length:
        a = result.angles_deg.index(0.0)
        for term in TERMS:
            np.testing.assert_allclose(result.ratio(term)[a], 1.0, rtol=0, atol=ROUND_OFF)
        for mode in (1, 2):
            np.testing.assert_allclose(result.nodes_ratio(mode)[a], 1.0, rtol=0, atol=ROUND_OFF)


def test_one_conical_element_is_not_exact_for_a_tapered_cantilever():
    """Its cubic shape functions hold the exact solution only at zero taper; otherwise the
    free-end stiffness is a Ritz upper bound (K_element - K_exact positive semidefinite),
    the error grows with angle and length, and m conical elements converge as m^-4."""
    for angle in st.ANGLES_DEG:
        k = st.shear_factor(*st.cone_radii(angle, 0.05))
        exact = st.exact_free_end_stiffness(angle, 0.1, shear="constant")
        one = st.free_end(*_plane(_cone_chain(angle, 0.1, 1), k))[0]
        assert np.linalg.eigvalsh(one - exact).min() >= -ROUND_OFF * np.abs(exact).max()
        errors = [np.abs(st.free_end(*_plane(_cone_chain(angle, 0.1, m), k))[0] / exact - 1).max()
                  for m in (8, 16, 32)]
        if angle == 0.0:
            assert max(errors) < ROUND_OFF and np.abs(one / exact - 1).max() < ROUND_OFF
        else:
            order = math.log2(errors[1] / errors[2])
            assert 3.5 < order < 4.2, (angle, errors)  # measured 3.79 (60 deg) .. 3.99 (15 deg)
    # measured at 60 deg, 0.1 m: K11 +11.8 %, K12 -11.8 %, K22 +94.9 %
    k = st.shear_factor(*st.cone_radii(60.0, 0.05))
    ratio = _terms3(st.free_end(*_plane(_cone_chain(60.0, 0.1, 1), k))[0]) / _terms3(
        st.exact_free_end_stiffness(60.0, 0.1, shear="constant"))
    np.testing.assert_allclose(ratio, [1.1177, 0.8819, 1.9489], atol=5e-4)


def test_stepped_cylinders_converge_to_the_exact_cantilever_as_n_squared():
    """Midpoint rule: |Ksc/Kexact - 1| ~ C / n^2 once a subelement's taper is mild (the
    observed order from 32 to 64 subelements is 1.92..2.0 at 0.1 m)."""
    result = st.stepped_comparison(0.1, subelements=(32, 64), angles_deg=(15.0, 30.0, 45.0, 60.0))
    for term in ("K11", "K12", "K22"):
        error = np.abs(result.exact_ratio(term) - 1)
        order = np.log2(error[:, 0] / error[:, 1])
        assert np.all((order > 1.85) & (order < 2.1)), (term, order)


def test_figure_range_ratios_tend_to_exact_over_cone_not_to_one(default, by_length):
    """In Figs 5-7 (n <= 8, 0.1 m) the stepped cylinders' own error falls for n >= 3 and is
    below 5 % at n = 8, so Ksc/Kc approaches Kexact/Kc, which is far from 1 at steep angles."""
    for term in ("K11", "K12", "K22"):
        error = np.abs(default.exact_ratio(term) - 1)[:, 2:]
        assert np.all(np.diff(error, axis=1) <= ROUND_OFF), term
        assert error[:, -1].max() < 0.05, term
        limit = 1.0 / default.cone_over_exact(term)
        np.testing.assert_allclose(default.ratio(term)[:, -1], limit, rtol=0.05)
    a60 = default.angles_deg.index(60.0)
    assert default.ratio("K22")[a60, -1] < 0.6 and default.ratio("K12")[a60, -1] > 1.15
    # the conical element's own error grows with the length (K22 at 60 deg: 1.09 .. 2.25)
    k22 = [r.cone_over_exact("K22")[a60] for r in by_length]
    assert np.all(np.diff(k22) > 0) and k22[0] < 1.1 and k22[-1] > 2.2
    shortest = by_length[0]  # 0.02 m: the ratios at n = 8 lie within 10 % of 1
    assert all(np.abs(shortest.ratio(term)[:, -1] - 1).max() < 0.1 for term in TERMS)


def test_frequencies_one_element_and_all_nodes(default):
    """The one-element (2-DOF) cone's f1 is 2.6 % (0 deg) to 86 % (60 deg) above the converged
    cone; n cylinders with every node kept approach n conical elements as n grows."""
    np.testing.assert_allclose(default.cone_over_exact("f1"), [1.0259, 1.1087, 1.2605, 1.4771, 1.8635], atol=5e-4)
    for mode in (1, 2):
        gap = np.abs(default.nodes_ratio(mode) - 1)[1:]
        assert np.all(np.diff(gap[:, 1:], axis=1) < 0) and gap[:, -1].max() < 0.09


# --------------------------------------------------------------------------- output

def test_json_holds_the_figures_data(default):
    data = json.loads(default.to_json())
    assert data["length_m"] == 0.1 and data["subelements"] == list(range(1, 9))
    assert data["angles_deg"] == list(st.ANGLES_DEG)
    for term in TERMS:
        assert np.array(data[f"{term}_ratio"]).shape == (5, 8)
        assert data[f"{term}_ratio"] == default.ratio(term).tolist()  # unrounded: the report's 1 to 7e-14 checks
    assert data["radius_rule"].startswith("midpoint") and len(data["cone_table"]) == 5
    assert "not the paper's data" in data["reconstruction"]
    assert st.stepped_comparison().to_json() == default.to_json()  # deterministic


def test_figures_are_written_as_png(default, tmp_path):
    pytest.importorskip("matplotlib")
    figures = st.plot_term(default, "K22", tmp_path / "fig7.png"), st.plot_lengths([default], tmp_path / "panel.png")
    for path in figures:
        assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with pytest.raises(ValueError, match="term"):
        st.plot_term(default, "K33", tmp_path / "x.png")


def test_subelement_axes_are_whole_numbers(default, tmp_path, monkeypatch):
    """Figs 5-7, 9, 10 and the panel over the lengths: the number of subelements is labelled 1 ... 8,
    one tick each, not 1.00 ... 8.00."""
    pytest.importorskip("matplotlib")
    from conegen.paper.stepped import figures

    caught = []
    save = figures.save_png
    monkeypatch.setattr(figures, "save_png", lambda figure, path: (caught.append(figure), save(figure, path))[1])
    st.plot_figures(default, tmp_path)
    st.plot_lengths([default], tmp_path / "panel.png")
    assert len(caught) == len(TERMS) + 1
    for figure in caught:
        figure.canvas.draw()
        for axes in figure.axes:
            labels = [tick.get_text() for tick in axes.get_xticklabels()]
            assert labels == [str(n) for n in default.subelements], labels
