//! Command-line arguments.

use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

/// Joint motion and joint torques for a robot arm that draws on a wall while pressing on it.
#[derive(Debug, Parser)]
#[command(name = "scriber", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// List the built-in robot models.
    Robots,
    /// Show or export a robot model.
    Robot {
        #[command(subcommand)]
        action: RobotAction,
    },
    /// Evaluate kinematics and dynamics at one joint state.
    Eval(EvalArgs),
    /// Simulate a drawing task: the built-in report scenario, or a scenario file.
    Draw(DrawArgs),
}

#[derive(Debug, Subcommand)]
pub enum RobotAction {
    /// Print the DH table, inertials, limits and rated torques.
    Show {
        /// A built-in name (see `scriber robots`), a robot file or a URDF file.
        robot: String,
        /// URDF only: the tip link (default: the end of the longest chain of movable joints).
        #[arg(long, value_name = "LINK")]
        tip: Option<String>,
    },
    /// Print the model as a robot file that loads back to the same model.
    Export {
        /// A built-in name or a robot file.
        robot: String,
    },
}

#[derive(Debug, Args)]
pub struct EvalArgs {
    /// A built-in name (see `scriber robots`), a robot file or a URDF file.
    #[arg(long)]
    pub robot: String,
    /// URDF only: the tip link, the TCP (default: the end of the longest chain of movable
    /// joints).
    #[arg(long, value_name = "LINK")]
    pub tip: Option<String>,
    /// Joint positions, comma-separated (rad or m; degrees for revolute joints with --deg).
    #[arg(long, allow_hyphen_values = true, value_name = "Q1,Q2,...")]
    pub q: String,
    /// Joint velocities (rad/s or m/s; deg/s with --deg). Default zero.
    #[arg(long, allow_hyphen_values = true, value_name = "QD1,...")]
    pub qd: Option<String>,
    /// Joint accelerations (rad/s^2 or m/s^2; deg/s^2 with --deg). Default zero.
    #[arg(long, allow_hyphen_values = true, value_name = "QDD1,...")]
    pub qdd: Option<String>,
    /// Wrench the environment applies on the tool at the TCP, base-frame components
    /// (N, N m). Default zero.
    #[arg(long, allow_hyphen_values = true, value_name = "FX,FY,FZ,MX,MY,MZ")]
    pub wrench: Option<String>,
    /// Read revolute joint values in degrees (prismatic joints stay in metres).
    #[arg(long)]
    pub deg: bool,
    /// Print exactly one JSON object instead of tables.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Args)]
pub struct DrawArgs {
    /// Scenario file (TOML). Without it, the founding report's scenario runs.
    pub scenario: Option<PathBuf>,
    /// Output folder for trajectory.csv, summary.json and the plots.
    #[arg(long, default_value = "scriber-out")]
    pub out: PathBuf,
    /// Exit with status 1 when a joint limit, a rated torque or reachability is violated.
    #[arg(long)]
    pub strict: bool,
    /// Skip the PNG and SVG plots.
    #[arg(long)]
    pub no_plots: bool,
    /// Print the summary as JSON on standard output instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Print nothing but warnings and errors.
    #[arg(long, short)]
    pub quiet: bool,
}
