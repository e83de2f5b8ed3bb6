//! Linear algebra shared by inflation and the solver, and the compressed grouping
//! ([`buckets::Buckets`]) that it and the mesh tables are built with.

pub mod buckets;
pub mod sparse_spd;
