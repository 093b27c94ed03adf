//! A separately excited, loaded DC motor driving its load through a gear whose backlash is
//! replaced by a first-order lag `K/(Ts + 1)` (a describing-function approximation of the
//! gear, eqs 1–4 below), as a nonlinear [`ContinuousBlock`] that keeps the
//! bilinear terms, and its steady states (operating points).
//!
//! The equations, with eq (1) corrected to the back-EMF `K_e i_f ω'` (the paper prints
//! `K_e i_a ω`; its own symbolic A matrix uses `K_e i_f`, and a separately excited machine's
//! EMF is proportional to the field current and the motor-shaft speed) and a load torque
//! `τ_L` added to eq (3) (a loaded motor):
//!
//! ```text
//! (1)  L_a di_a/dt = v_a − R_a i_a − K_e i_f ω'
//! (2)  L_f di_f/dt = v_f − R_f i_f
//! (3)  J dω'/dt    = K_e i_f i_a − f ω' − τ_L
//! (4)  dω/dt       = (K ω' − ω) / T
//! ```
//!
//! State order `x = [ω, ω', i_a, i_f]` (load speed behind the gear, motor speed, armature
//! current, field current), inputs `u = [v_a, v_f, τ_L]`, output the full state. Its linear
//! model is in [`super::linearisation`]; a speed loop adds the integral `∫(ω_ref − ω) dt` with
//! [`vs_design::augmentation`].

use nalgebra::SVector;

use crate::PlantError;
use crate::block::ContinuousBlock;
use crate::error::{finite, positive};

/// Physical parameters of the motor and its first-order gear, as given by a user (SI units).
///
/// Plain data; [`DcMotorParams::new`] validates it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DcMotorValues {
    /// Armature resistance R_a (Ω).
    pub armature_resistance: f64,
    /// Armature inductance L_a (H).
    pub armature_inductance: f64,
    /// Field resistance R_f (Ω).
    pub field_resistance: f64,
    /// Field inductance L_f (H).
    pub field_inductance: f64,
    /// Motor constant K_e (torque `K_e i_f i_a`, EMF `K_e i_f ω'`), in N·m/A² = V·s/(rad·A).
    pub motor_constant: f64,
    /// Inertia J referred to the motor shaft (kg·m²).
    pub inertia: f64,
    /// Viscous friction f on the motor shaft (N·m·s/rad).
    pub viscous_friction: f64,
    /// Static gain K of the first-order backlash approximation `K/(Ts + 1)` (dimensionless).
    pub backlash_gain: f64,
    /// Time constant T of the first-order backlash approximation (s).
    pub backlash_time_constant: f64,
}

/// Validated parameters of the motor: every value finite and strictly positive.
///
/// Fields are private; build with [`DcMotorParams::new`]. There is deliberately no `Default`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DcMotorParams {
    values: DcMotorValues,
}

impl DcMotorParams {
    /// Validates the values.
    ///
    /// # Errors
    /// [`PlantError::InvalidParameter`] naming the first field (in declaration order) that is
    /// non-finite or not > 0.
    pub fn new(values: DcMotorValues) -> Result<Self, PlantError> {
        positive("armature_resistance", values.armature_resistance)?;
        positive("armature_inductance", values.armature_inductance)?;
        positive("field_resistance", values.field_resistance)?;
        positive("field_inductance", values.field_inductance)?;
        positive("motor_constant", values.motor_constant)?;
        positive("inertia", values.inertia)?;
        positive("viscous_friction", values.viscous_friction)?;
        positive("backlash_gain", values.backlash_gain)?;
        positive("backlash_time_constant", values.backlash_time_constant)?;
        Ok(Self { values })
    }

    /// All values.
    pub fn values(&self) -> DcMotorValues {
        self.values
    }
    /// R_a (Ω).
    pub fn armature_resistance(&self) -> f64 {
        self.values.armature_resistance
    }
    /// L_a (H).
    pub fn armature_inductance(&self) -> f64 {
        self.values.armature_inductance
    }
    /// R_f (Ω).
    pub fn field_resistance(&self) -> f64 {
        self.values.field_resistance
    }
    /// L_f (H).
    pub fn field_inductance(&self) -> f64 {
        self.values.field_inductance
    }
    /// K_e.
    pub fn motor_constant(&self) -> f64 {
        self.values.motor_constant
    }
    /// J (kg·m²).
    pub fn inertia(&self) -> f64 {
        self.values.inertia
    }
    /// f (N·m·s/rad).
    pub fn viscous_friction(&self) -> f64 {
        self.values.viscous_friction
    }
    /// K of `K/(Ts + 1)`.
    pub fn backlash_gain(&self) -> f64 {
        self.values.backlash_gain
    }
    /// T of `K/(Ts + 1)` (s).
    pub fn backlash_time_constant(&self) -> f64 {
        self.values.backlash_time_constant
    }
}

/// A steady state of eqs (1)–(4): the state `[ω, ω', i_a, i_f]` and the constant inputs
/// `[v_a, v_f, τ_L]` that hold it.
///
/// Built only by [`DcMotor::steady_state`], [`DcMotor::at_motor_speed`] or
/// [`DcMotor::operating_point`], so it is always an equilibrium of the motor that produced
/// it (exactly, or within the residual the last one checks).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OperatingPoint {
    load_speed: f64,
    motor_speed: f64,
    armature_current: f64,
    field_current: f64,
    armature_voltage: f64,
    field_voltage: f64,
    load_torque: f64,
}

impl OperatingPoint {
    /// ω_0 (rad/s), the load speed behind the gear.
    pub fn load_speed(&self) -> f64 {
        self.load_speed
    }
    /// ω'_0 (rad/s), the motor speed.
    pub fn motor_speed(&self) -> f64 {
        self.motor_speed
    }
    /// i_a0 (A).
    pub fn armature_current(&self) -> f64 {
        self.armature_current
    }
    /// i_f0 (A).
    pub fn field_current(&self) -> f64 {
        self.field_current
    }
    /// v_a0 (V).
    pub fn armature_voltage(&self) -> f64 {
        self.armature_voltage
    }
    /// v_f0 (V).
    pub fn field_voltage(&self) -> f64 {
        self.field_voltage
    }
    /// τ_L0 (N·m), the load torque at the operating point.
    pub fn load_torque(&self) -> f64 {
        self.load_torque
    }
    /// The state `[ω, ω', i_a, i_f]`.
    pub fn state(&self) -> SVector<f64, 4> {
        SVector::<f64, 4>::new(
            self.load_speed,
            self.motor_speed,
            self.armature_current,
            self.field_current,
        )
    }
    /// The inputs `[v_a, v_f, τ_L]`.
    pub fn inputs(&self) -> SVector<f64, 3> {
        SVector::<f64, 3>::new(self.armature_voltage, self.field_voltage, self.load_torque)
    }
}

/// The nonlinear motor of eqs (1)–(4): `ContinuousBlock<4, 3, 4>` with state
/// `[ω, ω', i_a, i_f]`, inputs `[v_a, v_f, τ_L]` and the full state as output.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DcMotor {
    params: DcMotorParams,
}

impl DcMotor {
    /// The motor with the given parameters.
    pub fn new(params: DcMotorParams) -> Self {
        Self { params }
    }

    /// The parameters.
    pub fn params(&self) -> &DcMotorParams {
        &self.params
    }

    /// The steady state reached under constant inputs `v_a`, `v_f`, `τ_L`.
    ///
    /// From (2) `i_f = v_f/R_f`; from (1) `i_a = (v_a − K_e i_f ω')/R_a`; substituting into
    /// (3) gives the unique motor speed
    /// `ω' = (K_e i_f v_a/R_a − τ_L) / ((K_e i_f)²/R_a + f)` (the denominator is > 0), and
    /// (4) gives `ω = K ω'`.
    ///
    /// # Errors
    /// [`PlantError::InvalidParameter`] if an input is non-finite.
    pub fn steady_state(
        &self,
        armature_voltage: f64,
        field_voltage: f64,
        load_torque: f64,
    ) -> Result<OperatingPoint, PlantError> {
        let v_a = finite("armature_voltage", armature_voltage)?;
        let v_f = finite("field_voltage", field_voltage)?;
        let tau = finite("load_torque", load_torque)?;
        let p = &self.params.values;
        let i_f = v_f / p.field_resistance;
        let flux = p.motor_constant * i_f;
        let motor_speed = (flux * v_a / p.armature_resistance - tau)
            / (flux * flux / p.armature_resistance + p.viscous_friction);
        let i_a = (v_a - flux * motor_speed) / p.armature_resistance;
        self.checked_point(OperatingPoint {
            load_speed: p.backlash_gain * motor_speed,
            motor_speed,
            armature_current: i_a,
            field_current: i_f,
            armature_voltage: v_a,
            field_voltage: v_f,
            load_torque: tau,
        })
    }

    /// The steady state at a desired motor speed ω' under field voltage `v_f` and load torque
    /// `τ_L`: `i_f = v_f/R_f`, `i_a = (f ω' + τ_L)/(K_e i_f)` from (3),
    /// `v_a = R_a i_a + K_e i_f ω'` from (1), `ω = K ω'`.
    ///
    /// # Errors
    /// [`PlantError::InvalidParameter`] if an argument is non-finite, or naming
    /// `field_voltage` when it is zero (without field no armature current holds any speed),
    /// or when the resulting values overflow.
    pub fn at_motor_speed(
        &self,
        motor_speed: f64,
        field_voltage: f64,
        load_torque: f64,
    ) -> Result<OperatingPoint, PlantError> {
        let w = finite("motor_speed", motor_speed)?;
        let v_f = finite("field_voltage", field_voltage)?;
        let tau = finite("load_torque", load_torque)?;
        if v_f == 0.0 {
            return Err(PlantError::InvalidParameter {
                name: "field_voltage",
                value: v_f,
                requirement: "non-zero (the field must be excited to hold a speed)",
            });
        }
        let p = &self.params.values;
        let i_f = v_f / p.field_resistance;
        let flux = p.motor_constant * i_f;
        let i_a = (p.viscous_friction * w + tau) / flux;
        self.checked_point(OperatingPoint {
            load_speed: p.backlash_gain * w,
            motor_speed: w,
            armature_current: i_a,
            field_current: i_f,
            armature_voltage: p.armature_resistance * i_a + flux * w,
            field_voltage: v_f,
            load_torque: tau,
        })
    }

    /// Rejects an operating point whose computed values overflowed.
    fn checked_point(&self, op: OperatingPoint) -> Result<OperatingPoint, PlantError> {
        finite("load_speed", op.load_speed)?;
        finite("motor_speed", op.motor_speed)?;
        finite("armature_current", op.armature_current)?;
        finite("field_current", op.field_current)?;
        finite("armature_voltage", op.armature_voltage)?;
        Ok(op)
    }

    /// An operating point from a state `[ω, ω', i_a, i_f]` and inputs `[v_a, v_f, τ_L]` the
    /// caller has computed (from measurements, or from a reconstruction of published
    /// matrices), kept exactly as given once it is checked to be an equilibrium: each of
    /// eqs (1)–(4) must balance to within `relative_tolerance` of the largest of its terms.
    ///
    /// # Errors
    /// [`PlantError::InvalidParameter`] naming the first non-finite value, a negative or
    /// non-finite `relative_tolerance`, or naming `equilibrium` with the worst relative
    /// residual when the point does not balance.
    pub fn operating_point(
        &self,
        state: [f64; 4],
        inputs: [f64; 3],
        relative_tolerance: f64,
    ) -> Result<OperatingPoint, PlantError> {
        crate::error::non_negative("relative_tolerance", relative_tolerance)?;
        let names = [
            "load_speed",
            "motor_speed",
            "armature_current",
            "field_current",
        ];
        for (name, value) in names.into_iter().zip(state) {
            finite(name, value)?;
        }
        let names = ["armature_voltage", "field_voltage", "load_torque"];
        for (name, value) in names.into_iter().zip(inputs) {
            finite(name, value)?;
        }
        let [w, w_m, i_a, i_f] = state;
        let [v_a, v_f, tau] = inputs;
        let p = &self.params.values;
        let flux = p.motor_constant * i_f;
        // Each equation as (residual, scale of its largest term).
        let balances = [
            (
                v_a - p.armature_resistance * i_a - flux * w_m,
                [v_a, p.armature_resistance * i_a, flux * w_m],
            ),
            (
                v_f - p.field_resistance * i_f,
                [v_f, p.field_resistance * i_f, 0.0],
            ),
            (
                flux * i_a - p.viscous_friction * w_m - tau,
                [flux * i_a, p.viscous_friction * w_m, tau],
            ),
            (p.backlash_gain * w_m - w, [p.backlash_gain * w_m, w, 0.0]),
        ];
        let worst = balances
            .iter()
            .map(|(residual, terms)| {
                let scale = terms.iter().fold(0.0_f64, |m, t| m.max(t.abs()));
                if scale == 0.0 {
                    residual.abs()
                } else {
                    residual.abs() / scale
                }
            })
            // A NaN residual (an overflowing term) propagates and is refused.
            .fold(0.0_f64, |m, r| if r.is_nan() || r > m { r } else { m });
        if worst.is_nan() || worst > relative_tolerance {
            return Err(PlantError::InvalidParameter {
                name: "equilibrium",
                value: worst,
                requirement: "each of eqs (1)-(4) balanced within the relative tolerance",
            });
        }
        Ok(OperatingPoint {
            load_speed: w,
            motor_speed: w_m,
            armature_current: i_a,
            field_current: i_f,
            armature_voltage: v_a,
            field_voltage: v_f,
            load_torque: tau,
        })
    }
}

impl ContinuousBlock<4, 3, 4> for DcMotor {
    fn derivative(&self, _t: f64, x: &SVector<f64, 4>, u: &SVector<f64, 3>) -> SVector<f64, 4> {
        let p = &self.params.values;
        let (w, w_m, i_a, i_f) = (x[0], x[1], x[2], x[3]);
        let (v_a, v_f, tau) = (u[0], u[1], u[2]);
        SVector::<f64, 4>::new(
            (p.backlash_gain * w_m - w) / p.backlash_time_constant,
            (p.motor_constant * i_f * i_a - p.viscous_friction * w_m - tau) / p.inertia,
            (v_a - p.armature_resistance * i_a - p.motor_constant * i_f * w_m)
                / p.armature_inductance,
            (v_f - p.field_resistance * i_f) / p.field_inductance,
        )
    }

    fn output(&self, _t: f64, x: &SVector<f64, 4>, _u: &SVector<f64, 3>) -> SVector<f64, 4> {
        *x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A plausible motor of a few kilowatts (not any paper's).
    fn values() -> DcMotorValues {
        DcMotorValues {
            armature_resistance: 1.2,
            armature_inductance: 0.009,
            field_resistance: 60.0,
            field_inductance: 60.0,
            motor_constant: 0.33,
            inertia: 0.17,
            viscous_friction: 0.06,
            backlash_gain: 0.96,
            backlash_time_constant: 0.085,
        }
    }

    #[test]
    fn every_parameter_is_validated_by_name() {
        type Setter = fn(&mut DcMotorValues, f64);
        let cases: [(&str, Setter); 9] = [
            ("armature_resistance", |v, x| v.armature_resistance = x),
            ("armature_inductance", |v, x| v.armature_inductance = x),
            ("field_resistance", |v, x| v.field_resistance = x),
            ("field_inductance", |v, x| v.field_inductance = x),
            ("motor_constant", |v, x| v.motor_constant = x),
            ("inertia", |v, x| v.inertia = x),
            ("viscous_friction", |v, x| v.viscous_friction = x),
            ("backlash_gain", |v, x| v.backlash_gain = x),
            ("backlash_time_constant", |v, x| {
                v.backlash_time_constant = x
            }),
        ];
        for (expected, set) in cases {
            for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
                let mut v = values();
                set(&mut v, bad);
                match DcMotorParams::new(v) {
                    Err(PlantError::InvalidParameter { name, .. }) => assert_eq!(name, expected),
                    other => panic!("{expected} = {bad}: {other:?}"),
                }
            }
        }
        assert_eq!(DcMotorParams::new(values()).unwrap().values(), values());
    }

    #[test]
    fn steady_states_are_equilibria_of_the_nonlinear_dynamics() {
        let motor = DcMotor::new(DcMotorParams::new(values()).unwrap());
        // Residual |f(x0, u0)| relative to the size of the terms of each equation: the
        // equilibria are computed in closed form, so only rounding (~1e-13) remains.
        for (v_a, v_f, tau) in [
            (211.5, 194.4, 4.26),
            (100.0, 50.0, 0.0),
            (-30.0, 10.0, -2.0),
        ] {
            let op = motor.steady_state(v_a, v_f, tau).unwrap();
            let dx = motor.derivative(0.0, &op.state(), &op.inputs());
            assert!(dx.norm() < 1e-10 * (1.0 + op.state().norm()), "{dx}");
        }
        let op = motor.at_motor_speed(150.0, 120.0, 3.0).unwrap();
        let dx = motor.derivative(0.0, &op.state(), &op.inputs());
        assert!(dx.norm() < 1e-10 * op.state().norm(), "{dx}");
        // The two constructions agree: holding the speed needs exactly the voltage that
        // produces it.
        let back = motor
            .steady_state(op.armature_voltage(), op.field_voltage(), op.load_torque())
            .unwrap();
        assert!((back.motor_speed() - 150.0).abs() < 1e-9);
        assert!((back.load_speed() - motor.params().backlash_gain() * 150.0).abs() < 1e-9);
    }

    #[test]
    fn operating_point_inputs_are_checked() {
        let motor = DcMotor::new(DcMotorParams::new(values()).unwrap());
        assert!(matches!(
            motor.steady_state(f64::NAN, 1.0, 0.0),
            Err(PlantError::InvalidParameter {
                name: "armature_voltage",
                ..
            })
        ));
        assert!(matches!(
            motor.steady_state(1.0, f64::INFINITY, 0.0),
            Err(PlantError::InvalidParameter {
                name: "field_voltage",
                ..
            })
        ));
        assert!(matches!(
            motor.steady_state(1.0, 1.0, f64::NAN),
            Err(PlantError::InvalidParameter {
                name: "load_torque",
                ..
            })
        ));
        assert!(matches!(
            motor.at_motor_speed(f64::NAN, 1.0, 0.0),
            Err(PlantError::InvalidParameter {
                name: "motor_speed",
                ..
            })
        ));
        assert!(matches!(
            motor.at_motor_speed(10.0, 0.0, 0.0),
            Err(PlantError::InvalidParameter {
                name: "field_voltage",
                ..
            })
        ));
        // A field voltage so small that the armature current overflows.
        assert!(matches!(
            motor.at_motor_speed(10.0, 1e-320, 1.0),
            Err(PlantError::InvalidParameter {
                name: "armature_current",
                ..
            })
        ));
        assert!(matches!(
            motor.steady_state(f64::MAX, f64::MAX, 0.0),
            Err(PlantError::InvalidParameter { .. })
        ));
    }

    /// A computed equilibrium is kept bit for bit; a point off balance, a non-finite value or
    /// a bad tolerance is refused by name.
    #[test]
    fn given_operating_points_are_checked_to_balance() {
        let motor = DcMotor::new(DcMotorParams::new(values()).unwrap());
        let op = motor.at_motor_speed(150.0, 120.0, 3.0).unwrap();
        let state = [
            op.load_speed(),
            op.motor_speed(),
            op.armature_current(),
            op.field_current(),
        ];
        let inputs = [op.armature_voltage(), op.field_voltage(), op.load_torque()];
        let given = motor.operating_point(state, inputs, 1e-12).unwrap();
        assert_eq!(given, op);
        let dx = motor.derivative(0.0, &given.state(), &given.inputs());
        assert!(dx.norm() < 1e-10 * given.state().norm());
        let mut off = state;
        off[1] *= 1.01;
        assert!(matches!(
            motor.operating_point(off, inputs, 1e-6),
            Err(PlantError::InvalidParameter { name: "equilibrium", value, .. }) if value > 1e-3
        ));
        let mut nan = inputs;
        nan[2] = f64::NAN;
        assert!(matches!(
            motor.operating_point(state, nan, 1e-6),
            Err(PlantError::InvalidParameter {
                name: "load_torque",
                ..
            })
        ));
        assert!(matches!(
            motor.operating_point(state, inputs, -1.0),
            Err(PlantError::InvalidParameter {
                name: "relative_tolerance",
                ..
            })
        ));
    }
}
