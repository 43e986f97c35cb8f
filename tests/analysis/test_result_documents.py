"""The JSON documents of the typed results (``to_dict()``): keys and units, NaN and
infinities as None, complex numbers as {real, imag}, speeds in rev/min as typed; every
document passes ``json.dumps(..., allow_nan=False)``."""

from __future__ import annotations

import json
import math

import numpy as np

from conegen.analysis import Campbell, CriticalSpeed, ModalResult, Mode, Response, Stability
from conegen.units import RPM

SHAPE = np.array([1.0 + 0.0j, 0.5j])


def roundtrip(document: dict) -> dict:
    return json.loads(json.dumps(document, allow_nan=False))


def test_a_mode_and_a_modal_result():
    mode = Mode(complex(-0.5, 2 * math.pi * 100.0), 100.0, 0.0314, 0.0008, "forward", SHAPE)
    result = ModalResult(6000.0 * RPM, (mode,), "dense", rigid_body=("translation along v",),
                         overdamped=(complex(-3.0, 4.0),), rounding_bounds=(2.5e-12,))
    document = roundtrip(result.to_dict())
    assert document == {"speed_rpm": 6000.0, "solver": "dense", "frame": "fixed",
                        "modes": [{"frequency_hz": 100.0, "whirl": "forward", "log_dec": 0.0314,
                                   "damping_ratio": 0.0008,
                                   "eigenvalue": {"real": -0.5, "imag": 2 * math.pi * 100.0},
                                   "rounding_bound": 2.5e-12}],
                        "rigid_body": ["translation along v"],
                        "overdamped": [{"real": -3.0, "imag": 4.0, "damping_ratio": 0.6}],
                        "no_consistent_root": 0}


def test_non_finite_values_are_null():
    mode = Mode(complex(math.nan, math.inf), math.inf, math.nan, -math.inf, "mixed", SHAPE)
    assert roundtrip(mode.to_dict()) == {"frequency_hz": None, "whirl": "mixed", "log_dec": None,
                                         "damping_ratio": None, "eigenvalue": {"real": None, "imag": None}}
    response = Response(np.array([0.0, 100.0]), (3,), np.array([[0.0], [math.nan]], dtype=complex),
                        np.array([[1j], [0.0]]))
    node = roundtrip(response.to_dict())["nodes"][0]
    assert node["node"] == 3 and node["v_amplitude_m"] == [0.0, None] and node["w_phase_deg"] == [90.0, 0.0]
    assert set(node) == {"node", "v_amplitude_m", "v_phase_deg", "w_amplitude_m", "w_phase_deg", "major_axis_m"}
    assert roundtrip(response.to_dict())["stable"] is None
    flagged = Response(response.speeds, (3,), response.v, response.w, np.array([True, False]))
    assert roundtrip(flagged.to_dict())["stable"] == [True, False]


def test_speeds_come_back_in_rev_min_as_typed():
    """rpm -> rad/s -> rpm leaves the last bit on 8 of the 41 speeds of 0:60000:41; the
    documents give 15 significant digits, so they read as typed."""
    rpm = np.linspace(0.0, 60000.0, 41)
    assert np.any(rpm * RPM / RPM != rpm)
    stability = Stability(None, None, np.zeros(41))
    response = Response(rpm * RPM, (), np.zeros((41, 0), complex), np.zeros((41, 0), complex))
    assert roundtrip(response.to_dict())["speed_rpm"] == rpm.tolist()
    assert roundtrip(stability.to_dict()) == {"onset_rpm": None, "onset_kind": None, "onset_interval_rpm": None,
                                              "mode": None, "min_log_dec": [0.0] * 41,
                                              "divergence_rate_per_s": [0.0] * 41}


def test_a_campbell_document_names_tracks():
    """Two tracks crossing between the speeds: the table per speed is in frequency order,
    each entry with its track; the critical speed names its track, not a table column."""
    speeds = np.array([0.0, 100.0]) * RPM
    frequency = np.array([[10.0, 20.0], [30.0, 25.0]])
    whirl = np.array([["backward", "forward"], ["backward", "forward"]], dtype=object)
    log_dec = np.array([[0.1, 0.2], [0.3, math.nan]])
    critical = CriticalSpeed(50.0 * RPM, 1.0, 1, 50.0 / 60.0, "forward")
    result = Campbell(speeds, frequency, log_dec, whirl, (1.0,), (critical,), np.array([[0.99, 0.98]]))
    document = roundtrip(result.to_dict())
    assert document["speed_rpm"] == [0.0, 100.0] and document["orders"] == [1.0]
    assert document["tracks"] == [
        {"track": 0, "span_rpm": [0.0, 100.0], "frequency_hz": [10.0, 30.0], "whirl": ["backward", "backward"], "log_dec": [0.1, 0.3],
         "mac": [0.99]},
        {"track": 1, "span_rpm": [0.0, 100.0], "frequency_hz": [20.0, 25.0], "whirl": ["forward", "forward"], "log_dec": [0.2, None],
         "mac": [0.98]}]
    assert [[m["track"] for m in modes] for modes in document["modes"]] == [[0, 1], [1, 0]]
    assert document["modes"][1][0] == {"track": 1, "frequency_hz": 25.0, "whirl": "forward", "log_dec": None}
    assert document["critical_speeds_rpm"] == [50.0]
    assert document["critical_speeds"] == [{"speed_rpm": 50.0, "order": 1.0, "track": 1,
                                            "frequency_hz": 50.0 / 60.0, "whirl": "forward"}]


def test_a_campbell_document_holds_null_where_a_track_is_absent():
    """A track that ends (a mode leaving the lowest k) and one that starts: null in its arrays
    where it is absent, its span_rpm the speeds where it is present, and the table per speed
    only the tracks present."""
    speeds = np.array([0.0, 100.0, 200.0]) * RPM
    frequency = np.array([[10.0, 20.0, math.nan], [11.0, math.nan, 15.0], [12.0, math.nan, 14.0]])
    whirl = np.array([["forward", "backward", None], ["forward", None, "backward"],
                      ["forward", None, "backward"]], dtype=object)
    macs = np.array([[1.0, math.nan, math.nan], [1.0, math.nan, 0.99]])
    result = Campbell(speeds, frequency, frequency / 100, whirl, (), (), macs)
    document = roundtrip(result.to_dict())
    assert [t["span_rpm"] for t in document["tracks"]] == [[0.0, 200.0], [0.0, 0.0], [100.0, 200.0]]
    assert document["tracks"][1]["frequency_hz"] == [20.0, None, None]
    assert document["tracks"][2]["whirl"] == [None, "backward", "backward"]
    assert document["tracks"][2]["mac"] == [None, 0.99]
    assert [[m["track"] for m in modes] for modes in document["modes"]] == [[0, 1], [0, 2], [0, 2]]
