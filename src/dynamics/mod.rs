//! Crank torque and power from the loads on the wings, carried through the linkage by virtual
//! work, and the sizing of a torsion spring at the wing root.
