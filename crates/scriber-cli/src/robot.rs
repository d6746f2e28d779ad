//! `scriber robots`, `scriber robot show`, `scriber robot export`.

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
        show_joints(model);
    }
    println!();
    println!("Limits and ratings");
    println!(
        "{:>5} {:>24} {:>14} {:>14}",
        "joint", "range", "max velocity", "rated effort"
    );
    for (i, joint) in model.joints().iter().enumerate() {
        let unit = joint.kind.position_unit();
        let range = joint.limits.map_or_else(
            || "-".to_string(),
            |[lo, hi]| format!("[{lo:.4}, {hi:.4}] {unit}"),
        );
        println!(
            "{:>5} {:>24} {:>10} {}/s {:>9} {}",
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
    let tcp = model.joint_from_tcp();
    let t = tcp.translation;
    println!();
    println!(
        "TCP in the last joint frame: xyz ({:.5}, {:.5}, {:.5}) m",
        t.x, t.y, t.z
    );
}
