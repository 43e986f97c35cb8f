"""Example 3 (Fig. 8): the 3D elasticity solution of the cantilevered cones (conegen.paper.elasticity).

Coarse meshes keep the file fast (about 30 s): the properties checked (convergence,
agreement with beam theory where it holds, reciprocity, the harmonic cross-check, the
cache) do not need the report's meshes.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from conegen.rotor.model import hollow_circle_shear_factor
from conegen.paper import elasticity as el
from conegen.paper.elasticity import cache as elasticity_cache
from conegen.paper.elasticity import convergence as elasticity_convergence

#: Quarter-model levels (4, 2, 1), (8, 2, 2), (16, 2, 4): about 1 s per cone.
COARSE = el.MeshSpec(axial=4, circumferential=2, radial=1, levels=3)
E, NU = el.E, el.NU
G = E / (2 * (1 + NU))


def tube(length: float):
    """The 0-deg cone: a tube of radii 0.015 / 0.025 m; its A, I and Cowper shear factor."""
    geometry = el.ConeGeometry(0.0, length)
    r, R = (float(v) for v in geometry.radii(0.0))
    area, inertia = math.pi * (R**2 - r**2), math.pi * (R**4 - r**4) / 4
    return geometry, area, inertia, hollow_circle_shear_factor(NU, r / R)


def timoshenko_flexibility(length: float) -> np.ndarray:
    """Cantilever tip flexibility of the (v, Gamma) pair: L^3/3EI + L/kGA, L^2/2EI, L/EI."""
    _, area, inertia, k = tube(length)
    L = length
    return np.array([[L**3 / (3 * E * inertia) + L / (k * G * area), L**2 / (2 * E * inertia)],
                     [L**2 / (2 * E * inertia), L / (E * inertia)]])


def finest(geometry, mesh=COARSE) -> el.LevelResult:
    return el.solid_flexibility(geometry, E, NU, *mesh.level(mesh.levels - 1))


@pytest.fixture(scope="module")
def coarse_study(tmp_path_factory):
    cache = tmp_path_factory.mktemp("elasticity-cache")
    return el.study(0.1, (0.0, 45.0), mesh=COARSE, harmonic=(32, 8), cache=cache), cache


# --------------------------------------------------------------------------- the solution

@pytest.mark.parametrize("index", [0, 1], ids=["0deg", "45deg"])
def test_mesh_convergence(coarse_study, index):
    """Each refinement (axial and radial counts doubled) shrinks the change at least 3-fold,
    the observed order is that of a converging quadratic model (measured 2.1 to 2.9), and the
    Richardson limit lies beyond the finest value on the side the levels approach from."""
    c = coarse_study[0].convergence[index]
    first, second = np.array(c.relative_changes)
    assert np.all(second < first / 3), c.relative_changes
    assert all(1.5 < p < 4.5 for p in c.order), c.order
    K = np.array(c.K)
    assert np.all(np.sign(np.array(c.extrapolated) - K[-1]) == np.sign(K[-1] - K[-2]))


def test_reciprocity(coarse_study):
    """f12 = f21: the loads and the measured displacements are work-conjugate, so
    f = G^T K^-1 G is symmetric up to the direct solver's rounding (measured <= 1e-12)."""
    for c in coarse_study[0].convergence:
        assert max(c.reciprocity) < 1e-10, c.reciprocity


def test_tube_against_timoshenko():
    """The 0-deg cone (a tube, L / D = 2) against the Timoshenko cantilever.

    The flexibility agrees within 1.5 %: the fully fixed face also stops the warping and
    the Poisson contraction of the section, a local stiffening that beam theory lacks
    (here f11 -0.5 %, f12 -1.0 %, f22 -0.9 % on the report's mesh, -0.4/-0.9/-0.8 % on
    this one), and Cowper's k is an approximation of the shear flexibility.
    """
    geometry, *_ = tube(0.1)
    f = np.array(finest(geometry).flexibility)
    deviation = f / timoshenko_flexibility(0.1) - 1
    assert np.all(np.abs(deviation) < 0.015), deviation
    assert np.all(deviation < 0), deviation  # the clamp stiffens


def test_tube_end_effect_cancels_in_length_differences():
    """What beam theory leaves out is an end effect: in the difference of two lengths it
    cancels. Pure bending of a prismatic tube is exact in elasticity (curvature M / EI), so
    f22(0.4) - f22(0.2) = 0.2 / EI within the circumferential discretization error of two
    quadratic elements per quarter (measured 1.0e-3; 6e-5 with four); the deviation of f22 and
    f12 at one length falls as 1 / L (a fixed end compliance), at least 1.6-fold per doubling."""
    deviation, f22 = {}, {}
    for L in (0.2, 0.4):
        f = np.array(finest(tube(L)[0]).flexibility)
        deviation[L] = f / timoshenko_flexibility(L) - 1
        f22[L] = f[1, 1]
    _, _, inertia, _ = tube(0.2)
    assert (f22[0.4] - f22[0.2]) * E * inertia / 0.2 == pytest.approx(1.0, abs=2e-3)
    for i, j in ((0, 1), (1, 1)):
        assert abs(deviation[0.4][i, j]) < abs(deviation[0.2][i, j]) / 1.6, (deviation, i, j)


@pytest.mark.parametrize("angle", [0.0, 60.0])
def test_solid_against_the_harmonic_solution(angle):
    """The quarter-model 3D solution against the n = 1 circumferential harmonic on the same
    meridian mesh (exact in theta; separate code for the strains, loads and symmetry): they
    differ only by the circumferential discretization, below 3e-4 with four quadratic
    elements per quarter (measured <= 1.3e-4), and that difference falls as nth^-4 (at least
    8-fold from two to four elements)."""
    geometry = el.ConeGeometry(angle, 0.1)
    reference = np.array(el.stiffness_terms(el.harmonic_flexibility(geometry, E, NU, 8, 2).stiffness))
    error = {n: np.abs(np.array(el.stiffness_terms(el.solid_flexibility(geometry, E, NU, 8, n, 2).stiffness))
                       / reference - 1) for n in (2, 4)}
    assert np.all(error[4] < 3e-4), error
    assert np.all(error[4] < error[2] / 8), error


def test_harmonic_reference_agrees_with_the_extrapolation(coarse_study):
    """The Richardson limit of the coarse 3D levels and the harmonic reference agree within
    the 3D circumferential error of two elements per quarter plus the estimated error."""
    for c in coarse_study[0].convergence:
        assert all(abs(d) < 3e-3 + e for d, e in zip(c.harmonic_difference, c.estimated_error)), c


# --------------------------------------------------------------------------- the beam element

def test_element_is_timoshenko_for_the_cylinder_and_signs_match():
    """One element on the tube is the exact Timoshenko cantilever (the inverse of its flexibility),
    with K12 < 0 in conegen's (v, Gamma) convention (Gamma = dv/ds): the elasticity K12 is
    negative too, so the ratios compare like signs."""
    geometry, *_ = tube(0.1)
    K = el.element_stiffness(geometry, E, NU)
    np.testing.assert_allclose(K, np.linalg.inv(timoshenko_flexibility(0.1)), rtol=1e-10)
    assert K[0, 1] < 0 and finest(geometry).stiffness[0, 1] < 0


def test_ratios_and_json(coarse_study):
    result = coarse_study[0]
    data = result.to_json()
    assert set(data) >= {"length_m", "E", "nu", "mean_radius_m", "thickness_m", "angles_deg", "K11_ratio",
                         "K12_ratio", "K22_ratio", "K_elasticity", "K_element", "convergence"}
    assert data["mean_radius_m"] == 0.02 and data["thickness_m"] == 0.01
    json.dumps(data)
    for i in range(len(result.angles_deg)):
        Kel, Kfe = np.array(result.K_element[i]), np.array(result.K_elasticity[i])
        ratios = [result.K11_ratio[i], result.K12_ratio[i], result.K22_ratio[i]]
        np.testing.assert_allclose(ratios, Kel[[0, 0, 1], [0, 1, 1]] / Kfe[[0, 0, 1], [0, 1, 1]], rtol=1e-14)
    assert 0.99 < result.K22_ratio[0] < 1.01  # the tube: beam theory holds for the rotation


def test_table_and_figures(coarse_study, tmp_path):
    result = coarse_study[0]
    table = el.table_markdown(result)
    assert table.count("\n") == 1 + len(result.angles_deg)
    assert f"{result.K22_ratio[1]:.4f}" in table
    for draw, name in ((el.figure, "fig8.png"), (el.convergence_figure, "convergence.png")):
        path = draw(result, tmp_path / name)
        assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert el.conclusions([result])


def test_fig8_axis_ends_with_the_data(coarse_study, tmp_path, monkeypatch):
    """Fig. 8's angle axis runs over the computed angles (ticks at each), not to 75 degrees past them."""
    from conegen.paper.elasticity import figures

    caught = []
    save = figures.save_png
    monkeypatch.setattr(figures, "save_png", lambda figure, path: (caught.append(figure), save(figure, path))[1])
    result = coarse_study[0]
    el.figure(result, tmp_path / "fig8.png")
    axes = caught[0].axes[0]
    low, high = axes.get_xlim()
    span = max(result.angles_deg) - min(result.angles_deg)
    assert min(result.angles_deg) - 0.1 * span <= low < min(result.angles_deg)
    assert max(result.angles_deg) < high <= max(result.angles_deg) + 0.1 * span
    assert list(axes.get_xticks()) == list(result.angles_deg)


# --------------------------------------------------------------------------- the cache

def _numbers(result: el.ElasticityComparison) -> dict:
    data = result.to_json()
    for volatile in ("runtime_s", "from_cache"):
        data.pop(volatile)
    return data


def test_cache_hit_and_recompute(coarse_study, monkeypatch):
    """A second call reads every cone from the cache (the same numbers, no solve);
    ``recompute=True`` solves again and rewrites the same numbers."""
    first, cache = coarse_study
    assert first.from_cache == (False, False)
    calls = []
    solve = el.solid_flexibility
    monkeypatch.setattr(elasticity_convergence, "solid_flexibility", lambda *a: calls.append(a) or solve(*a))
    again = el.study(0.1, (0.0, 45.0), mesh=COARSE, harmonic=(32, 8), cache=cache)
    assert again.from_cache == (True, True) and not calls
    assert _numbers(again) == _numbers(first)
    fresh = el.study(0.1, (45.0,), mesh=COARSE, harmonic=(32, 8), cache=cache, recompute=True)
    assert fresh.from_cache == (False,) and len(calls) == COARSE.levels
    assert fresh.K_elasticity[0] == first.K_elasticity[1]  # deterministic
    assert not [p for p in cache.iterdir() if p.suffix != ".json"]  # atomic writes leave no temporaries


def test_damaged_cache_entry_is_recomputed(tmp_path):
    geometry = el.ConeGeometry(30.0, 0.1)
    path = tmp_path / f"{el.cache_key(geometry, E, NU, COARSE, None)}.json"
    path.write_text("{not json")
    with pytest.warns(elasticity_cache.CacheEntryWarning, match="not valid JSON"):
        result = el.study(0.1, (30.0,), mesh=COARSE, harmonic=None, cache=tmp_path)
    assert result.from_cache == (False,) and result.convergence[0].harmonic is None
    assert json.loads(path.read_text())["key"] == path.stem


def test_an_edited_entry_is_recomputed_not_reported(coarse_study, tmp_path):
    """One changed digit in a real entry (the 0-deg cone's finest flexibility): the checksum catches it,
    the cone is solved again (one line on the progress stream names the entry), the numbers are the
    first run's, and nothing reads "nan"."""
    first, cache = coarse_study
    for entry in cache.iterdir():
        (tmp_path / entry.name).write_bytes(entry.read_bytes())
    path = tmp_path / f"{el.cache_key(el.ConeGeometry(0.0, 0.1), E, NU, COARSE, (32, 8))}.json"
    text = path.read_text()
    number = json.dumps(json.loads(text)["levels"][-1]["flexibility"][0][0])
    edited = number[:3] + str((int(number[3]) + 1) % 10) + number[4:]
    assert text.count(number) == 1
    path.write_text(text.replace(number, edited))
    lines = []
    again = el.study(0.1, (0.0, 45.0), mesh=COARSE, harmonic=(32, 8), cache=tmp_path, progress=lines.append)
    assert again.from_cache == (False, True)
    assert again.K_elasticity == first.K_elasticity and again.ratio("K12") == first.ratio("K12")
    assert [c.K for c in again.convergence] == [c.K for c in first.convergence]
    (warning,) = [line for line in lines if line.startswith("warning:")]
    assert warning == f"warning: elasticity cache entry {path}: its checksum does not match its content; recomputed"
    assert "nan" not in " ".join(lines).lower() and "nan" not in json.dumps(_numbers(again)).lower()


def fake_solver(calls: list):
    """A stand-in for ``solve_cone`` (counted in ``calls``): levels of the mesh's counts with a
    positive definite flexibility, and the two harmonic references."""
    def solve(geometry, young, nu, mesh, harmonic):
        calls.append(geometry)
        def level(counts, k):
            return el.LevelResult(tuple(counts), 100 * (k + 1), ((2e-6 * (1 + k / 10), 1e-5), (1e-5, 1e-3)), 0.25)
        levels = [level(mesh.level(k), k) for k in range(mesh.levels)]
        references = [] if harmonic is None else [level((harmonic[0] // 2, harmonic[1] // 2), 0), level(harmonic, 1)]
        return levels, references
    return solve


def resigned(path, change):
    """Edit an entry's JSON by ``change`` and give it the checksum of its new content (what the schema must catch)."""
    data = json.loads(path.read_text())
    change(data)
    data.pop("checksum")
    path.write_text(json.dumps({"checksum": elasticity_cache.checksum(data), **data}))


def _set_level(index, key, value):
    return lambda data: data["levels"][index].__setitem__(key, value)


CORRUPTIONS = {
    "changed digit": lambda p: p.write_text(p.read_text().replace('"dofs": 200', '"dofs": 201')),
    "truncated": lambda p: p.write_bytes(p.read_bytes()[: len(p.read_bytes()) // 2]),
    "folder": lambda p: (p.unlink(), p.mkdir(), (p / "inside").write_text("")),
    "no checksum": lambda p: p.write_text(json.dumps({k: v for k, v in json.loads(p.read_text()).items()
                                                      if k != "checksum"})),
    "nan": lambda p: resigned(p, _set_level(1, "flexibility", [[math.nan, 1e-5], [1e-5, 1e-3]])),
    "empty levels": lambda p: resigned(p, lambda data: data.__setitem__("levels", [])),
    "1x1 flexibility": lambda p: resigned(p, _set_level(0, "flexibility", [[2e-6]])),
    "singular flexibility": lambda p: resigned(p, _set_level(2, "flexibility", [[1.0, 1.0], [1.0, 1.0]])),
    "other counts": lambda p: resigned(p, _set_level(0, "counts", [4, 2, 2])),
    "no harmonic": lambda p: resigned(p, lambda data: data.__setitem__("harmonic", [])),
    "dofs a bool": lambda p: resigned(p, _set_level(0, "dofs", True)),
    "other inputs": lambda p: resigned(p, lambda data: data["inputs"]["material"].__setitem__("nu", 0.25)),
}


@pytest.mark.parametrize("corruption", list(CORRUPTIONS))
def test_a_bad_entry_is_recomputed(tmp_path, monkeypatch, corruption):
    """Every malformed entry is recomputed (counted: the solver runs again), reported in one line
    naming it, and rewritten, so that the next call is a hit; nothing is read from it."""
    calls = []
    monkeypatch.setattr(elasticity_cache, "solve_cone", fake_solver(calls))
    geometry, harmonic = el.ConeGeometry(30.0, 0.1), (32, 8)
    arguments = (geometry, E, NU, COARSE, harmonic, tmp_path, False)
    fresh = elasticity_cache.cached_cone(*arguments)
    assert fresh[2] is False and len(calls) == 1 and elasticity_cache.cached_cone(*arguments) == (*fresh[:2], True)
    path = tmp_path / f"{el.cache_key(geometry, E, NU, COARSE, harmonic)}.json"
    CORRUPTIONS[corruption](path)
    warnings = []
    assert elasticity_cache.cached_cone(*arguments, warn=warnings.append) == (*fresh[:2], False)
    assert len(calls) == 2
    (warning,) = warnings
    assert warning.startswith(f"elasticity cache entry {path}: ") and warning.endswith("; recomputed")
    assert "\n" not in warning
    assert elasticity_cache.cached_cone(*arguments) == (*fresh[:2], True) and len(calls) == 2


def test_an_unwritable_cache_leaves_the_result_uncached(tmp_path, monkeypatch):
    calls = []
    monkeypatch.setattr(elasticity_cache, "solve_cone", fake_solver(calls))
    blocked = tmp_path / "cache"
    blocked.write_text("a file where the cache folder goes")
    warnings = []
    levels, references, hit = elasticity_cache.cached_cone(el.ConeGeometry(30.0, 0.1), E, NU, COARSE, None, blocked,
                                                           False, warn=warnings.append)
    assert not hit and len(levels) == COARSE.levels and references == [] and len(calls) == 1
    (warning,) = warnings
    assert warning.startswith(f"elasticity cache entry {blocked}/") and "not cached" in warning


def test_cache_key_changes_with_every_input(monkeypatch):
    base = {"geometry": el.ConeGeometry(30.0, 0.1), "young": E, "nu": NU, "mesh": COARSE, "harmonic": (32, 8)}
    key = el.cache_key(**base)
    assert el.cache_key(**base) == key
    changed = [dict(base, geometry=el.ConeGeometry(30.0, 0.2)), dict(base, geometry=el.ConeGeometry(45.0, 0.1)),
               dict(base, geometry=el.ConeGeometry(30.0, 0.1, thickness=0.011)), dict(base, young=2.0e11),
               dict(base, nu=0.29), dict(base, mesh=el.MeshSpec(4, 2, 1, levels=4)),
               dict(base, mesh=el.MeshSpec(4, 3, 1)), dict(base, harmonic=None), dict(base, harmonic=(64, 16))]
    keys = {el.cache_key(**inputs) for inputs in changed}
    assert key not in keys and len(keys) == len(changed)
    monkeypatch.setattr(elasticity_cache, "SOLVER_VERSION", el.SOLVER_VERSION + 1)
    assert el.cache_key(**base) != key


def test_richardson():
    """Exact for q = 1 + h^2 sampled at h = 1, 1/2, 1/4; no extrapolation without monotone convergence."""
    assert el.richardson([2.0, 1.25, 1.0625]) == pytest.approx((1.0, 2.0, 0.0625))
    value, order, error = el.richardson([1.0, 2.0, 1.5])
    assert value == 1.5 and math.isnan(order) and error == 0.5
