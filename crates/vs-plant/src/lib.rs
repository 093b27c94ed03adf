//! Plant models (DC motor with gear backlash, Boeing 747 lateral dynamics), the backlash describing function and hard nonlinear elements.
//!
//! Work in progress: see the project's issues for what this crate will hold.
