"""Maze-flight cross-check (Simulation chapter, report §6.1): `cargo run --example maze_flight`
re-flown here, against its pinned summary snapshots/maze_flight.json.snap.

Taken from the Rust side: only the data files the example reads (examples/data/maze_flight.toml,
maze-cascade.toml, maze-vehicle.toml and the maze maze-route.txt) and the pinned answer.
Rebuilt here, from the chapter's formulas and nothing of our code:
- the maze: our own parser of the text format, a box per wall cell, the outer frame, the ground;
- the vehicle: the 12-state Newton–Euler model in ZYX Euler angles (R = R_z(ψ) R_y(θ) R_x(φ),
  thrust k ΣΩ² along body z, quadratic drag −½ρC_dA|v|v, I ω̇ = τ − ω × Iω, Θ̇ = W(Θ)⁻¹ ω
  solved from W), the rotor torques from the rotor geometry;
- the controller: the PIDs (derivative on the measured rate, output limit, conditional
  integration), the cascade (position PIDs → R_z(ψ)ᵀ → tilt references → attitude PDs), the
  thrust with its tilt compensation, the allocation Ω² = M⁻¹[T, τ] clamped to [0, Ω_max²];
- the loop: the controller every control period, its rotor speeds held (zero-order hold) while
  CasADi's CVODES integrates the model. That is the independent part: our side uses RK4.

What our runner does at every control instant t_k = k h (src/sim/closed_loop.rs) and is copied
here because it decides *which* instant a number belongs to:
1. the monitors, in order: the route's progress (the next waypoint becomes the target when the
   vehicle's centre is within the tolerance of the current one), the position bounds, the wall
   clearance (kept when smaller than the smallest so far; below 0 a contact, which ends a
   'crash' run);
2. the reference (the current waypoint) is read and the controller runs;
3. every log_step the state is logged; the deviation from the route is measured on the log;
4. the model is integrated to the next instant with the rotor speeds held.
"""

import math

import casadi as ca
import numpy as np
import pytest

from pinned import ROOT, exercise_data, snapshot_json, snapshot_text

DATA = ROOT / "examples" / "data"

# CVODES, restarted every control period (the held input jumps there). Adams with functional
# iteration: with the input held the model is not stiff, and no Jacobian is needed (that of the
# drag |v| v is 0/0 at v = 0 in CasADi's symbolic form, and the flight starts at rest).
# Tolerances 1e-12, not 1e-10: at 1e-10 CVODES's own error, summed over 4500 restarts, reaches
# 7e-8 m in position, 40 times our RK4's error (RK4 at 10 ms against CVODES at 1e-13: 1.6e-9 m
# over the whole flight; CVODES at 1e-12 against 1e-14: 6e-10 m). 1e-12 is about as fast.
CVODES_OPTS = {
    "reltol": 1e-12,
    "abstol": 1e-12,
    "max_num_steps": 100_000,
    "linear_multistep_method": "adams",
    "nonlinear_solver_iteration": "functional",
}

# Tolerances against the pinned summary (it keeps 9 decimals).
# - Lengths (deviation, clearance, the position there): 1e-6 m. Measured: 2.0e-10 m
#   (deviation) and 1.7e-10 m (clearance), at the JSON's rounding; 1.8e-9 m (the position);
#   along the whole flight, 1.6e-9 m (RK4 at 10 ms against CVODES at 1e-13). So 1e-6
#   is a wide margin for the integrators, while 1e-3 would be too wide to see the physics:
#   without the quadratic drag the deviation moves by 8e-5 m and the clearance by 1.2e-5 m,
#   without the tilt compensation the clearance by 6.3e-4 m (measured; the reached times do
#   move, by up to 0.15 s and 0.06 s).
POSITION_TOL = 1e-6
# - Times: every number is taken at a control instant, so it must be the same instant. A
#   waypoint counts as reached at the first instant within the tolerance: the instant could
#   only move if some instant's distance were within POSITION_TOL of the threshold
#   (test_reaching_is_not_on_a_knife_edge; measured: the closest is 9.4e-5 m off, at t = 14.10 s
#   before waypoint 4). The same for the largest deviation's and smallest clearance's instants.
TIME_TOL = 1e-9


# ---------------------------------------------------------------------------------------------
# The data files


def load_mission():
    mission = exercise_data("maze_flight.toml")
    cascade = exercise_data("maze-cascade.toml")
    vehicle = exercise_data("maze-vehicle.toml")
    return mission, cascade, vehicle


def parse_maze(text):
    """The Path-planning chapter's maze format: ';' comment lines, rows top to bottom are
    y = ny−1 … 0, columns x = 0 … nx−1, '#' a wall; layers separated by '---'. Returns the set
    of wall cells (i, j, layer) and the dimensions (nx, ny, nz)."""
    layers = [[]]
    for raw in text.splitlines():
        line = raw.rstrip()
        if not line or line.startswith(";"):
            continue
        if line == "---":
            layers.append([])
            continue
        layers[-1].append(line)
    ny, nx = len(layers[0]), len(layers[0][0])
    walls = set()
    for z, rows in enumerate(layers):
        assert len(rows) == ny and all(len(r) == nx for r in rows), "a rectangular maze"
        for r, row in enumerate(rows):
            for i, ch in enumerate(row):
                assert ch in ".#SG", ch
                if ch == "#":
                    walls.add((i, ny - 1 - r, z))
    return walls, (nx, ny, len(layers))


# The outer frame's thickness [m] (our walls.rs uses 10 m): anything thicker than a vehicle could
# cross in one step gives the same clearances, since only the frame's inner faces are ever near.
FRAME = 10.0


def wall_boxes(mission):
    """Axis-aligned boxes (min corners, max corners, names) of a flat maze: each wall cell a
    cell-sized square around its centre, from the ground to wall_height; the four outer walls
    just outside the grid, as high; the ground (everything below z = 0)."""
    walls, (nx, ny, nz) = parse_maze((DATA / mission["maze"]).read_text(encoding="utf-8"))
    assert nz == 1, "this mission flies a flat maze"
    m = mission["map"]
    size, (ox, oy, oz), height = m["cell_size"], m["origin"], m["wall_height"]
    h = size / 2
    lo, hi, names = [], [], []
    for i, j, _ in sorted(walls):
        cx, cy = ox + size * i, oy + size * j
        lo.append([cx - h, cy - h, 0.0])
        hi.append([cx + h, cy + h, height])
        names.append(f"wall cell ({i}, {j})")
    # The inside of the maze runs from the first cell's outer face to the last cell's.
    x0, x1 = ox - h, ox - h + size * nx
    y0, y1 = oy - h, oy - h + size * ny
    ground = min(0.0, oz - h)
    frame = [
        ("the maze's outer wall at x min", [x0 - FRAME, y0 - FRAME, ground], [x0, y1 + FRAME, height]),
        ("the maze's outer wall at x max", [x1, y0 - FRAME, ground], [x1 + FRAME, y1 + FRAME, height]),
        ("the maze's outer wall at y min", [x0 - FRAME, y0 - FRAME, ground], [x1 + FRAME, y0, height]),
        ("the maze's outer wall at y max", [x0 - FRAME, y1, ground], [x1 + FRAME, y1 + FRAME, height]),
        ("the ground", [x0 - FRAME, y0 - FRAME, ground - FRAME], [x1 + FRAME, y1 + FRAME, ground]),
    ]
    for name, a, b in frame:
        lo.append(a)
        hi.append(b)
        names.append(name)
    return np.array(lo), np.array(hi), names


def clearance(boxes, p, radius):
    """The gap between the vehicle (a sphere of `radius` around p) and the nearest box, and
    that box's name (the first of equally near ones)."""
    lo, hi, names = boxes
    distances = np.linalg.norm(p - np.clip(p, lo, hi), axis=1)
    i = int(np.argmin(distances))
    return float(distances[i]) - radius, names[i]


def route_deviation(waypoints, p):
    """The distance from p to the route's polyline (the nearest of its segments)."""
    best = math.inf
    for a, b in zip(waypoints[:-1], waypoints[1:]):
        d = b - a
        s = np.clip(np.dot(p - a, d) / np.dot(d, d), 0.0, 1.0) if np.dot(d, d) > 0 else 0.0
        best = min(best, float(np.linalg.norm(p - (a + s * d))))
    return best


# ---------------------------------------------------------------------------------------------
# The vehicle


def arm_direction(degrees):
    """(cos a, sin a), exact at multiples of 90°: a plus layout then has exact zeros in its
    mixing matrix (cos 90° in floating point is 6e-17, not 0)."""
    if degrees % 90 == 0:
        return [(1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0)][int(degrees // 90) % 4]
    a = math.radians(degrees)
    return math.cos(a), math.sin(a)


def mixing_matrix(v):
    """[T, τx, τy, τz] = M [Ω1², …, Ω4²]: rotor i at L (cos a_i, sin a_i, 0) pushes k Ω² along
    body z, so its moment is r_i × (0, 0, k Ω²), and its drag reaction turns the body against
    its spin, −s_i b Ω² about z (s_i = +1 counter-clockwise seen from above)."""
    k, b, arm = v["thrust_coefficient"], v["drag_torque_coefficient"], v["arm_length"]
    cols = []
    for rotor in v["rotor"]:
        c, s = arm_direction(rotor["arm_angle"])
        moment = np.cross([arm * c, arm * s, 0.0], [0.0, 0.0, k])
        spin = {"counter-clockwise": 1.0, "clockwise": -1.0}[rotor["spin"]]
        cols.append([k, moment[0], moment[1], moment[2] - spin * b])
    return np.array(cols).T


def rotation_zyx(phi, theta, psi):
    """R = R_z(ψ) R_y(θ) R_x(φ): body to world."""
    cf, sf, ct, st, cp, sp = ca.cos(phi), ca.sin(phi), ca.cos(theta), ca.sin(theta), ca.cos(psi), ca.sin(psi)
    rz = ca.vertcat(ca.horzcat(cp, -sp, 0), ca.horzcat(sp, cp, 0), ca.horzcat(0, 0, 1))
    ry = ca.vertcat(ca.horzcat(ct, 0, st), ca.horzcat(0, 1, 0), ca.horzcat(-st, 0, ct))
    rx = ca.vertcat(ca.horzcat(1, 0, 0), ca.horzcat(0, cf, -sf), ca.horzcat(0, sf, cf))
    return rz @ ry @ rx


def euler_rate_map(phi, theta):
    """W(φ, θ) with ω = W Θ̇ for ZYX angles: ω = φ̇ e_x + R_x(φ)ᵀ (θ̇ e_y + R_y(θ)ᵀ ψ̇ e_z)."""
    cf, sf, ct, st = ca.cos(phi), ca.sin(phi), ca.cos(theta), ca.sin(theta)
    return ca.vertcat(ca.horzcat(1, 0, -st), ca.horzcat(0, cf, sf * ct), ca.horzcat(0, -sf, cf * ct))


def euler_model(v):
    """ẋ = f(x, Ω), x = [p, ṗ, Θ, ω] (world position and velocity, ZYX angles, body rate):
    m p̈ = −m g e_z + R (0, 0, T) − D ṗ − ½ρC_dA |ṗ| ṗ,  Θ̇ = W(Θ)⁻¹ ω,  I ω̇ = τ − ω × Iω."""
    x, w = ca.SX.sym("x", 12), ca.SX.sym("omega", 4)
    vel, euler, rate = x[3:6], x[6:9], x[9:12]
    m, g = v["mass"], v["gravity"]
    squares = w * w
    thrust_torque = ca.DM(mixing_matrix(v)) @ squares
    thrust, torque = thrust_torque[0], thrust_torque[1:4]
    q = v.get("quadratic_drag")
    quadratic = 0.5 * q["air_density"] * q["drag_coefficient"] * q["reference_area"] if q else 0.0
    speed = ca.sqrt(ca.sumsqr(vel))
    linear_drag = ca.DM(v["linear_drag"]) * vel
    accel = (ca.vertcat(0, 0, -m * g) + rotation_zyx(euler[0], euler[1], euler[2]) @ ca.vertcat(0, 0, thrust)
             - linear_drag - quadratic * speed * vel) / m
    inertia = ca.DM(v["inertia"])
    angular = (torque - ca.cross(rate, inertia * rate)) / inertia
    euler_rates = ca.solve(euler_rate_map(euler[0], euler[1]), rate)
    return x, w, ca.vertcat(vel, accel, euler_rates, angular)


# ---------------------------------------------------------------------------------------------
# The controller


class Pid:
    """u = K_p e + K_i ∫e − K_d ẏ (derivative on the measured rate ẏ, so a new waypoint gives no
    derivative kick), clamped to ±limit; the integral advances by e·dt after the update unless
    the output was clamped and the error pushes it further out (conditional integration)."""

    def __init__(self, spec):
        assert spec.get("derivative_of", "measurement") == "measurement"
        assert spec.get("derivative_filter", 0.0) == 0.0
        self.kp, self.ki, self.kd = spec["kp"], spec["ki"], spec["kd"]
        self.limit = spec.get("output_limit", math.inf)
        self.integral = 0.0

    def update(self, error, rate, dt):
        unlimited = self.kp * error + self.ki * self.integral - self.kd * rate
        output = min(max(unlimited, -self.limit), self.limit)
        if not (output != unlimited and error * unlimited > 0.0):
            self.integral += error * dt
        return output


# Below this cos φ cos θ the thrust's tilt compensation is held (our attitude.rs: 0.1).
MIN_TILT_COSINE = 0.1


class Cascade:
    """maze-cascade.toml's cascade, its PIDs' state included:
    a_x, a_y = PID(p* − p; ṗ) (±3 m/s²);  a_b = R_z(ψ)ᵀ (a_x, a_y);  θ* = a_b,x / g, φ* = −a_b,y / g;
    a_φ, a_θ, a_ψ = PD(Θ* − Θ; Θ̇);  a_z = PID(z* − z; ż) (±3 m/s²);
    T = m (g + a_z) / max(cos φ cos θ, 0.1);  τ = diag(I) a;  Ω² = M⁻¹ [T, τ] clamped to [0, Ω_max²]."""

    def __init__(self, v, gains):
        self.v = v
        self.x_pid, self.y_pid = Pid(gains["horizontal"]), Pid(gains["horizontal"])
        self.roll, self.pitch = Pid(gains["tilt"]), Pid(gains["tilt"])
        self.yaw, self.z_pid = Pid(gains["yaw"]), Pid(gains["vertical"])
        self.allocation = np.linalg.inv(mixing_matrix(v))
        self.max_square = v.get("max_rotor_speed", math.inf) ** 2

    def update(self, x, target, dt):
        v, g = self.v, self.v["gravity"]
        ax = self.x_pid.update(target[0] - x[0], x[3], dt)
        ay = self.y_pid.update(target[1] - x[1], x[4], dt)
        c, s = math.cos(x[8]), math.sin(x[8])
        theta_ref, phi_ref, psi_ref = (c * ax + s * ay) / g, -(-s * ax + c * ay) / g, 0.0
        # The derivative terms oppose the Euler-angle rates Θ̇ = W⁻¹ ω (not ω itself).
        phi, theta = x[6], x[7]
        euler_rates = np.linalg.solve(np.array(euler_rate_map(phi, theta)), x[9:12])
        a_phi = self.roll.update(phi_ref - phi, euler_rates[0], dt)
        a_theta = self.pitch.update(theta_ref - theta, euler_rates[1], dt)
        a_psi = self.yaw.update(psi_ref - x[8], euler_rates[2], dt)
        a_z = self.z_pid.update(target[2] - x[2], x[5], dt)
        thrust = v["mass"] * (g + a_z) / max(math.cos(phi) * math.cos(theta), MIN_TILT_COSINE)
        torque = np.array(v["inertia"]) * [a_phi, a_theta, a_psi]
        squares = self.allocation @ np.array([thrust, *torque])
        return np.sqrt(np.clip(squares, 0.0, self.max_square))


# ---------------------------------------------------------------------------------------------
# The flight

# Our runner stops a run whose position leaves ±1e6 m (src/control/flight.rs): never near here,
# but checked so that a run that would have stopped is not compared as complete.
POSITION_BOUND = 1e6


def fly():
    """The maze flight, from hover at the first waypoint. Returns what the summary reports and
    the distance to the current waypoint at every instant (for the knife-edge check)."""
    mission, gains, v = load_mission()
    assert mission["walls"]["model"] == "crash"
    radius, tolerance = mission["vehicle_radius"], mission["route"]["tolerance"]
    waypoints = [np.array(w, dtype=float) for w in mission["route"]["waypoints"]]
    loop = mission["loop"]
    h, horizon = loop["control_period"], loop["horizon"]
    n = int(round(horizon / h))
    assert abs(n * h - horizon) < 1e-9
    log_every = int(round(loop["log_step"] / h))
    boxes = wall_boxes(mission)

    # One integrator, reused every period: the rotor speeds are its parameter p (held over the
    # period: the zero-order hold). The model has no explicit time, so each period is [0, h].
    xs, ws, rhs = euler_model(v)
    step = ca.integrator("step", "cvodes", {"x": xs, "p": ws, "ode": rhs}, 0.0, h, CVODES_OPTS)

    controller = Cascade(v, gains)
    x = np.zeros(12)
    x[0:3] = waypoints[0]
    current, reached = 1, [0.0]        # the vehicle starts at waypoint 0
    smallest, contact, completed = None, None, True
    deviation = (0.0, 0.0)
    distances = []                     # (k, index of the target, distance to it) per instant
    for k in range(n + 1):
        t = k * h                      # times counted from 0, as our runner does
        p = x[0:3]
        # 1. The monitors, in our runner's order: the route's progress ...
        if current < len(waypoints):
            d = float(np.linalg.norm(p - waypoints[current]))
            distances.append((k, current, d))
            if d <= tolerance:
                reached.append(t)
                current += 1
        # ... the position bounds ...
        if np.any(np.abs(p) > POSITION_BOUND):
            completed = False
            break
        # ... and the clearance, the first of equal smallest kept.
        gap, wall = clearance(boxes, p, radius)
        if smallest is None or gap < smallest[0]:
            smallest = (gap, t, p.copy(), wall)
        if gap < 0.0:
            contact = (t, p.copy())
            completed = False
            break
        # 2. The reference is the current waypoint (the last one held once reached); the
        #    controller runs at every instant but the horizon's, after which nothing is held.
        if k < n:
            target = waypoints[min(current, len(waypoints) - 1)]
            speeds = controller.update(x, target, h)
        # 3. The log, every log_step and at the end: the deviation from the route.
        if k % log_every == 0 or k == n:
            dev = route_deviation(waypoints, p)
            if dev > deviation[0]:      # the first of equal largest kept
                deviation = (dev, t)
        if k == n:
            break
        # 4. The rotor speeds held over [t_k, t_k+1]: CVODES.
        x = np.array(step(x0=x, p=speeds)["xf"]).ravel()
        assert np.all(np.isfinite(x)) and abs(x[7]) < math.radians(89), f"the model left its range at t = {t}"
    arrival = reached[-1] if len(reached) == len(waypoints) else None
    return {"reached": reached, "arrival": arrival, "largest_deviation": deviation, "smallest_clearance": smallest,
            "contact": contact, "completed": completed, "distances": distances, "tolerance": tolerance}


@pytest.fixture(scope="module")
def ours():
    return fly()


@pytest.fixture(scope="module")
def pinned():
    return snapshot_json("maze_flight")


# ---------------------------------------------------------------------------------------------
# The comparison


def test_every_waypoint_is_reached_at_the_same_instant(ours, pinned):
    assert len(ours["reached"]) == len(pinned["reached"])
    for i, (a, b) in enumerate(zip(ours["reached"], pinned["reached"])):
        assert abs(a - b) < TIME_TOL, f"waypoint {i}: reached at {a:.2f} s here, {b:.2f} s pinned"
    assert pinned["arrival"] is not None and abs(ours["arrival"] - pinned["arrival"]) < TIME_TOL


def test_reaching_is_not_on_a_knife_edge(ours):
    """The instant a waypoint is reached depends on the integrator only if the distance there
    (or at the instant before) is within the integrators' difference of the tolerance."""
    tol = ours["tolerance"]
    closest = min(abs(d - tol) for _, _, d in ours["distances"])
    assert closest > POSITION_TOL, f"an instant is {closest:.2e} m from the {tol} m threshold"


def test_largest_deviation_from_the_route(ours, pinned):
    dev, t = ours["largest_deviation"]
    pinned_dev, pinned_t = pinned["largest_deviation"]
    assert abs(dev - pinned_dev) < POSITION_TOL, (dev, pinned_dev)
    assert abs(t - pinned_t) < TIME_TOL, (t, pinned_t)


def test_smallest_wall_clearance(ours, pinned):
    gap, t, p, _ = ours["smallest_clearance"]
    pinned_gap, pinned_t, pinned_p = pinned["smallest_clearance"]
    assert abs(gap - pinned_gap) < POSITION_TOL, (gap, pinned_gap)
    assert abs(t - pinned_t) < TIME_TOL, (t, pinned_t)
    assert np.max(np.abs(p - np.array(pinned_p))) < POSITION_TOL, (p, pinned_p)


def test_no_contact_and_the_whole_horizon_flown(ours, pinned):
    assert ours["contact"] is None and pinned["contact"] is None
    assert ours["completed"] and pinned["completed"]


def test_the_printed_maze_and_nearest_wall(ours):
    """The text snapshot names the maze's size and the wall nearest at the smallest clearance:
    our parser and wall boxes must agree with both."""
    text = snapshot_text("maze_flight.snap")
    mission = exercise_data("maze_flight.toml")
    _, (nx, ny, _) = parse_maze((DATA / mission["maze"]).read_text(encoding="utf-8"))
    assert f"{nx} × {ny} cells" in text
    wall = ours["smallest_clearance"][3]
    assert f"nearest: {wall}\n" in text, wall
