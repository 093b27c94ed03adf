//! A hand-written baseline of paper A's closed-loop step (Fig. 3a): straight-line code on
//! plain `[f64; 5]` arrays for exactly this system — one input, the controller sampled at
//! every step (T_c = h), `sign` switching, the exogenous input F entering through D = e1, and
//! both LTI blocks discretised exactly under zero-order hold:
//!
//! ```text
//! e = x_m − x_p,  S = C e,
//! u_eq = (C B̂)⁻¹ [C A_m e + C (A_m − Â_p) x_p + C B_m r],          (A.5, F̂ = 0)
//! k = max(k₀, (|C| ā |x_p| + |C D| f̄ + |C| b̄ |u_eq| + η) / (1 − β)), (A.10)
//! u = u_eq + (C B̂)⁻¹ k sgn(S),
//! x_p⁺ = Φ_p x_p + Γ_p u + (Ψ_p D) F,   x_m⁺ = Φ_m x_m + Γ_m r.
//! ```
//!
//! It performs the same arithmetic as the library's generic loop, minus what the library
//! cannot know in general: the output matrix is the identity, the disturbance is one column
//! (`Ψ_p D` is precomputed), the model has no disturbance, and the signals are single steps.
//! It checks only the final plant state for finiteness, once per step. The coefficients are
//! computed here from the printed matrices and the design's C, (C B̂)⁻¹ and β, independently
//! of the controller's own precomputation.

use vs_control::model_following::UncertainPlant;
use vs_design::Mat;
use vs_design::dense::from_static;
use vs_design::expm::zoh_discretise;
use vs_papers::paper_a::printed::PAPER_A_D;
use vs_papers::paper_a::scenario::{PaperAOptions, paper_a_design, printed_model, printed_plant};
use vs_sim::SimError;

/// A step signal `before` for `t < time`, `after` from `time` on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Step {
    pub(crate) time: f64,
    pub(crate) before: f64,
    pub(crate) after: f64,
}

impl Step {
    #[inline(always)]
    fn value(&self, t: f64) -> f64 {
        if t >= self.time {
            self.after
        } else {
            self.before
        }
    }
}

/// Paper A's loop of Fig. 3a as straight-line code.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HandWrittenPaperA {
    pub(crate) h: f64,
    pub(crate) phi_p: [[f64; 5]; 5],
    pub(crate) gamma_p: [f64; 5],
    pub(crate) psi_d_p: [f64; 5],
    pub(crate) phi_m: [[f64; 5]; 5],
    pub(crate) gamma_m: [f64; 5],
    pub(crate) c: [f64; 5],
    pub(crate) c_am: [f64; 5],
    pub(crate) c_am_minus_ap: [f64; 5],
    pub(crate) c_bm: f64,
    pub(crate) g_inv: f64,
    pub(crate) abs_c_abar: [f64; 5],
    pub(crate) abs_cd_fbar: f64,
    pub(crate) abs_c_bbar: f64,
    pub(crate) eta: f64,
    pub(crate) inv_one_minus_beta: f64,
    pub(crate) gain_floor: f64,
    pub(crate) model_input: Step,
    pub(crate) plant_reference: Step,
    pub(crate) step_index: u64,
    pub(crate) plant_state: [f64; 5],
    pub(crate) model_state: [f64; 5],
    pub(crate) input: f64,
}

/// A 1×n row times an n×m matrix, as a plain row.
fn row_times(row: &[f64; 5], m: &[[f64; 5]; 5]) -> [f64; 5] {
    core::array::from_fn(|j| (0..5).map(|i| row[i] * m[i][j]).sum())
}

fn to_array(m: &Mat<f64>) -> [[f64; 5]; 5] {
    core::array::from_fn(|i| core::array::from_fn(|j| m[(i, j)]))
}

#[inline(always)]
fn dot(a: &[f64; 5], b: &[f64; 5]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3] + a[4] * b[4]
}

impl HandWrittenPaperA {
    /// The loop of [`PaperAOptions::figure_3a`] (1 p.u. step of r at t = 0, F = 0) at rest.
    ///
    /// # Errors
    /// Errors of the design layer.
    pub fn figure_3a() -> Result<Self, SimError> {
        let config = PaperAOptions::figure_3a()?;
        let design = paper_a_design(&config)?;
        let (ap, bp) = printed_plant();
        let (am, bm) = printed_model();
        let h = config.step;
        let d = Mat::from_fn(5, 1, |i, _| PAPER_A_D[i]);
        let bounds = UncertainPlant::with_relative_bounds(
            from_static(&ap),
            from_static(&bp),
            d.clone(),
            config.a_relative_bound,
            config.b_relative_bound,
            vec![config.f_bound],
        )?;
        let plant_inputs = Mat::from_fn(5, 2, |i, j| if j == 0 { bp[i] } else { d[(i, 0)] });
        let (phi_p, gammas_p) =
            zoh_discretise(from_static(&ap).as_ref(), plant_inputs.as_ref(), h)?;
        let model_inputs = Mat::from_fn(5, 1, |i, _| bm[i]);
        let (phi_m, gamma_m) = zoh_discretise(from_static(&am).as_ref(), model_inputs.as_ref(), h)?;

        let c: [f64; 5] = core::array::from_fn(|j| design.c()[(0, j)]);
        let abs_c = c.map(f64::abs);
        let am_rows = to_array(&from_static(&am));
        let am_minus_ap = to_array(&from_static(&(am - ap)));
        let a_bound = to_array(&bounds.a_bound().to_owned());
        let cd: f64 = (0..5).map(|i| c[i] * PAPER_A_D[i]).sum();
        Ok(Self {
            h,
            phi_p: to_array(&phi_p),
            gamma_p: core::array::from_fn(|i| gammas_p[(i, 0)]),
            psi_d_p: core::array::from_fn(|i| gammas_p[(i, 1)]),
            phi_m: to_array(&phi_m),
            gamma_m: core::array::from_fn(|i| gamma_m[(i, 0)]),
            c,
            c_am: row_times(&c, &am_rows),
            c_am_minus_ap: row_times(&c, &am_minus_ap),
            c_bm: (0..5).map(|i| c[i] * bm[i]).sum(),
            g_inv: design.cb_inverse()[(0, 0)],
            abs_c_abar: row_times(&abs_c, &a_bound),
            abs_cd_fbar: cd.abs() * config.f_bound,
            abs_c_bbar: (0..5).map(|i| abs_c[i] * bounds.b_bound()[(i, 0)]).sum(),
            eta: config.eta,
            inv_one_minus_beta: 1.0 / (1.0 - design.beta()),
            gain_floor: design.options().gain_floor,
            model_input: Step {
                time: 0.0,
                before: 0.0,
                after: 1.0,
            },
            plant_reference: Step {
                time: 0.0,
                before: 0.0,
                after: 0.0,
            },
            step_index: 0,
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
        self.step_index = step_index;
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

    /// The sliding variable `S = C (x_m − x_p)` at the current grid instant.
    pub fn sliding_variable(&self) -> f64 {
        let e: [f64; 5] = core::array::from_fn(|i| self.model_state[i] - self.plant_state[i]);
        dot(&self.c, &e)
    }

    /// One closed-loop step from `t_k` to `t_{k+1}`; `false` if the plant state turned
    /// non-finite.
    #[inline]
    pub fn step(&mut self) -> bool {
        let t = self.step_index as f64 * self.h;
        let r = self.model_input.value(t);
        let f = self.plant_reference.value(t);
        let xp = self.plant_state;
        let xm = self.model_state;
        let e = [
            xm[0] - xp[0],
            xm[1] - xp[1],
            xm[2] - xp[2],
            xm[3] - xp[3],
            xm[4] - xp[4],
        ];
        let s = dot(&self.c, &e);
        let u_eq =
            self.g_inv * (dot(&self.c_am, &e) + dot(&self.c_am_minus_ap, &xp) + self.c_bm * r);
        let abs_xp = [
            xp[0].abs(),
            xp[1].abs(),
            xp[2].abs(),
            xp[3].abs(),
            xp[4].abs(),
        ];
        let rho = dot(&self.abs_c_abar, &abs_xp) + self.abs_cd_fbar + self.abs_c_bbar * u_eq.abs();
        let k = ((rho + self.eta) * self.inv_one_minus_beta).max(self.gain_floor);
        let sigma = if s > 0.0 {
            1.0
        } else if s < 0.0 {
            -1.0
        } else {
            0.0
        };
        let u = u_eq + self.g_inv * (k * sigma);
        let mut xp_next = [0.0; 5];
        let mut xm_next = [0.0; 5];
        for i in 0..5 {
            xp_next[i] = dot(&self.phi_p[i], &xp) + self.gamma_p[i] * u + self.psi_d_p[i] * f;
            xm_next[i] = dot(&self.phi_m[i], &xm) + self.gamma_m[i] * r;
        }
        self.plant_state = xp_next;
        self.model_state = xm_next;
        self.input = u;
        self.step_index += 1;
        xp_next.iter().all(|x| x.is_finite())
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
