//! The cascaded controller of report §6.2–6.3, read from `examples/data/maze-cascade.toml`:
//!
//! ```text
//! a = sat(PID(p* − p; ṗ))                    x, y, z: accelerations, each limited [m/s²]
//! a_b = R_z(ψ)ᵀ (a_x, a_y)                   into the heading frame
//! θ* = a_b,x / g,  φ* = −a_b,y / g           at hover ẍ = g θ, ÿ = −g φ
//! τ = diag(I) PD(Θ* − Θ; Θ̇)                  the attitude PD scaled by the inertias
//! T = m (g + a_z) / (cos φ cos θ),  Ω = allocate(T, τ)   clamped to the motor limits
//! ```
//!
//! It is the Control chapter's [`PositionController`] with z moved from the attitude loop into
//! the position loop (the same PID on z, output an acceleration) and saturation on the three
//! position outputs: no second controller is written.

use serde::{Deserialize, Serialize};

use crate::control::spec::PidSpec;
use crate::control::{AttitudeSettings, PositionController};
use crate::data::{DataError, DataFile};
use crate::model::Vehicle;

// ANCHOR: cascade_spec
/// `examples/data/maze-cascade.toml`: the tuned gains of the cascade.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct CascadeSpec {
    /// x and y: output an acceleration [m/s²] per metre, limited by `output_limit`.
    pub horizontal: PidSpec,
    /// z: output a vertical acceleration [m/s²] per metre, limited by `output_limit`.
    pub vertical: PidSpec,
    /// Roll and pitch: output an angular acceleration [rad/s²] per rad.
    pub tilt: PidSpec,
    /// Yaw: output an angular acceleration [rad/s²] per rad.
    pub yaw: PidSpec,
}
// ANCHOR_END: cascade_spec

impl CascadeSpec {
    /// The bundled `examples/data/maze-cascade.toml`.
    pub fn bundled() -> Result<Self, DataError> {
        Self::load(crate::data::bundled_data("maze-cascade.toml"))
    }

    /// Reads and checks a cascade file.
    pub fn load(path: impl AsRef<std::path::Path>) -> Result<Self, DataError> {
        let file = DataFile::read(path)?;
        let spec: Self = file.parse()?;
        for (table, pid) in [
            ("horizontal", &spec.horizontal),
            ("vertical", &spec.vertical),
            ("tilt", &spec.tilt),
            ("yaw", &spec.yaw),
        ] {
            pid.check(&file, table)?;
        }
        Ok(spec)
    }

    /// The same gains without the position loop's saturation (§6.2's "without the saturation
    /// block").
    pub fn without_saturation(&self) -> Self {
        let open = |p: &PidSpec| PidSpec { output_limit: None, ..*p };
        Self { horizontal: open(&self.horizontal), vertical: open(&self.vertical), ..self.clone() }
    }

    /// Whether the position loop's outputs are limited.
    pub fn saturated(&self) -> bool {
        self.horizontal.output_limit.is_some() || self.vertical.output_limit.is_some()
    }

    /// The inner loop: the tilt PD on roll and pitch, the yaw PD, and z's PID.
    pub fn attitude_settings(&self) -> AttitudeSettings {
        let tilt = self.tilt.settings();
        AttitudeSettings {
            roll: tilt,
            pitch: tilt,
            yaw: self.yaw.settings(),
            altitude: self.vertical.settings(),
        }
    }

    // ANCHOR: controller
    /// The controller for `vehicle`, its state at zero.
    pub fn controller<'a>(&self, vehicle: &'a Vehicle) -> PositionController<'a> {
        PositionController::new(vehicle, self.horizontal.settings(), self.attitude_settings())
    }
    // ANCHOR_END: controller
}

impl std::fmt::Display for CascadeSpec {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let limit = |p: &PidSpec| match p.output_limit {
            Some(l) => format!(", output within ±{} m/s²", crate::fixed::fixed(l, 2)),
            None => ", no saturation".to_string(),
        };
        writeln!(f, "x, y PIDs (m/s² per m):       {}{}", self.horizontal, limit(&self.horizontal))?;
        writeln!(f, "z PID (m/s² per m):           {}{}", self.vertical, limit(&self.vertical))?;
        writeln!(f, "roll, pitch PDs (1/s² per rad): {}", self.tilt)?;
        writeln!(f, "yaw PD (1/s² per rad):        {}", self.yaw)
    }
}
