//! Paper B: sliding-mode output zeroing of square MIMO plants with uncertain actuator and
//! sensor hysteresis (Parlangeli & Corradini, IEEE TAC 2005), on the Boeing 747 lateral
//! model: hysteresis parameter sets, the SISO, sensor-only and MIMO loops of section VI, and
//! a classical yaw damper for contrast ([`scenario`]).

pub mod scenario;
