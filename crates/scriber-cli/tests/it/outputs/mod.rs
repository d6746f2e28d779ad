//! The files `scriber draw` writes: the trajectory CSV, the HTML report, and the set of
//! outputs as a whole.

mod csv;
mod report;
mod set;
