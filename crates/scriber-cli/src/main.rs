//! `scriber`: joint motion and joint torques for a robot arm that draws on a wall.
//!
//! A thin program over the `scriber` library: it parses arguments, reads and writes files,
//! prints, and picks the exit status (0 success, 1 a `--strict` check failed, 2 bad input).

mod cli;
mod draw;
mod eval;
mod output;
mod robot;

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    reset_sigpipe();
    let args = cli::Cli::parse();
    let result = match args.command {
        cli::Command::Robots => robot::list(),
        cli::Command::Robot { action } => robot::run(action),
        cli::Command::Eval(eval_args) => eval::run(&eval_args),
        cli::Command::Draw(draw_args) => draw::run(&draw_args),
    };
    match result {
        Ok(code) => code,
        Err(err) => {
            let mut message = format!("error: {err}");
            for cause in err.chain().skip(1) {
                message.push_str(&format!(": {cause}"));
            }
            eprintln!("{message}");
            ExitCode::from(2)
        }
    }
}

/// Lets `scriber ... | head` end quietly, as command-line tools do, instead of failing on a
/// closed pipe.
fn reset_sigpipe() {
    #[cfg(unix)]
    // SAFETY: restoring the default disposition of SIGPIPE before any thread starts.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}
