"""Hardware chapter cross-check: the Crazyflie firmware's PID attitude controller in the loop,
rebuilt here from the firmware's C sources, against the step pinned in
snapshots/crazyflie_firmware_step.json.snap.

Taken from the Rust side: the data files the example reads (crazyflie_firmware.toml for the
gains and the motor lag, crazyflie-with-markers.toml for the airframe, thrust_pwm.toml's
[firmware] map from PWM to thrust) and the pinned answer. Nothing here is read from src/.
Rebuilt here, from Bitcraze crazyflie-firmware release 2026.08:
- src/utils/src/pid.c: pidUpdate (derivative on the measurement, integral clamped to iLimit,
  output limit 0 = none, no D filter: ATTITUDE_LPF_ENABLE and ATTITUDE_RATE_LPF_ENABLE are false
  in platform_defaults.h) and pidReset;
- src/modules/src/controller/controller_pid.c: controllerPid on a legacy setpoint (roll and
  pitch modeAbs, yaw modeVelocity, x, y, z modeDisable: thrust passed through), the
  reinitialisation on the first tick's mode change (attitude PIDs reset to the current
  attitude, rate PIDs to 0, attitudeDesired roll/pitch to the current ones), the yaw setpoint
  moved by yaw_rate·dt each tick (the pinned yaw_rate taken as setpoint->attitudeRate.yaw, i.e.
  after crtp_commander_rpyt.c's inversion of the legacy packet's yaw) and capped to ±180°
  (YAW_MAX_DELTA is 0: no clamp), the rate loop fed -gyro.y, and control->yaw = -control->yaw;
- src/modules/src/controller/attitude_pid_controller.c: saturateSignedInt16 (a C cast: it
  truncates toward zero), only pidYaw is a yaw angle;
- src/modules/src/power_distribution_quadrotor.c: powerDistributionLegacy (r = roll/2 and
  p = pitch/2 truncated to int16, the sums in float truncated to int32) and powerDistributionCap
  (the highest motor brought down to 65535 and the others by as much; idle thrust 0). The
  battery compensation of stabilizer.c between the two is left out (a simulated aircraft);
- src/modules/interface/stabilizer_types.h: ATTITUDE_RATE 500 Hz, attitude in degrees with
  pitch inverted (firmware pitch = -θ), gyro in deg/s.
The controller runs in numpy.float32, as the firmware does (the int16 truncations matter).
The aircraft: each motor's PWM p gives T = a (p/65535)² + b (p/65535) per rotor, a rotor speed
sqrt(T/k) commanded, followed with a first-order lag ω ← ω + (1 − e^(−dt/τ))(ω_cmd − ω) once
per 2 ms tick (starting at the first tick's command); the 12-state Newton–Euler model (ENU,
ZYX Euler angles, body rates) written in CasADi and integrated over each tick by CVODES with the
rotor speeds held.
"""

import math

import casadi as ca
import numpy as np
import pytest

from pinned import exercise_data, snapshot_json

F32 = np.float32

# Tolerances, from the differences measured 2026-12-19 (CVODES at reltol 1e-11 here against the
# Rust side's RK4 at 2 ms). Measured worst differences over the 101 pinned samples:
#   roll 5.6e-5 deg (t = 0.75 s), pitch 3.2e-6 deg, yaw 1.7e-5 deg,
#   rate_x 1.5e-3 deg/s (t = 0.64 s), rate_y 2.3e-4 deg/s, rate_z 2.7e-4 deg/s, z 5.5e-8 m.
# They are not the integrator's: a plain RK4 at 2 ms on this file's model gives the same
# differences to two digits. Over the first 0.1 s they are 1e-9 to 4e-6 (a bias of ~1e-7
# relative in the rates, float32 rounding somewhere on one side); later the firmware's int16 and
# int32 truncations flip by one unit here and there and the runs part a little further
# (CVODES at reltol 1e-9 against 1e-12 differs by as much, 1.6e-3 deg/s). The tolerances are
# about 5 times the measured worst: room for a few more flips on another machine, and tight
# enough to see the firmware's integer casts (rounding r = roll/2 instead of truncating it moves
# z by 1.3e-6 m and roll by 2.2e-4 deg; the PID outputs passed on without their int16 cast
# move z by 8e-5 m). They do NOT tell float32 from float64 in the controller (float64
# measured: yaw 4.7e-5 deg, the rest as above). A sign or a gain error is far outside them (dropping the minus on gyro y: the
# roll runs away by hundreds of degrees).
ANGLE_TOL = 3e-4   # deg
RATE_TOL = 6e-3    # deg/s
Z_TOL = 3e-7       # m

CVODES_OPTS = {"reltol": 1e-11, "abstol": 1e-13, "max_num_steps": 100_000}

# Which signs the firmware uses; the teeth check flips one of these to see the test fail.
GYRO_Y_SIGN = -1.0      # controller_pid.c: attitudeControllerCorrectRatePID(.., -sensors->gyro.y, ..)
YAW_OUTPUT_SIGN = -1    # controller_pid.c: control->yaw = -control->yaw


# ---------------------------------------------------------------- the firmware, in float32

def c_int(x):
    """A C cast of a float to an integer type: truncation toward zero."""
    return int(math.trunc(float(x)))


def saturate_signed_int16(x):
    """attitude_pid_controller.c: saturateSignedInt16."""
    if x > F32(32767):
        return 32767
    if x < F32(-32767):
        return -32767
    return c_int(x)


def cap_angle(a):
    """controller_pid.c: capAngle."""
    while a > F32(180):
        a = F32(a - F32(360))
    while a < F32(-180):
        a = F32(a + F32(360))
    return a


class Pid:
    """pid.c: PidObject with pidUpdate and pidReset, no D filter, no output limit, kff = 0."""

    def __init__(self, gains, dt):
        self.kp, self.ki, self.kd = F32(gains["kp"]), F32(gains["ki"]), F32(gains["kd"])
        self.kff = F32(0)
        self.i_limit = F32(gains["integration_limit"])
        self.dt = dt
        self.desired = F32(0)
        self.reset(F32(0))

    def reset(self, actual):
        self.error = F32(0)
        self.prev_measured = F32(actual)
        self.integ = F32(0)
        self.deriv = F32(0)

    def update(self, measured, is_yaw_angle):
        measured = F32(measured)
        self.error = F32(self.desired - measured)
        if is_yaw_angle:
            if self.error > F32(180):
                self.error = F32(self.error - F32(360))
            elif self.error < F32(-180):
                self.error = F32(self.error + F32(360))
        output = F32(F32(0) + F32(self.kp * self.error))
        delta = F32(-F32(measured - self.prev_measured))
        if is_yaw_angle:
            if delta > F32(180):
                delta = F32(delta - F32(360))
            elif delta < F32(-180):
                delta = F32(delta + F32(360))
        self.deriv = F32(delta / self.dt)
        output = F32(output + F32(self.kd * self.deriv))
        self.integ = F32(self.integ + F32(self.error * self.dt))
        if self.i_limit != 0:
            self.integ = F32(min(max(self.integ, -self.i_limit), self.i_limit))
        output = F32(output + F32(self.ki * self.integ))
        output = F32(output + F32(self.kff * self.desired))
        self.prev_measured = measured
        return output


class ControllerPid:
    """controller_pid.c: controllerPid on a legacy setpoint, called once per attitude tick
    (500 Hz), with attitude_pid_controller.c's six PIDs and the legacy mixer and cap."""

    def __init__(self, gains, setpoint):
        self.dt = F32(F32(1.0) / F32(gains["rates"]["attitude"]))  # ATTITUDE_UPDATE_DT
        att, rate = gains["attitude_pid"], gains["rate_pid"]
        self.roll, self.pitch, self.yaw = (Pid(att[a], self.dt) for a in ("roll", "pitch", "yaw"))
        self.roll_rate, self.pitch_rate, self.yaw_rate = (
            Pid(rate[a], self.dt) for a in ("roll", "pitch", "yaw"))
        self.sp_roll = F32(setpoint["roll"])
        self.sp_pitch = F32(setpoint["pitch"])          # legacy: positive nose up
        self.sp_yaw_rate = F32(setpoint["yaw_rate"])    # setpoint->attitudeRate.yaw
        self.sp_thrust = F32(setpoint["thrust"])
        self.desired_yaw = F32(0)   # static attitude_t attitudeDesired: zero-initialised
        self.first = True           # setpointModeChanged: previous_mode zero-init

    def step(self, roll, pitch, yaw, gyro):
        """State in the firmware's convention (deg, pitch inverted), gyro [deg/s] -> PWM m1..m4."""
        roll, pitch, yaw = F32(roll), F32(pitch), F32(yaw)
        gx, gy, gz = (F32(g) for g in gyro)
        if self.first:   # controllerPidReinitialize
            self.roll.reset(roll)
            self.pitch.reset(pitch)
            self.yaw.reset(yaw)
            for p in (self.roll_rate, self.pitch_rate, self.yaw_rate):
                p.reset(F32(0))
            self.first = False
        # yaw in modeVelocity: the setpoint moves; yawMaxDelta is 0 (no clamp)
        self.desired_yaw = cap_angle(F32(self.desired_yaw + F32(self.sp_yaw_rate * self.dt)))
        self.desired_yaw = cap_angle(self.desired_yaw)
        thrust = self.sp_thrust                     # mode.z == modeDisable
        # mode.x/y == modeDisable: attitudeDesired roll/pitch = the setpoint's
        self.roll.desired, self.pitch.desired, self.yaw.desired = (
            self.sp_roll, self.sp_pitch, self.desired_yaw)
        rate_roll = self.roll.update(roll, False)
        rate_pitch = self.pitch.update(pitch, False)
        rate_yaw = self.yaw.update(yaw, True)
        self.roll_rate.desired, self.pitch_rate.desired, self.yaw_rate.desired = (
            rate_roll, rate_pitch, rate_yaw)
        out_roll = saturate_signed_int16(self.roll_rate.update(gx, False))
        out_pitch = saturate_signed_int16(self.pitch_rate.update(F32(GYRO_Y_SIGN) * gy, False))
        out_yaw = saturate_signed_int16(self.yaw_rate.update(gz, False))
        out_yaw = YAW_OUTPUT_SIGN * out_yaw        # int16 negation (never -32768: saturated)
        # power_distribution_quadrotor.c: powerDistributionLegacy
        r = c_int(F32(F32(out_roll) / F32(2)))
        p = c_int(F32(F32(out_pitch) / F32(2)))
        y = F32(out_yaw)
        r, p = F32(r), F32(p)
        m = [
            c_int(F32(F32(F32(thrust - r) + p) + y)),
            c_int(F32(F32(F32(thrust - r) - p) - y)),
            c_int(F32(F32(F32(thrust + r) - p) + y)),
            c_int(F32(F32(F32(thrust + r) + p) - y)),
        ]
        # powerDistributionCap, idle thrust 0
        reduction = max(max(m) - 65535, 0)
        return [max(mi - reduction, 0) for mi in m]


# ---------------------------------------------------------------- the aircraft, in CasADi

def rigid_body(v):
    """ẋ of x = [p (world), v (world), φ θ ψ, ω (body)] with rotor speeds u, from the vehicle."""
    x = ca.SX.sym("x", 12)
    u = ca.SX.sym("u", 4)
    m, g = v["mass"], v["gravity"]
    k, L, b = v["thrust_coefficient"], v["arm_length"], v["drag_torque_coefficient"]
    J = ca.diag(ca.DM(v["inertia"]))
    vel, (phi, theta, psi), w = x[3:6], (x[6], x[7], x[8]), x[9:12]
    thrusts = k * u**2
    tau = ca.SX.zeros(3)
    for i, rotor in enumerate(v["rotor"]):
        a = math.radians(rotor["arm_angle"])
        s = {"counter-clockwise": 1.0, "clockwise": -1.0}[rotor["spin"]]
        r_i = ca.DM([L * math.cos(a), L * math.sin(a), 0.0])
        tau += ca.cross(r_i, ca.vertcat(0, 0, thrusts[i])) + ca.vertcat(0, 0, -s * b * u[i] ** 2)
    cx, sx, cy, sy, cz, sz = (ca.cos(phi), ca.sin(phi), ca.cos(theta), ca.sin(theta),
                              ca.cos(psi), ca.sin(psi))
    Rx = ca.vertcat(ca.horzcat(1, 0, 0), ca.horzcat(0, cx, -sx), ca.horzcat(0, sx, cx))
    Ry = ca.vertcat(ca.horzcat(cy, 0, sy), ca.horzcat(0, 1, 0), ca.horzcat(-sy, 0, cy))
    Rz = ca.vertcat(ca.horzcat(cz, -sz, 0), ca.horzcat(sz, cz, 0), ca.horzcat(0, 0, 1))
    R = Rz @ Ry @ Rx
    drag = ca.diag(ca.DM(v["linear_drag"]))
    acc = (R @ ca.vertcat(0, 0, ca.sum1(thrusts)) - drag @ vel) / m - ca.vertcat(0, 0, g)
    pq, qq, rq = w[0], w[1], w[2]
    euler_rates = ca.vertcat(
        pq + (qq * sx + rq * cx) * ca.tan(theta),
        qq * cx - rq * sx,
        (qq * sx + rq * cx) / cy,
    )
    wdot = ca.solve(J, tau - ca.cross(w, J @ w))
    return x, u, ca.vertcat(vel, acc, euler_rates, wdot)


def simulate(pinned, gyro_y_sign=None):
    """The step, ticked at 500 Hz; the state after every tick, from t = 0."""
    gains = exercise_data(pinned["firmware"])
    vehicle = exercise_data(pinned["vehicle"])
    fw = exercise_data(pinned["thrust_map"])["firmware"]
    dt = 1.0 / gains["rates"]["attitude"]
    alpha = 1.0 - math.exp(-dt / gains["motors"]["time_constant"])
    k = vehicle["thrust_coefficient"]

    x, u, rhs = rigid_body(vehicle)
    step = ca.integrator("tick", "cvodes", {"x": x, "p": u, "ode": rhs}, 0.0, dt, CVODES_OPTS)

    ctrl = ControllerPid(gains, pinned["setpoint"])
    state = np.zeros(12)
    state[0:3] = pinned["start"]
    n = round(pinned["duration"] / dt)
    states = [state.copy()]
    omega = None
    pwms = []
    for _ in range(n):
        phi, theta, psi = np.degrees(state[6:9])
        pwm = ctrl.step(phi, -theta, psi, np.degrees(state[9:12]))
        pwms.append(pwm)
        cmd = np.empty(4)
        for i, pi in enumerate(pwm):
            s = min(max(pi, 0), 65535) / 65535.0
            cmd[i] = math.sqrt(max(fw["a"] * s * s + fw["b"] * s, 0.0) / k)
        omega = cmd.copy() if omega is None else omega + alpha * (cmd - omega)
        state = np.array(step(x0=state, p=omega)["xf"]).ravel()
        states.append(state.copy())
    return np.array(states), np.array(pwms), dt


@pytest.fixture(scope="module")
def run():
    pinned = snapshot_json("crazyflie_firmware_step")
    states, pwms, dt = simulate(pinned)
    every = round(0.01 / dt)
    assert len(pinned["times"]) == len(states[::every]), "pinned sample count"
    return pinned, states[::every], pwms, dt


def channels(samples):
    """Our samples in the pinned channels' units."""
    return {
        "roll": np.degrees(samples[:, 6]),
        "pitch": np.degrees(samples[:, 7]),
        "yaw": np.degrees(samples[:, 8]),
        "rate_x": np.degrees(samples[:, 9]),
        "rate_y": np.degrees(samples[:, 10]),
        "rate_z": np.degrees(samples[:, 11]),
        "z": samples[:, 2],
    }


def test_sample_times(run):
    pinned, samples, _, _ = run
    assert np.allclose(pinned["times"], 0.01 * np.arange(len(samples)), atol=1e-9)
    assert np.allclose(samples[0, 0:3], pinned["start"])


def test_firmware_step_matches_pinned(run):
    pinned, samples, _, _ = run
    ours = channels(samples)
    tols = {"roll": ANGLE_TOL, "pitch": ANGLE_TOL, "yaw": ANGLE_TOL, "rate_x": RATE_TOL,
            "rate_y": RATE_TOL, "rate_z": RATE_TOL, "z": Z_TOL}
    failures = []
    for name, tol in tols.items():
        theirs = np.asarray(pinned[name], float)
        err = np.abs(ours[name] - theirs)
        i = int(np.argmax(err))
        if not err[i] <= tol:
            failures.append(
                f"{name} at t = {pinned['times'][i]:.3f} s: ours {ours[name][i]:.9f}, "
                f"pinned {theirs[i]:.9f} (difference {err[i]:.3g}, tolerance {tol})")
    assert not failures, "firmware step differs from the pinned one:\n  " + "\n  ".join(failures)


def test_step_physics(run):
    """Plain physics of our own run: the step goes where the setpoint asks."""
    pinned, samples, pwms, dt = run
    sp = pinned["setpoint"]
    ours = channels(samples)
    # the setpoint's thrust nearly holds the aircraft up at hover: 4 T(p) ≈ m g within 0.5 %
    v = exercise_data(pinned["vehicle"])
    fw = exercise_data(pinned["thrust_map"])["firmware"]
    s = sp["thrust"] / 65535.0
    assert abs(4 * (fw["a"] * s * s + fw["b"] * s) / (v["mass"] * v["gravity"]) - 1) < 5e-3
    # roll ends near the asked roll; the legacy pitch -5° (nose down) is our θ = +5°
    assert abs(ours["roll"][-1] - sp["roll"]) < 1.5, ("roll", ours["roll"][-1])
    assert abs(ours["pitch"][-1] + sp["pitch"]) < 1.0, ("pitch", ours["pitch"][-1])
    # the yaw advances at about the asked rate over the last half second
    half = len(samples) // 2
    span = pinned["times"][-1] - pinned["times"][half]
    yaw_rate = (ours["yaw"][-1] - ours["yaw"][half]) / span
    assert abs(yaw_rate - sp["yaw_rate"]) < 0.15 * abs(sp["yaw_rate"]), ("yaw rate", yaw_rate)
    # tilted, the same thrust no longer holds it: it sinks
    assert ours["z"][-1] < pinned["start"][2], ("z", ours["z"][-1])
    # and no motor was capped or cut off
    assert pwms.max() < 65535 and pwms.min() > 0, (pwms.min(), pwms.max())
