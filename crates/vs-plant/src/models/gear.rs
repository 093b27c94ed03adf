//! A truth model of a geared DC drive: the separately excited motor of [`super::dc_motor`]
//! (eqs 1–2 and the torque of eq 3, bilinear terms kept) coupled to the load through a gear
//! with a real backlash gap and a compliant shaft (the standard two-inertia backlash model),
//! instead of the first-order lag of eq 4.
//!
//! State `x = [ω_l, ω_m, i_a, i_f, φ]`: load speed, motor speed, armature current, field
//! current and the shaft twist on the load side `φ = θ_m/n − θ_l` (n the gear ratio); inputs
//! `u = [v_a, v_f, τ_L]`; output the full state. The first four states correspond to the
//! first-order model's `[ω, ω', i_a, i_f]`.
//!
//! ```text
//! L_a di_a/dt = v_a − R_a i_a − K_e i_f ω_m
//! L_f di_f/dt = v_f − R_f i_f
//! J_m dω_m/dt = K_e i_f i_a − f_m ω_m − τ_s/n
//! J_l dω_l/dt = τ_s − f_l ω_l − F_c tanh(ω_l/ω_c) − τ_L
//! dφ/dt       = ω_m/n − ω_l
//! ```
//!
//! The shaft torque `τ_s(φ, φ̇)` ([`GearParams::shaft_torque`]) has a dead zone of half-width
//! α in the twist: `τ_s = 0` for `|φ| ≤ α`; in contact, with penetration `p = φ ∓ α`,
//! `τ_s = k_s p + c_s w(p) φ̇` where the damping weight `w = min(1, |p|/δ)` ramps the damping in
//! over an engagement depth δ, so that the torque is continuous in the state at the moment of
//! contact (a plain `c_s φ̇` would jump from 0 at impact). Teeth can only push: in contact the
//! torque is clipped to the sign of the penetration (a fast separation does not make the
//! damper pull). With a zero gap (α = 0) the coupling is bilateral: `τ_s = k_s φ + c_s φ̇`,
//! unweighted and unclipped. Coulomb friction is smoothed by `tanh(ω_l/ω_c)`.

use nalgebra::SVector;

use crate::PlantError;
use crate::block::ContinuousBlock;
use crate::error::{finite, non_negative, positive};

/// Parameters of the truth model as given by a user (SI units, load-side shaft quantities).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearValues {
    /// R_a (Ω), > 0.
    pub armature_resistance: f64,
    /// L_a (H), > 0.
    pub armature_inductance: f64,
    /// R_f (Ω), > 0.
    pub field_resistance: f64,
    /// L_f (H), > 0.
    pub field_inductance: f64,
    /// K_e, > 0.
    pub motor_constant: f64,
    /// Motor-side inertia J_m (kg·m²), > 0.
    pub motor_inertia: f64,
    /// Viscous friction on the motor shaft f_m (N·m·s/rad), ≥ 0.
    pub motor_viscous_friction: f64,
    /// Load inertia J_l (kg·m²), > 0.
    pub load_inertia: f64,
    /// Viscous friction on the load f_l (N·m·s/rad), ≥ 0.
    pub load_viscous_friction: f64,
    /// Coulomb friction torque on the load F_c (N·m), ≥ 0.
    pub load_coulomb_friction: f64,
    /// Speed ω_c of the tanh smoothing of the Coulomb friction (rad/s), > 0.
    pub coulomb_smoothing_speed: f64,
    /// Gear ratio n = ω_m/ω_l in contact, > 0.
    pub gear_ratio: f64,
    /// Shaft stiffness k_s (N·m/rad, load side), > 0.
    pub shaft_stiffness: f64,
    /// Shaft damping c_s (N·m·s/rad, load side), ≥ 0.
    pub shaft_damping: f64,
    /// Backlash half-width α (rad, load side; the gap is 2α wide), ≥ 0.
    pub backlash_half_width: f64,
    /// Engagement depth δ over which the damping ramps in after contact (rad), > 0.
    pub damping_engagement_depth: f64,
}

/// Validated truth-model parameters; private fields, built by [`GearParams::new`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearParams {
    values: GearValues,
}

/// An equilibrium of the truth model: state `[ω_l, ω_m, i_a, i_f, φ]` and inputs
/// `[v_a, v_f, τ_L]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearEquilibrium {
    /// The state.
    pub state: SVector<f64, 5>,
    /// The constant inputs that hold it.
    pub inputs: SVector<f64, 3>,
}

impl GearParams {
    /// Validates the values.
    ///
    /// # Errors
    /// [`PlantError::InvalidParameter`] naming the first field (in declaration order) that is
    /// non-finite or out of its range (see the field docs).
    pub fn new(values: GearValues) -> Result<Self, PlantError> {
        let v = &values;
        positive("armature_resistance", v.armature_resistance)?;
        positive("armature_inductance", v.armature_inductance)?;
        positive("field_resistance", v.field_resistance)?;
        positive("field_inductance", v.field_inductance)?;
        positive("motor_constant", v.motor_constant)?;
        positive("motor_inertia", v.motor_inertia)?;
        non_negative("motor_viscous_friction", v.motor_viscous_friction)?;
        positive("load_inertia", v.load_inertia)?;
        non_negative("load_viscous_friction", v.load_viscous_friction)?;
        non_negative("load_coulomb_friction", v.load_coulomb_friction)?;
        positive("coulomb_smoothing_speed", v.coulomb_smoothing_speed)?;
        positive("gear_ratio", v.gear_ratio)?;
        positive("shaft_stiffness", v.shaft_stiffness)?;
        non_negative("shaft_damping", v.shaft_damping)?;
        non_negative("backlash_half_width", v.backlash_half_width)?;
        positive("damping_engagement_depth", v.damping_engagement_depth)?;
        Ok(Self { values })
    }

    /// All values.
    pub fn values(&self) -> GearValues {
        self.values
    }

    /// The shaft torque τ_s (load side) at twist φ and twist rate φ̇ (see the module doc).
    pub fn shaft_torque(&self, twist: f64, twist_rate: f64) -> f64 {
        let v = &self.values;
        let (k, c, alpha) = (v.shaft_stiffness, v.shaft_damping, v.backlash_half_width);
        if alpha == 0.0 {
            return k * twist + c * twist_rate;
        }
        if twist > alpha {
            let p = twist - alpha;
            let w = (p / v.damping_engagement_depth).min(1.0);
            (k * p + c * w * twist_rate).max(0.0)
        } else if twist < -alpha {
            let p = twist + alpha;
            let w = (-p / v.damping_engagement_depth).min(1.0);
            (k * p + c * w * twist_rate).min(0.0)
        } else {
            0.0
        }
    }

    /// The load friction torque `f_l ω_l + F_c tanh(ω_l/ω_c)`.
    pub fn load_friction(&self, load_speed: f64) -> f64 {
        let v = &self.values;
        v.load_viscous_friction * load_speed
            + v.load_coulomb_friction * (load_speed / v.coulomb_smoothing_speed).tanh()
    }

    /// The equilibrium at motor speed ω_m under field voltage `v_f` and load torque `τ_L`, in
    /// closed form: `ω_l = ω_m/n`, the shaft carries `τ_s = f_l ω_l + F_c tanh(ω_l/ω_c) + τ_L`
    /// with twist `φ = τ_s/k_s + α sign(τ_s)` (0 when τ_s = 0), `i_f = v_f/R_f`,
    /// `i_a = (f_m ω_m + τ_s/n)/(K_e i_f)`, `v_a = R_a i_a + K_e i_f ω_m`.
    ///
    /// # Errors
    /// [`PlantError::InvalidParameter`] for a non-finite argument, a zero field voltage
    /// (naming `field_voltage`), or values that overflow.
    pub fn equilibrium_at_motor_speed(
        &self,
        motor_speed: f64,
        field_voltage: f64,
        load_torque: f64,
    ) -> Result<GearEquilibrium, PlantError> {
        let w_m = finite("motor_speed", motor_speed)?;
        let v_f = finite("field_voltage", field_voltage)?;
        let tau_l = finite("load_torque", load_torque)?;
        if v_f == 0.0 {
            return Err(PlantError::InvalidParameter {
                name: "field_voltage",
                value: v_f,
                requirement: "non-zero (the field must be excited to hold a speed)",
            });
        }
        let v = &self.values;
        let w_l = w_m / v.gear_ratio;
        let tau_s = self.load_friction(w_l) + tau_l;
        let twist = if tau_s == 0.0 {
            0.0
        } else {
            tau_s / v.shaft_stiffness + v.backlash_half_width * tau_s.signum()
        };
        let i_f = v_f / v.field_resistance;
        let flux = v.motor_constant * i_f;
        let i_a = (v.motor_viscous_friction * w_m + tau_s / v.gear_ratio) / flux;
        let v_a = v.armature_resistance * i_a + flux * w_m;
        finite("twist", twist)?;
        finite("armature_current", i_a)?;
        finite("armature_voltage", v_a)?;
        Ok(GearEquilibrium {
            state: SVector::<f64, 5>::new(w_l, w_m, i_a, i_f, twist),
            inputs: SVector::<f64, 3>::new(v_a, v_f, tau_l),
        })
    }
}

/// The truth model as a `ContinuousBlock<5, 3, 5>` (state `[ω_l, ω_m, i_a, i_f, φ]`, inputs
/// `[v_a, v_f, τ_L]`, full-state output).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearTruthModel {
    params: GearParams,
}

impl GearTruthModel {
    /// The model with the given parameters.
    pub fn new(params: GearParams) -> Self {
        Self { params }
    }

    /// The parameters.
    pub fn params(&self) -> &GearParams {
        &self.params
    }
}

impl ContinuousBlock<5, 3, 5> for GearTruthModel {
    fn derivative(&self, _t: f64, x: &SVector<f64, 5>, u: &SVector<f64, 3>) -> SVector<f64, 5> {
        let v = &self.params.values;
        let (w_l, w_m, i_a, i_f, twist) = (x[0], x[1], x[2], x[3], x[4]);
        let (v_a, v_f, tau_l) = (u[0], u[1], u[2]);
        let twist_rate = w_m / v.gear_ratio - w_l;
        let tau_s = self.params.shaft_torque(twist, twist_rate);
        let flux = v.motor_constant * i_f;
        SVector::<f64, 5>::new(
            (tau_s - self.params.load_friction(w_l) - tau_l) / v.load_inertia,
            (flux * i_a - v.motor_viscous_friction * w_m - tau_s / v.gear_ratio) / v.motor_inertia,
            (v_a - v.armature_resistance * i_a - flux * w_m) / v.armature_inductance,
            (v_f - v.field_resistance * i_f) / v.field_inductance,
            twist_rate,
        )
    }

    fn output(&self, _t: f64, x: &SVector<f64, 5>, _u: &SVector<f64, 3>) -> SVector<f64, 5> {
        *x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A drive of a few kilowatts with a stiff shaft and a 4 mrad gap (not any paper's).
    fn values() -> GearValues {
        GearValues {
            armature_resistance: 1.2,
            armature_inductance: 0.009,
            field_resistance: 60.0,
            field_inductance: 60.0,
            motor_constant: 0.333,
            motor_inertia: 0.104,
            motor_viscous_friction: 0.031,
            load_inertia: 0.0696,
            load_viscous_friction: 0.031,
            load_coulomb_friction: 0.21,
            coulomb_smoothing_speed: 0.1,
            gear_ratio: 1.0,
            shaft_stiffness: 1670.0,
            shaft_damping: 1.67,
            backlash_half_width: 2e-3,
            damping_engagement_depth: 2e-4,
        }
    }

    fn params() -> GearParams {
        GearParams::new(values()).unwrap()
    }

    #[test]
    fn every_parameter_is_validated_by_name() {
        type Setter = fn(&mut GearValues, f64);
        let strict: [(&str, Setter); 11] = [
            ("armature_resistance", |v, x| v.armature_resistance = x),
            ("armature_inductance", |v, x| v.armature_inductance = x),
            ("field_resistance", |v, x| v.field_resistance = x),
            ("field_inductance", |v, x| v.field_inductance = x),
            ("motor_constant", |v, x| v.motor_constant = x),
            ("motor_inertia", |v, x| v.motor_inertia = x),
            ("load_inertia", |v, x| v.load_inertia = x),
            ("coulomb_smoothing_speed", |v, x| {
                v.coulomb_smoothing_speed = x
            }),
            ("gear_ratio", |v, x| v.gear_ratio = x),
            ("shaft_stiffness", |v, x| v.shaft_stiffness = x),
            ("damping_engagement_depth", |v, x| {
                v.damping_engagement_depth = x
            }),
        ];
        let loose: [(&str, Setter); 5] = [
            ("motor_viscous_friction", |v, x| {
                v.motor_viscous_friction = x
            }),
            ("load_viscous_friction", |v, x| v.load_viscous_friction = x),
            ("load_coulomb_friction", |v, x| v.load_coulomb_friction = x),
            ("shaft_damping", |v, x| v.shaft_damping = x),
            ("backlash_half_width", |v, x| v.backlash_half_width = x),
        ];
        let base = values();
        assert_eq!(GearParams::new(base).unwrap().values(), base);
        let check = |expected: &str, set: Setter, bad: f64| {
            let mut v = base;
            set(&mut v, bad);
            match GearParams::new(v) {
                Err(PlantError::InvalidParameter { name, .. }) => assert_eq!(name, expected),
                other => panic!("{expected} = {bad}: {other:?}"),
            }
        };
        for (name, set) in strict {
            for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
                check(name, set, bad);
            }
        }
        for (name, set) in loose {
            for bad in [-1e-9, f64::NAN, f64::NEG_INFINITY] {
                check(name, set, bad);
            }
            // Zero is admissible for these.
            let mut v = base;
            set(&mut v, 0.0);
            assert!(GearParams::new(v).is_ok(), "{name} = 0");
        }
    }

    #[test]
    fn equilibrium_arguments_are_checked() {
        let p = params();
        let bad = |r: Result<GearEquilibrium, PlantError>, expected: &str| match r {
            Err(PlantError::InvalidParameter { name, .. }) => assert_eq!(name, expected),
            other => panic!("{expected}: {other:?}"),
        };
        bad(
            p.equilibrium_at_motor_speed(f64::NAN, 1.0, 0.0),
            "motor_speed",
        );
        bad(
            p.equilibrium_at_motor_speed(1.0, f64::INFINITY, 0.0),
            "field_voltage",
        );
        bad(
            p.equilibrium_at_motor_speed(1.0, 1.0, f64::NAN),
            "load_torque",
        );
        bad(p.equilibrium_at_motor_speed(1.0, 0.0, 0.0), "field_voltage");
        bad(
            p.equilibrium_at_motor_speed(1.0, 1e-320, 1.0),
            "armature_current",
        );
        // i_a ≈ 11 ω_m stays finite, v_a ≈ 13 ω_m overflows.
        bad(
            p.equilibrium_at_motor_speed(f64::MAX / 12.0, 1.0, 0.0),
            "armature_voltage",
        );
        // The shaft torque f_l ω_l + F_c + τ_L overflows.
        bad(p.equilibrium_at_motor_speed(1e300, 1.0, f64::MAX), "twist");
        // Zero shaft torque sits in the middle of the gap.
        let mut v = p.values();
        v.load_viscous_friction = 0.0;
        v.load_coulomb_friction = 0.0;
        let free = GearParams::new(v).unwrap();
        let eq = free.equilibrium_at_motor_speed(50.0, 100.0, 0.0).unwrap();
        assert_eq!(eq.state[4], 0.0);
    }

    #[test]
    fn shaft_torque_vanishes_in_the_gap_and_is_continuous_at_contact() {
        let p = params();
        let alpha = p.values().backlash_half_width;
        for twist in [-alpha, -0.5 * alpha, 0.0, 0.3 * alpha, alpha] {
            for rate in [-50.0, 0.0, 50.0] {
                assert_eq!(p.shaft_torque(twist, rate), 0.0);
            }
        }
        // Just past contact the torque is bounded by k_s·ε plus the damping weighted by ε/δ,
        // so it tends to zero with the penetration ε: continuous at the flanks.
        let v = p.values();
        for eps in [1e-6, 1e-9, 1e-12] {
            for rate in [-50.0, 50.0] {
                let bound = (v.shaft_stiffness
                    + v.shaft_damping * 50.0 / v.damping_engagement_depth)
                    * eps
                    * (1.0 + 1e-12);
                assert!(p.shaft_torque(alpha + eps, rate).abs() <= bound);
                assert!(p.shaft_torque(-alpha - eps, rate).abs() <= bound);
            }
        }
        // Deep in contact: spring plus full damping; teeth never pull.
        let deep = alpha + 10.0 * v.damping_engagement_depth;
        let expected = v.shaft_stiffness * (deep - alpha) + v.shaft_damping * 0.1;
        assert!((p.shaft_torque(deep, 0.1) - expected).abs() < 1e-12 * expected);
        assert_eq!(p.shaft_torque(deep, -1e6), 0.0);
        assert_eq!(p.shaft_torque(-deep, 1e6), 0.0);
    }
}
