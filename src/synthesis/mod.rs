//! Dimensional synthesis in closed or convex form: link lengths straight from a target motion
//! (Freudenstein function generation as a bounded least-squares problem).

pub mod freudenstein;
