//! Linear algebra shared by inflation and the solver.

pub mod sparse_spd;
