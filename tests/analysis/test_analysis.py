"""Rotordynamic analyses (conegen.analysis) against closed forms and invariants.

BLAS is held to one thread for this module when threadpoolctl is present: the
dense eigenproblems are small, and OpenBLAS threads on a shared two-core machine
make them 10-40x slower.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import replace

import numpy as np
import pytest
import scipy.linalg
import scipy.optimize
import scipy.sparse as sps
import scipy.sparse.linalg
from reference.timoshenko_pinned import (
    euler_bernoulli,
    timoshenko_static,
    whirl_frequency,
)

from conegen import analysis as an
from conegen.analysis import roots, shapes
from conegen.analysis.tolerances import STABILITY_TOL
from conegen.analysis import sweep as sweep_module
from conegen.rotor import pencil as pencil_module
from conegen.rotor.model import (
    Bearing,
    Disk,
    DistributedUnbalance,
    Rotor,
    Segment,
    ShaftMaterial,
    Support,
    Unbalance,
)
from conegen.rotor.system import assemble

try:
    from threadpoolctl import threadpool_limits
except ImportError:  # pragma: no cover
    threadpool_limits = None


@pytest.fixture(autouse=True, scope="module")
def _one_blas_thread():
    if threadpool_limits is None:
        yield
    else:
        with threadpool_limits(limits=1):
            yield


E, NU, RHO, L, D = 2.11e11, 0.3, 7810.0, 1.0, 0.05
G_MOD = E / (2 * (1 + NU))
K_SHEAR = 6 * (1 + NU) / (7 + 6 * NU)
STEEL = ShaftMaterial.from_nu("steel", E, NU, RHO)
RPM = math.pi / 30
A_SEC, I_SEC = math.pi * D**2 / 4, math.pi * D**4 / 64
SHAFT = {"L": L, "d": D, "E": E, "G": G_MOD, "rho": RHO, "k": K_SHEAR}


def pinned_shaft(elements: int, shear: str = "nodal", material: ShaftMaterial = STEEL, **extra) -> Rotor:
    return Rotor((Segment(L, D, 0.0, material, elements),),
                 supports=(Support(0, ("v", "w")), Support(elements, ("v", "w"))), shear=shear, **extra)


def disk_rotor(elements: int = 12, material: ShaftMaterial = STEEL, **extra) -> Rotor:
    """Pinned shaft (1.2 m) with a heavy disk at a quarter span: strong gyroscopic split."""
    return Rotor((Segment(1.2, D, 0.0, material, elements),), disks=(Disk(elements // 4, 15.0, 0.4, 0.2),),
                 supports=(Support(0, ("v", "w")), Support(elements, ("v", "w"))), **extra)


# --------------------------------------------------------------------------- 1. pinned Timoshenko shaft

def test_reference_limits():
    """The spinning closed form at Omega = 0 equals the non-rotating Timoshenko quadratic (1e-12),
    and tends to Euler-Bernoulli for a slender, shear-rigid shaft (Rayleigh term ~ (n pi r_g/L)^2/2
    = 1.5e-7 for L = 100 m: tolerance 1e-6)."""
    for n in (1, 2, 3):
        assert whirl_frequency(n, 0.0, **SHAFT) == pytest.approx(timoshenko_static(n, **SHAFT), rel=1e-12)
        slender = dict(SHAFT, L=100.0, G=1e3 * E)
        assert whirl_frequency(n, 0.0, **slender) == pytest.approx(
            euler_bernoulli(n, L=100.0, d=D, E=E, rho=RHO), rel=1e-6)
        # the gyroscopic moment stiffens the forward whirl and softens the backward one
        assert (whirl_frequency(n, 3000.0, **SHAFT, direction="forward") > timoshenko_static(n, **SHAFT)
                > whirl_frequency(n, 3000.0, **SHAFT, direction="backward"))


MESHES = (5, 10, 20, 40)
SPEEDS_RPM = (0.0, 10000.0, 30000.0)


def _errors(shear: str) -> np.ndarray:
    """Relative errors (meshes, speeds, modes 1-3, backward/forward) against the closed form;
    conegen's modes are matched to the reference by their whirl labels."""
    errors = np.empty((len(MESHES), len(SPEEDS_RPM), 3, 2))
    for a, n_el in enumerate(MESHES):
        system = assemble(pinned_shaft(n_el, shear))
        for b, rpm in enumerate(SPEEDS_RPM):
            speed = rpm * RPM
            result = an.modes(system, speed, k=6, solver="dense")
            assert len(result.modes) == 6
            for n in (1, 2, 3):
                pair = result.modes[2 * n - 2: 2 * n]
                for c, direction in enumerate(("backward", "forward")):
                    reference = whirl_frequency(n, speed, **SHAFT, direction=direction) / (2 * math.pi)
                    if speed == 0:
                        found = pair[c].frequency_hz
                    else:
                        labelled = [m for m in pair if m.whirl == direction]
                        assert len(labelled) == 1, [m.whirl for m in pair]
                        found = labelled[0].frequency_hz
                    errors[a, b, n - 1, c] = abs(found - reference) / reference
    return errors


def test_pinned_shaft_nodal_shear():
    """Nodal shear coordinates (12-DOF GBN element). Relative errors of modes 1-3 (worst over
    0/10000/30000 rpm and forward/backward), and the observed order log2(e_h / e_h/2):

        elements   mode 1    mode 2    mode 3
        5          1.08e-4   1.68e-3   8.41e-3
        10         6.80e-6   1.08e-4   5.43e-4
        20         4.26e-7   6.80e-6   3.43e-5
        40         2.66e-8   4.26e-7   2.15e-6
        order      3.95-4.00 (5->10: 3.95, 10->20: 3.98, 20->40: 4.00)

    Fourth order, as a cubic element's frequencies. Tolerances: 3e-8 / 5e-7 / 2.5e-6 at 40 elements
    (observed + ~15%), order 3.9 <= p <= 4.1 on the last two halvings. Forward/backward labels match
    the closed form's branches at 10000 and 30000 rpm."""
    errors = _errors("nodal")
    worst = errors.max(axis=(1, 3))  # (meshes, modes)
    assert np.all(worst[-1] < [3e-8, 5e-7, 2.5e-6]), worst[-1]
    order = np.log2(errors[:-1] / errors[1:])
    assert np.all((order[1:] > 3.9) & (order[1:] < 4.1)), order
    assert np.all(order[0] > 3.8)


def test_pinned_shaft_condensed_shear():
    """Condensed shear (Nelson's 8 DOF). Relative errors (worst over speeds, whirl):

        elements   mode 1    mode 2    mode 3
        5          1.80e-4   2.74e-3   1.28e-2
        10         2.57e-5   3.96e-4   1.91e-3
        20         5.26e-6   8.03e-5   3.90e-4
        40         1.25e-6   1.89e-5   9.20e-5
        order      2.8 (5->10), 2.3 (10->20), 2.07-2.09 (20->40)

    Second order asymptotically -- a property of Nelson's (1980) element itself, not of the
    condensation: the closed-form Nelson element (tests/reference/nelson1980.py), assembled
    independently, has the same errors at rest (1.7957e-4 ... 1.1806e-6; the errors agree to
    1e-4 relative, i.e. the frequencies to ~1e-11). The static condensation keeps the shear
    strain constant per element and drops the inertia of the shear coordinates, so the condensed
    form is less accurate than the nodal one at every mesh (by 1.7x at 5 elements, 47x at 40 for mode 1). Tolerances: 1.5e-6 / 2.2e-5 /
    1.1e-4 at 40 elements, 1.9 <= p <= 2.4 on the last halving."""
    errors = _errors("condensed")
    worst = errors.max(axis=(1, 3))
    assert np.all(worst[-1] < [1.5e-6, 2.2e-5, 1.1e-4]), worst[-1]
    order = np.log2(errors[:-1] / errors[1:])
    assert np.all((order[-1] > 1.9) & (order[-1] < 2.4)), order
    from reference.nelson1980 import nelson1980_element

    exact_rad = whirl_frequency(1, 0.0, **SHAFT)
    for a, n_el in enumerate(MESHES):
        element = nelson1980_element(0.0, D / 2, L / n_el, E, G_MOD, RHO, K_SHEAR)
        size = 4 * (n_el + 1)
        M, K = np.zeros((size, size)), np.zeros((size, size))
        for e in range(n_el):
            block = np.ix_(range(4 * e, 4 * e + 8), range(4 * e, 4 * e + 8))
            M[block] += element["MT"] + element["MR"]
            K[block] += element["K"]
        free = [i for i in range(size) if i not in (0, 1, 4 * n_el, 4 * n_el + 1)]
        lowest = math.sqrt(scipy.linalg.eigh(K[np.ix_(free, free)], M[np.ix_(free, free)], eigvals_only=True)[0])
        assert errors[a, 0, 0, 0] == pytest.approx(abs(lowest - exact_rad) / exact_rad, rel=1e-4)
    nodal_40 = assemble(pinned_shaft(40, "nodal"))
    condensed_40 = assemble(pinned_shaft(40, "condensed"))
    exact = whirl_frequency(1, 0.0, **SHAFT) / (2 * math.pi)
    assert (abs(an.modes(nodal_40, 0.0, k=2).modes[0].frequency_hz - exact)
            < abs(an.modes(condensed_40, 0.0, k=2).modes[0].frequency_hz - exact) / 10)


# --------------------------------------------------------------------------- 2. internal damping

def _first_forward_critical(system) -> float:
    """Omega where the first forward whirl frequency of the (undamped) system equals Omega."""
    from scipy.optimize import brentq

    def gap(speed):
        forward = [m for m in an.modes(system, speed, k=4).modes if m.whirl == "forward"]
        return 2 * math.pi * forward[0].frequency_hz - speed
    return brentq(gap, 100.0, 2000.0, xtol=1e-10)


def _onset_is_forward_critical(system, critical: float) -> bool:
    result = an.stability(system, np.linspace(0.45 * critical, 1.55 * critical, 12), k=6)
    return (result.onset_speed is not None and abs(result.onset_speed / critical - 1) < 1e-3
            and result.mode.whirl == "forward")


def test_viscous_internal_damping_onset_is_first_forward_critical():
    """Viscous internal damping eta_v on an isotropic, externally undamped rotor (disk rotor on
    rigid pinned supports). On a forward circular mode (N x = i x), eta_v KE (lambda - i Omega) x:
    at lambda = i omega the internal damping is eta_v (omega - Omega) KE, negative above the
    forward critical speed omega = Omega -- the classical onset (Kimball, Newkirk; Zorzi & Nelson
    1977), exactly the undamped system's first forward critical speed. Tolerance 1e-3 (stability
    refines to 1e-6). With the sign of KCv flipped, the same assertion fails."""
    damped = assemble(disk_rotor(material=replace(STEEL, eta_v=2e-4)))
    critical = _first_forward_critical(assemble(disk_rotor()))
    assert _onset_is_forward_critical(damped, critical)
    calls = []
    result = an.stability(damped, np.linspace(0.45 * critical, 1.55 * critical, 12), k=6,
                          progress=lambda i, n: calls.append((i, n)))
    assert calls == [(i, 12) for i in range(1, 13)]
    assert result.log_dec[0] > 0 and result.log_dec[-1] < 0
    flipped = replace(damped, KCv=-damped.KCv)
    assert not _onset_is_forward_critical(flipped, critical)


def test_stability_sweep_equals_full_solves_at_every_speed():
    """``stability`` takes its modes from one continuation sweep: at every sample its lowest log
    decrement is that of ``modes`` (full solves) to 1e-9 (both refined to the pencil's backward
    error, ~1e-12), on a rotor that turns unstable (viscous internal damping) with anisotropic
    damped bearings; the onset equals a root search on full solves to 1e-6 relative."""
    from scipy.optimize import brentq

    system = assemble(replace(_tapered_bearing_rotor(), segments=tuple(
        replace(s, material=replace(STEEL, eta_v=5e-4)) for s in _tapered_bearing_rotor().segments)))
    speeds = np.linspace(0.0, 3000.0, 16)
    result = an.stability(system, speeds, k=6)

    def lowest(speed: float) -> float:
        return min(m.log_dec for m in an.modes(system, speed, 6).modes)

    np.testing.assert_allclose(result.log_dec, [lowest(s) for s in speeds], rtol=0, atol=1e-9)
    assert result.onset_speed is not None
    i = int(np.searchsorted(speeds, result.onset_speed))
    exact = brentq(lambda s: lowest(s) + STABILITY_TOL, speeds[i - 1], speeds[i],
                   xtol=1e-9 * speeds[i])
    assert result.onset_speed == pytest.approx(exact, rel=1e-6)


def test_hysteretic_damping_whirl_iteration():
    """Hysteretic damping: the returned modes are roots of the equations evaluated at their own
    signed whirl speed (fixed point, residual < 1e-9), the forward whirl is damped below the
    forward critical speed and destabilised above it (relative whirl omega - Omega changes sign),
    and the dense and sparse iterations agree (1e-9)."""
    system = assemble(disk_rotor(material=replace(STEEL, eta_h=2e-3)))
    critical = _first_forward_critical(assemble(disk_rotor()))
    for speed, sign in ((0.5 * critical, 1.0), (1.5 * critical, -1.0)):
        result = an.modes(system, speed, k=4)
        for mode in result.modes:
            omega = (1 if mode.whirl == "forward" else -1) * abs(mode.eigenvalue.imag)
            M, C, K = system.fixed_frame(speed, whirl=omega)
            x = mode.shape[system.free]
            lam = mode.eigenvalue
            assert shapes.residual(M, C, K, lam, x) < 1e-9
        first_forward = next(m for m in result.modes if m.whirl == "forward")
        assert np.sign(first_forward.log_dec) == sign
        sparse = an.modes(system, speed, k=4, solver="sparse")
        for a, b in zip(result.modes, sparse.modes):
            assert abs(a.eigenvalue - b.eigenvalue) < 1e-9 * abs(a.eigenvalue)


# --------------------------------------------------------------------------- 3. distributed unbalance

def test_distributed_unbalance_equals_many_nodal_unbalances():
    """A constant mass-centre eccentricity e along the shaft (the element's consistent Qc, Qs)
    against nodal unbalances m e = rho A dl e (dl = L/n, half at the end nodes) on refined meshes:
    the lumped load converges to the distributed one at second order (the midspan difference
    falls 4.0x per halving: 8.1e-3, 2.0e-3, 5.0e-4, 1.26e-4 at 10/20/40/80 elements, tolerance 1.5e-4
    at 80),
    while the distributed response differs by 7.6e-6 between 10 and 80 elements (tolerance 2e-5)."""
    e, phase, speed = 1e-5, 0.3, 0.6 * 2 * math.pi * 101.75

    def midspan(n, kind):
        if kind == "distributed":
            extra = {"distributed_unbalances": (DistributedUnbalance(0, e, phase),)}
        else:
            dl = L / n
            extra = {"unbalances": tuple(Unbalance(i, RHO * A_SEC * dl * e * (0.5 if i in (0, n) else 1.0),
                                                    phase) for i in range(n + 1))}
        system = assemble(pinned_shaft(n, **extra))
        calls = []
        response = an.unbalance_response(system, [speed], [n // 2], progress=lambda i, n: calls.append(i))
        assert calls == [1]
        return np.array([response.v[0, 0], response.w[0, 0]])

    fine = midspan(80, "distributed")
    assert np.linalg.norm(midspan(10, "distributed") - fine) < 2e-5 * np.linalg.norm(fine)
    gaps = [np.linalg.norm(midspan(n, "nodal") - midspan(n, "distributed")) / np.linalg.norm(fine)
            for n in (10, 20, 40, 80)]
    assert gaps[-1] < 1.5e-4 and all(3.9 < a / b < 4.1 for a, b in itertools.pairwise(gaps)), gaps
    # a forward circular orbit in phase with the unbalance below the critical speed
    assert np.angle(fine[0]) == pytest.approx(phase, abs=1e-9)
    assert fine[1] == pytest.approx(-1j * fine[0], rel=1e-9)


def test_internal_damping_in_the_unbalance_response():
    """Nodal unbalance (phase 0): F = Omega^2 (Qc - i Qs) is a forward circle (F_w = -i F_v), and
    on an isotropic rotor the synchronous forward response sees no internal damping: with
    viscous or hysteretic eta the response equals the undamped one (1e-10). On anisotropic
    bearings the backward part P- X is excited, and the response solves the fixed-frame
    equations with the forward part at whirl +Omega (no hysteretic term) and the backward part at
    whirl -Omega (``system.fixed_frame(Omega, whirl=-Omega)``), residual 1e-10 of |F|."""
    unbalance = (Unbalance(4, 1e-4),)
    speeds = [200.0, 450.0, 900.0]
    plain = an.unbalance_response(assemble(disk_rotor(unbalances=unbalance)), speeds, [3, 6])
    for eta in ({"eta_v": 1e-4}, {"eta_h": 1e-2}):
        damped = assemble(disk_rotor(material=replace(STEEL, **eta), unbalances=unbalance))
        response = an.unbalance_response(damped, speeds, [3, 6])
        assert np.allclose(response.v, plain.v, rtol=1e-10, atol=0)
        assert np.allclose(response.w, plain.w, rtol=1e-10, atol=0)
        assert np.allclose(response.w, -1j * response.v, rtol=1e-10, atol=0)
        assert np.allclose(response.major_axis, response.v_amplitude, rtol=1e-10)
    bearings = (Bearing(0, [[3e7, 0], [0, 8e7]], np.eye(2) * 1e3), Bearing(12, [[3e7, 0], [0, 8e7]], np.eye(2) * 1e3))
    rotor = Rotor((Segment(1.2, D, 0.0, replace(STEEL, eta_h=1e-2), 12),), disks=(Disk(3, 15.0, 0.4, 0.2),),
                  bearings=bearings, unbalances=unbalance)
    system = assemble(rotor)
    N = system.quarter_turn[system.free][:, system.free]
    hysteresis_free = replace(system, Dh=0 * system.Dh, KCh=0 * system.KCh)
    for speed in speeds:
        X = an.unbalance_response(system, [speed], range(13))
        x = np.zeros(system.n_dofs, dtype=complex)
        x[system.dofs.lateral("v")], x[system.dofs.lateral("w")] = X.v[0], X.w[0]
        # rotations/shear are not in Response: solve again for the full vector
        M0, C0, K0 = hysteresis_free.fixed_frame(speed)
        backward = (sps.identity(system.free.size) + 1j * N) / 2   # P-
        Z = K0 + 1j * speed * C0 - speed**2 * M0 + 1j * (system.reduce(system.Dh) @ backward)
        full = sps.linalg.spsolve(Z.tocsc(), system.unbalance_force(speed))
        assert np.allclose(system.expand(full)[system.dofs.lateral("v")], X.v[0], rtol=1e-12, atol=0)
        plus, minus = (full - 1j * (N @ full)) / 2, (full + 1j * (N @ full)) / 2
        assert np.linalg.norm(minus) > 1e-3 * np.linalg.norm(full)   # the backward part is there
        Mb, Cb, Kb = system.fixed_frame(speed, whirl=-speed)
        residual = ((K0 + 1j * speed * C0 - speed**2 * M0) @ plus + (Kb + 1j * speed * Cb - speed**2 * Mb) @ minus
                    - system.unbalance_force(speed))
        assert np.linalg.norm(residual) < 1e-10 * np.linalg.norm(system.unbalance_force(speed))


# --------------------------------------------------------------------------- 4. fixed vs rotating frame

def test_fixed_and_rotating_frames_agree():
    """Isotropic rotor (disk, isotropic damped bearings, viscous internal damping): q = R(Omega t) p
    maps a forward root lambda to lambda - i Omega and a backward one to lambda + i Omega (the
    rotating frame reports the root with Im > 0, the conjugate when Im < 0). Complex eigenvalues
    agree to 1e-8 relative; a plain undamped rotor gives |f_forward - Omega/2pi| and
    f_backward + Omega/2pi."""
    bearing = {"stiffness": np.eye(2) * 5e7, "damping": np.eye(2) * 2e3}
    rotor = Rotor((Segment(1.2, D, 0.0, replace(STEEL, eta_v=1e-5), 12),), disks=(Disk(3, 15.0, 0.4, 0.2),),
                  bearings=(Bearing(0, **bearing), Bearing(12, **bearing)))
    system = assemble(rotor)
    speed = 700.0
    fixed = an.modes(system, speed, k=12).modes
    mapped = []
    for m in fixed:
        assert m.whirl in ("forward", "backward")
        lam = m.eigenvalue - 1j * speed if m.whirl == "forward" else m.eigenvalue + 1j * speed
        mapped.append(lam if lam.imag > 0 else lam.conjugate())
    rotating = an.modes(system, speed, k=8, frame="rotating")
    assert rotating.frame == "rotating"
    for m in rotating.modes:
        nearest = min(mapped, key=lambda z: abs(z - m.eigenvalue))
        assert abs(nearest - m.eigenvalue) < 1e-8 * abs(m.eigenvalue)
    undamped = assemble(disk_rotor())
    freqs = [abs(m.frequency_hz - speed / (2 * math.pi)) if m.whirl == "forward" else
             m.frequency_hz + speed / (2 * math.pi) for m in an.modes(undamped, speed, k=12).modes]
    for m in an.modes(undamped, speed, k=6, frame="rotating").modes:
        assert min(abs(f - m.frequency_hz) for f in freqs) < 1e-8 * m.frequency_hz


def test_fixed_and_rotating_frames_agree_with_hysteretic_damping():
    """Hysteretic damping eta_h on an isotropic rotor: in the rotating frame it is plain damping
    eta_h KE / |omega_r| at the rotating-frame frequency, in the fixed frame the circulatory form at
    |omega - Omega|; both whirl iterations converge to roots that map by -/+ i Omega (1e-8)."""
    system = assemble(disk_rotor(material=replace(STEEL, eta_h=2e-3)))
    speed = 450.0
    mapped = []
    for m in an.modes(system, speed, k=8).modes:
        lam = m.eigenvalue - 1j * speed if m.whirl == "forward" else m.eigenvalue + 1j * speed
        mapped.append(lam if lam.imag > 0 else lam.conjugate())
    for m in an.modes(system, speed, k=4, frame="rotating").modes:
        nearest = min(mapped, key=lambda z: abs(z - m.eigenvalue))
        assert abs(nearest - m.eigenvalue) < 1e-8 * abs(m.eigenvalue), (nearest, m.eigenvalue)


# --------------------------------------------------------------------------- 5. disk rotor, Campbell

def test_disk_rotor_campbell_tracking_and_critical_speeds():
    """Heavy disk at a quarter span, 0-3000 rad/s (31 samples). Whirl: every forward track rises
    with speed and every backward one falls (gyroscopic stiffening: verifies the sign convention
    of Im(V conj W)); labels stay constant along each track; the MAC between neighbouring speeds
    stays > 0.99 on every track. Progress: each speed, then each interval of the critical-speed
    search. Critical speeds of order 1: 2 pi f = Omega at the refined speed to
    1e-6 (observed ~1e-12), bracketed by the sampled curves; the first forward one equals an
    independent brentq on the first forward frequency (1e-9)."""
    system = assemble(disk_rotor())
    speeds = np.linspace(0.0, 3000.0, 31)
    calls = []
    result = an.campbell(system, speeds, k=6, progress=lambda i, n: calls.append((i, n)))
    assert calls[-1] == (61, 61) and len(calls) == 61  # 31 speeds, then 30 intervals of the search
    f = result.frequency_hz
    assert np.all(result.mac > 0.99), result.mac.min(axis=0)
    for j in range(f.shape[1]):
        labels = set(result.whirl[:, j])
        assert len(labels) == 1, labels
        label = labels.pop()
        steps = np.diff(f[:, j])
        assert np.all(steps > 0) if label == "forward" else np.all(steps < 0), (j, label)
    criticals = [c for c in result.critical_speeds if c.order == 1.0]
    assert len(criticals) >= 4
    for c in criticals:
        assert abs(2 * math.pi * c.frequency_hz / c.speed - 1) < 1e-6
        assert c.whirl == result.whirl[-1, c.track]
        i = np.searchsorted(speeds, c.speed)
        gap = 2 * math.pi * f[[i - 1, i], c.track] - speeds[[i - 1, i]]
        assert gap[0] * gap[1] <= 0
    forward = [c for c in criticals if c.whirl == "forward"]
    assert forward and forward[0].speed == pytest.approx(_first_forward_critical(system), rel=1e-9)


def test_campbell_tracks_crossing_modes():
    """Heavy disk at mid-span, 0-4000 rad/s: the second backward whirl (172.8 Hz at rest; the disk
    tilts) falls to ~31 Hz and crosses the first forward and backward whirls (43.5 Hz; no disk
    tilt, so nearly speed independent): a true crossing (symmetric vs antisymmetric shapes). Tracked
    by MAC, each curve keeps its identity: the falling track starts above and ends below the other
    two by > 10%, its whirl stays "backward", and the neighbour MAC stays > 0.99 on every track
    where it is present on both sides (sorting by frequency would swap the shapes: MAC ~ 0 at the
    crossing). The forward whirl at 485.9 Hz rises out of the lowest 6 at once and its track ends
    there; a backward one enters and starts a track: 6 tracks present at every speed."""
    rotor = Rotor((Segment(1.2, D, 0.0, STEEL, 12),), disks=(Disk(6, 15.0, 0.8, 0.4),),
                  supports=(Support(0, ("v", "w")), Support(12, ("v", "w"))))
    speeds = np.linspace(0.0, 4000.0, 41)
    result = an.campbell(assemble(rotor), speeds, k=6, orders=())
    f = result.frequency_hz
    assert result.critical_speeds == () and result.orders == ()
    assert np.all(np.isfinite(f).sum(axis=1) == 6) and f.shape[1] == 7
    assert np.nanmin(result.mac) > 0.99, np.nanmin(result.mac, axis=0)
    falling = int(np.nanargmin(f[-1]))
    assert f[0, falling] == pytest.approx(172.8, rel=1e-3) and set(result.whirl[:, falling]) == {"backward"}
    crossed = [j for j in range(f.shape[1]) if f[0, j] < 0.9 * f[0, falling] and f[-1, j] > 1.1 * f[-1, falling]]
    assert len(crossed) == 2, f[[0, -1]]
    assert {result.whirl[-1, j] for j in crossed} == {"forward", "backward"}
    # sorting each speed by frequency would not be continuous: the sorted lowest curve jumps shape
    sorted_lowest = np.sort(f, axis=1)[:, 0]
    assert np.nanargmin(f[0]) != np.nanargmin(f[-1]) and sorted_lowest[-1] == f[-1, falling]


# --------------------------------------------------------------------------- 6. static deflection

@pytest.mark.parametrize("shear", ["nodal", "condensed"])
def test_static_deflection_pinned_beam(shear):
    """Midspan deflection of a pinned uniform beam under its weight w = rho A g:
    5 w L^4 / (384 E I) + w L^2 / (8 k G A) (bending + shear). The element is exact in statics for
    the consistent load (observed 8e-14 at 10 elements, tolerance 1e-9); the reactions balance the
    weight (1e-10), half at each end."""
    n = 10
    system = assemble(pinned_shaft(n, shear))
    g = 9.80665
    static = an.static_deflection(system, gravity=(-g, 0.0))
    w = RHO * A_SEC * g
    exact = 5 * w * L**4 / (384 * E * I_SEC) + w * L**2 / (8 * K_SHEAR * G_MOD * A_SEC)
    mid = static.displacement[system.dofs.index(n // 2, "v")]
    assert -mid == pytest.approx(exact, rel=1e-9)
    assert np.all(static.displacement[system.dofs.lateral("w")] == 0)
    weight = RHO * A_SEC * L * g
    assert sum(r[2] for r in static.reactions) == pytest.approx(weight, rel=1e-10)
    assert [r[2] for r in static.reactions] == pytest.approx([weight / 2] * 2, rel=1e-10)


def test_static_reactions_with_bearings_and_disk():
    """Rotor on two anisotropic bearings (with cross-coupling) and a disk, gravity along v and w:
    the bearing reactions (-Kb q) and the weight sum to zero in both directions (1e-9)."""
    bearing = {"stiffness": [[4e7, 1e6], [-2e6, 6e7]], "damping": np.zeros((2, 2))}
    rotor = Rotor((Segment(1.2, D, 0.0, STEEL, 12),), disks=(Disk(4, 15.0, 0.4, 0.2),),
                  bearings=(Bearing(1, **bearing, label="left"), Bearing(11, **bearing, label="right")))
    system = assemble(rotor)
    gravity = (-9.80665, 2.0)
    static = an.static_deflection(system, gravity=gravity)
    mass = RHO * A_SEC * 1.2 + 15.0
    assert [r[0] for r in static.reactions] == ["left", "right"]
    assert sum(r[2] for r in static.reactions) == pytest.approx(-mass * gravity[0], rel=1e-9)
    assert sum(r[3] for r in static.reactions) == pytest.approx(-mass * gravity[1], rel=1e-9)


# --------------------------------------------------------------------------- 7. dense vs sparse

def test_dense_and_sparse_solvers_agree():
    """200 elements (condensed shear, 800 free DOFs) on anisotropic damped bearings with a disk at
    1000 rad/s: the lowest 10 roots of the dense and the sparse shift-invert solvers agree to 1e-8
    relative (observed 1.8e-10: both refined by one shift-invert step), and so do their shapes
    (MAC > 1 - 1e-8, observed 1 - 2e-16); "auto" takes the sparse one."""
    K0, C0 = np.array([[2e7, 0], [0, 3e7]]), np.array([[2e3, 0], [0, 3e3]])
    rotor = Rotor((Segment(1.5, D, 0.0, STEEL, 200),), disks=(Disk(60, 20.0, 0.2, 0.1),),
                  bearings=(Bearing(10, K0, C0), Bearing(190, K0, C0)), shear="condensed")
    system = assemble(rotor)
    dense = an.modes(system, 1000.0, k=10, solver="dense")
    sparse = an.modes(system, 1000.0, k=10)
    assert dense.solver == "dense" and sparse.solver == "sparse"
    assert len(dense.modes) == len(sparse.modes) == 10
    for a, b in zip(dense.modes, sparse.modes):
        assert abs(a.eigenvalue - b.eigenvalue) < 1e-8 * abs(a.eigenvalue)
        assert an.mac(a.shape, b.shape) > 1 - 1e-8


# --------------------------------------------------------------------------- details

def test_mode_normalisation_and_response_orbit():
    """Shapes: the largest translation is exactly 1; log decrement and damping ratio follow from
    lambda. Response: major axis of a circular orbit equals |V|, of a line |V| (definitions)."""
    system = assemble(disk_rotor())
    mode = an.modes(system, 500.0, k=2).modes[0]
    translations = np.concatenate([system.dofs.lateral("v"), system.dofs.lateral("w")])
    assert np.max(np.abs(mode.shape[translations])) == pytest.approx(1.0, abs=1e-15)
    assert 1.0 + 0j in mode.shape[translations]
    response = an.Response(np.array([1.0]), (0,), np.array([[2.0 + 0j]]), np.array([[-2.0j]]))
    assert response.major_axis[0] == pytest.approx(2.0) and response.minor_axis[0] == pytest.approx(2.0)
    line = an.Response(np.array([1.0]), (0,), np.array([[3.0j]]), np.array([[0j]]))
    assert line.major_axis[0] == pytest.approx(3.0) and line.minor_axis[0] == pytest.approx(0.0)
    assert line.v_phase_deg[0] == pytest.approx(90.0)


# --------------------------------------------------------------------------- 7. sweeps by continuation

def _tapered_bearing_rotor(elements: int = 40, bearings=None) -> Rotor:
    """A tapered hollow shaft with two disks and two anisotropic, cross-coupled damped bearings
    (the benchmark rotor of bench/rotor.py, smaller): condensed shear, 4 x 41 - 0 free DOFs."""
    a, c = round(0.3 * elements), round(0.3 * elements)
    b = elements - a - c
    segments = (Segment(0.45, (0.06, 0.09), (0.02, 0.04), STEEL, a), Segment(0.60, 0.09, 0.04, STEEL, b),
                Segment(0.45, (0.09, 0.05), (0.04, 0.0), STEEL, c))
    if bearings is None:
        bearings = (Bearing(2, [[3.0e7, 2.0e6], [-1.0e6, 5.0e7]], [[4.0e3, 1.0e2], [1.0e2, 6.0e3]]),
                    Bearing(elements - 2, [[1.5e7, 0.0], [0.0, 2.5e7]], [[2.0e3, 0.0], [0.0, 3.0e3]]))
    return Rotor(segments, disks=(Disk(a, 25.0, 0.40, 0.22), Disk(a + b, 15.0, 0.20, 0.11)),
                 bearings=bearings, shear="condensed")


def _counting_sweep(monkeypatch) -> list:
    sweeps = []
    original = sweep_module.Sweep.__init__

    def init(self, *args, **kwargs):
        original(self, *args, **kwargs)
        sweeps.append(self)
    monkeypatch.setattr(sweep_module.Sweep, "__init__", init)
    return sweeps


@pytest.mark.parametrize("shear", ["condensed", "nodal"])
def test_campbell_by_continuation_equals_modes_at_every_speed(monkeypatch, shear):
    """A Campbell sweep computes each speed by continuation (Rayleigh-Ritz on the previous
    speed's modes, then the refinement of ``modes``): at every speed its modes are those of
    ``modes`` at that speed, frequencies to 1e-9 relative and log decrements to 1e-9
    (observed ~1e-11: both are refined to the backward error ~1e-12 of the pencil), and the
    continuation was really used (every speed after the first)."""
    sweeps = _counting_sweep(monkeypatch)
    system = assemble(replace(_tapered_bearing_rotor(), shear=shear))
    speeds = np.linspace(0.0, 1300.0, 14)
    result = an.campbell(system, speeds, k=8, orders=())
    assert sweeps[0].continued == speeds.size - 1 and sweeps[0].solved == 1
    for i, speed in enumerate(speeds):
        reference = an.modes(system, speed, 8)
        order = np.argsort(result.frequency_hz[i])
        np.testing.assert_allclose(result.frequency_hz[i][order], reference.frequency_hz, rtol=1e-9)
        np.testing.assert_allclose(result.log_dec[i][order], [m.log_dec for m in reference.modes], atol=1e-9)
        assert list(result.whirl[i][order]) == [m.whirl for m in reference.modes]


def test_campbell_continuation_falls_back_where_the_modes_jump(monkeypatch):
    """Bearings whose stiffness jumps 1e5 -> 1e9 N/m between two samples (a speed table): the
    modes change beyond what continuation accepts, the sweep solves that speed in full (one more
    full solve), and every speed has the 10 modes of ``modes``. With the checks disabled
    (CONTINUATION_STEP, CONTINUATION_TOL, and no margin), the continued sweep gives other
    frequencies there: the checks are what keeps the sweep right. (The Campbell tracks of such a
    jump follow shapes, not the lowest modes: the sweep's candidates are compared.)"""
    table = [0.0, 500.0, 510.0, 2000.0]
    soft, stiff = np.diag([1e5, 1e5]), np.diag([1e9, 1e9])
    stiffness = [soft, soft, stiff, stiff]
    damping = [np.diag([1e2, 1e2])] * 4
    bearings = (Bearing(2, stiffness, damping, speeds=table), Bearing(38, stiffness, damping, speeds=table))
    system = assemble(_tapered_bearing_rotor(bearings=bearings))
    speeds = np.array([0.0, 250.0, 500.0, 510.0, 800.0])

    def sweep() -> tuple[sweep_module.Sweep, list[np.ndarray]]:
        state, carried, found = sweep_module.Sweep(system, 10), None, []
        for speed in speeds:
            result, carried = state.modes(speed, carried)
            found.append(np.sort([m.frequency_hz for m in result]))
        return state, found

    state, found = sweep()
    assert state.solved == 2 and state.continued == 3
    for speed, frequencies in zip(speeds, found):
        np.testing.assert_allclose(frequencies, an.modes(system, speed, 10).frequency_hz, rtol=1e-9)
    monkeypatch.setattr(sweep_module, "CONTINUATION_STEP", 1e300)
    monkeypatch.setattr(sweep_module, "CONTINUATION_TOL", 1e300)
    monkeypatch.setattr(sweep_module, "CONTINUATION_MARGIN", 0)  # keep = count: no margin test
    state, unchecked = sweep()
    assert state.solved == 1
    assert not np.allclose(unchecked[3], found[3], rtol=1e-6)


def test_campbell_critical_speeds_equal_a_search_on_full_solves():
    """The critical speeds of the sweep (brentq on the tracked mode, continued from the
    bracket's left sample) equal a brentq of 2 pi f - Omega on ``modes`` (full solves, the mode
    chosen by MAC), to 1e-9 relative."""
    system = assemble(_tapered_bearing_rotor())
    speeds = np.linspace(100.0, 1300.0, 13)
    result = an.campbell(system, speeds, k=6)
    assert result.critical_speeds
    for c in result.critical_speeds:
        i = np.searchsorted(speeds, c.speed) - 1
        left = an.modes(system, speeds[i], 10).modes
        shape = min(left, key=lambda m: abs(m.frequency_hz - result.frequency_hz[i, c.track])).shape

        def gap(speed: float) -> float:
            mode = max(an.modes(system, speed, 10).modes, key=lambda m: an.mac(m.shape, shape))
            return abs(mode.eigenvalue.imag) - speed

        exact = scipy.optimize.brentq(gap, speeds[i], speeds[i + 1], xtol=1e-13 * speeds[i + 1], rtol=1e-14)
        assert c.speed == pytest.approx(exact, rel=1e-9)


def _fixed_frame_by_hand(system, speed: float) -> tuple[np.ndarray, ...]:
    """The fixed-frame (M, C, K) on the free DOFs formed densely from the global matrices and each
    bearing's coefficients placed by its node's DOF indices (the equations of ``conegen.rotor.system``),
    without the pencil family, the bearing stamp or ``conegen.element.equations``."""
    n = system.n_dofs
    Kb, Cb = np.zeros((n, n)), np.zeros((n, n))
    for bearing in system.rotor.bearings:
        k, c = bearing.coefficients(speed)
        index = [system.dofs.index(bearing.node, "v"), system.dofs.index(bearing.node, "w")]
        Kb[np.ix_(index, index)] += k
        Cb[np.ix_(index, index)] += c
    dense = {name: getattr(system, name).toarray() for name in ("M", "G", "KE", "KA", "Dv", "KCv")}
    C = Cb + dense["Dv"] - speed * dense["G"]
    K = dense["KE"] + dense["KA"] + Kb - speed * dense["KCv"]
    keep = np.ix_(system.free, system.free)
    return dense["M"][keep], C[keep], K[keep]


@pytest.mark.parametrize("shear", ["condensed", "nodal"])
def test_pencil_family_equals_the_equations_formed_by_hand(shear):
    """What every analysis forms per speed (``system.pencils.at``: data arrays on fixed patterns,
    also behind ``RotorSystem.fixed_frame``) equals the fixed-frame equations formed densely by
    hand (``_fixed_frame_by_hand``): M, C and K to rounding (1e-15 of each matrix's largest entry)
    on a rotor with viscous internal damping, an axial load, a speed-dependent bearing table
    (between, at and beyond its speeds), a constant bearing and a support, and the band storage is
    each matrix's entries (the sum K + s C + s^2 M against the dense sum, at a complex s)."""
    table = [0.0, 400.0, 900.0]
    stiffness = [np.array([[1e7, 2e6], [-1e6, 3e7]]) * f for f in (1.0, 1.5, 3.0)]
    damping = [np.array([[2e3, 1e2], [1e2, 4e3]]) * f for f in (1.0, 0.5, 0.2)]
    segments = (Segment(0.5, (0.05, 0.08), (0.01, 0.02), replace(STEEL, eta_v=2e-5), 6, axial_load=3e4),
                Segment(0.4, 0.08, 0.02, STEEL, 4))
    rotor = Rotor(segments, disks=(Disk(6, 12.0, 0.3, 0.15),),
                  bearings=(Bearing(1, stiffness, damping, speeds=table),
                            Bearing(9, [[2e7, 0.0], [0.0, 2e7]], [[1e3, 0.0], [0.0, 1e3]])),
                  supports=(Support(10, ("v", "w")),), shear=shear)
    system = assemble(rotor)
    for speed in (0.0, 250.0, 400.0, 1200.0):
        pencil = system.pencils.at(speed)
        expected = _fixed_frame_by_hand(system, speed)
        for got, want in zip((pencil.M, pencil.C, pencil.K), expected):
            assert np.abs(got.toarray() - want).max() <= 1e-15 * np.abs(want).max()
        for got, want in zip(system.fixed_frame(speed), expected):
            assert np.abs(got.toarray() - want).max() <= 1e-15 * np.abs(want).max()
        s = -3.0 + 700.0j
        band = pencil.complex_bands[0] * s * s + pencil.complex_bands[2] + s * pencil.complex_bands[1]
        M, C, K = expected
        dense = K + s * C + s * s * M
        lower, upper = pencil.band.lower, pencil.band.upper
        rows, cols = np.nonzero(np.abs(dense) > 0)
        assert np.all(np.abs(rows - cols) <= max(lower, upper))
        np.testing.assert_allclose(band[lower + upper + rows - cols, cols], dense[rows, cols],
                                   rtol=1e-14, atol=1e-15 * np.abs(dense).max())


@pytest.mark.parametrize("fraction", [0.0, 1.0])
def test_pencil_band_and_sparse_factorisations_agree(monkeypatch, fraction):
    """The banded LAPACK factorisation of K + s C + s^2 M (the default: the node order is
    banded) and SuperLU (BAND_FRACTION = 0 forces it) give the modes of the dense solver to
    1e-10 (sparse solver, 400+ free DOFs)."""
    monkeypatch.setattr(pencil_module, "BAND_FRACTION", fraction)
    system = assemble(_tapered_bearing_rotor(elements=101))
    assert pencil_module.Pencil.of(*system.fixed_frame(0.0)).banded == (fraction > 0)
    sparse = an.modes(system, 700.0, 6, solver="sparse")
    dense = an.modes(system, 700.0, 6, solver="dense")
    np.testing.assert_allclose(sparse.frequency_hz, dense.frequency_hz, rtol=1e-10)
    np.testing.assert_allclose([m.log_dec for m in sparse.modes], [m.log_dec for m in dense.modes], atol=1e-9)


@pytest.mark.parametrize("f, low, high", [
    (lambda x: x**3 - 2 * x - 5, 2.0, 3.0), (lambda x: math.cos(x) - x, 0.0, 1.0),
    (lambda x: math.exp(x) - 1e6, 0.0, 20.0), (lambda x: 1e-8 * math.atan(x - 0.3), -5.0, 5.0),
    (lambda x: x - 1e-3, 0.0, 1e4), (lambda x: math.tanh(50 * (x - 0.7)), 0.0, 1.0)])
def test_root_finder_equals_brentq(f, low, high):
    """``analysis.roots.bracketed_root`` (Illinois regula falsi, used instead of scipy.optimize for its import
    cost) finds brentq's root to the tolerance asked (1e-12 of the bracket end)."""
    xtol = 1e-12 * high
    exact = scipy.optimize.brentq(f, low, high, xtol=xtol / 10, rtol=1e-15)
    assert abs(roots.bracketed_root(f, low, high, xtol=xtol, rtol=1e-14) - exact) <= 2 * xtol + 1e-14 * abs(exact)
    with pytest.raises(ValueError, match="does not bracket"):
        roots.bracketed_root(lambda x: x * x + 1, -1.0, 1.0, xtol=1e-9)


def test_assignment_equals_linear_sum_assignment():
    """``analysis.roots.assignment`` (scipy.sparse.csgraph matching on 1 + MAC) reaches the optimum of
    ``scipy.optimize.linear_sum_assignment`` on 300 seeded random MAC-like tables (rows <= columns,
    30 % exact zeros), and assigns distinct columns; both of its paths are taken (each row's
    maximum in a column of its own, and the matching)."""
    rng = np.random.default_rng(20261216)
    paths = set()
    for _ in range(300):
        rows, cols = rng.integers(1, 12), 0
        cols = rows + rng.integers(0, 5)
        table = rng.random((rows, cols))
        table[rng.random((rows, cols)) < 0.3] = 0.0
        assigned = roots.assignment(table)
        r, c = scipy.optimize.linear_sum_assignment(-table)
        assert len(set(assigned)) == rows
        assert table[np.arange(rows), assigned].sum() == pytest.approx(table[r, c].sum(), rel=1e-12, abs=1e-12)
        paths.add(len(set(np.argmax(table, axis=1))) == rows)
    assert paths == {True, False}
