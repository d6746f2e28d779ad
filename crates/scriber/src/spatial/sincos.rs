//! Sines and cosines for the kernels: error below 1 ulp like `f64::sin_cos`, but inlined and,
//! two at a time, about half the cost of the library calls (six of those took as long as the
//! rest of forward kinematics).
//!
//! A port of fdlibm's `__rem_pio2` (medium range), `__kernel_sin` and `__kernel_cos` as musl
//! has them. The polynomials are written once, generic over [`Lanes`], for one `f64` or for
//! two in an SSE2 register, which give the same bits. The packed path is compiled only where
//! the target has SSE2 (`target_arch = "x86_64"` and `target_feature = "sse2"`, the x86-64
//! baseline, which a target spec may still turn off); everywhere else [`sin_cos_2`] is two
//! scalar [`sin_cos`], and [`sin_cos_2_scalar`] is that path on every target, so it stays
//! tested.
//!
//! fdlibm's notice, preserved as it asks:
//!
//! ```text
//! ====================================================
//! Copyright (C) 1993 by Sun Microsystems, Inc. All rights reserved.
//!
//! Developed at SunSoft, a Sun Microsystems, Inc. business.
//! Permission to use, copy, modify, and distribute this
//! software is freely granted, provided that this notice
//! is preserved.
//! ====================================================
//! ```

use core::ops::{Add, Mul, Sub};

// pi/2 in three 33-bit parts (`PIO2_1 + PIO2_2 + PIO2_3`, so `n * PIO2_k` is exact for
// |n| < 2^20) and the tail beyond each part (`PIO2_kT`).
const INV_PIO2: f64 = core::f64::consts::FRAC_2_PI;
const PIO2_1: f64 = 1.570_796_326_734_125_6; // 0x3FF921FB54400000
const PIO2_1T: f64 = 6.077_100_506_506_192e-11; // 0x3DD0B4611A626331
const PIO2_2: f64 = 6.077_100_506_303_966e-11; // 0x3DD0B4611A600000
const PIO2_2T: f64 = 2.022_266_248_795_950_6e-21; // 0x3BA3198A2E037073
const PIO2_3: f64 = 2.022_266_248_711_166_5e-21; // 0x3BA3198A2E000000
const PIO2_3T: f64 = 8.478_427_660_368_9e-32; // 0x397B839A252049C1

// Adding and subtracting 1.5 * 2^52 rounds to the nearest integer (no SSE4.1 `round` on
// baseline x86-64, and `f64::round` would be a library call).
const TO_INT: f64 = 1.5 / f64::EPSILON;
/// Beyond 2^20 pi/2 (and for NaN and infinities) the library does the reduction.
const MEDIUM: f64 = 1_647_099.0;
// fdlibm refines the reduction when exponents differ (`ex - ey > 16`, `> 49`); these
// float tests `|y0| 2^k < |x|` hold whenever those do, so they are at least as accurate.
const TWO_16: f64 = 65536.0;
const TWO_49: f64 = 562_949_953_421_312.0;

/// One `f64` or a pair of them.
pub(crate) trait Lanes: Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> {
    fn splat(x: f64) -> Self;
}

impl Lanes for f64 {
    #[inline(always)]
    fn splat(x: f64) -> f64 {
        x
    }
}

/// First step of the reduction: `x = n pi/2 + r - w` with `t` holding `n` in its low
/// bits (two's complement, which saves a saturating float-to-int conversion), `f = n`.
#[inline(always)]
fn reduce<T: Lanes>(x: T) -> (T, T, T, T) {
    let t = x * T::splat(INV_PIO2) + T::splat(TO_INT);
    let f = t - T::splat(TO_INT);
    (t, f, x - f * T::splat(PIO2_1), f * T::splat(PIO2_1T))
}

/// sin(x + y) for |x| <= pi/4, `y` the tail of `x` (fdlibm `__kernel_sin`).
#[inline(always)]
fn kernel_sin<T: Lanes>(x: T, y: T) -> T {
    let k = T::splat;
    let z = x * x;
    let w = z * z;
    let r = k(8.333_333_333_322_49e-3)
        + z * (k(-1.984_126_982_985_795e-4) + z * k(2.755_731_370_707_006_8e-6))
        + z * w * (k(-2.505_076_025_340_686_3e-8) + z * k(1.589_690_995_211_55e-10));
    let v = z * x;
    x - ((z * (k(0.5) * y - v * r) - y) - v * k(-1.666_666_666_666_663_2e-1))
}

/// cos(x + y) for |x| <= pi/4, `y` the tail of `x` (fdlibm `__kernel_cos`).
#[inline(always)]
fn kernel_cos<T: Lanes>(x: T, y: T) -> T {
    let k = T::splat;
    let z = x * x;
    let w = z * z;
    let r = z
        * (k(4.166_666_666_666_66e-2) + z * (k(-1.388_888_888_887_411e-3) + z * k(2.480_158_728_947_673e-5)))
        + w * w
            * (k(-2.755_731_435_139_066_3e-7)
                + z * (k(2.087_572_321_298_175e-9) + z * k(-1.135_964_755_778_819_5e-11)));
    let hz = k(0.5) * z;
    let w = k(1.0) - hz;
    w + (((k(1.0) - w) - hz) + (z * r - x * y))
}

/// `(sin, cos)` of `n pi/2 + y` from those of `y`: `n` quarter turns, `n` in `t`'s bits.
#[inline(always)]
fn quadrant(t: f64, s: f64, c: f64) -> (f64, f64) {
    let n = t.to_bits();
    let (s, c) = if n & 1 == 0 { (s, c) } else { (c, -s) };
    if n & 2 == 0 {
        (s, c)
    } else {
        (-s, -c)
    }
}

/// `(sin x, cos x)`.
#[inline(always)]
pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
    let ax = x.abs();
    if ax >= MEDIUM || ax.is_nan() {
        return x.sin_cos();
    }
    let (t, f, mut r, mut w) = reduce(x);
    let mut y0 = r - w;
    if y0.abs() * TWO_16 < ax {
        // x is close to a multiple of pi/2: more bits of pi/2 are needed.
        let t = r;
        w = f * PIO2_2;
        r = t - w;
        w = f * PIO2_2T - ((t - r) - w);
        y0 = r - w;
        if y0.abs() * TWO_49 < ax {
            let t = r;
            w = f * PIO2_3;
            r = t - w;
            w = f * PIO2_3T - ((t - r) - w);
            y0 = r - w;
        }
    }
    let y1 = (r - y0) - w;
    quadrant(t, kernel_sin(y0, y1), kernel_cos(y0, y1))
}

/// `[(sin x0, cos x0), (sin x1, cos x1)]`, the same bits as two [`sin_cos`].
#[inline(always)]
pub(crate) fn sin_cos_2(x: [f64; 2]) -> [(f64, f64); 2] {
    #[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
    {
        let ax = [x[0].abs(), x[1].abs()];
        if ax[0] < MEDIUM && ax[1] < MEDIUM {
            let (t, _, r, w) = reduce(F64x2::new(x));
            let y0 = r - w;
            let y = y0.get();
            // Unless a lane is close to a multiple of pi/2 (`sin_cos` refines those).
            let close = |k: usize| y[k].abs() * TWO_16 < ax[k];
            if !close(0) && !close(1) {
                let y1 = (r - y0) - w;
                let (t, s, c) = (t.get(), kernel_sin(y0, y1).get(), kernel_cos(y0, y1).get());
                return [quadrant(t[0], s[0], c[0]), quadrant(t[1], s[1], c[1])];
            }
        }
    }
    sin_cos_2_scalar(x)
}

/// `[(sin x0, cos x0), (sin x1, cos x1)]` one lane at a time: what [`sin_cos_2`] does on
/// targets without SSE2, kept callable everywhere so the tests cover it.
#[inline(always)]
pub(crate) fn sin_cos_2_scalar(x: [f64; 2]) -> [(f64, f64); 2] {
    [sin_cos(x[0]), sin_cos(x[1])]
}

#[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
use x86_64::F64x2;

#[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
mod x86_64 {
    use super::Lanes;
    use core::arch::x86_64::{
        __m128d, _mm_add_pd, _mm_loadu_pd, _mm_mul_pd, _mm_set1_pd, _mm_storeu_pd, _mm_sub_pd,
    };
    use core::ops::{Add, Mul, Sub};

    // SAFETY (every `unsafe` below): this module is compiled only when the target has SSE2
    // (`target_feature = "sse2"`), so the intrinsics are available; loads and stores use
    // local arrays.

    /// Two `f64` lanes in an SSE2 register.
    #[derive(Clone, Copy)]
    pub(super) struct F64x2(__m128d);

    impl F64x2 {
        #[inline(always)]
        pub(super) fn new(x: [f64; 2]) -> F64x2 {
            F64x2(unsafe { _mm_loadu_pd(x.as_ptr()) })
        }
        #[inline(always)]
        pub(super) fn get(self) -> [f64; 2] {
            let mut out = [0.0; 2];
            unsafe { _mm_storeu_pd(out.as_mut_ptr(), self.0) };
            out
        }
    }

    impl Lanes for F64x2 {
        #[inline(always)]
        fn splat(x: f64) -> F64x2 {
            F64x2(unsafe { _mm_set1_pd(x) })
        }
    }
    impl Add for F64x2 {
        type Output = F64x2;
        #[inline(always)]
        fn add(self, other: F64x2) -> F64x2 {
            F64x2(unsafe { _mm_add_pd(self.0, other.0) })
        }
    }
    impl Sub for F64x2 {
        type Output = F64x2;
        #[inline(always)]
        fn sub(self, other: F64x2) -> F64x2 {
            F64x2(unsafe { _mm_sub_pd(self.0, other.0) })
        }
    }
    impl Mul for F64x2 {
        type Output = F64x2;
        #[inline(always)]
        fn mul(self, other: F64x2) -> F64x2 {
            F64x2(unsafe { _mm_mul_pd(self.0, other.0) })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Distance in units in the last place, sign-aware.
    fn ulps(a: f64, b: f64) -> u64 {
        let key = |x: f64| {
            let bits = x.to_bits() as i64;
            if bits < 0 {
                i64::MIN - bits
            } else {
                bits
            }
        };
        key(a).abs_diff(key(b))
    }

    #[test]
    fn sin_cos_matches_the_library() {
        let mut worst = 0;
        let mut previous = 0.0;
        let mut check = |x: f64| {
            let (s, c) = sin_cos(x);
            let (ls, lc) = x.sin_cos();
            worst = worst.max(ulps(s, ls)).max(ulps(c, lc));
            // The packed pair gives the same bits, whichever lane and neighbour.
            let bits = |(s, c): (f64, f64)| (s.to_bits(), c.to_bits());
            let (one, other) = (bits((s, c)), bits(sin_cos(previous)));
            let [a, b] = sin_cos_2([x, previous]).map(bits);
            let [d, e] = sin_cos_2([previous, x]).map(bits);
            assert_eq!([a, b, d, e], [one, other, other, one], "sin_cos_2 at {x:e}");
            previous = x;
        };
        // Dense sweep of joint-like angles, multiples of pi/2 and their neighbours, large
        // arguments, tiny ones.
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        for _ in 0..200_000 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let unit = (state >> 11) as f64 / (1u64 << 53) as f64;
            check((unit - 0.5) * 20.0);
            check((unit - 0.5) * 4e6);
        }
        for k in -1000..=1000 {
            let x = k as f64 * std::f64::consts::FRAC_PI_2;
            for d in -3..=3_i64 {
                check(f64::from_bits((x.to_bits() as i64 + d) as u64));
            }
        }
        for x in [0.0, -0.0, 1e-300, -1e-20, 5e-324, 1e300, 1647098.0, 1647100.0] {
            check(x);
        }
        assert!(worst <= 1, "worst difference {worst} ulp");
        let (s, c) = sin_cos(f64::NAN);
        assert!(s.is_nan() && c.is_nan());
        assert!(sin_cos(f64::INFINITY).0.is_nan());
        assert!(sin_cos_2([0.5, f64::NAN])[1].1.is_nan());
    }

    /// The fallback of targets without SSE2, run on every target: two scalar `sin_cos`,
    /// within 1 ulp of the library on joint-like, large, tiny and quarter-turn angles.
    #[test]
    fn scalar_fallback_matches_the_library() {
        let mut worst = 0;
        let mut check = |pair: [f64; 2]| {
            let got = sin_cos_2_scalar(pair);
            for (x, (s, c)) in pair.into_iter().zip(got) {
                let (ls, lc) = x.sin_cos();
                if x.is_finite() {
                    worst = worst.max(ulps(s, ls)).max(ulps(c, lc));
                } else {
                    assert!(s.is_nan() && c.is_nan(), "sin_cos({x}) should be NaN");
                }
            }
        };
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut unit = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..100_000 {
            check([(unit() - 0.5) * 20.0, (unit() - 0.5) * 4e6]);
            check([(unit() - 0.5) * 1e9, (unit() - 0.5) * 1e-3]);
        }
        for k in -500..=500 {
            let x = k as f64 * std::f64::consts::FRAC_PI_2;
            check([x, f64::from_bits(x.to_bits() + 1)]);
        }
        check([f64::NAN, f64::INFINITY]);
        check([f64::NEG_INFINITY, 5e-324]);
        assert!(worst <= 1, "worst difference {worst} ulp");
    }
}
