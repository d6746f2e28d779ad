//! What a run concludes: the verdict's claims checked by re-running, which samples it names,
//! and the founding report's torque table.

mod first_and_binding;
mod report_numbers;
mod verdict;
