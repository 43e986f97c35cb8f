"""conegen <-> ROSS 2.3 interoperability (conegen.ross).

(a) A tapered rotor (conical hollow segments, 2 disks, 2 anisotropic damped bearings):
    conegen (shear="condensed") and ``to_ross_rotor`` analysed by ROSS's own
    ``run_modal`` give the same damped frequencies and log decrements. Both models hold
    the same matrices (to round-off, see (c)); what is left is the eigen-solvers'
    round-off (ARPACK shift-invert on ROSS's 12-DOF-per-node state matrix, which holds
    the extra axial/torsional DOFs, against a dense or sparse solve of conegen's 4 DOF
    per node): ~1e-10 observed, 1e-6 asserted.
(b) A cylindrical rotor built in plain ROSS (Timoshenko, shear, rotary inertia,
    gyroscopic) and in conegen: same damped modes at 3 speeds and the same unbalance
    response (ROSS's Timoshenko element equals conegen's on cylinders, 1.4e-13).
(c) Every element of ``to_ross_rotor`` holds conegen's condensed element matrices
    after the DOF map (1e-12), and the assembled ROSS matrices equal conegen's.

ROSS's axial (z) and torsional (theta) modes are uncoupled from bending: they are
dropped from the ROSS results by their (exactly zero) lateral content.
"""

from __future__ import annotations

import numpy as np
import pytest

import ross  # noqa: E402  -- a hard requirement of the tests, as in test_reference_codes.py

from conegen.element import element_matrices  # noqa: E402
from conegen.rotor.model import Bearing, Disk, PointMass, Rotor, Segment, ShaftMaterial, Unbalance  # noqa: E402
from conegen.ross import (LATERAL, ConegenShaftElement, from_ross_lateral, ross_material,  # noqa: E402
                          ross_unbalance, shaft_elements, to_ross_rotor)
from conegen.rotor.system import assemble  # noqa: E402

pytestmark = pytest.mark.ross

STEEL = ShaftMaterial("steel", 2.11e11, 8.12e10, 7810.0)
N_MODES = 8


def tapered_rotor(elements=(4, 3, 5)) -> Rotor:
    segments = (
        Segment(0.30, (0.060, 0.090), (0.020, 0.040), STEEL, elements[0], label="cone_up"),
        Segment(0.40, (0.090, 0.090), (0.040, 0.040), STEEL, elements[1], label="tube"),
        Segment(0.50, (0.090, 0.050), (0.040, 0.000), STEEL, elements[2], label="cone_down"),
    )
    n = sum(elements)
    return Rotor(
        segments,
        disks=(Disk(elements[0], 25.0, 0.40, 0.22), Disk(n - 2, 12.0, 0.15, 0.08)),
        bearings=(Bearing(1, [[2.0e7, 3.0e6], [-2.0e6, 3.5e7]], [[4.0e3, 2.0e2], [2.0e2, 6.0e3]]),
                  Bearing(n - 1, [[1.2e7, -1.5e6], [1.0e6, 2.6e7]], [[2.5e3, 0.0], [0.0, 3.5e3]])),
        point_masses=(PointMass(elements[0] + 2, 1.5),),
        unbalances=(Unbalance(elements[0], 2.0e-4, 0.3),),
        shear="condensed", name="tapered")


# --------------------------------------------------------------------------- conegen side

def conegen_eigenvalues(rotor: Rotor, speed: float, count: int) -> np.ndarray:
    """The lowest ``count`` damped eigenvalues (Im > 0, by Im) of the conegen model:
    ``conegen.analysis.modes`` when it exists, else a dense solve of ``fixed_frame``."""
    system = assemble(rotor)
    try:
        from conegen.analysis import modes
    except ImportError:
        modes = None
    if modes is not None:
        result = modes(system, speed, k=2 * count + 4)
        lam = np.array([m.eigenvalue for m in result.modes], dtype=complex)
    else:
        M, C, K = (a.toarray() for a in system.fixed_frame(speed))
        n = M.shape[0]
        A = np.block([[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
        lam = np.linalg.eigvals(A)
    lam = lam[lam.imag > 0]  # one of each conjugate pair
    return lam[np.argsort(lam.imag)][:count]


def conegen_unbalance(rotor: Rotor, speeds, node: int) -> tuple[np.ndarray, np.ndarray]:
    """Complex (v, w) amplitudes at a node (Re(X e^{i Omega t}))."""
    system = assemble(rotor)
    try:
        from conegen.analysis import unbalance_response
    except ImportError:
        unbalance_response = None
    if unbalance_response is not None:
        r = unbalance_response(system, np.asarray(speeds, dtype=float), [node])
        return np.asarray(r.v)[:, 0], np.asarray(r.w)[:, 0]
    v, w = [], []
    for speed in speeds:
        M, C, K = (a.toarray() for a in system.fixed_frame(speed))
        x = system.expand(np.linalg.solve(K - speed**2 * M + 1j * speed * C, system.unbalance_force(speed)))
        v.append(x[system.dofs.index(node, "v")])
        w.append(x[system.dofs.index(node, "w")])
    return np.array(v), np.array(w)


# --------------------------------------------------------------------------- ROSS side

def ross_eigenvalues(rotor_ross, speed: float, count: int) -> np.ndarray:
    """The lowest ``count`` lateral damped eigenvalues from ROSS's run_modal."""
    modal = rotor_ross.run_modal(speed, num_modes=2 * count + 8)
    lam, vec = modal.evalues, modal.evectors[: rotor_ross.ndof]
    per_node = rotor_ross.number_dof
    lateral = np.zeros(rotor_ross.ndof, dtype=bool)
    for k in (0, 1, 3, 4):
        lateral[k::per_node] = True
    share = np.linalg.norm(vec[lateral], axis=0) / np.linalg.norm(vec, axis=0)
    keep = (share > 0.5) & (lam.imag > 0)
    lam = lam[keep]
    lam = lam[np.argsort(lam.imag)]
    assert lam.size >= count, "ROSS returned too few lateral modes"
    return lam[:count]


def frequency_and_log_dec(lam: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    zeta = -lam.real / np.abs(lam)
    return lam.imag / (2 * np.pi), 2 * np.pi * zeta / np.sqrt(1 - zeta**2)


def relative(a, b) -> float:
    return float(np.max(np.abs(np.asarray(a) - np.asarray(b)) / np.abs(np.asarray(b))))


@pytest.fixture(scope="module")
def tapered():
    rotor = tapered_rotor()
    return rotor, to_ross_rotor(rotor)


def assert_modes_agree(rotor, rotor_ross, speed: float, *, eigenvalues: bool) -> np.ndarray:
    """conegen's and ROSS's lowest N_MODES modes at ``speed``: frequencies and log decrements (and
    the eigenvalues themselves with ``eigenvalues``) to 1e-6 relative; returns conegen's log
    decrements."""
    lam_c = conegen_eigenvalues(rotor, speed, N_MODES)
    lam_r = ross_eigenvalues(rotor_ross, speed, N_MODES)
    f_c, d_c = frequency_and_log_dec(lam_c)
    f_r, d_r = frequency_and_log_dec(lam_r)
    if eigenvalues:
        assert relative(lam_r, lam_c) < 1e-6
    assert relative(f_r, f_c) < 1e-6
    assert relative(d_r, d_c) < 1e-6
    return d_c


# --------------------------------------------------------------------------- (a)

@pytest.mark.parametrize("speed", [0.0, 700.0])
def test_tapered_rotor_modes_equal_ross_run_modal(tapered, speed):
    d_c = assert_modes_agree(*tapered, speed, eigenvalues=True)
    assert np.all(d_c > 0)  # damped bearings: every mode decays


# --------------------------------------------------------------------------- (b)

CYL_OD, CYL_ID, CYL_L, CYL_N = 0.08, 0.02, 1.2, 12
CYL_BEARINGS = [(0, dict(kxx=1.5e7, kxy=2.0e6, kyx=-1.0e6, kyy=3.0e7, cxx=3.0e3, cxy=1.0e2, cyx=1.0e2, cyy=5.0e3)),
                (CYL_N, dict(kxx=2.5e7, kxy=0.0, kyx=0.0, kyy=1.0e7, cxx=2.0e3, cxy=0.0, cyx=0.0, cyy=1.5e3))]
CYL_DISKS = [(4, 30.0, 0.35, 0.20), (8, 18.0, 0.20, 0.11)]  # node, m, Ip, Id
UNB_NODE, UNB_MAG, UNB_PHASE = 4, 3.0e-4, 0.7


@pytest.fixture(scope="module")
def cylinder():
    material = ross.Material(name="steel_conegen", rho=STEEL.rho, E=STEEL.E, G_s=STEEL.G)
    shaft = [ross.ShaftElement(L=CYL_L / CYL_N, idl=CYL_ID, odl=CYL_OD, material=material, shear_effects=True,
                               rotary_inertia=True, gyroscopic=True) for _ in range(CYL_N)]
    disks = [ross.DiskElement(n=n, m=m, Id=Id, Ip=Ip) for n, m, Ip, Id in CYL_DISKS]
    bearings = [ross.BearingElement(n=n, **c) for n, c in CYL_BEARINGS]
    plain_ross = ross.Rotor(shaft, disks, bearings)

    def matrix(c, key):
        return [[c[f"{key}xx"], c[f"{key}xy"]], [c[f"{key}yx"], c[f"{key}yy"]]]
    rotor = Rotor((Segment(CYL_L, CYL_OD, CYL_ID, STEEL, CYL_N),),
                  disks=tuple(Disk(n, m, Ip, Id) for n, m, Ip, Id in CYL_DISKS),
                  bearings=tuple(Bearing(n, matrix(c, "k"), matrix(c, "c")) for n, c in CYL_BEARINGS),
                  unbalances=(Unbalance(UNB_NODE, UNB_MAG, UNB_PHASE),), shear="condensed")
    return rotor, plain_ross


@pytest.mark.parametrize("speed", [0.0, 400.0, 1500.0])
def test_cylinder_plain_ross_modes_equal_conegen(cylinder, speed):
    assert_modes_agree(*cylinder, speed, eigenvalues=False)


def test_cylinder_plain_ross_unbalance_response_equals_conegen(cylinder):
    rotor, plain_ross = cylinder
    speeds = np.array([150.0, 600.0, 1300.0])
    response = plain_ross.run_unbalance_response(UNB_NODE, UNB_MAG, UNB_PHASE, frequency=speeds)
    assert ross_unbalance(rotor) == ([UNB_NODE], [UNB_MAG], [UNB_PHASE])
    for node in (2, UNB_NODE, 10):
        x = response.forced_resp[6 * node]
        y = response.forced_resp[6 * node + 1]
        v, w = conegen_unbalance(rotor, speeds, node)
        for a, b in ((x, v), (y, w)):
            assert relative(np.abs(a), np.abs(b)) < 1e-8
            assert np.max(np.abs(np.angle(a / b))) < 1e-8  # phase, rad


# --------------------------------------------------------------------------- (c)

def test_every_ross_element_holds_conegens_condensed_matrices(tapered):
    rotor, rotor_ross = tapered
    m = element_matrices(rotor.cones, rotor.materials, rotor.element_values("axial_load"),
                         condense_shear=True, names=("MT", "MR", "G", "KB", "KS", "KA"))
    M8, K8, G8 = m["MT"] + m["MR"], m["KB"] + m["KS"] + m["KA"], m["G"]
    assert len(rotor_ross.shaft_elements) == rotor.n_elements
    for k, element in enumerate(rotor_ross.shaft_elements):
        assert isinstance(element, ross.ShaftElement) and isinstance(element, ConegenShaftElement)
        assert element.n == k
        for ours, theirs, gyro in ((M8[k], element.M(), False), (K8[k], element.K(), False),
                                   (G8[k], element.G(), True)):
            assert relative(from_ross_lateral(theirs, gyroscopic=gyro).ravel()[np.abs(ours.ravel()) > 0],
                            ours.ravel()[np.abs(ours.ravel()) > 0]) < 1e-12
            assert np.abs(from_ross_lateral(theirs, gyroscopic=gyro) - ours).max() <= 1e-12 * np.abs(ours).max()
        # axial and torsional entries: ROSS's own element of the same geometry
        own = ross.ShaftElement(L=element.L, idl=element.idl, odl=element.odl, idr=element.idr,
                                odr=element.odr, material=element.material)
        rest = np.ones((12, 12), dtype=bool)
        rest[np.ix_(LATERAL, LATERAL)] = False
        assert np.array_equal(element.M()[rest], own.M()[rest])
        assert np.array_equal(element.K()[rest], own.K()[rest])
        assert np.all(element.G()[rest] == 0)
        assert element.conegen_kappa == pytest.approx(own.kappa, rel=1e-14)


def test_assembled_ross_matrices_equal_conegen(tapered):
    rotor, rotor_ross = tapered
    system = assemble(rotor)
    Kb, Cb = system.bearing_matrices(0.0)
    index = np.array([6 * node + k for node in range(rotor.n_nodes) for k in (0, 1, 3, 4)])
    pairs = (("M", rotor_ross.M(0), system.M), ("K", rotor_ross.K(0), system.KE + system.KA + Kb),
             ("C", rotor_ross.C(0), Cb), ("G", -rotor_ross.G(), system.G))
    for name, theirs, ours in pairs:
        ours = ours.toarray()
        assert np.abs(theirs[np.ix_(index, index)] - ours).max() <= 1e-12 * np.abs(ours).max(), name


def test_element_api_segment_copy_and_errors(monkeypatch):
    segment = Segment(0.6, (0.1, 0.06), (0.03, 0.0), STEEL, 3)
    elements = shaft_elements(segment, first_node=5)
    assert [e.n for e in elements] == [5, 6, 7]
    assert elements[0].material == ross_material(STEEL)
    # copy with a changed geometry (ross.Rotor.add_nodes splits elements this way) stays conegen's
    half = elements[0].copy(L=elements[0].L / 2, idr=0.028, odr=0.095)
    assert isinstance(half, ConegenShaftElement)
    from conegen.element import Cone, Material
    ref = element_matrices(Cone(0.015, 0.05, 0.014, 0.0475, elements[0].L / 2),
                           Material(STEEL.E, STEEL.G, STEEL.rho, half.conegen_kappa), condense_shear=True)
    assert np.abs(from_ross_lateral(half.K()) - (ref["KB"] + ref["KS"])[0]).max() < 1e-12 * np.abs(half.K()).max()
    assert elements[1].copy() == elements[1]
    # internal damping has no ROSS form
    damped = Segment(0.6, 0.1, 0.0, ShaftMaterial("d", 2e11, 8e10, 7800, eta_v=1e-4), 2)
    with pytest.raises(ValueError, match="internal damping"):
        shaft_elements(damped)
    # ROSS missing: a clear message
    import conegen.ross as interop
    monkeypatch.setitem(__import__("sys").modules, "ross", None)
    with pytest.raises(ImportError, match="install ross-rotordynamics"):
        interop._ross()


def test_to_ross_rotor_supports_tables_and_point_masses():
    from conegen.rotor.model import Support
    table = Bearing(0, [[[1e7, 0], [0, 2e7]], [[2e7, 1e6], [-1e6, 3e7]]], [[1e3, 0], [0, 1e3]],
                    speeds=[0.0, 1000.0])
    rotor = Rotor((Segment(0.8, 0.06, 0.0, STEEL, 4),), bearings=(table,),
                  supports=(Support(4, ("v", "w")),), point_masses=(PointMass(2, 2.5),), shear="condensed")
    rotor_ross = to_ross_rotor(rotor)
    tabulated, support = rotor_ross.bearing_elements
    assert np.array_equal(tabulated.frequency, [0.0, 1000.0])
    assert tabulated.K(0.0)[0, 0] == pytest.approx(1e7) and tabulated.K(1000.0)[1, 0] == pytest.approx(-1e6)
    assert support.n == 4 and support.K(0)[0, 0] == support.K(0)[1, 1] > 1e6 * assemble(rotor).KE.diagonal().max() / 2
    point = next(d for d in rotor_ross.disk_elements if d.n == 2)
    assert point.m == 2.5 and point.Ip == 0 and point.Id == 0
    clamped = Rotor((Segment(0.8, 0.06, 0.0, STEEL, 2),), supports=(Support(0, ("v", "w", "B", "Gamma")),))
    with pytest.raises(ValueError, match="translations only"):
        to_ross_rotor(clamped)
