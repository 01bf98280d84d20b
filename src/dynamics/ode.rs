//! The one call into ode_solvers: a state carried from one time to another by Dopri5 with its
//! error control and sparse output. Its endpoint is the integrated state itself; the dense
//! output of ode_solvers 0.6.2 is not used (on a forced oscillator it is off by 1e-3 at a
//! 1e-10 tolerance), nor its Dop853 (which mistakes a time-dependent forcing for stiffness).

use ode_solvers::{Dopri5, OutputType, SVector, System};

/// The state at `end` of `system` started at `y` at `start`, to relative tolerance `rtol` and
/// absolute tolerance `atol`; the integrator's complaint in words when it gives up.
pub(crate) fn advance<F, const N: usize>(
    system: F,
    start: f64,
    end: f64,
    y: SVector<f64, N>,
    rtol: f64,
    atol: f64,
) -> Result<SVector<f64, N>, String>
where
    F: System<f64, SVector<f64, N>>,
{
    let mut solver = Dopri5::new(system, start, end, end - start, y, rtol, atol);
    solver.set_output(OutputType::Sparse);
    solver.integrate().map_err(|e| e.to_string())?;
    solver
        .y_out()
        .last()
        .copied()
        .ok_or_else(|| "no output".to_string())
}
