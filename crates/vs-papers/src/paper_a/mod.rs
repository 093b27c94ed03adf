//! Paper A: variable-structure model-following control of a separately excited DC motor
//! driving its load through a gear with backlash.
//!
//! - [`printed`]: the matrices printed in section 5, the reduced reference model, the
//!   reconstruction of physical parameters from the print, and the motor and gear
//!   parameter sets built from it;
//! - [`form`]: the five-state integral-augmented linearisation of section 2, built from the
//!   motor's own linear model by the general integral augmentation, and its comparison with
//!   the printed A_p;
//! - [`scenario`]: the closed loop of section 6 (reference model, VSMFC, exact ZOH);
//! - [`truth`]: the same controller on a truth model with a real backlash gap.

pub mod form;
pub mod printed;
pub mod scenario;
pub mod truth;
