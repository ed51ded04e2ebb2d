//! The separable passes of the five basis responses, register-blocked: the three row
//! kernels (smoothing, first and second derivative, one radius) share every load of the
//! clamp-extended row, and the five column passes (I_x = r1 ⊗ g0, I_y = r0 ⊗ g1,
//! I_xx = r2 ⊗ g0, I_xy = r1 ⊗ g1, I_yy = r0 ⊗ g2) share every load of the three row
//! planes, accumulating blocks of 8 pixels in registers. Every output is still the centre
//! tap plus the symmetric pairs d = 1..r in increasing d, so results do not depend on the
//! block a pixel falls in.

/// Pixels accumulated together.
const B: usize = 8;

/// Defines a function twice, as written and compiled with AVX2, and calls the AVX2 build
/// where the CPU has it (checked at run time, cached by the standard library). Only the
/// register width changes: Rust never fuses a multiply and an add into one rounding, and
/// these loops have no reassociable reductions, so both builds give the same bits.
macro_rules! multiversion {
    ($(#[$m:meta])* $vis:vis fn $name:ident($($arg:ident: $ty:ty),* $(,)?) $(-> $ret:ty)? $body:block) => {
        $(#[$m])*
        $vis fn $name($($arg: $ty),*) $(-> $ret)? {
            #[inline(always)]
            fn imp($($arg: $ty),*) $(-> $ret)? $body
            #[cfg(target_arch = "x86_64")]
            {
                #[target_feature(enable = "avx2")]
                fn avx2($($arg: $ty),*) $(-> $ret)? {
                    imp($($arg),*)
                }
                if std::arch::is_x86_feature_detected!("avx2") {
                    // SAFETY: this CPU supports AVX2, the only feature `avx2` was compiled for.
                    return unsafe { avx2($($arg),*) };
                }
            }
            imp($($arg),*)
        }
    };
}
pub(crate) use multiversion;

multiversion! {
/// Row pass: out[k][i] = Σ_t taps[k][t] · src(i + t − r) for k = 0, 1, 2, where `src` is the
/// clamp-extended row (length n + 2r) and taps 0 and 2 are even, taps 1 odd (one radius r).
pub(crate) fn rows3(src: &[f32], taps: [&[f32]; 3], out: [&mut [f32]; 3]) {
    let n = out[0].len();
    let [o0, o1, o2] = out;
    let mut x = 0;
    while x + B <= n {
        let a = rows3_block::<B>(src, taps, x);
        o0[x..x + B].copy_from_slice(&a[0]);
        o1[x..x + B].copy_from_slice(&a[1]);
        o2[x..x + B].copy_from_slice(&a[2]);
        x += B;
    }
    for x in x..n {
        let a = rows3_block::<1>(src, taps, x);
        (o0[x], o1[x], o2[x]) = (a[0][0], a[1][0], a[2][0]);
    }
}
}

#[inline(always)]
fn rows3_block<const N: usize>(src: &[f32], taps: [&[f32]; 3], x: usize) -> [[f32; N]; 3] {
    let r = taps[0].len() / 2;
    let c = &src[x + r..x + r + N];
    let mut a = [[0.0f32; N]; 3];
    for (ak, t) in a.iter_mut().zip(taps) {
        for (v, &s) in ak.iter_mut().zip(c) {
            *v = t[r] * s;
        }
    }
    for d in 1..=r {
        let (lo, hi) = (&src[x + r - d..x + r - d + N], &src[x + r + d..x + r + d + N]);
        let (k0, k1, k2) = (taps[0][r + d], taps[1][r + d], taps[2][r + d]);
        for i in 0..N {
            let (s, t) = (hi[i] + lo[i], hi[i] - lo[i]);
            a[0][i] += k0 * s;
            a[1][i] += k1 * t;
            a[2][i] += k2 * s;
        }
    }
    a
}

multiversion! {
/// Column pass at row position `y` of the three `w`-wide row planes (rows clamped to their
/// height): the five basis responses of that row. `offs` is scratch.
pub(crate) fn columns5(
    rows: [&[f32]; 3],
    w: usize,
    y: i64,
    taps: [&[f32]; 3],
    offs: &mut Vec<(usize, usize)>,
    out: [&mut [f32]; 5],
) {
    let r = taps[0].len() / 2;
    let last = (rows[0].len() / w) as i64 - 1;
    let at = |y: i64| y.clamp(0, last) as usize * w;
    offs.clear();
    offs.extend((0..=r as i64).map(|d| (at(y - d), at(y + d))));
    let [ix, iy, ixx, ixy, iyy] = out;
    let mut x = 0;
    let mut put = |x: usize, a: &[&[f32]; 5]| {
        for (o, v) in [&mut *ix, &mut *iy, &mut *ixx, &mut *ixy, &mut *iyy].into_iter().zip(a) {
            o[x..x + v.len()].copy_from_slice(v);
        }
    };
    while x + B <= w {
        let a = columns5_block::<B>(rows, taps, offs, x);
        put(x, &[&a[0], &a[1], &a[2], &a[3], &a[4]]);
        x += B;
    }
    for x in x..w {
        let a = columns5_block::<1>(rows, taps, offs, x);
        put(x, &[&a[0], &a[1], &a[2], &a[3], &a[4]]);
    }
}
}

#[inline(always)]
fn columns5_block<const N: usize>(
    rows: [&[f32]; 3],
    taps: [&[f32]; 3],
    offs: &[(usize, usize)],
    x: usize,
) -> [[f32; N]; 5] {
    let r = taps[0].len() / 2;
    let [g0, g1, g2] = taps;
    let at = |p: usize, off: usize| -> &[f32] { &rows[p][off + x..off + x + N] };
    let c = offs[0].0;
    let (c0, c1, c2) = (at(0, c), at(1, c), at(2, c));
    let mut a = [[0.0f32; N]; 5];
    for i in 0..N {
        a[0][i] = g0[r] * c1[i];
        a[1][i] = g1[r] * c0[i];
        a[2][i] = g0[r] * c2[i];
        a[3][i] = g1[r] * c1[i];
        a[4][i] = g2[r] * c0[i];
    }
    for (d, &(lo, hi)) in offs.iter().enumerate().skip(1) {
        let (l0, l1, l2) = (at(0, lo), at(1, lo), at(2, lo));
        let (h0, h1, h2) = (at(0, hi), at(1, hi), at(2, hi));
        let (k0, k1, k2) = (g0[r + d], g1[r + d], g2[r + d]);
        for i in 0..N {
            a[0][i] += k0 * (h1[i] + l1[i]);
            a[1][i] += k1 * (h0[i] - l0[i]);
            a[2][i] += k0 * (h2[i] + l2[i]);
            a[3][i] += k1 * (h1[i] - l1[i]);
            a[4][i] += k2 * (h0[i] + l0[i]);
        }
    }
    a
}
