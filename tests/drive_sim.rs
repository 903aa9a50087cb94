//! The car-like and omnidirectional drives in the simulation (issue #36).
