//! What a run concludes: the verdict's claims checked by re-running, and the founding
//! report's torque table.

mod report_numbers;
mod verdict;
