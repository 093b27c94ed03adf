//! Paper B: sliding-mode output zeroing with actuator and sensor hysteresis (Boeing 747).

use super::Context;

/// Runs every paper-B section.
pub fn run(ctx: &mut Context) -> Result<(), String> {
    ctx.progress("paper B");
    ctx.report.heading(
        2,
        "Paper B — output zeroing with actuator and sensor hysteresis",
    );
    ctx.report
        .para("Not yet reproduced: the sections of this paper are added as the library grows.");
    Ok(())
}
