//! `scriber`: joint motion and joint torques for a robot arm that draws on a wall.
//!
//! A thin program over the `scriber` library: it parses arguments, reads and writes files,
//! prints, and picks the exit status (0 success, 1 a `--strict` check failed, 2 bad input or
//! an I/O failure; see `docs/errors.md`).

mod cell;
mod cli;
mod draw;
mod eval;
mod export;
mod output;
mod place;
mod replay;
mod robot;
mod sweep;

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
        cli::Command::Place(place_args) => place::run(&place_args),
        cli::Command::Sweep(sweep_args) => sweep::run(&sweep_args),
        cli::Command::Export(export_args) => export::run(&export_args),
    };
    match result {
        Ok(code) => code,
        Err(err) => {
            eprintln!("{}", report(err.chain().map(|cause| cause.to_string())));
            ExitCode::from(2)
        }
    }
}

/// The longest line printed whole for an error, characters; longer ones lose their middle.
const MAX_LINE_CHARS: usize = 480;
/// What a cut line keeps of its start and its end, characters: the start says where and
/// what, the end usually what to do about it; with the note and a `  caused by: ` prefix
/// the line stays within [`MAX_LINE_CHARS`].
const CUT_KEEP: (usize, usize) = (280, 140);
/// The most printed for an error, bytes; the rest is cut.
const MAX_REPORT_BYTES: usize = 4096;

/// An error for the terminal, from the `Display` of each error of its chain: `error: ...`
/// then `  caused by: ...` a cause a line. scriber's errors end their message with their
/// cause's (so `to_string()` is complete), which is stripped here to print each once; a
/// level that is only a file name stays on the line of its cause. Lines
/// longer than [`MAX_LINE_CHARS`] and reports longer than [`MAX_REPORT_BYTES`] are cut, the
/// last defence against a message that quotes a pathological input.
fn report(chain: impl Iterator<Item = String>) -> String {
    let messages: Vec<String> = chain.collect();
    let mut parts: Vec<String> = Vec::new();
    for (i, message) in messages.iter().enumerate() {
        let own = match messages.get(i + 1) {
            // A wrapper that says nothing more than its cause.
            Some(cause) if cause == message => continue,
            Some(cause) => message
                .strip_suffix(cause.as_str())
                .and_then(|m| m.strip_suffix(": "))
                .unwrap_or(message),
            None => message,
        };
        match parts.last_mut() {
            // A level that only names a file (a robot file over its joint's error) reads
            // best on one line with its cause.
            Some(previous) if !previous.contains(char::is_whitespace) => {
                *previous = format!("{previous}: {own}")
            }
            _ => parts.push(own.to_string()),
        }
    }
    let mut report = String::new();
    for (i, part) in parts.iter().enumerate() {
        let prefix = if i == 0 { "error: " } else { "\n  caused by: " };
        report.push_str(prefix);
        report.push_str(&part.lines().map(cut_line).collect::<Vec<_>>().join("\n"));
    }
    if report.len() > MAX_REPORT_BYTES {
        let mut end = MAX_REPORT_BYTES;
        while !report.is_char_boundary(end) {
            end -= 1;
        }
        let cut = report.len() - end;
        report.truncate(end);
        report.push_str(&format!("... ({cut} more bytes not shown)"));
    }
    report
}

fn cut_line(line: &str) -> String {
    let count = line.chars().count();
    if count <= MAX_LINE_CHARS {
        return line.to_string();
    }
    let (head, tail) = CUT_KEEP;
    let start: String = line.chars().take(head).collect();
    let end: String = line.chars().skip(count - tail).collect();
    format!(
        "{start} ... ({} characters not shown) ... {end}",
        count - head - tail
    )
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

#[cfg(test)]
mod tests {
    use super::*;

    fn chain(messages: &[&str]) -> String {
        report(messages.iter().map(|m| m.to_string()))
    }

    #[test]
    fn each_cause_prints_once_on_its_own_line() {
        let printed = chain(&[
            "s.toml:1:9: robot = \"arm.toml\": arm.toml: joint 2: `mass` must be > 0",
            "arm.toml: joint 2: `mass` must be > 0",
            "joint 2: `mass` must be > 0",
        ]);
        assert_eq!(
            printed,
            "error: s.toml:1:9: robot = \"arm.toml\"\n  caused by: arm.toml: joint 2: `mass` must be > 0"
        );
        // Context that does not repeat its cause, and a wrapper equal to its cause.
        let printed = chain(&[
            "cannot write out/summary.json",
            "Permission denied",
            "Permission denied",
        ]);
        assert_eq!(
            printed,
            "error: cannot write out/summary.json\n  caused by: Permission denied"
        );
    }

    #[test]
    fn multi_line_messages_keep_their_lines() {
        let message = "s.toml:2:5: oops\n  |\n2 | a = = 1\n  |     ^";
        assert_eq!(chain(&[message]), format!("error: {message}"));
    }

    #[test]
    fn pathological_messages_are_cut() {
        let long = "x".repeat(200_000);
        let printed = chain(&[&long]);
        assert!(printed.len() < MAX_LINE_CHARS + 100, "{}", printed.len());
        assert!(
            printed.contains(" ... (199580 characters not shown) ... "),
            "{printed}"
        );
        // The end of a long line, where the advice usually is, is kept.
        let advice = format!("{}: move the wall closer", "p".repeat(600));
        assert!(chain(&[&advice]).ends_with("move the wall closer"));
        let many: String = (0..1000).map(|i| format!("line {i}\n")).collect();
        let printed = chain(&[&many]);
        assert!(printed.len() <= MAX_REPORT_BYTES + 40, "{}", printed.len());
        assert!(printed.ends_with("more bytes not shown)"), "{printed}");
        assert!(printed.lines().all(|l| l.chars().count() <= MAX_LINE_CHARS + 50));
    }
}
