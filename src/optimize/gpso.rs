//! GPSO: a hybrid genetic-algorithm / particle-swarm optimiser (seed 000, section 4) as an
//! argmin solver.
