//! The derivative stencil: joint rates and accelerations of a sample from the quadratic
//! through it and its neighbours (see the [module docs](super) for the formulas and their
//! errors).

/// Which samples give the joint rate and acceleration of a sample (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Stencil {
    /// The only sample: its step rate, no acceleration.
    Single,
    /// One of two samples: their difference quotient, no acceleration.
    Pair,
    /// The first of three (one-sided).
    Forward,
    /// The middle of three.
    Central,
    /// The last of three (one-sided).
    Backward,
}

/// Weights of the first and second derivative at `offsets[at]` (= 0) of the quadratic
/// through three samples at times `offsets` (relative to the sample): the non-uniform
/// three-point formulas, exact for quadratics.
pub(crate) fn three_point_weights(offsets: [f64; 3], at: usize) -> ([f64; 3], [f64; 3]) {
    let x = offsets[at];
    let mut first = [0.0; 3];
    let mut second = [0.0; 3];
    for m in 0..3 {
        let (a, b) = (offsets[(m + 1) % 3], offsets[(m + 2) % 3]);
        let denominator = (offsets[m] - a) * (offsets[m] - b);
        first[m] = (2.0 * x - a - b) / denominator;
        second[m] = 2.0 / denominator;
    }
    (first, second)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The three-point weights differentiate any quadratic exactly at each of its three
    /// (unequally spaced) nodes, to round-off; for a cubic the first derivative at the middle
    /// node is off by `q''' a b / 6`, the second-order error the module docs state.
    #[test]
    pub(super) fn three_point_weights_are_exact_for_quadratics_and_second_order_for_cubics() {
        let (a, b) = (0.013, 0.007);
        let quadratic = |t: f64| 0.3 - 1.7 * t + 2.9 * t * t;
        for (offsets, at) in [([0.0, a, a + b], 0), ([-a, 0.0, b], 1), ([-(a + b), -b, 0.0], 2)] {
            let (first, second) = three_point_weights(offsets, at);
            let d1: f64 = (0..3).map(|m| first[m] * quadratic(offsets[m])).sum();
            let d2: f64 = (0..3).map(|m| second[m] * quadratic(offsets[m])).sum();
            assert!((d1 + 1.7).abs() < 1e-12, "{at}: {d1}");
            assert!((d2 - 5.8).abs() < 1e-9, "{at}: {d2}");
        }
        // The quadratic through t^3 at (-a, 0, b) has slope a b at 0: error q''' a b / 6.
        let nodes = [-a, 0.0, b];
        let (first, _) = three_point_weights(nodes, 1);
        let d1: f64 = (0..3).map(|m| first[m] * nodes[m].powi(3)).sum();
        assert!((d1 - a * b).abs() < 1e-15, "{d1}");
    }
}
