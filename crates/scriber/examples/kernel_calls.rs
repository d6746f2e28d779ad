//! Calls one kernel many times on the UR3 bench model, for instruction counts that do not
//! depend on a noisy machine:
//!
//! ```sh
//! cargo build --release -p scriber --example kernel_calls
//! valgrind --tool=callgrind target/release/examples/kernel_calls mass_matrix 100000
//! ```
//!
//! Kernels: `fk`, `jacobian`, `gravity`, `rnea`, `mass_matrix` (the state of
//! `benches/kernels.rs`). Divide the instruction count of a run by its number of calls,
//! after subtracting a run with 0 calls (loading the model).

use scriber::{algorithm, model::robot_file, Data};
use std::hint::black_box;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let kernel = args.next().ok_or("usage: kernel_calls KERNEL CALLS")?;
    let calls: usize = args.next().ok_or("usage: kernel_calls KERNEL CALLS")?.parse()?;
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("benches/ur3.toml");
    let model = robot_file::load(&path)?;
    let mut data = Data::new(&model);
    let q = [0.31, -1.12, 1.57, -0.73, 0.48, 2.05];
    let qd = [0.5, -0.3, 0.2, 0.7, -0.6, 0.1];
    let qdd = [-0.2, 0.4, -0.5, 0.3, 0.6, -0.7];
    let wrench = [0.0; 6];
    // The choice is made once, outside the timed loops.
    let mut repeat = |kernel: &mut dyn FnMut(&mut Data)| {
        for _ in 0..calls {
            kernel(&mut data);
        }
    };
    match kernel.as_str() {
        "fk" => repeat(&mut |data| {
            algorithm::forward_kinematics(&model, data, black_box(&q));
        }),
        "jacobian" => repeat(&mut |data| {
            algorithm::jacobian(&model, data, black_box(&q));
        }),
        "gravity" => repeat(&mut |data| {
            algorithm::gravity(&model, data, black_box(&q));
        }),
        "rnea" => repeat(&mut |data| {
            let (qd, qdd) = (black_box(&qd), black_box(&qdd));
            algorithm::rnea(&model, data, black_box(&q), qd, qdd, &wrench);
        }),
        "mass_matrix" => repeat(&mut |data| {
            algorithm::mass_matrix(&model, data, black_box(&q));
        }),
        other => return Err(format!("unknown kernel {other:?}").into()),
    }
    black_box(&data);
    Ok(())
}
