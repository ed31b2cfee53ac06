//! One place for the conventions between our frame and a real Crazyflie: what we mean by φ, θ,
//! ψ̇; what Bitcraze's Rust library puts on the radio for `setpoint_rpyt`; what the firmware makes
//! of it. Each step is written as its source does it, so that the tests below can follow a
//! command across both boundaries and state what the aircraft does with it.
//!
//! ```text
//! ours (ENU world, body x forward, y left, z up; right-handed angles)
//!   φ > 0  right side down        θ > 0  nose down (accelerates +x)     ψ̇ > 0  counter-clockwise
//!     │  to_setpoint (setpoint.rs): degrees, limits, thrust → PWM
//!     ▼
//! crazyflie-lib 0.8.2  Commander::setpoint_rpyt(roll, pitch, yawrate, thrust)
//!   src/subsystems/commander.rs, lines 96–102: the packet is (roll, −pitch, yawrate, thrust),
//!   "Pitch is negated for compatibility with crazyflie-lib-python" (cflib's send_setpoint does
//!   the same, commander.py line 96); port 3 (commander), channel 0; 3 × f32 + u16, little endian
//!     │  radio
//!     ▼
//! crazyflie-firmware 2026.08  src/modules/src/crtp_commander_rpyt.c (default modes: roll and
//!   pitch ANGLE, yaw RATE)
//!   attitude.roll = values->roll; attitude.pitch = values->pitch;            (lines 194, 204)
//!   attitudeRate.yaw = -values->yaw;  // "legacy rate input is inverted"    (lines 214–215,
//!                                        since commit f31693b6, 2018-06-22, first in 2018.10)
//!   thrust = 0 while locked or below MIN_THRUST 1000, capped at MAX_THRUST 60000 (135–138);
//!   the lock opens on a packet with thrust 0 (125–130)
//!     │
//!     ▼
//! the firmware's attitude, in its legacy body frame ("pitch is inverted", stabilizer_types.h
//!   line 178; the Kalman estimator logs pitch = −θ, kalman_core.c 804–807): roll = φ,
//!   pitch = −θ (positive nose up), yaw rate = ψ̇ (counter-clockwise, controller_pid.c line 88).
//!   Its own velocity loop (controller/position_controller_pid.c, lines 251–252) asks for
//!   pitch = −PID(v_x), roll = −PID(v_y): to go forward a negative pitch, to go left a negative roll.
//! ```
//!
//! So, per unit of our command: roll passes as it is, pitch is passed to the library as θ (the
//! library negates it into the firmware's nose-up convention), and the yaw rate is passed as −ψ̇
//! (the firmware negates it back). The versions: [`CRAZYFLIE_LIB`] (a test holds it to
//! Cargo.lock, so a new library version makes someone read its commander again) and
//! [`FIRMWARE_RELEASE`] (the files above are the same on the firmware's main branch of
//! December 2026, commit 2a18fc29).

use serde::Serialize;

/// The crazyflie-lib version whose `setpoint_rpyt` this file describes (crates.io, commit
/// ff8e2a6f of Bitcraze's crazyflie-lib-rs).
pub const CRAZYFLIE_LIB: &str = "0.8.2";
/// The firmware release whose `crtp_commander_rpyt.c` and controllers this file describes.
pub const FIRMWARE_RELEASE: &str = "2026.08";
/// Below this thrust the firmware keeps the motors off (`MIN_THRUST`, crtp_commander_rpyt.c).
pub const FIRMWARE_MIN_THRUST: u16 = 1_000;
/// Above this thrust the firmware caps it (`MAX_THRUST`, crtp_commander_rpyt.c).
pub const FIRMWARE_MAX_THRUST: u16 = 60_000;

/// The four arguments of crazyflie-lib's `Commander::setpoint_rpyt`, as our code passes them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CrazyflieSetpoint {
    /// `roll` [deg], positive right side down (our φ).
    pub roll: f32,
    /// `pitch` [deg]: our θ, positive nose down; the library negates it on the wire.
    pub pitch: f32,
    /// `yawrate` [deg/s]: −ψ̇, positive clockwise seen from above; the firmware negates it.
    pub yaw_rate: f32,
    /// `thrust`, 0 ..= 65535 (the firmware caps it at [`FIRMWARE_MAX_THRUST`]).
    pub thrust: u16,
}

/// A setpoint older than this [s] makes the firmware level the aircraft, and one older than 2 s
/// stops its motors (`COMMANDER_WDT_TIMEOUT_STABILIZE`, `_SHUTDOWN`, supervisor.c lines 58-59):
/// a flight must send setpoints more often than this.
pub const FIRMWARE_SETPOINT_TIMEOUT: f64 = 0.5;

/// The setpoint rates [Hz] a flight may use: more often than [`FIRMWARE_SETPOINT_TIMEOUT`], at
/// most the firmware's attitude rate. `None` when `rate` is fine, else the message.
pub fn setpoint_rate_problem(rate: f64) -> Option<String> {
    let lowest = 1.0 / FIRMWARE_SETPOINT_TIMEOUT;
    (!(rate > lowest && rate <= 500.0)).then(|| {
        format!(
            "expected --rate above {lowest} Hz (the firmware levels the aircraft when its last setpoint is older than {FIRMWARE_SETPOINT_TIMEOUT} s) and at most 500 Hz (its attitude rate), found {}",
            crate::data::shown(rate)
        )
    })
}

/// The legacy setpoint packet as it travels (the firmware's `struct CommanderCrtpLegacyValues`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RpytPacket {
    /// [deg].
    pub roll: f32,
    /// [deg].
    pub pitch: f32,
    /// [deg/s].
    pub yaw: f32,
    /// PWM units.
    pub thrust: u16,
}

/// The CRTP port and channel of the legacy setpoint (crazyflie-lib `COMMANDER_PORT`, `RPYT_CHANNEL`).
pub const RPYT_PORT_CHANNEL: (u8, u8) = (3, 0);

impl RpytPacket {
    /// What crazyflie-lib 0.8.2's `setpoint_rpyt` puts on the radio for these arguments.
    pub fn from_library(args: &CrazyflieSetpoint) -> Self {
        Self { roll: args.roll, pitch: -args.pitch, yaw: args.yaw_rate, thrust: args.thrust }
    }

    /// The packet's 14 payload bytes, little endian, in the library's order.
    pub fn to_bytes(&self) -> [u8; 14] {
        let mut b = [0u8; 14];
        b[0..4].copy_from_slice(&self.roll.to_le_bytes());
        b[4..8].copy_from_slice(&self.pitch.to_le_bytes());
        b[8..12].copy_from_slice(&self.yaw.to_le_bytes());
        b[12..14].copy_from_slice(&self.thrust.to_le_bytes());
        b
    }
}

/// What the firmware's controller is asked for, in its own (legacy) convention.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FirmwareSetpoint {
    /// `attitude.roll` [deg], positive right side down.
    pub roll: f32,
    /// `attitude.pitch` [deg], legacy: positive nose up.
    pub pitch: f32,
    /// `attitudeRate.yaw` [deg/s], positive counter-clockwise seen from above.
    pub yaw_rate: f32,
    /// `thrust`: 0 (motors off) while locked or below [`FIRMWARE_MIN_THRUST`].
    pub thrust: f32,
}

/// crtp_commander_rpyt.c's decode in its default modes: `thrust_locked` is the decoder's lock,
/// which a packet with thrust 0 opens.
///
/// **Task** `firmware_decode` (`scripts/task.sh start firmware_decode`). `packet` is the legacy
/// setpoint as it arrives by radio: `roll`, `pitch` [deg], `yaw` [deg/s] and `thrust` (PWM
/// units, 0 ..= 65535); `thrust_locked` is whether the decoder's thrust lock is still closed.
/// Return what the firmware's attitude controller is asked for, a [`FirmwareSetpoint`] in the
/// firmware's own legacy convention, as crtp_commander_rpyt.c (firmware [`FIRMWARE_RELEASE`])
/// decodes it in its default modes (roll and pitch ANGLE, yaw RATE): roll and pitch pass as they
/// are (degrees, the pitch positive nose up), and the yaw rate is the packet's negated ("legacy
/// rate input is inverted"), so that it is counter-clockwise positive. The thrust, as an f32 in
/// PWM units, is 0 (motors off) while the lock is closed or below [`FIRMWARE_MIN_THRUST`], and
/// otherwise the packet's capped at [`FIRMWARE_MAX_THRUST`]; the attitude is decoded whatever the
/// thrust. No errors. Every attitude setpoint our cascade sends to the simulated firmware in the
/// onboard comparison is decoded by it, so that flight (b) of its answer is yours, and so is the
/// firmware in the loop of the `crazyflie` example's dry run. Checked by
/// `tests/tasks/hardware.rs` and the onboard comparison's answer.
pub fn firmware_decode(packet: &RpytPacket, thrust_locked: bool) -> FirmwareSetpoint {
    let raw = packet.thrust;
    let thrust =
        if thrust_locked || raw < FIRMWARE_MIN_THRUST { 0.0 } else { raw.min(FIRMWARE_MAX_THRUST) as f32 };
    FirmwareSetpoint { roll: packet.roll, pitch: packet.pitch, yaw_rate: -packet.yaw, thrust }
}

/// The attitude the firmware's setpoint asks for, in our convention: (φ [rad], θ [rad], ψ̇ [rad/s]).
pub fn firmware_setpoint_in_our_frame(s: &FirmwareSetpoint) -> [f64; 3] {
    [(s.roll as f64).to_radians(), -(s.pitch as f64).to_radians(), (s.yaw_rate as f64).to_radians()]
}

/// The arguments to pass to `setpoint_rpyt` so that the firmware is asked for φ, θ [deg] and ψ̇
/// [deg/s] of ours: the inverse of the library's and the firmware's sign changes.
///
/// **Task** `wire_signs` (`scripts/task.sh start wire_signs`). `roll`, `pitch` [deg] and
/// `yaw_rate` [deg/s] are what our controller asks for, in our convention (φ > 0 right side
/// down, θ > 0 nose down, ψ̇ > 0 counter-clockwise seen from above); `thrust` is already the
/// PWM integer. Return the four arguments of crazyflie-lib's `setpoint_rpyt` (a
/// [`CrazyflieSetpoint`], in f32) that make the firmware's attitude controller receive that
/// command: follow it through [`RpytPacket::from_library`] (what the library puts on the radio)
/// and [`firmware_decode`] (what the firmware makes of the packet) to the firmware's own legacy
/// convention (roll φ, pitch positive nose up, yaw rate counter-clockwise), and undo each sign
/// change on the way. The thrust passes as it is. Checked by `tests/tasks/hardware.rs`, which
/// sends commands through both, and by the onboard comparison's answer, whose cascade flies the
/// firmware through these arguments.
pub fn library_arguments(roll: f64, pitch: f64, yaw_rate: f64, thrust: u16) -> CrazyflieSetpoint {
    // Firmware convention wanted: roll φ, pitch −θ, yaw rate ψ̇. The firmware negates the wire's
    // yaw, the library the argument's pitch.
    let (firmware_pitch, firmware_yaw_rate) = (-pitch, yaw_rate);
    let wire_pitch = firmware_pitch;
    let wire_yaw = -firmware_yaw_rate;
    CrazyflieSetpoint { roll: roll as f32, pitch: -wire_pitch as f32, yaw_rate: wire_yaw as f32, thrust }
}

/// The sign of the tilt the firmware's own velocity loop asks for (position_controller_pid.c,
/// lines 251–252: pitch = −PID(v_x), roll = −PID(v_y), PID error = desired − measured), for a
/// velocity error in the body frame [m/s] and a positive gain: the reference for "which way is
/// forward" on the firmware's side of the wire. Returns (roll, pitch) [deg] in the firmware's
/// legacy convention.
pub fn firmware_velocity_loop_tilt(body_vx_error: f64, body_vy_error: f64, gain: f64) -> (f64, f64) {
    (-gain * body_vy_error, -gain * body_vx_error)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hardware::setpoint::{AttitudeCommand, SetpointLimits, to_setpoint};

    const LIMITS: SetpointLimits = SetpointLimits { max_tilt: 20.0, max_yaw_rate: 200.0 };

    /// Our command, through our conversion, the library and the firmware's decode.
    fn at_firmware(command: AttitudeCommand) -> FirmwareSetpoint {
        firmware_decode(&RpytPacket::from_library(&to_setpoint(&command, &LIMITS, |t| t)), false)
    }
    fn level() -> AttitudeCommand {
        AttitudeCommand { roll: 0.0, pitch: 0.0, yaw_rate: 0.0, thrust: 30_000.0 }
    }

    #[test]
    fn the_described_library_is_the_one_in_cargo_lock() {
        let lock = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/Cargo.lock")).unwrap();
        let version = lock
            .split("[[package]]")
            .find(|p| p.contains("name = \"crazyflie-lib\"\n"))
            .and_then(|p| p.lines().find_map(|l| l.strip_prefix("version = \"")))
            .map(|v| v.trim_end_matches('"'))
            .expect("crazyflie-lib in Cargo.lock");
        assert_eq!(
            version, CRAZYFLIE_LIB,
            "Cargo.lock has crazyflie-lib {version}: read its Commander::setpoint_rpyt \
             (src/subsystems/commander.rs) for sign changes, then update src/hardware/wire.rs"
        );
    }

    #[test]
    fn forward_reaches_the_firmware_as_its_own_forward_pitch() {
        // θ > 0 accelerates +x in our model; the firmware's velocity loop asks for this sign of
        // pitch when it wants to go forward (a positive v_x error).
        let theta = 0.1;
        let s = at_firmware(AttitudeCommand { pitch: theta, ..level() });
        let (_, forward_pitch) = firmware_velocity_loop_tilt(1.0, 0.0, 1.0);
        assert!(s.pitch * forward_pitch as f32 > 0.0, "firmware pitch {} for a forward demand", s.pitch);
        assert!((s.pitch + theta.to_degrees() as f32).abs() < 1e-4, "{} deg", s.pitch);
    }

    #[test]
    fn left_reaches_the_firmware_as_its_own_left_roll() {
        // φ < 0 accelerates +y (ÿ = −g φ).
        let s = at_firmware(AttitudeCommand { roll: -0.1, ..level() });
        let (left_roll, _) = firmware_velocity_loop_tilt(0.0, 1.0, 1.0);
        assert!(s.roll * left_roll as f32 > 0.0, "firmware roll {} for a left demand", s.roll);
        assert!((s.roll + 0.1f64.to_degrees() as f32).abs() < 1e-4);
    }

    #[test]
    fn counter_clockwise_reaches_the_firmware_as_a_counter_clockwise_rate() {
        let s = at_firmware(AttitudeCommand { yaw_rate: 1.0, ..level() });
        assert!((s.yaw_rate - 1f64.to_degrees() as f32).abs() < 1e-3, "firmware yaw rate {}", s.yaw_rate);
    }

    #[test]
    fn every_command_arrives_as_itself() {
        for (roll, pitch, yaw_rate) in [(0.1, 0.2, 0.3), (-0.3, 0.05, -1.0), (0.0, -0.25, 2.5)] {
            let s = at_firmware(AttitudeCommand { roll, pitch, yaw_rate, thrust: 30_000.0 });
            let ours = firmware_setpoint_in_our_frame(&s);
            for (got, want) in ours.iter().zip([roll, pitch, yaw_rate]) {
                assert!((got - want).abs() < 1e-6, "{ours:?} for {:?}", (roll, pitch, yaw_rate));
            }
            assert_eq!(s.thrust, 30_000.0);
        }
    }

    #[test]
    fn the_firmware_keeps_low_or_locked_thrust_off_and_caps_the_rest() {
        let packet = |thrust| RpytPacket { roll: 0.0, pitch: 0.0, yaw: 0.0, thrust };
        assert_eq!(firmware_decode(&packet(999), false).thrust, 0.0);
        assert_eq!(firmware_decode(&packet(1000), false).thrust, 1000.0);
        assert_eq!(firmware_decode(&packet(65_535), false).thrust, 60_000.0);
        assert_eq!(firmware_decode(&packet(30_000), true).thrust, 0.0);
    }

    #[test]
    fn setpoints_must_come_more_often_than_the_firmware_waits() {
        assert!(setpoint_rate_problem(50.0).is_none() && setpoint_rate_problem(500.0).is_none());
        for bad in [2.0, 1e-9, 0.0, -1.0, 501.0, f64::NAN, f64::INFINITY] {
            let e = setpoint_rate_problem(bad).unwrap_or_else(|| panic!("{bad} Hz accepted"));
            assert!(e.contains("above 2 Hz") && e.contains("0.5 s"), "{e}");
        }
    }

    #[test]
    fn the_packet_is_laid_out_as_the_library_sends_it() {
        let args = CrazyflieSetpoint { roll: 1.0, pitch: 2.0, yaw_rate: -3.0, thrust: 0x1234 };
        let b = RpytPacket::from_library(&args).to_bytes();
        assert_eq!(&b[0..4], &1.0f32.to_le_bytes());
        assert_eq!(&b[4..8], &(-2.0f32).to_le_bytes(), "the library negates pitch");
        assert_eq!(&b[8..12], &(-3.0f32).to_le_bytes());
        assert_eq!(&b[12..14], &[0x34, 0x12]);
    }
}
