//! `urscript`: one program for a Universal Robots controller.
//!
//! - `set_tcp` and `set_payload` from the scenario's tool (the pen);
//! - `movej` to an approach pose above the first point (the pen-up clearance along the wall
//!   normal), `zero_ftsensor()` there, out of contact, then `movej` onto the first point;
//! - while the pen is down, `force_mode` in a frame on the wall whose z axis points into
//!   it, pressing along z with the scenario's force (compliant along z only; the limits
//!   are the largest speed along z and the largest deviation along the other axes), and
//!   `servoj` along the checked joint trajectory, one call a control period (`t` the period,
//!   `lookahead_time` 0.1 s, `gain` 300: UR's documented middle of 0.03-0.2 s and 100-2000,
//!   which smooths without lagging a drawing's corners much);
//! - `end_force_mode()` for pen-up moves and at the end, then `movej` to a retract pose above
//!   the last point.
//!
//! Comments give the scenario, the verdict and each joint's peak use.

use super::resample::State;
use std::fmt::Write;

/// Everything the program needs, in the controller's conventions: base-frame poses as
/// `p[x, y, z, rx, ry, rz]` (m, rotation vector in rad), joint angles in rad.
pub struct Program<'a> {
    /// The program's name (a URScript identifier).
    pub name: &'a str,
    /// Comment lines for the top of the program.
    pub comments: &'a [String],
    /// The TCP in the flange frame.
    pub tcp: [f64; 6],
    /// The tool's mass (kg) and centre of mass in the flange frame (m), when it has one.
    pub payload: Option<(f64, [f64; 3])>,
    /// Joints above the first point.
    pub approach: &'a [f64],
    /// Joints above the last point.
    pub retract: &'a [f64],
    /// The wall frame: its z axis into the wall.
    pub wall_frame: [f64; 6],
    /// Pressing force, N.
    pub force: f64,
    /// The control period, s.
    pub period: f64,
    /// The checked trajectory at the control rate.
    pub states: &'a [State],
}

/// The largest TCP speed along the pressing axis in force mode, m/s.
pub const FORCE_MODE_SPEED: f64 = 0.1;
/// The largest deviation along and about the other axes in force mode, m and rad.
pub const FORCE_MODE_DEVIATION: [f64; 2] = [0.01, 0.1];
/// `servoj`'s look-ahead time, s, and gain.
pub const SERVOJ_LOOKAHEAD: f64 = 0.1;
/// `servoj`'s proportional gain.
pub const SERVOJ_GAIN: f64 = 300.0;
/// Joint speed (rad/s) and acceleration (rad/s^2) of the approach and retract moves.
pub const MOVEJ_SPEED: [f64; 2] = [0.5, 1.0];

fn number(x: f64) -> String {
    // Six decimals of a metre or radian (a micrometre, a microradian) and no exponent:
    // URScript reads plain decimals.
    let s = format!("{x:.6}");
    if s == "-0.000000" {
        "0.000000".into()
    } else {
        s
    }
}

fn list(v: &[f64]) -> String {
    v.iter().map(|x| number(*x)).collect::<Vec<_>>().join(", ")
}

fn pose(p: &[f64; 6]) -> String {
    format!("p[{}]", list(p))
}

/// The program's text.
pub fn program(p: &Program) -> String {
    let mut out = String::new();
    for line in p.comments {
        let _ = writeln!(out, "# {line}");
    }
    let _ = writeln!(out, "def {}():", p.name);
    let _ = writeln!(out, "  set_tcp({})", pose(&p.tcp));
    if let Some((mass, com)) = p.payload {
        let _ = writeln!(out, "  set_payload({}, [{}])", number(mass), list(&com));
    }
    let [v, a] = MOVEJ_SPEED;
    let _ = writeln!(out, "  # approach: above the first point, out of contact");
    let _ = writeln!(
        out,
        "  movej([{}], a={}, v={})",
        list(p.approach),
        number(a),
        number(v)
    );
    let _ = writeln!(out, "  zero_ftsensor()");
    let first = &p.states[0];
    let _ = writeln!(
        out,
        "  movej([{}], a={}, v={})",
        list(&first.q),
        number(a),
        number(0.2 * v)
    );
    let frame = pose(&p.wall_frame);
    let [d, r] = FORCE_MODE_DEVIATION;
    let limits = list(&[d, d, FORCE_MODE_SPEED, r, r, r]);
    let mut pressing = false;
    let _ = writeln!(out, "  # the checked trajectory, one servoj a control period");
    for s in p.states {
        if s.pen_down && !pressing {
            let _ = writeln!(
                out,
                "  force_mode({frame}, [0, 0, 1, 0, 0, 0], [0.0, 0.0, {}, 0.0, 0.0, 0.0], 2, [{limits}])",
                number(p.force)
            );
            pressing = true;
        } else if !s.pen_down && pressing {
            let _ = writeln!(out, "  end_force_mode()");
            pressing = false;
        }
        let _ = writeln!(
            out,
            "  servoj([{}], t={}, lookahead_time={}, gain={})",
            list(&s.q),
            number(p.period),
            number(SERVOJ_LOOKAHEAD),
            number(SERVOJ_GAIN)
        );
    }
    if pressing {
        let _ = writeln!(out, "  end_force_mode()");
    }
    let _ = writeln!(out, "  stopj(2.0)");
    let _ = writeln!(out, "  # retract: above the last point");
    let _ = writeln!(
        out,
        "  movej([{}], a={}, v={})",
        list(p.retract),
        number(a),
        number(v)
    );
    let _ = writeln!(out, "end");
    let _ = writeln!(out, "{}()", p.name);
    out
}
