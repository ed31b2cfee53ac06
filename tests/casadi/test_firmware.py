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

The second step, snapshots/crazyflie_firmware_position_step.json.snap: the same aircraft at rest
at `start`, given one position setpoint `target` with yaw `yaw` (modeAbs for x, y, z and yaw),
flown by controller_pid.c with its position part. Rebuilt here besides the above:
- src/modules/src/controller/position_controller_pid.c: positionController (the yaw-turned body
  frame x_b = x cos ψ + y sin ψ, y_b = -x sin ψ + y cos ψ; position PIDs with outputLimit
  velMax × velMaxOverhead, z fmaxf(zVelMax, 0.5) × velMaxOverhead) and velocityController
  (pitch = -PID(v_b,x), roll = -PID(v_b,y), outputLimit pLimit / rLimit × rpLimitOverhead, then
  constrained to ±pLimit / ±rLimit; thrust = thrustRaw × thrustScale + thrustBase with the vz
  outputLimit UINT16_MAX / 2 / thrustScale (C integer division: 32767 / 1000), at least
  thrustMin, constrained to 0..UINT16_MAX), positionControllerResetAllPID;
- src/utils/src/pid.c: the outputLimit of pidUpdate (constrain after the feed-forward);
- controller_pid.c: per attitude tick the yaw setpoint (modeAbs: the setpoint's yaw), then
  positionController when RATE_DO_EXECUTE(POSITION_RATE, step), then the attitude part (no
  modeDisable: thrust and roll/pitch are the position controller's); the reinitialisation on the
  first tick also resets the position PIDs to the current position and the velocity PIDs to 0.
  The stabilizer step is taken as 0 on the first attitude tick (the pinned run's choice: the
  position controller runs on the first tick and every fifth after). On the aircraft the phase
  is whatever it is when the setpoint arrives (stabilizer.c starts stabilizerStep at 1).
Its gains, limits and rates are crazyflie_firmware.toml's, the file the Rust side reads, so the
check is the same on every machine. That the file's numbers are the firmware's C defaults is a
separate comparison, run by hand against a local mirror of bitcraze/crazyflie-firmware
(platform_defaults_cf2.h, pid.h, stabilizer_types.h and position_controller_pid.c at release
2026.08) when the file is updated for a new release:

    python tests/casadi/test_firmware.py    # from the repository root; needs the mirror

Last run 2026-12-19: every number agrees, every kff is 0, every position and velocity K_d is 0.
"""

import functools
import math
import pathlib
import re
import subprocess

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

# The position step (snapshots/crazyflie_firmware_position_step.json.snap), measured 2026-12-19
# over the 301 pinned samples (3 s). Worst differences:
#   x 1.7e-7 m (t = 3.0 s), y 3.8e-7 m (3.0 s), z 1.2e-7 m (2.43 s),
#   vx 6.6e-7 m/s (2.07 s), vy 1.2e-6 m/s (2.86 s), vz 2.8e-6 m/s (2.73 s),
#   roll 7.2e-5 deg (0.95 s), pitch 6.0e-5 deg (3.0 s), yaw 4.9e-6 deg (1.09 s).
# Over the first 0.1 s they are 4e-10 m, 4e-9 m/s, 6e-7 deg. Not the integrator's: a plain RK4
# at 2 ms and CVODES at reltol 1e-12 agree with each other to two digits and with the above to
# 20 %. Small perturbations (CVODES at reltol 1e-9, or the controller in float64) move them by
# up to: z 4.6e-7 m, vx 9.7e-7 m/s, vz 3.2e-6 m/s, pitch 7.1e-5 deg, and yaw 2.8e-5 deg, the
# firmware's integer casts flipping by a unit here and there. The tolerances are about 5 times
# the worst of all these. They see the int16 cast of the yaw rate PID's output (without it: yaw
# 6.6e-4 deg) and rounding r = roll/2 instead of truncating it (y 6.4e-6 m, vy 2.7e-5 m/s, roll
# 7.0e-4 deg). Far outside them: the position controller's signs (pitch = +PID(vx) or roll =
# +PID(vy) fly off 15 m the wrong way), the yaw-turned frame's sin sign (small, as yaw stays
# under 1°, yet y 3.7 mm and roll 0.33 deg), the position controller called after the attitude
# part instead of before (x 2.4 mm, pitch 0.20 deg), the baro-hold thrust base 38000 (z 2.6 cm).
# Not seen by this step at all, as they never act in it: the position PIDs' outputLimit (their
# outputs stay under 1.0001 m/s, the limit is 1.1), rpLimitOverhead (the ±22° output limit is
# always followed by the ±20° clamp), the vz output limit (|thrustRaw| stays under 11 of
# 32.767: the C integer division is invisible), thrustMin and the 0..65535 clamp (the thrust
# command stays within 43840..46757), and the reset of the position PIDs to the current position
# (with K_d = 0 and zero integrals, prevMeasured is unused). The first hard lean does cap the
# motors at 65535.
POSITION_STEP_TOLS = {
    "x": 2.5e-6, "y": 2.5e-6, "z": 2.5e-6,        # m
    "vx": 2e-5, "vy": 2e-5, "vz": 2e-5,           # m/s
    "roll": 4e-4, "pitch": 4e-4,                  # deg
    "yaw_angle": 1.5e-4,                          # deg
}

CVODES_OPTS = {"reltol": 1e-11, "abstol": 1e-13, "max_num_steps": 100_000}

# Which signs the firmware uses; the teeth check flips one of these to see the test fail.
GYRO_Y_SIGN = -1.0      # controller_pid.c: attitudeControllerCorrectRatePID(.., -sensors->gyro.y, ..)
YAW_OUTPUT_SIGN = -1    # controller_pid.c: control->yaw = -control->yaw
POS_PITCH_SIGN = -1.0   # position_controller_pid.c: attitude->pitch = -runPid(.. vx ..)
POS_ROLL_SIGN = -1.0    # position_controller_pid.c: attitude->roll = -runPid(.. vy ..)
BODY_FRAME_SIN_SIGN = 1.0   # position_controller_pid.c: body x = x cos(yaw) + y sin(yaw), ..

# The firmware's C sources (a local mirror of bitcraze/crazyflie-firmware).
FIRMWARE_GIT_DIR = pathlib.Path("/work/.mirror/bitcraze+crazyflie-firmware/repo")
FIRMWARE_RELEASE = "2026.08"
FIRMWARE_FILES = {
    "cf2": "src/platform/interface/platform_defaults_cf2.h",
    "pid_h": "src/utils/interface/pid.h",
    "stab": "src/modules/interface/stabilizer_types.h",
    "pos_c": "src/modules/src/controller/position_controller_pid.c",
}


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


def constrain(value, lo, hi):
    """num.c: constrain = fminf(maxVal, fmaxf(minVal, value))."""
    return F32(min(F32(hi), max(F32(lo), F32(value))))


class Pid:
    """pid.c: PidObject with pidUpdate and pidReset, no D filter, kff = 0; outputLimit 0 (none)
    unless given (the position controller sets one on its PIDs on every call)."""

    def __init__(self, gains, dt):
        self.kp, self.ki, self.kd = F32(gains["kp"]), F32(gains["ki"]), F32(gains["kd"])
        self.kff = F32(0)
        self.i_limit = F32(gains["integration_limit"])
        self.output_limit = F32(0)   # DEFAULT_PID_OUTPUT_LIMIT
        self.dt = F32(dt)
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
        if self.output_limit != 0:
            output = constrain(output, -self.output_limit, self.output_limit)
        self.prev_measured = measured
        return output


class AttitudeRateMixer:
    """attitude_pid_controller.c's six PIDs at ATTITUDE_RATE, then controller_pid.c's
    control->yaw = -control->yaw and power_distribution_quadrotor.c's legacy mixer and cap."""

    def __init__(self, gains):
        self.dt = F32(F32(1.0) / F32(gains["rates"]["attitude"]))  # ATTITUDE_UPDATE_DT
        att, rate = gains["attitude_pid"], gains["rate_pid"]
        self.roll, self.pitch, self.yaw = (Pid(att[a], self.dt) for a in ("roll", "pitch", "yaw"))
        self.roll_rate, self.pitch_rate, self.yaw_rate = (
            Pid(rate[a], self.dt) for a in ("roll", "pitch", "yaw"))

    def reset(self, roll, pitch, yaw):
        """attitudeControllerResetAllPID: angle PIDs to the current attitude, rate PIDs to 0."""
        self.roll.reset(roll)
        self.pitch.reset(pitch)
        self.yaw.reset(yaw)
        for p in (self.roll_rate, self.pitch_rate, self.yaw_rate):
            p.reset(F32(0))

    def update(self, roll, pitch, yaw, gyro, desired, thrust):
        """Attitude (firmware convention, deg), gyro [deg/s], attitudeDesired (roll, pitch, yaw),
        control->thrust -> PWM m1..m4."""
        gx, gy, gz = (F32(g) for g in gyro)
        self.roll.desired, self.pitch.desired, self.yaw.desired = desired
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


class ControllerPid:
    """controller_pid.c: controllerPid on a legacy setpoint, called once per attitude tick
    (500 Hz), with attitude_pid_controller.c's six PIDs and the legacy mixer and cap."""

    def __init__(self, gains, setpoint):
        self.att = AttitudeRateMixer(gains)
        self.dt = self.att.dt
        self.sp_roll = F32(setpoint["roll"])
        self.sp_pitch = F32(setpoint["pitch"])          # legacy: positive nose up
        self.sp_yaw_rate = F32(setpoint["yaw_rate"])    # setpoint->attitudeRate.yaw
        self.sp_thrust = F32(setpoint["thrust"])
        self.desired_yaw = F32(0)   # static attitude_t attitudeDesired: zero-initialised
        self.first = True           # setpointModeChanged: previous_mode zero-init

    def step(self, roll, pitch, yaw, gyro):
        """State in the firmware's convention (deg, pitch inverted), gyro [deg/s] -> PWM m1..m4."""
        roll, pitch, yaw = F32(roll), F32(pitch), F32(yaw)
        if self.first:   # controllerPidReinitialize
            self.att.reset(roll, pitch, yaw)
            self.first = False
        # yaw in modeVelocity: the setpoint moves; yawMaxDelta is 0 (no clamp)
        self.desired_yaw = cap_angle(F32(self.desired_yaw + F32(self.sp_yaw_rate * self.dt)))
        self.desired_yaw = cap_angle(self.desired_yaw)
        thrust = self.sp_thrust                     # mode.z == modeDisable
        # mode.x/y == modeDisable: attitudeDesired roll/pitch = the setpoint's
        return self.att.update(roll, pitch, yaw, gyro,
                               (self.sp_roll, self.sp_pitch, self.desired_yaw), thrust)


# ---------------------------------------------------------------- the position controller

def firmware_source(path):
    """One file of the firmware release, from the local mirror; None if it is not there."""
    try:
        out = subprocess.run(
            ["git", "--git-dir", str(FIRMWARE_GIT_DIR), "show", f"{FIRMWARE_RELEASE}:{path}"],
            check=True, capture_output=True, text=True)
    except (OSError, subprocess.CalledProcessError):
        return None
    return out.stdout


def c_defines(text):
    """`#define NAME VALUE` lines -> {NAME: [VALUE, ...]} (a name under several #if branches
    has several)."""
    found = {}
    for name, value in re.findall(r"^[ \t]*#define[ \t]+(\w+)[ \t]+([^\n/]+)", text, re.M):
        found.setdefault(name, []).append(value.strip())
    return found


def c_number(token, defines, where):
    """A C literal (`25.0f`, `33.3`, `500`) or a macro naming one, as a float."""
    token = token.strip()
    m = re.fullmatch(r"([-+]?\d+(?:\.\d*)?(?:[eE][-+]?\d+)?)[fF]?", token)
    if m:
        return float(m.group(1))
    if token in defines:
        values = defines[token]
        assert len(values) == 1, f"{token} is defined {len(values)} times in {where}: {values}"
        return c_number(values[0], defines, where)
    raise AssertionError(f"cannot read {token!r} as a number ({where})")


@functools.cache
def firmware_defaults():
    """The firmware's defaults for what the position step uses, read from the C sources of the
    release, as {section: {key: (value, constant, file)}} in the data file's layout (sections
    rates, rate_pid, attitude_pid, position_pid, velocity_pid); None without the mirror."""
    files = {name: firmware_source(path) for name, path in FIRMWARE_FILES.items()}
    if any(text is None for text in files.values()):
        return None
    cf2, pid_h, stab, pos_c = (files[n] for n in ("cf2", "pid_h", "stab", "pos_c"))
    where = {n: FIRMWARE_FILES[n].rsplit("/", 1)[1] for n in FIRMWARE_FILES}
    d_cf2, d_pid, d_stab = c_defines(cf2), c_defines(pid_h), c_defines(stab)

    def cf2_const(name):
        return (c_number(name, d_cf2, where["cf2"]), name, where["cf2"])

    # position_controller_pid.c's file-scope constants: `static [const] float NAME = VALUE;`
    statics = dict(re.findall(r"^static\s+(?:const\s+)?float\s+(\w+)\s*=\s*([^;]+);", pos_c, re.M))

    def pos_static(name):
        assert name in statics, f"{name} not found in {where['pos_c']}"
        return (c_number(statics[name], d_cf2, where["pos_c"]), f"{name} = {statics[name]}",
                where["pos_c"])

    # .thrustBase / .thrustMin in the `this` initialiser, outside CONFIG_CONTROLLER_PID_IMPROVED_
    # BARO_Z_HOLD (not set by any Crazyflie 2.x defconfig; Kconfig: default n)
    base = re.search(r"#else\s*\.thrustBase\s*=\s*(\w+)\s*,", pos_c)
    tmin = re.search(r"\.thrustMin\s*=\s*(\w+)\s*,", pos_c)
    assert base and tmin, f".thrustBase / .thrustMin not found in {where['pos_c']}"
    dt = re.search(r"#define\s+DT\s+\(float\)\(1\.0f/(\w+)\)", pos_c)
    assert dt and dt.group(1) == "POSITION_RATE", f"DT is not 1/POSITION_RATE in {where['pos_c']}"

    def pid(prefix, i_limit):
        return {"kp": cf2_const(prefix + "_KP"), "ki": cf2_const(prefix + "_KI"),
                "kd": cf2_const(prefix + "_KD"), "kff": cf2_const(prefix + "_KFF"),
                "integration_limit": i_limit}

    default_i = (c_number("DEFAULT_PID_INTEGRATION_LIMIT", d_pid, where["pid_h"]),
                 "DEFAULT_PID_INTEGRATION_LIMIT", where["pid_h"])
    vel_max = [cf2_const(f"PID_POS_VEL_{a}_MAX") for a in "XYZ"]

    def rate(name):
        return (c_number(name, d_stab, where["stab"]), name, where["stab"])

    return {
        "rates": {"attitude": rate("ATTITUDE_RATE"), "position": rate("POSITION_RATE"),
                  "main_loop": rate("RATE_MAIN_LOOP")},
        "rate_pid": {a: pid(f"PID_{A}_RATE", cf2_const(f"PID_{A}_RATE_INTEGRATION_LIMIT"))
                     for a, A in (("roll", "ROLL"), ("pitch", "PITCH"), ("yaw", "YAW"))},
        "attitude_pid": {a: pid(f"PID_{A}", cf2_const(f"PID_{A}_INTEGRATION_LIMIT"))
                         for a, A in (("roll", "ROLL"), ("pitch", "PITCH"), ("yaw", "YAW"))},
        "position_pid": {
            **{a: pid(f"PID_POS_{a.upper()}", default_i) for a in "xyz"},
            "velocity_max": (tuple(v[0] for v in vel_max), ", ".join(v[1] for v in vel_max),
                             where["cf2"]),
            "velocity_overhead": pos_static("velMaxOverhead"),
        },
        "velocity_pid": {
            **{a: pid(f"PID_VEL_{a.upper()}", default_i) for a in "xyz"},
            "roll_max": pos_static("rLimit"),
            "pitch_max": pos_static("pLimit"),
            "tilt_overhead": pos_static("rpLimitOverhead"),
            "thrust_base": cf2_const(base.group(1)),
            "thrust_min": cf2_const(tmin.group(1)),
            "thrust_scale": pos_static("thrustScale"),
        },
    }


def defaults_values(tree):
    """firmware_defaults() without the constants' names: plain values."""
    if isinstance(tree, dict):
        return {k: defaults_values(v) for k, v in tree.items()}
    return tree[0]


def position_gains(data_file):
    """What the position step flies with: the data file's rates, PID sets, limits and motors (the
    firmware's defaults, as check_firmware_defaults_match_data_file compares by hand)."""
    data = exercise_data(data_file)
    gains = dict(data)
    gains["rates"] = {**data["rates"], "main_loop": 1000.0}
    return gains


class PositionControllerPid:
    """position_controller_pid.c: positionController and velocityController, called at
    POSITION_RATE, with their six PIDs (pid.c, dt = DT = 1/POSITION_RATE).

    Their derivative filters: PID_POS_XY_FILT_ENABLE etc. are true (platform_defaults.h), so
    pidUpdate sends delta/dt through lpf2pApply into pid->deriv; but every one of these six
    K_d is 0 (the data file says so, and test_the_rebuilt_position_controller_may_leave_out_its_derivative_filters holds it), so outD = 0 * deriv = 0 whatever
    the (finite: a stable biquad fed finite inputs) filter gives, and deriv is used nowhere else:
    the filter changes nothing and is left out. (CONFIG_CONTROLLER_PID_FILTER_ALL, which would
    filter the whole output instead, is off: Kconfig default n, set only in flapper_defconfig.)
    Their iLimit is DEFAULT_PID_INTEGRATION_LIMIT: positionControllerInit calls pidInit, which
    sets it, and never pidSetIntegralLimit. kff 0 for all six."""

    def __init__(self, gains):
        self.dt = F32(F32(1.0) / F32(gains["rates"]["position"]))   # DT
        pp, vp = gains["position_pid"], gains["velocity_pid"]
        self.pid_x, self.pid_y, self.pid_z = (Pid(pp[a], self.dt) for a in "xyz")
        self.pid_vx, self.pid_vy, self.pid_vz = (Pid(vp[a], self.dt) for a in "xyz")
        self.x_vel_max, self.y_vel_max, self.z_vel_max = (F32(v) for v in pp["velocity_max"])
        self.vel_max_overhead = F32(pp["velocity_overhead"])
        self.r_limit, self.p_limit = F32(vp["roll_max"]), F32(vp["pitch_max"])
        self.rp_limit_overhead = F32(vp["tilt_overhead"])
        self.thrust_scale = F32(vp["thrust_scale"])
        # uint16_t thrustBase, thrustMin (initialised from float macros)
        assert float(vp["thrust_base"]).is_integer() and float(vp["thrust_min"]).is_integer()
        self.thrust_base = F32(int(vp["thrust_base"]))
        self.thrust_min = F32(int(vp["thrust_min"]))

    def reset_all(self, x, y, z):
        """positionControllerResetAllPID(x, y, z)."""
        self.pid_x.reset(x)
        self.pid_y.reset(y)
        self.pid_z.reset(z)
        for p in (self.pid_vx, self.pid_vy, self.pid_vz):
            p.reset(F32(0))

    @staticmethod
    def run_pid(measured, pid, setpoint):
        pid.desired = F32(setpoint)
        return pid.update(measured, False)

    @staticmethod
    def yaw_cos_sin(yaw):
        a = F32(F32(F32(yaw) * F32(math.pi)) / F32(180))   # yaw * (float)M_PI / 180.0f
        return F32(np.cos(a)), F32(BODY_FRAME_SIN_SIGN) * F32(np.sin(a))

    def position(self, target, position, velocity, yaw):
        """positionController on a position setpoint (mode x, y, z modeAbs) -> thrust, roll,
        pitch of attitudeDesired (firmware convention: pitch positive nose up)."""
        self.pid_x.output_limit = F32(self.x_vel_max * self.vel_max_overhead)
        self.pid_y.output_limit = F32(self.y_vel_max * self.vel_max_overhead)
        self.pid_z.output_limit = F32(max(self.z_vel_max, F32(0.5)) * self.vel_max_overhead)
        c, s = self.yaw_cos_sin(yaw)
        sx, sy, sz = (F32(v) for v in target)
        px, py, pz = (F32(v) for v in position)
        setp_body_x = F32(F32(sx * c) + F32(sy * s))
        setp_body_y = F32(F32(-sx * s) + F32(sy * c))
        state_body_x = F32(F32(px * c) + F32(py * s))
        state_body_y = F32(F32(-px * s) + F32(py * c))
        v_sp = (self.run_pid(state_body_x, self.pid_x, setp_body_x),
                self.run_pid(state_body_y, self.pid_y, setp_body_y),
                self.run_pid(pz, self.pid_z, sz))
        return self.velocity(v_sp, velocity, yaw)

    def velocity(self, v_sp, velocity, yaw):
        """velocityController."""
        self.pid_vx.output_limit = F32(self.p_limit * self.rp_limit_overhead)
        self.pid_vy.output_limit = F32(self.r_limit * self.rp_limit_overhead)
        # (UINT16_MAX / 2 / thrustScale): 65535 / 2 is C integer division, 32767
        self.pid_vz.output_limit = F32(F32(65535 // 2) / self.thrust_scale)
        c, s = self.yaw_cos_sin(yaw)
        vx, vy, vz = (F32(v) for v in velocity)
        body_vx = F32(F32(vx * c) + F32(vy * s))
        body_vy = F32(F32(-vx * s) + F32(vy * c))
        pitch = F32(POS_PITCH_SIGN) * self.run_pid(body_vx, self.pid_vx, v_sp[0])
        roll = F32(POS_ROLL_SIGN) * self.run_pid(body_vy, self.pid_vy, v_sp[1])
        roll = constrain(roll, -self.r_limit, self.r_limit)
        pitch = constrain(pitch, -self.p_limit, self.p_limit)
        thrust_raw = self.run_pid(vz, self.pid_vz, v_sp[2])
        thrust = F32(F32(thrust_raw * self.thrust_scale) + self.thrust_base)
        if thrust < self.thrust_min:
            thrust = self.thrust_min
        thrust = constrain(thrust, F32(0), F32(65535))
        return thrust, roll, pitch


class ControllerPidPosition:
    """controller_pid.c: controllerPid on one position setpoint (mode x, y, z modeAbs, yaw
    modeAbs at `yaw` [deg]), called once per attitude tick: the yaw setpoint, then
    positionController when RATE_DO_EXECUTE(POSITION_RATE), then the attitude part. The tick
    counter is the stabilizer's at the main loop rate, 0 on the first attitude tick (so the
    position controller runs on the first tick and on every fifth after)."""

    def __init__(self, gains, target, yaw):
        self.att = AttitudeRateMixer(gains)
        self.pos = PositionControllerPid(gains)
        rates = gains["rates"]
        self.main_per_att = round(rates["main_loop"] / rates["attitude"])
        self.main_per_pos = round(rates["main_loop"] / rates["position"])
        self.target = target
        self.sp_yaw = F32(yaw)
        self.tick = 0
        self.first = True           # setpointModeChanged: previous_mode zero-init
        self.desired = [F32(0), F32(0), F32(0)]   # static attitudeDesired
        self.actuator_thrust = F32(0)             # static actuatorThrust
        self.log = []               # (thrust, desired roll, desired pitch) per tick

    def step(self, state):
        """The 12-state (ours) -> PWM m1..m4, through the firmware's state_t and gyro."""
        phi, theta, psi = np.degrees(state[6:9])
        roll, pitch, yaw = F32(phi), F32(-theta), F32(psi)   # firmware pitch: nose up
        if self.first:   # controllerPidReinitialize
            self.pos.reset_all(*state[0:3])
            self.att.reset(roll, pitch, yaw)
            self.desired[0], self.desired[1] = roll, pitch
            self.first = False
        stabilizer_step = self.tick * self.main_per_att
        # yaw modeAbs
        self.desired[2] = cap_angle(cap_angle(self.sp_yaw))
        if stabilizer_step % self.main_per_pos == 0:   # RATE_DO_EXECUTE(POSITION_RATE, ..)
            self.actuator_thrust, self.desired[0], self.desired[1] = self.pos.position(
                self.target, state[0:3], state[3:6], yaw)
        # mode.z, x, y modeAbs: neither the thrust nor roll/pitch is taken from the setpoint
        pwm = self.att.update(roll, pitch, yaw, np.degrees(state[9:12]), tuple(self.desired),
                              self.actuator_thrust)
        # control->thrust == 0 would reinitialise and cut the motors: never, thrust >= thrustMin
        assert self.actuator_thrust != 0
        self.log.append((float(self.actuator_thrust), float(self.desired[0]),
                         float(self.desired[1])))
        self.tick += 1
        return pwm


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


def fly(pinned, gains, law, duration):
    """The aircraft of `pinned` (its vehicle and thrust map; the motor lag of `gains`) flown by
    `law` (the 12-state -> PWM m1..m4) at the attitude rate; the state after every tick, from
    t = 0, and the PWMs."""
    vehicle = exercise_data(pinned["vehicle"])
    fw = exercise_data(pinned["thrust_map"])["firmware"]
    dt = 1.0 / gains["rates"]["attitude"]
    alpha = 1.0 - math.exp(-dt / gains["motors"]["time_constant"])
    k = vehicle["thrust_coefficient"]

    x, u, rhs = rigid_body(vehicle)
    step = ca.integrator("tick", "cvodes", {"x": x, "p": u, "ode": rhs}, 0.0, dt, CVODES_OPTS)

    state = np.zeros(12)
    state[0:3] = pinned["start"]
    n = round(duration / dt)
    states = [state.copy()]
    omega = None
    pwms = []
    for _ in range(n):
        pwm = law(state)
        pwms.append(pwm)
        cmd = np.empty(4)
        for i, pi in enumerate(pwm):
            s = min(max(pi, 0), 65535) / 65535.0
            cmd[i] = math.sqrt(max(fw["a"] * s * s + fw["b"] * s, 0.0) / k)
        omega = cmd.copy() if omega is None else omega + alpha * (cmd - omega)
        state = np.array(step(x0=state, p=omega)["xf"]).ravel()
        states.append(state.copy())
    return np.array(states), np.array(pwms), dt


def simulate(pinned):
    """The step, ticked at 500 Hz; the state after every tick, from t = 0."""
    gains = exercise_data(pinned["firmware"])
    ctrl = ControllerPid(gains, pinned["setpoint"])

    def law(state):
        phi, theta, psi = np.degrees(state[6:9])
        return ctrl.step(phi, -theta, psi, np.degrees(state[9:12]))

    return fly(pinned, gains, law, pinned["duration"])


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


# ---------------------------------------------------------------- the position controller's step

def simulate_position(pinned):
    """The position step: the position/velocity PIDs at 100 Hz, attitude/rate at 500 Hz."""
    gains = position_gains(pinned["firmware"])
    ctrl = ControllerPidPosition(gains, pinned["target"], pinned["yaw"])
    states, pwms, dt = fly(pinned, gains, ctrl.step, pinned["duration"])
    return states, pwms, np.array(ctrl.log), dt


@pytest.fixture(scope="module")
def position_run():
    pinned = snapshot_json("crazyflie_firmware_position_step")
    states, pwms, log, dt = simulate_position(pinned)
    every = round(0.01 / dt)
    assert len(pinned["times"]) == len(states[::every]), "pinned sample count"
    return pinned, states[::every], pwms, log, dt


def position_channels(samples):
    """Our samples in the position step's pinned channels' units."""
    return {
        "x": samples[:, 0], "y": samples[:, 1], "z": samples[:, 2],
        "vx": samples[:, 3], "vy": samples[:, 4], "vz": samples[:, 5],
        "roll": np.degrees(samples[:, 6]),
        "pitch": np.degrees(samples[:, 7]),
        "yaw_angle": np.degrees(samples[:, 8]),
    }


def test_position_sample_times(position_run):
    pinned, samples, _, _, _ = position_run
    assert np.allclose(pinned["times"], 0.01 * np.arange(len(samples)), atol=1e-9)
    assert np.allclose(samples[0, 0:3], pinned["start"])
    assert pinned["yaw"] == 0.0 and np.all(samples[0, 3:] == 0)   # at rest, level, yaw 0


def test_the_rebuilt_position_controller_may_leave_out_its_derivative_filters():
    """The rebuilt controller drops the position and velocity PIDs' D filters, right only while
    their K_d are 0 in the data file (the firmware's defaults, compared by hand)."""
    data = exercise_data("crazyflie_firmware.toml")
    for section in ("position_pid", "velocity_pid"):
        for axis in ("x", "y", "z"):
            assert data[section][axis]["kd"] == 0.0, f"[{section}] {axis}.kd is not 0: its D filter matters"


def check_firmware_defaults_match_data_file():
    """crazyflie_firmware.toml's [rates], [rate_pid], [attitude_pid], [position_pid] and
    [velocity_pid] are the firmware's C defaults (compared as the firmware's floats). Run by hand
    (see the module's docstring): it needs the local firmware mirror."""
    c = firmware_defaults()
    assert c is not None, f"no firmware mirror at {FIRMWARE_GIT_DIR} (release {FIRMWARE_RELEASE})"
    data = exercise_data("crazyflie_firmware.toml")
    failures = []

    def same(a, b):
        a, b = np.atleast_1d(np.asarray(a, float)), np.atleast_1d(np.asarray(b, float))
        return a.shape == b.shape and np.array_equal(a.astype(F32), b.astype(F32))

    for section in ("rates", "rate_pid", "attitude_pid", "position_pid", "velocity_pid"):
        for key, ours in data[section].items():
            entries = ours.items() if isinstance(ours, dict) else [(None, ours)]
            for sub, value in entries:
                name = f"[{section}] {key}" + (f".{sub}" if sub else "")
                fw = c[section].get(key)
                fw = fw.get(sub) if sub and isinstance(fw, dict) else fw
                if fw is None:
                    failures.append(f"{name}: no firmware constant read for it")
                elif not same(value, fw[0]):
                    failures.append(f"{name} = {value} in crazyflie_firmware.toml, but the "
                                    f"firmware's {fw[1]} ({fw[2]}) is {fw[0]}")
    # what the data file leaves out and the rebuilt controller assumes: every kff is 0, and the
    # six position/velocity PIDs have kd = 0 (which makes their D filters irrelevant)
    for section in ("rate_pid", "attitude_pid", "position_pid", "velocity_pid"):
        for key, pid in c[section].items():
            if isinstance(pid, dict) and pid["kff"][0] != 0:
                failures.append(f"{pid['kff'][1]} is {pid['kff'][0]}, not 0")
            if section in ("position_pid", "velocity_pid") and isinstance(pid, dict) \
                    and pid["kd"][0] != 0:
                failures.append(f"{pid['kd'][1]} is {pid['kd'][0]}, not 0: its D filter matters")
    assert not failures, "data file against firmware source:\n  " + "\n  ".join(failures)


def test_position_step_matches_pinned(position_run):
    pinned, samples, _, _, _ = position_run
    ours = position_channels(samples)
    failures = []
    for name, tol in POSITION_STEP_TOLS.items():
        theirs = np.asarray(pinned[name], float)
        err = np.abs(ours[name] - theirs)
        i = int(np.argmax(err))
        if not err[i] <= tol:
            failures.append(
                f"{name} at t = {pinned['times'][i]:.3f} s: ours {ours[name][i]:.9f}, "
                f"pinned {theirs[i]:.9f} (difference {err[i]:.3g}, tolerance {tol})")
    assert not failures, "position step differs from the pinned one:\n  " + "\n  ".join(failures)


def test_position_step_physics(position_run):
    """Plain physics of our own run: it flies to the target, tilted no more than the limit,
    leaning the way it goes."""
    pinned, samples, pwms, log, dt = position_run
    ours = position_channels(samples)
    target = np.asarray(pinned["target"], float)
    # it ends near the target (z still climbing the last centimetres on the z integral), slowly
    end = samples[-1]
    assert np.all(np.abs(end[0:3] - target) < 0.03), ("end position", end[0:3], target)
    assert np.all(np.abs(end[3:6]) < 0.05), ("end velocity", end[3:6])
    # and got there in time: within 5 cm of the target in x and y by 2 s
    i2 = int(round(2.0 / 0.01))
    assert np.all(np.abs(samples[i2, 0:2] - target[0:2]) < 0.05), samples[i2, 0:2]
    # the tilt asked for never exceeds the 20° limit, nor does the tilt flown
    limit = exercise_data(pinned["firmware"])["velocity_pid"]["roll_max"]
    assert np.abs(log[:, 1:3]).max() <= limit, np.abs(log[:, 1:3]).max()
    assert max(np.abs(ours["roll"]).max(), np.abs(ours["pitch"]).max()) <= limit
    # the first move: nose down (θ > 0) to go +x, left side down (φ < 0) to go +y, and the
    # velocities follow the same signs
    assert ours["pitch"][1] > 0 and ours["roll"][1] < 0, (ours["pitch"][1], ours["roll"][1])
    assert np.argmax(np.abs(ours["pitch"]) > 1) == np.argmax(ours["pitch"] > 1)
    assert np.argmax(np.abs(ours["roll"]) > 1) == np.argmax(ours["roll"] < -1)
    assert ours["vx"][20] > 0 and ours["vy"][20] > 0 and ours["vz"][50] > 0
    # yaw held near 0 (it is knocked 0.84° off in the first hard lean) and back within 0.05°
    assert np.abs(ours["yaw_angle"]).max() < 1.5, np.abs(ours["yaw_angle"]).max()
    assert abs(ours["yaw_angle"][-1]) < 0.05, ours["yaw_angle"][-1]
    # the thrust command stays within [thrustMin, 65535]
    vp = exercise_data(pinned["firmware"])["velocity_pid"]
    assert log[:, 0].min() >= vp["thrust_min"] and log[:, 0].max() <= 65535


if __name__ == "__main__":
    check_firmware_defaults_match_data_file()
    print(f"crazyflie_firmware.toml agrees with the firmware's C defaults at {FIRMWARE_RELEASE}")
