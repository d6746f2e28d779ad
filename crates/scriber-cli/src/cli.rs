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
    /// Find where to put the board: the placement with the most force headroom (or the
    /// smallest share of a rating) with every limit met.
    Place(PlaceArgs),
    /// Run a scenario over a grid of key values (`--vary`): one summary row a run, a heatmap.
    Sweep(SweepArgs),
    /// Export a scenario's checked motion for a real robot: a URScript program, a ROS 2
    /// JointTrajectory (YAML) or a joint trajectory CSV.
    Export(ExportArgs),
}

/// The formats `scriber export` writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ExportFormat {
    /// A URScript program for a Universal Robots controller: force mode while the pen is
    /// down, servoj along the checked joint trajectory at the controller's rate.
    Urscript,
    /// A ROS 2 `trajectory_msgs/msg/JointTrajectory` as YAML.
    Ros2Yaml,
    /// The joint trajectory: time, positions, rates, accelerations, pen state.
    Csv,
}

/// The UR controller generation, for its control rate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum UrController {
    /// e-Series: 500 Hz.
    ESeries,
    /// CB3: 125 Hz.
    Cb3,
}

#[derive(Debug, clap::Args)]
pub struct ExportArgs {
    /// Scenario file (TOML).
    pub scenario: PathBuf,
    /// What to write.
    #[arg(long = "to", value_enum)]
    pub format: ExportFormat,
    /// The file to write (replaced as a whole).
    #[arg(long)]
    pub out: PathBuf,
    /// Sample rate of the written trajectory, Hz. Default: the run's own samples for csv and
    /// ros2-yaml, the controller's rate for urscript.
    #[arg(long, value_name = "HZ")]
    pub rate: Option<f64>,
    /// The UR controller (urscript): its control rate and the servoj period.
    #[arg(long, value_enum, default_value = "e-series")]
    pub controller: UrController,
    /// Write the motion even when the verdict finds a broken limit.
    #[arg(long)]
    pub allow_infeasible: bool,
    /// urscript: the robot's joint angles are the UR controller's (needed for a robot that
    /// is not a catalog UR arm).
    #[arg(long)]
    pub assume_ur_angles: bool,
    /// Set a scenario key, as `draw --set` does (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

/// What `scriber place` optimises.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum PlaceObjective {
    /// The largest pressing force within every rating.
    Headroom,
    /// The smallest largest share of any joint's rating.
    Share,
}

#[derive(Debug, clap::Args)]
pub struct PlaceArgs {
    /// Scenario file (TOML), with a `wall.point`.
    pub scenario: PathBuf,
    /// A key to search and its range, `KEY=LOW:HIGH` (repeatable). Default: wall.distance
    /// -0.1:0.1 m, wall.point[1] and wall.point[2] within 0.1 m of the file's, wall.yaw_deg
    /// and wall.tilt_deg -15:15.
    #[arg(long, value_name = "KEY=LOW:HIGH")]
    pub search: Vec<String>,
    /// What to optimise.
    #[arg(long, value_enum, default_value = "headroom")]
    pub objective: PlaceObjective,
    /// Grid points a key of the coarse search (the local search starts from its best cells).
    #[arg(long, default_value_t = 3)]
    pub grid: usize,
    /// Best grid cells the local search (Nelder-Mead) starts from.
    #[arg(long, default_value_t = 3)]
    pub starts: usize,
    /// Nelder-Mead iterations from each start.
    #[arg(long, default_value_t = 40)]
    pub iterations: u64,
    /// Set a scenario key for every placement, as `draw --set` does (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Worker threads (default: one a core).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Output folder for best.toml and candidates.csv.
    #[arg(long, default_value = "scriber-place")]
    pub out: PathBuf,
    /// Print nothing but errors.
    #[arg(long, short)]
    pub quiet: bool,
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
    /// Are two models the same robot? TCP differences over random joint positions, the
    /// base and tool transforms that best align them, hints, and inertial differences.
    Compare(CompareArgs),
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
    /// Output folder for trajectory.csv, summary.json, the plots and report.html.
    #[arg(long, default_value = "scriber-out")]
    pub out: PathBuf,
    /// Set a scenario key, as the file would (repeatable; later ones win): a dotted path
    /// with 0-based indices and a TOML value, e.g. `contact.force=20`, `wall.point[0]=0.55`,
    /// `wall.point=[0.5,0,0.4]`, `robot=ur10e` (a bare word is a string).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Exit with status 1 when a joint limit, a speed limit, a rated torque, tracking,
    /// reachability or the wall (a link through it) is violated.
    #[arg(long)]
    pub strict: bool,
    /// Skip the PNG and SVG plots.
    #[arg(long)]
    pub no_plots: bool,
    /// Skip report.html, the self-contained page with the 3D replay and interactive plots.
    #[arg(long)]
    pub no_report: bool,
    /// Print the summary as JSON on standard output instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Print nothing but warnings and errors.
    #[arg(long, short)]
    pub quiet: bool,
    /// Write every Nth sample to trajectory.csv (and always the last); the summary still
    /// uses every sample.
    #[arg(long, value_name = "N", default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..))]
    pub csv_every: u64,
    /// Warn before the run when trajectory.csv would be larger than this, GB (10^9 bytes).
    #[arg(long, value_name = "GB", default_value_t = 1.0, value_parser = non_negative_gb)]
    pub csv_warn_gb: f64,
    /// Write no trajectory.csv (an old one in the output folder is removed, so it cannot
    /// pass for this run's).
    #[arg(long, conflicts_with = "csv_every")]
    pub no_csv: bool,
    /// Replay these joints instead of solving the motion: a CSV with `time_s` and one
    /// `q<i>_rad` (or `q<i>_m`) column a joint, as `scriber export --to csv` or
    /// `trajectory.csv` write it, or a robot's log; torques and the verdict follow it. Rows
    /// at the scenario's sample times are used as they are, others interpolated linearly.
    #[arg(long, value_name = "FILE.csv")]
    pub joints: Option<PathBuf>,
}

#[derive(Debug, Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct SweepArgs {
    #[command(subcommand)]
    pub action: Option<SweepAction>,
    /// Scenario file (TOML).
    #[arg(required = true)]
    pub scenario: Option<PathBuf>,
    /// A key to vary, as `--set` names it: `KEY=START:STOP:COUNT` (COUNT evenly spaced values
    /// from START to STOP, both included) or `KEY=v1,v2,...` (each value as `--set` types it).
    /// Repeatable: every combination runs, the first --vary varying slowest.
    #[arg(
        long = "vary",
        value_name = "KEY=VALUES",
        required = true,
        allow_hyphen_values = true
    )]
    pub vary: Vec<String>,
    /// Set a scenario key for every run, as `scriber draw --set` does (repeatable; a --vary of
    /// the same key wins).
    #[arg(long = "set", value_name = "KEY=VALUE", allow_hyphen_values = true)]
    pub set: Vec<String>,
    /// Output folder for sweep.csv, sweep.jsonl and the heatmap (replaced as a whole).
    #[arg(long, default_value = "scriber-sweep")]
    pub out: PathBuf,
    /// Runs at a time (default: one a core).
    #[arg(long, short, value_name = "N", value_parser = clap::value_parser!(u16).range(1..))]
    pub jobs: Option<u16>,
    /// What colours the heatmap's feasible cells: the limiting joint's share of its rated
    /// torque, or the force headroom.
    #[arg(long, value_enum, default_value_t = HeatmapColor::Share)]
    pub color: HeatmapColor,
    /// Skip the heatmap.
    #[arg(long)]
    pub no_plots: bool,
    /// Print nothing but warnings and errors (no progress bar).
    #[arg(long, short)]
    pub quiet: bool,
    /// Run only the I-th of N equal slices of the grid (1 <= I <= N), for a cluster: each
    /// shard's folder holds its rows and a shard.json, and `scriber sweep merge` joins the
    /// folders into the files the whole sweep writes.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
}

#[derive(Debug, Subcommand)]
pub enum SweepAction {
    /// Join the folders of a sharded sweep (`--shard I/N`, every I once) into exactly the files
    /// the unsharded sweep writes.
    Merge(MergeArgs),
}

#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The shards' output folders, in any order.
    #[arg(required = true, value_name = "DIR")]
    pub shards: Vec<PathBuf>,
    /// Output folder for the joined sweep.csv, sweep.jsonl and heatmap (replaced as a whole).
    #[arg(long, default_value = "scriber-sweep")]
    pub out: PathBuf,
    /// Print nothing but warnings and errors.
    #[arg(long, short)]
    pub quiet: bool,
}

/// What colours a sweep's heatmap.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum HeatmapColor {
    /// The limiting joint's share of its rated torque (`limiting_share`).
    Share,
    /// The force headroom, N (`force_headroom_n`).
    Headroom,
}

/// A size in GB: a finite number >= 0.
fn non_negative_gb(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(v),
        _ => Err(format!(
            "expected a size in GB, a finite number >= 0, got `{text}`"
        )),
    }
}

#[derive(Debug, Args)]
pub struct CompareArgs {
    /// Model A: a built-in name, a robot file or a URDF file.
    pub a: String,
    /// Model B, with as many joints as A.
    pub b: String,
    /// URDF only: A's tip link (default: the end of the longest chain of movable joints).
    #[arg(long, value_name = "LINK")]
    pub tip_a: Option<String>,
    /// URDF only: B's tip link.
    #[arg(long, value_name = "LINK")]
    pub tip_b: Option<String>,
    /// Random joint positions to compare at.
    #[arg(long, default_value_t = 200, value_name = "N")]
    pub samples: usize,
    /// Seed of the random joint positions.
    #[arg(long, default_value_t = 1, value_name = "S")]
    pub seed: u64,
    /// Print exactly one JSON object instead of tables.
    #[arg(long)]
    pub json: bool,
}
