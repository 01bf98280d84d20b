//! Aerodynamic loads of a flapping wing: force-coefficient models, the wing description
//! (planform, mass, pitch law) and the quasi-steady blade-element model driven by a wing's
//! sampled motion.
