"""Hoops cross-check (Hardware chapter, report §7.3): the plan through the hoops rebuilt here,
and its clearance to each rim measured here, against the pinned planned records of
snapshots/hoops.json.snap.

Taken from the Rust side: the data files the example reads (examples/data/hoops.toml and the
trajectory file it names, min_snap_hoops.toml) and the pinned answer. Rebuilt here:
- the trajectory: CasADi's own QP at hoops.toml's degree (the report's 20), built and solved in
  a Chebyshev basis of its own (min_snap_chebyshev.py: CasADi's symbolic derivatives, qrqp), and
  evaluated in that basis, never through monomials, so that where the plan rests on a hoop's
  plane the sign of d is the plan's, not rounding's (ours takes a point within the trajectory's
  rounding scale as on the plane, hardware/hoops.rs);
- the geometry: for each hoop, d = (p − c)·n, ρ = |(p − c) − d n| and the gap
  √((ρ − R)² + d²) − r − r_v, with numpy, at the trajectory's points every millisecond (as the
  Rust watch samples the plan); a crossing is a sign change of d at ρ < R (ρ interpolated).
"""

import numpy as np
import pytest

from min_snap_chebyshev import build, position, solve
from pinned import exercise_data, snapshot_json
from test_min_snap import problem_from_file

# The two solutions (ours by clarabel in a Legendre basis, this one by qrqp in a Chebyshev one)
# agree closely at degree 20: measured 2026-12-20, smallest gaps by 1.5e-9 m, their instants
# exactly, radii at a crossing by 1.3e-6 m, crossing instants by 1 ms (a crossing at a hoop's
# centre is where the plan rests on the plane, d growing like (t − t_k)³: ours is dated at the
# instant nearest the plane, this one at the first on the new side). A hoop moved by a millimetre
# moves the gaps a thousand times GAP_TOL.
GAP_TOL = 1e-6          # m
RADIAL_TOL = 1e-5       # m, at a crossing
GAP_TIME_TOL = 0.005    # s
CROSSING_TIME_TOL = 0.005  # s


@pytest.fixture(scope="module")
def plan():
    mission = exercise_data("hoops.toml")
    p = problem_from_file(mission["trajectory"])
    p["degree"] = mission["degree"]
    h, a, lower, upper, _ = build(p)
    return mission, p, solve(h, a, lower, upper)


def watch(mission, p, u):
    """Each hoop's smallest gap (gap, t) and crossings (t, ρ, forward) over the plan, every ms."""
    points = [w["fixed"][0] for w in p["waypoints"]]
    records = []
    start, end = p["knots"][0], p["knots"][-1]
    times = np.arange(round(start * 1000), round(end * 1000) + 1) / 1000.0
    positions = np.array([position(p, u, t) for t in times])
    for hoop in mission["hoop"]:
        c = np.array(points[hoop["waypoint"] - 1], float)
        n = np.array(hoop["normal"], float)
        n /= np.linalg.norm(n)
        offset = positions - c
        d = offset @ n
        rho = np.linalg.norm(offset - np.outer(d, n), axis=1)
        gap = np.sqrt((rho - hoop["radius"]) ** 2 + d**2) - hoop["tube"] - mission["vehicle_radius"]
        k = int(np.argmin(gap))
        crossings = []
        for i in range(1, len(times)):
            if (d[i - 1] < 0.0) != (d[i] < 0.0):
                s = d[i - 1] / (d[i - 1] - d[i])
                radial = rho[i - 1] + s * (rho[i] - rho[i - 1])
                if radial < hoop["radius"]:
                    crossings.append((times[i], radial, bool(d[i - 1] < 0.0)))
        records.append({"smallest": (gap[k], times[k]), "crossings": crossings})
    return records


def test_the_plan_clears_every_rim_as_pinned(plan):
    mission, p, u = plan
    pinned = snapshot_json("hoops")["planned"]
    ours = watch(mission, p, u)
    assert len(ours) == len(pinned) == len(mission["hoop"])
    for hoop, mine, theirs in zip(mission["hoop"], ours, pinned):
        gap, t, _ = theirs["smallest"]
        assert mine["smallest"][0] == pytest.approx(gap, abs=GAP_TOL), hoop["name"]
        assert mine["smallest"][1] == pytest.approx(t, abs=GAP_TIME_TOL), hoop["name"]
        assert len(mine["crossings"]) == len(theirs["crossings"]), (hoop["name"], mine["crossings"], theirs["crossings"])
        for (time, radial, forward), c in zip(mine["crossings"], theirs["crossings"]):
            assert forward == c["forward"], hoop["name"]
            assert time == pytest.approx(c["time"], abs=CROSSING_TIME_TOL), hoop["name"]
            assert radial == pytest.approx(c["radial"], abs=RADIAL_TOL), hoop["name"]


def test_the_plan_goes_through_each_hoop_forward_inside_its_opening(plan):
    """Independent of the pin: every hoop is crossed in its own direction, inside the opening."""
    mission, p, u = plan
    for hoop, record in zip(mission["hoop"], watch(mission, p, u)):
        opening = hoop["radius"] - hoop["tube"] - mission["vehicle_radius"]
        assert any(forward and radial < opening for _, radial, forward in record["crossings"]), hoop["name"]
        assert record["smallest"][0] > 0.0, hoop["name"]
