//! Plans a car-like robot can drive (issue #36): the smoother, the Hybrid-A* search and
//! `validate --drive`.
