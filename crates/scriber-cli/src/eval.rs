//! `scriber eval`: kinematics and dynamics at one joint state, as tables or one JSON object.

use crate::cli::EvalArgs;
use anyhow::{bail, Result};
use scriber::{algorithm, catalog, Data, JointKind, Model};
use serde_json::json;
use std::process::ExitCode;

/// Parses a comma-separated list of numbers for the option `name`.
pub fn parse_list(name: &str, text: &str) -> Result<Vec<f64>> {
    text.split(',')
        .enumerate()
        .map(|(i, item)| {
            let item = item.trim();
            match item.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => bail!("--{name}: value {} `{item}` is not a finite number", i + 1),
            }
        })
        .collect()
}

fn joint_values(model: &Model, name: &str, text: Option<&str>, deg: bool) -> Result<Vec<f64>> {
    let Some(text) = text else {
        return Ok(vec![0.0; model.dof()]);
    };
    let mut values = parse_list(name, text)?;
    if values.len() != model.dof() {
        bail!(
            "--{name}: expected {} values (one a joint of {}), got {}",
            model.dof(),
            model.name(),
            values.len()
        );
    }
    if deg {
        for (v, joint) in values.iter_mut().zip(model.joints()) {
            if joint.kind == JointKind::Revolute {
                *v = v.to_radians();
            }
        }
    }
    let bound = scriber::limits::MAX_JOINT_VALUE;
    for (k, (v, joint)) in values.iter().zip(model.joints()).enumerate() {
        let unit = joint.kind.position_unit();
        if v.abs() > bound {
            bail!(
                "--{name}: joint {}: {} {unit} is beyond the bound of {} on a joint value{}",
                k + 1,
                scriber::limits::show(*v),
                scriber::limits::show(bound),
                if deg { " (given in degrees)" } else { "" }
            );
        }
        // A position outside the joint's range is still evaluated, and said.
        if let (Some([lo, hi]), "q") = (joint.limits, name) {
            if *v < lo || *v > hi {
                eprintln!(
                    "note: --q: joint {} at {} {unit} is outside its range [{}, {}] {unit}",
                    k + 1,
                    scriber::limits::show(*v),
                    scriber::limits::show(lo),
                    scriber::limits::show(hi)
                );
            }
        }
    }
    Ok(values)
}

fn rows(m: &nalgebra::DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|r| m.row(r).iter().copied().collect())
        .collect()
}

pub fn run(args: &EvalArgs) -> Result<ExitCode> {
    let model = catalog::resolve_with(&args.robot, args.tip.as_deref(), std::path::Path::new("."))?;
    let q = joint_values(&model, "q", Some(&args.q), args.deg)?;
    let qd = joint_values(&model, "qd", args.qd.as_deref(), args.deg)?;
    let qdd = joint_values(&model, "qdd", args.qdd.as_deref(), args.deg)?;
    let wrench = match &args.wrench {
        None => [0.0; 6],
        Some(text) => {
            let w = parse_list("wrench", text)?;
            if w.len() != 6 {
                bail!("--wrench: expected 6 values FX,FY,FZ,MX,MY,MZ, got {}", w.len());
            }
            [w[0], w[1], w[2], w[3], w[4], w[5]]
        }
    };
    let mut data = Data::new(&model);
    let pose = algorithm::forward_kinematics(&model, &mut data, &q).to_homogeneous_rows();
    let jacobian = nalgebra::DMatrix::from_iterator(
        6,
        model.dof(),
        algorithm::jacobian(&model, &mut data, &q).iter().copied(),
    );
    let jacobian_tcp = nalgebra::DMatrix::from_iterator(
        6,
        model.dof(),
        algorithm::jacobian_tcp_axes(&model, &mut data, &q)
            .iter()
            .copied(),
    );
    let gravity = algorithm::gravity(&model, &mut data, &q).as_slice().to_vec();
    let mass_matrix = algorithm::mass_matrix(&model, &mut data, &q).clone();
    let static_torque = algorithm::static_torque(&model, &mut data, &q, &wrench)
        .as_slice()
        .to_vec();
    let tau = algorithm::rnea(&model, &mut data, &q, &qd, &qdd, &wrench)
        .as_slice()
        .to_vec();
    let manipulability = algorithm::manipulability(&model, &mut data, &q);

    if args.json {
        let value = json!({
            "robot": model.name(),
            "q": q, "qd": qd, "qdd": qdd, "wrench": wrench,
            "pose": pose,
            "jacobian": rows(&jacobian),
            "jacobian_tcp": rows(&jacobian_tcp),
            "gravity": gravity,
            "mass_matrix": rows(&mass_matrix),
            "static_torque": static_torque,
            "tau": tau,
            "manipulability": manipulability,
        });
        println!("{value}");
        return Ok(ExitCode::SUCCESS);
    }
    println!("robot {} at q = {:?} (rad or m)", model.name(), q);
    println!();
    println!("TCP pose in the base frame (rotation | position m)");
    for row in &pose[..3] {
        println!(
            "  {:>10.6} {:>10.6} {:>10.6} | {:>10.6}",
            row[0], row[1], row[2], row[3]
        );
    }
    println!();
    println!("Jacobian at the TCP, base axes, rows [vx vy vz wx wy wz]");
    for (r, label) in ["vx", "vy", "vz", "wx", "wy", "wz"].iter().enumerate() {
        let row: Vec<String> = jacobian.row(r).iter().map(|v| format!("{v:>10.5}")).collect();
        println!("  {label} {}", row.join(" "));
    }
    println!("  manipulability sqrt(det(J J^T)) = {manipulability:.6e}");
    println!();
    println!("Mass matrix M(q)");
    for r in 0..model.dof() {
        let row: Vec<String> = mass_matrix.row(r).iter().map(|v| format!("{v:>10.5}")).collect();
        println!("  {}", row.join(" "));
    }
    println!();
    println!(
        "{:>8} {:>14} {:>16} {:>16} {:>10}",
        "joint", "gravity g(q)", "g - J^T F", "tau (dynamics)", "rated"
    );
    for (i, joint) in model.joints().iter().enumerate() {
        let rated = joint.max_torque.map_or("-".to_string(), |t| format!("{t}"));
        println!(
            "{:>8} {:>14.6} {:>16.6} {:>16.6} {:>10}  {}",
            i + 1,
            gravity[i],
            static_torque[i],
            tau[i],
            rated,
            joint.kind.effort_unit()
        );
    }
    println!();
    println!("tau = M(q) qdd + C(q, qd) qd + g(q) - J(q)^T F, F = {wrench:?} applied by the environment at the TCP");
    Ok(ExitCode::SUCCESS)
}
