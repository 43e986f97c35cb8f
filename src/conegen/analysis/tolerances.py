"""Tolerances and limits of the analyses, each with the reason for its value: the one home of
every number the solvers, sweeps and classifications compare against."""

from __future__ import annotations

from typing import Literal

Solver = Literal["auto", "dense", "sparse"]
Frame = Literal["fixed", "rotating"]
#: Free DOFs up to which ``solver="auto"`` takes the dense eigensolver.
DENSE_LIMIT = 400
#: Relative accuracy asked of ARPACK; each root is then refined by a shift-invert step (``refine``).
ARPACK_TOL = 1e-10
#: Sweeps (``campbell``): modes computed in the span of the previous speed's modes are accepted
#: when every refined root has a backward error below this (the full solve reaches ~1e-11).
CONTINUATION_TOL = 1e-9
#: ... and each refined root lies within this relative distance of its Ritz value.
CONTINUATION_STEP = 1e-4
#: Modes carried by a sweep beyond those reported (the margin that keeps the set complete).
CONTINUATION_MARGIN = 4
#: Shift-invert steps ``Sweep.follow`` may take to follow one root to a nearby speed.
FOLLOW_STEPS = 6
#: ... and stops at a step that changes the root by at most this (relative): the steps converge
#: quadratically, so the root is then at the steps' own noise floor (~1e-11 relative, observed:
#: further steps move it by that much in no particular direction).
FOLLOW_TOL = 1e-10
#: Relative amplitude (|V|^2 + |W|^2 over the largest) of the nodes that vote on the whirl.
WHIRL_AMPLITUDE = 1e-4
#: |Im(V conj W)| / (|V|^2 + |W|^2) below which a node's orbit is a straight line (no vote).
WHIRL_PLANAR = 1e-6
#: Log decrement below -STABILITY_TOL counts as unstable (round-off of undamped modes is ~1e-12).
STABILITY_TOL = 1e-8
#: A rigid motion is free when the restraint of the bearings and axial load on it (or the damping's
#: rank on the free ones) is below this fraction of the largest: their round-off (``rigid``).
RIGID_TOL = 1e-10
#: Roots with a damping ratio -Re lambda / |lambda| of 1/sqrt(2) or more are overdamped, not modes:
#: above it the receptance of a single-DOF oscillator has no resonance peak (log decrement 2 pi).
OVERDAMPED_RATIO = 0.7071067811865476
#: A mode is refused when round-off of the matrices (relative eps per entry) could move it by more
#: than this (relative; the first-order bound of ``eigen.rounding_bounds``, ~10x the error observed
#: on the pinned shaft, nodal and condensed, 300 to 30,000 elements); each reported mode carries its
#: bound (``ModalResult.rounding_bounds``), and the CLI names any above ROUNDING_NOTE.
ROUNDING_LIMIT = 1e-4
ROUNDING_NOTE = 1e-6
#: The completeness certificate (``certify``) refines its samples of arg det P until neighbours
#: differ by at most this (rad; below pi, so that the wrapped differences add up to the change;
#: a missing root deep inside the circle turns the argument steadily and is always counted, one
#: within a sample spacing of the circle could escape, which the gap choice keeps unlikely) ...
CERTIFY_STEP = 0.7853981633974483
#: ... with at most this many samples on the half circle (else no proof: the solver asks for more roots).
CERTIFY_POINTS = 513
#: Free DOFs up to which a sparse solve that cannot be proved complete falls back to the dense one.
DENSE_FALLBACK = 4000
#: ... on a circle in the first gap between found roots whose radii differ by this ratio, from
#: this many equally spaced samples (22.5 degrees apart on the half circle).
CERTIFY_GAP = 1.05
CERTIFY_START = 9
#: Campbell tracks: a track goes on to the mode of the next speed assigned to it (largest total
#: MAC) only with a MAC at least this; below, it ends there and the mode starts a track (two
#: different modes of one rotor have MAC ~ 0, one mode over a speed step ~ 1).
TRACK_MAC = 0.5
#: Critical speeds: the search follows each mode in steps of at most the sweep's speed range over
#: this many (whatever the user's speed grid: a coarse grid is refined inside the search).
CRITICAL_SEARCH_STEPS = 32
#: ... halves a step where following fails at most this many times, and inserts at most this
#: many midpoints where the frequency curve may touch the order line between two samples.
CRITICAL_REFINEMENTS = 8
#: A critical speed is reported only if |2 pi f - order Omega| <= this times order Omega there
#: (the followed roots' noise floor, FOLLOW_RESIDUAL, is ~1e-8 relative at worst).
CRITICAL_TOL = 1e-7
#: ``Sweep.follow`` accepts a root with a backward error below this: the refinement's own floor
#: on an ill-conditioned pencil (near-rigid-body modes on 1e2 N/m bearings: up to 1.2e-7 observed,
#: the full solve's too; the root then steady to ~1e-8 relative) is above CONTINUATION_TOL.
FOLLOW_RESIDUAL = 1e-6
#: Modes refined beyond the k reported before the k are chosen: refinement can move a root across
#: the overdamped ratio or past a near-equal neighbour (seen: a near-double root at 500 Hz on
#: 1e6 N s/m bearings, 1.4e-6 apart, and a mode at a damping ratio of 0.7071), so the choice and
#: the order are made on refined roots, and --modes K stays the start of --modes K + 4.
SELECTION_MARGIN = 4
