//! The fastest hand-written code for paper A's closed-loop step (Fig. 3a) that this project
//! knows: the loop of [`crate::baseline::HandWrittenPaperA`] with every coefficient that is
//! zero (or one) by the structure of the system left out of the arithmetic.
//!
//! The structure, checked entry by entry when the loop is built (an entry that is not
//! exactly 0 or 1 where the code assumes it is an error, not a silently wrong loop):
//!
//! - x1 (the integral of the speed error) feeds nothing back, so column 1 of A_p and A_m is
//!   zero and column 1 of Φ_p, Φ_m is e1; x3 (the load speed) does not enter the model
//!   (column 3 of A_m is zero, column 3 of Φ_m is e3);
//! - x5 (the field current) is driven by nothing but itself (row 5 of A_p, A_m and of B is
//!   zero): row 5 of Φ is `e^{−h} e5ᵀ`, row 5 of Γ is zero;
//! - the switching vector has no x3 entry (C is designed on [x1, x2, x4, x5]), so
//!   C A_m, C (A_m − A_p) and |C| ā lose the columns above;
//! - Fig. 3a's exogenous input F is zero, so the `Ψ D F` term is absent.
//!
//! What is left per step: 4 + 3 + 4 + 4 products for S, the two parts of u_eq and ρ, 4 × 4 +
//! 4 + 1 for the plant and 4 × 3 + 4 + 1 for the model, against 20, 30 and 30 for the dense
//! loop. The sums are written as balanced pairs, which shortens the dependency chain from
//! x_p through S and u back to x_p. Finiteness is tested once per step on the sum of both
//! states, as the library does.

use vs_sim::SimError;

use crate::baseline::HandWrittenPaperA;

/// Paper A's loop of Fig. 3a with its structural zeros left out.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StructuredPaperA {
    h: f64,
    /// Columns 2…5 of Φ_p, rows 1…4 (row 5 is `phi_p_55 e5ᵀ`, column 1 is e1).
    phi_p: [[f64; 4]; 4],
    phi_p_55: f64,
    /// Rows 1…4 of Γ_p (row 5 is zero).
    gamma_p: [f64; 4],
    /// Columns 2, 4, 5 of Φ_m, rows 1…4 (columns 1 and 3 are e1 and e3).
    phi_m: [[f64; 4]; 3],
    phi_m_55: f64,
    /// Rows 1…4 of Γ_m.
    gamma_m: [f64; 4],
    /// C on x1, x2, x4, x5.
    c: [f64; 4],
    /// C A_m on x2, x4, x5.
    c_am: [f64; 3],
    /// C (A_m − A_p) on x2…x5.
    c_am_minus_ap: [f64; 4],
    c_bm: f64,
    g_inv: f64,
    /// |C| ā on x2…x5.
    abs_c_abar: [f64; 4],
    /// |C D| f̄ + η, the constant part of ρ + η.
    rho_constant: f64,
    abs_c_bbar: f64,
    inv_one_minus_beta: f64,
    gain_floor: f64,
    /// r = 1 from t = `step_time` on (Fig. 3a's step), 0 before.
    step_time: f64,
    grid_index: f64,
    plant_state: [f64; 5],
    model_state: [f64; 5],
    input: f64,
}

/// The entry `value` of `name` must be exactly `expected` for the structured code to be
/// this system's loop.
fn require(name: &'static str, value: f64, expected: f64) -> Result<(), SimError> {
    if value == expected {
        Ok(())
    } else {
        Err(SimError::InvalidParameter {
            name,
            value,
            requirement: "exactly the 0 or 1 that the structured loop leaves out",
        })
    }
}

impl StructuredPaperA {
    /// The loop of Fig. 3a at rest, from the coefficients of the dense hand-written loop.
    ///
    /// # Errors
    /// Errors of the design layer; [`SimError::InvalidParameter`] if a coefficient that the
    /// structure makes 0 or 1 is not exactly that.
    pub fn figure_3a() -> Result<Self, SimError> {
        let k = HandWrittenPaperA::figure_3a()?;
        // Column 1 of both transition matrices is e1; column 3 of Φ_m is e3.
        for (i, (&p, &m)) in k.phi_p.iter().zip(k.phi_m.iter()).enumerate() {
            let unit = if i == 0 { 1.0 } else { 0.0 };
            require("Φ_p column 1", p[0], unit)?;
            require("Φ_m column 1", m[0], unit)?;
            require("Φ_m column 3", m[2], if i == 2 { 1.0 } else { 0.0 })?;
        }
        // Row 5 of Φ_p, Φ_m is diagonal, row 5 of Γ_p, Γ_m is zero.
        for j in 0..4 {
            require("Φ_p row 5", k.phi_p[4][j], 0.0)?;
            require("Φ_m row 5", k.phi_m[4][j], 0.0)?;
        }
        require("Γ_p row 5", k.gamma_p[4], 0.0)?;
        require("Γ_m row 5", k.gamma_m[4], 0.0)?;
        require("C x3", k.c[2], 0.0)?;
        require("C A_m x1", k.c_am[0], 0.0)?;
        require("C A_m x3", k.c_am[2], 0.0)?;
        require("C (A_m − A_p) x1", k.c_am_minus_ap[0], 0.0)?;
        require("|C| ā x1", k.abs_c_abar[0], 0.0)?;
        require("time of the step of r", k.model_input.time, 0.0)?;
        require("r before its step", k.model_input.before, 0.0)?;
        require("r after its step", k.model_input.after, 1.0)?;
        require("F before its step", k.plant_reference.before, 0.0)?;
        require("F after its step", k.plant_reference.after, 0.0)?;
        let [c1, c2, _, c4, c5] = k.c;
        let [_, am2, _, am4, am5] = k.c_am;
        let [_, d2, d3, d4, d5] = k.c_am_minus_ap;
        let [_, a2, a3, a4, a5] = k.abs_c_abar;
        Ok(Self {
            h: k.h,
            phi_p: core::array::from_fn(|j| core::array::from_fn(|i| k.phi_p[i][j + 1])),
            phi_p_55: k.phi_p[4][4],
            gamma_p: core::array::from_fn(|i| k.gamma_p[i]),
            phi_m: [1, 3, 4].map(|j| core::array::from_fn(|i| k.phi_m[i][j])),
            phi_m_55: k.phi_m[4][4],
            gamma_m: core::array::from_fn(|i| k.gamma_m[i]),
            c: [c1, c2, c4, c5],
            c_am: [am2, am4, am5],
            c_am_minus_ap: [d2, d3, d4, d5],
            c_bm: k.c_bm,
            g_inv: k.g_inv,
            abs_c_abar: [a2, a3, a4, a5],
            rho_constant: k.abs_cd_fbar + k.eta,
            abs_c_bbar: k.abs_c_bbar,
            inv_one_minus_beta: k.inv_one_minus_beta,
            gain_floor: k.gain_floor,
            step_time: k.model_input.time,
            grid_index: 0.0,
            plant_state: [0.0; 5],
            model_state: [0.0; 5],
            input: 0.0,
        })
    }

    /// Back to rest at t = 0.
    pub fn reset(&mut self) {
        self.set_state(0, [0.0; 5], [0.0; 5]);
    }

    /// Puts the loop at grid index `step_index` with the given plant and model states.
    pub fn set_state(&mut self, step_index: u64, plant_state: [f64; 5], model_state: [f64; 5]) {
        self.grid_index = step_index as f64;
        self.plant_state = plant_state;
        self.model_state = model_state;
        self.input = 0.0;
    }

    /// The plant state x_p at the current grid instant.
    pub fn plant_state(&self) -> [f64; 5] {
        self.plant_state
    }

    /// The model state x_m at the current grid instant.
    pub fn model_state(&self) -> [f64; 5] {
        self.model_state
    }

    /// The plant input u applied over the last step.
    pub fn input(&self) -> f64 {
        self.input
    }

    /// One closed-loop step from `t_k` to `t_{k+1}`; `false` if a state turned non-finite.
    #[inline]
    pub fn step(&mut self) -> bool {
        let t = self.grid_index * self.h;
        let r = if t >= self.step_time { 1.0 } else { 0.0 };
        let [x1, x2, x3, x4, x5] = self.plant_state;
        let [m1, m2, m3, m4, m5] = self.model_state;
        let (e1, e2, e4, e5) = (m1 - x1, m2 - x2, m4 - x4, m5 - x5);
        let c = &self.c;
        let s = (c[0] * e1 + c[1] * e2) + (c[2] * e4 + c[3] * e5);
        let am = &self.c_am;
        let d = &self.c_am_minus_ap;
        let model_part = am[0] * e2 + (am[1] * e4 + am[2] * e5);
        let plant_part = (d[0] * x2 + d[1] * x3) + (d[2] * x4 + d[3] * x5);
        let u_eq = self.g_inv * ((model_part + plant_part) + self.c_bm * r);
        let a = &self.abs_c_abar;
        let state_bound = (a[0] * x2.abs() + a[1] * x3.abs()) + (a[2] * x4.abs() + a[3] * x5.abs());
        let rho = (state_bound + self.rho_constant) + self.abs_c_bbar * u_eq.abs();
        let raw_gain = rho * self.inv_one_minus_beta;
        let k = if raw_gain > self.gain_floor {
            raw_gain
        } else {
            self.gain_floor
        };
        let sigma = if s > 0.0 {
            1.0
        } else if s < 0.0 {
            -1.0
        } else {
            0.0
        };
        let u = u_eq + self.g_inv * (k * sigma);
        let p = &self.phi_p;
        let plant: [f64; 4] = core::array::from_fn(|i| {
            let free = (p[0][i] * x2 + p[1][i] * x3) + (p[2][i] * x4 + p[3][i] * x5);
            free + self.gamma_p[i] * u
        });
        let m = &self.phi_m;
        let model: [f64; 4] = core::array::from_fn(|i| {
            (m[0][i] * m2 + (m[1][i] * m4 + m[2][i] * m5)) + self.gamma_m[i] * r
        });
        self.plant_state = [
            plant[0] + x1,
            plant[1],
            plant[2],
            plant[3],
            self.phi_p_55 * x5,
        ];
        self.model_state = [
            model[0] + m1,
            model[1],
            model[2] + m3,
            model[3],
            self.phi_m_55 * m5,
        ];
        self.input = u;
        self.grid_index += 1.0;
        let total = self.plant_state.iter().sum::<f64>() + self.model_state.iter().sum::<f64>();
        total.is_finite()
    }

    /// Runs `n_steps` steps from rest; `false` if a state turned non-finite.
    pub fn run(&mut self, n_steps: u64) -> bool {
        self.reset();
        let mut finite = true;
        for _ in 0..n_steps {
            finite &= self.step();
        }
        finite
    }
}
