//! `scriber robots`, `scriber robot show`, `scriber robot export`, `scriber robot compare`.

use crate::cli::RobotAction;
use anyhow::Result;
use scriber::model::robot_file;
use scriber::{catalog, Model};
use std::process::ExitCode;

pub fn list() -> Result<ExitCode> {
    println!("{:<12} {:>4} {:>9}  description", "name", "dof", "mass [kg]");
    for name in catalog::names() {
        let model = catalog::load(name)?;
        let first_line = catalog::source(name)
            .and_then(|text| text.lines().next())
            .map(|line| line.trim_start_matches('#').trim())
            .unwrap_or("");
        println!(
            "{:<12} {:>4} {:>9.3}  {}",
            name,
            model.dof(),
            model.total_mass(),
            first_line
        );
    }
    Ok(ExitCode::SUCCESS)
}

pub fn run(action: RobotAction) -> Result<ExitCode> {
    match action {
        RobotAction::Show { robot, tip } => show(&catalog::resolve_with(
            &robot,
            tip.as_deref(),
            std::path::Path::new("."),
        )?),
        RobotAction::Export { robot } => {
            let model = catalog::resolve(&robot)?;
            let text = robot_file::model_to_toml(&model)
                .ok_or_else(|| anyhow::anyhow!("{robot}: this model has no DH description to export"))?;
            print!("{text}");
            Ok(ExitCode::SUCCESS)
        }
        RobotAction::Compare(args) => compare(&args),
    }
}

fn optional(value: Option<f64>, precision: usize) -> String {
    value.map_or_else(|| "-".to_string(), |v| format!("{v:.precision$}"))
}

fn show(model: &Model) -> Result<ExitCode> {
    println!(
        "robot: {}   joints: {}   mass: {:.4} kg",
        model.name(),
        model.dof(),
        model.total_mass()
    );
    let g = model.gravity();
    println!("gravity: [{}, {}, {}] m/s^2 (base frame)", g.x, g.y, g.z);
    if let Some(dh) = model.description() {
        println!();
        println!("DH table ({:?} convention; lengths m, angles rad)", dh.convention);
        println!(
            "{:>5} {:>10} {:>11} {:>11} {:>11} {:>11}",
            "joint", "kind", "theta", "d", "a", "alpha"
        );
        for (i, row) in dh.joints.iter().enumerate() {
            println!(
                "{:>5} {:>10} {:>11.6} {:>11.6} {:>11.6} {:>11.6}",
                i + 1,
                format!("{:?}", row.kind).to_lowercase(),
                row.theta,
                row.d,
                row.a,
                row.alpha
            );
        }
        println!();
        println!("Inertials (link frame i; inertia about the centre of mass, kg m^2)");
        println!(
            "{:>5} {:>8} {:>30}  inertia [ixx iyy izz ixy ixz iyz]",
            "link", "mass kg", "com [m]"
        );
        for (i, row) in dh.joints.iter().enumerate() {
            println!(
                "{:>5} {:>8.4} {:>30}  {:?}",
                i + 1,
                row.mass,
                format!("({:.5}, {:.5}, {:.5})", row.com[0], row.com[1], row.com[2]),
                row.inertia
            );
        }
        if let Some(tool) = &dh.tool {
            println!();
            println!(
                "tool: xyz {:?} m, rpy {:?} rad, mass {} kg, com {:?} m, inertia {:?} kg m^2",
                tool.xyz, tool.rpy, tool.mass, tool.com, tool.inertia
            );
        } else {
            println!();
            println!("tool: none (the TCP is the last DH frame)");
        }
    }
    if model.description().is_none() {
        show_chain(model);
        show_joints(model);
    }
    show_tcp(model);
    println!();
    println!("Limits and ratings");
    // An acceleration column only for a robot that gives acceleration limits.
    let accelerations = model.joints().iter().any(|j| j.max_acceleration.is_some());
    println!(
        "{:>5} {:>24} {:>14} {:>14}{}",
        "joint",
        "range",
        "max velocity",
        "rated effort",
        if accelerations {
            format!(" {:>20}", "max acceleration")
        } else {
            String::new()
        }
    );
    for (i, joint) in model.joints().iter().enumerate() {
        let unit = joint.kind.position_unit();
        let range = joint.limits.map_or_else(
            || "-".to_string(),
            |[lo, hi]| format!("[{lo:.4}, {hi:.4}] {unit}"),
        );
        let acceleration = if accelerations {
            format!(" {:>14} {unit}/s^2", optional(joint.max_acceleration, 4))
        } else {
            String::new()
        };
        println!(
            "{:>5} {:>24} {:>10} {}/s {:>9} {}{acceleration}",
            i + 1,
            range,
            optional(joint.max_velocity, 4),
            unit,
            optional(joint.max_torque, 1),
            joint.kind.effort_unit()
        );
    }
    if !model.notes().is_empty() {
        println!();
        println!("Notes");
        for note in model.notes() {
            println!("- {note}");
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// The robot file's links and joints from the root to the tip, fixed joints included, each
/// movable joint with the model joint it became.
fn show_chain(model: &Model) {
    let Some((root, steps)) = model.chain() else {
        return;
    };
    println!();
    println!("Chain from the root link to the tip (fixed joints are folded into the links)");
    println!("  {root}");
    for (k, step) in steps.iter().enumerate() {
        let joint = step.model_joint.map_or(String::new(), |j| format!(", joint {j}"));
        let tip = if k + 1 == steps.len() {
            "   <- the tip (TCP)"
        } else {
            ""
        };
        println!("  -> {} ({}{joint}) -> {}{tip}", step.joint, step.kind, step.link);
    }
}

/// Where the TCP is in the frame the robot ends in, turned how, and where the pen points.
fn show_tcp(model: &Model) {
    let tcp = model.joint_from_tcp();
    let (roll, pitch, yaw) = nalgebra::Rotation3::from_matrix_unchecked(tcp.rotation).euler_angles();
    let z = tcp.rotation.column(2);
    let t = tcp.translation;
    println!();
    println!(
        "TCP in the last joint's frame: xyz ({:.5}, {:.5}, {:.5}) m, rpy ({:.4}, {:.4}, {:.4}) rad",
        t.x, t.y, t.z, roll, pitch, yaw
    );
    println!(
        "  its z axis (the pen) points along ({:.3}, {:.3}, {:.3}): {:.1} deg from the last joint's axis",
        z.x,
        z.y,
        z.z,
        model.pen_tilt().to_degrees()
    );
}

/// Joints and bodies of a model without a DH table (a URDF): names, kinds, axes, masses.
fn show_joints(model: &Model) {
    println!();
    println!("Joints (axis in the joint's child link frame; joint frames move along their z)");
    println!(
        "{:>5} {:<28} {:>10} {:>28} {:>9} {:>30}",
        "joint", "name", "kind", "axis", "mass kg", "com [m] (joint frame)"
    );
    for (i, (joint, body)) in model.joints().iter().zip(model.bodies()).enumerate() {
        // joint_from_link maps link axes to joint axes; the axis is joint z in link axes.
        let axis = joint.joint_from_link.rotation.transpose() * nalgebra::Vector3::z();
        let kind = match (joint.kind, joint.limits) {
            (scriber::JointKind::Revolute, None) => "continuous",
            (scriber::JointKind::Revolute, Some(_)) => "revolute",
            (scriber::JointKind::Prismatic, _) => "prismatic",
        };
        println!(
            "{:>5} {:<28} {:>10} {:>28} {:>9.4} {:>30}",
            i + 1,
            joint.name,
            kind,
            format!("({:.4}, {:.4}, {:.4})", axis.x, axis.y, axis.z),
            body.mass,
            format!("({:.5}, {:.5}, {:.5})", body.com.x, body.com.y, body.com.z)
        );
    }
}

fn compare(args: &crate::cli::CompareArgs) -> Result<ExitCode> {
    use scriber::algorithm::compare::{self, CompareOptions, PoseDifference};
    let here = std::path::Path::new(".");
    let a = catalog::resolve_with(&args.a, args.tip_a.as_deref(), here)
        .map_err(|e| anyhow::anyhow!("model A: {e}"))?;
    let b = catalog::resolve_with(&args.b, args.tip_b.as_deref(), here)
        .map_err(|e| anyhow::anyhow!("model B: {e}"))?;
    if args.samples < 2 {
        anyhow::bail!(
            "--samples: expected at least 2 joint positions, got {}",
            args.samples
        );
    }
    let options = CompareOptions {
        samples: args.samples,
        seed: args.seed,
    };
    let c = compare::compare(&a, &b, &options)
        .map_err(|e| anyhow::anyhow!("robot compare {} {}: {e}", args.a, args.b))?;
    if args.json {
        println!("{}", serde_json::to_string(&c)?);
        return Ok(ExitCode::SUCCESS);
    }
    let pose = |d: &PoseDifference| {
        format!(
            "position max {} m (rms {} m), orientation max {} rad = {:.4} deg (rms {} rad)",
            number(d.max_position_m),
            number(d.rms_position_m),
            number(d.max_orientation_rad),
            d.max_orientation_rad.to_degrees(),
            number(d.rms_orientation_rad)
        )
    };
    println!("A: {} (model `{}`)", args.a, c.a);
    println!("B: {} (model `{}`)", args.b, c.b);
    println!("joints: {}", c.joints);
    println!(
        "{} random joint positions (seed {}), uniform in both models' limits:",
        c.samples, c.seed
    );
    for (i, [lo, hi]) in c.sampled_ranges.iter().enumerate() {
        let unit = a.joints()[i].kind.position_unit();
        println!("  joint {}: [{lo:.4}, {hi:.4}] {unit}", i + 1);
    }
    println!();
    println!("1. TCP of A against TCP of B, frames as they are (distance between the TCP points;");
    println!("   angle of the rotation from one TCP orientation to the other):");
    println!("   {}", pose(&c.raw));
    println!("   worst at q = {:?}", rounded(&c.raw.worst_q));
    println!();
    println!("2. Best fixed transforms with T_base * FK_B(q) * T_tool = FK_A(q)");
    println!("   (least squares over the samples; 1 rad of orientation error weighs as 1 m):");
    let placement = |name: &str, p: &compare::Placement, what: &str| {
        println!(
            "   {name}: xyz [{:.6}, {:.6}, {:.6}] m, rpy [{:.6}, {:.6}, {:.6}] rad ({:.4} deg about one axis): {what}",
            p.xyz[0],
            p.xyz[1],
            p.xyz[2],
            p.rpy[0],
            p.rpy[1],
            p.rpy[2],
            p.angle_rad.to_degrees()
        );
    };
    placement("T_base", &c.alignment.base, "B's base frame in A's base frame");
    placement("T_tool", &c.alignment.tool, "A's TCP frame in B's TCP frame");
    println!("   residual after alignment: {}", pose(&c.alignment.residual));
    let r = &c.alignment.residual;
    if r.max_position_m < 1e-9 && r.max_orientation_rad < 1e-9 {
        println!("   => the same kinematics up to the choice of base and TCP frames (residual below 1e-9:");
        println!("      round-off and the digits the files print).");
    } else {
        println!("   worst at q = {:?}", rounded(&r.worst_q));
    }
    println!();
    if c.hints.is_empty() {
        println!(
            "3. Hints: none (no single joint offset, flipped axis or length scale explains the residual)."
        );
    } else {
        println!("3. Hints (each a refit with one more unknown, best first):");
        for hint in &c.hints {
            println!("   - {}", hint.message);
        }
    }
    println!();
    let i = &c.inertials;
    println!(
        "4. Inertials. Total mass: A {:.4} kg, B {:.4} kg (B - A = {:+.4} kg).",
        i.total_mass_a_kg,
        i.total_mass_b_kg,
        i.total_mass_b_kg - i.total_mass_a_kg
    );
    println!(
        "   Gravity in A's base frame: A [{:.4}, {:.4}, {:.4}], B [{:.4}, {:.4}, {:.4}] m/s^2.",
        i.gravity_a[0], i.gravity_a[1], i.gravity_a[2], i.gravity_b[0], i.gravity_b[1], i.gravity_b[2]
    );
    println!("   Body by body at q = 0, in A's base frame (B's through T_base): mass, distance between the");
    println!("   centres of mass, and |I_A - I_B| (largest principal value of the difference of the");
    println!("   inertias about the centres of mass, kg m^2).");
    println!(
        "   {:>4} {:>10} {:>10} {:>10} {:>12} {:>14}",
        "body", "A kg", "B kg", "B - A kg", "com dist m", "|dI| kg m^2"
    );
    for body in &i.bodies {
        println!(
            "   {:>4} {:>10.4} {:>10.4} {:>+10.4} {:>12.5} {:>14.3e}",
            body.body,
            body.mass_a_kg,
            body.mass_b_kg,
            body.mass_b_kg - body.mass_a_kg,
            body.com_distance_m,
            body.inertia_difference_kg_m2
        );
    }
    println!();
    println!("5. Limits and ratings, A | B (range rad or m; velocity rad/s or m/s; effort N m or N):");
    println!(
        "   {:>5} {:>20} {:>20} {:>9} {:>9} {:>9} {:>9}",
        "joint", "range A", "range B", "vel A", "vel B", "effort A", "effort B"
    );
    let range =
        |r: Option<[f64; 2]>| r.map_or_else(|| "-".to_string(), |[lo, hi]| format!("[{lo:.4}, {hi:.4}]"));
    for j in &c.joint_ratings {
        println!(
            "   {:>5} {:>20} {:>20} {:>9} {:>9} {:>9} {:>9}",
            j.joint,
            range(j.limits_a),
            range(j.limits_b),
            optional(j.max_velocity_a, 4),
            optional(j.max_velocity_b, 4),
            optional(j.max_effort_a, 1),
            optional(j.max_effort_b, 1)
        );
    }
    Ok(ExitCode::SUCCESS)
}

/// Six decimals down to 1e-3, scientific below.
fn number(value: f64) -> String {
    if value == 0.0 || value.abs() >= 1e-3 {
        format!("{value:.6}")
    } else {
        format!("{value:.3e}")
    }
}

/// Joint values to six decimals, for reading.
fn rounded(q: &[f64]) -> Vec<f64> {
    q.iter().map(|v| (v * 1e6).round() / 1e6).collect()
}
