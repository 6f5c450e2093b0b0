//! Biot–Savart law for straight vortex segments with a smooth core.
//!
//! The velocity induced at `p` by a segment from `a` to `b` carrying circulation Γ is
//! (Katz & Plotkin 2001, ch. 10, straight vortex segment, with a Rosenhead/Vatistas-type
//! smooth core)
//!
//! ```text
//! r1 = p − a,  r2 = p − b,  r0 = b − a,  c = r1 × r2
//! v  = Γ/(4π) · c · r0·(r1/|r1| − r2/|r2|) / (|c|² + δ²|r0|²)
//! ```
//!
//! `|c|/|r0|` is the distance to the segment's line, so the core factor is `d²/(d² + δ²)`
//! with an absolute core radius δ (m). The expression is evaluated as
//! `(r0·r1 |r2| − r0·r2 |r1|) / (|r1||r2|(|c|² + δ²|r0|²) + tiny)`: two square roots and one
//! division per evaluation, no branch, and exactly zero when `p` is an end point or lies on
//! the segment (self-induction).
//!
//! Sources are stored structure-of-arrays ([`Segments`]); targets are SoA slices. The inner
//! loop runs over a block of targets for one source segment, which the compiler vectorises
//! (no floating-point reduction in the inner loop). The exact block kernel is compiled twice
//! (AVX2, baseline) and chosen at run time, so binaries stay portable; the Newton-refined
//! kernel ([`Kernel::Refined`], AVX-512F intrinsics in [`super::simd`]) avoids the divider.

use rayon::prelude::*;

/// Number of targets per block (one rayon task, accumulators stay in L1).
pub const TARGET_BLOCK: usize = 64;

/// Added to the denominator so that a target at a segment end point gives exactly 0.
const TINY: f64 = f64::MIN_POSITIVE;

/// Vortex segments, structure of arrays: end points `a`, `b` (m) and `Γ/(4π)` (m²/s).
///
/// Capacity is reserved up front; [`Segments::push`] within capacity never allocates.
#[derive(Debug, Clone, Default)]
pub struct Segments {
    /// Start point x, y, z (m), length `len()`.
    pub ax: Vec<f64>,
    /// Start point y (m).
    pub ay: Vec<f64>,
    /// Start point z (m).
    pub az: Vec<f64>,
    /// End point x (m).
    pub bx: Vec<f64>,
    /// End point y (m).
    pub by: Vec<f64>,
    /// End point z (m).
    pub bz: Vec<f64>,
    /// Circulation divided by 4π (m²/s).
    pub g: Vec<f64>,
    /// Segment vector `b − a`, x (m).
    pub rx: Vec<f64>,
    /// Segment vector y (m).
    pub ry: Vec<f64>,
    /// Segment vector z (m).
    pub rz: Vec<f64>,
    /// Squared length `|b − a|²` (m²).
    pub l2: Vec<f64>,
}

impl Segments {
    /// Empty set with room for `cap` segments.
    pub fn with_capacity(cap: usize) -> Self {
        Self {
            ax: Vec::with_capacity(cap),
            ay: Vec::with_capacity(cap),
            az: Vec::with_capacity(cap),
            bx: Vec::with_capacity(cap),
            by: Vec::with_capacity(cap),
            bz: Vec::with_capacity(cap),
            g: Vec::with_capacity(cap),
            rx: Vec::with_capacity(cap),
            ry: Vec::with_capacity(cap),
            rz: Vec::with_capacity(cap),
            l2: Vec::with_capacity(cap),
        }
    }

    /// Number of segments.
    pub fn len(&self) -> usize {
        self.g.len()
    }

    /// True if there are no segments.
    pub fn is_empty(&self) -> bool {
        self.g.is_empty()
    }

    /// Remove all segments (keeps capacity).
    pub fn clear(&mut self) {
        self.ax.clear();
        self.ay.clear();
        self.az.clear();
        self.bx.clear();
        self.by.clear();
        self.bz.clear();
        self.g.clear();
        self.rx.clear();
        self.ry.clear();
        self.rz.clear();
        self.l2.clear();
    }

    /// Append a segment `a → b` with circulation `gamma` (m²/s).
    #[inline]
    pub fn push(&mut self, a: [f64; 3], b: [f64; 3], gamma: f64) {
        self.ax.push(a[0]);
        self.ay.push(a[1]);
        self.az.push(a[2]);
        self.bx.push(b[0]);
        self.by.push(b[1]);
        self.bz.push(b[2]);
        self.g.push(gamma * FRAC_1_4PI);
        let r = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        self.rx.push(r[0]);
        self.ry.push(r[1]);
        self.rz.push(r[2]);
        self.l2.push(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    }
}

/// 1/(4π).
pub const FRAC_1_4PI: f64 = 0.25 * std::f64::consts::FRAC_1_PI;

/// Velocity (m/s) induced at `p` by one segment `a → b` with circulation `gamma` (m²/s):
/// the plain scalar reference, written directly from the formula with nalgebra vectors.
pub fn segment_velocity_reference(
    p: &nalgebra::Vector3<f64>,
    a: &nalgebra::Vector3<f64>,
    b: &nalgebra::Vector3<f64>,
    gamma: f64,
    core_radius: f64,
) -> nalgebra::Vector3<f64> {
    let r1 = p - a;
    let r2 = p - b;
    let r0 = b - a;
    let c = r1.cross(&r2);
    let n1 = r1.norm();
    let n2 = r2.norm();
    if n1 == 0.0 || n2 == 0.0 {
        return nalgebra::Vector3::zeros();
    }
    let den = c.norm_squared() + core_radius * core_radius * r0.norm_squared();
    if den == 0.0 {
        return nalgebra::Vector3::zeros();
    }
    c * (gamma / (4.0 * std::f64::consts::PI) * r0.dot(&(r1 / n1 - r2 / n2)) / den)
}

/// One target block: add to `(u, v, w)` the velocity induced at `(px, py, pz)` by all
/// segments in `s`. All target slices have the same length (≤ any size).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn block_body(
    px: &[f64],
    py: &[f64],
    pz: &[f64],
    u: &mut [f64],
    v: &mut [f64],
    w: &mut [f64],
    s: &Segments,
    delta2: f64,
) {
    let n = px.len();
    let (py, pz) = (&py[..n], &pz[..n]);
    let (u, v, w) = (&mut u[..n], &mut v[..n], &mut w[..n]);
    for k in 0..s.len() {
        let (ax, ay, az) = (s.ax[k], s.ay[k], s.az[k]);
        let (bx, by, bz) = (s.bx[k], s.by[k], s.bz[k]);
        let g = s.g[k];
        let (r0x, r0y, r0z) = (s.rx[k], s.ry[k], s.rz[k]);
        let core = delta2 * s.l2[k];
        for t in 0..n {
            let r1x = px[t] - ax;
            let r1y = py[t] - ay;
            let r1z = pz[t] - az;
            let r2x = px[t] - bx;
            let r2y = py[t] - by;
            let r2z = pz[t] - bz;
            let cx = r1y * r2z - r1z * r2y;
            let cy = r1z * r2x - r1x * r2z;
            let cz = r1x * r2y - r1y * r2x;
            let n1 = (r1x * r1x + r1y * r1y + r1z * r1z).sqrt();
            let n2 = (r2x * r2x + r2y * r2y + r2z * r2z).sqrt();
            let d1 = r0x * r1x + r0y * r1y + r0z * r1z;
            let d2 = r0x * r2x + r0y * r2y + r0z * r2z;
            let c2 = cx * cx + cy * cy + cz * cz;
            let f = g * (d1 * n2 - d2 * n1) / (n1 * n2 * (c2 + core) + TINY);
            u[t] += f * cx;
            v[t] += f * cy;
            w[t] += f * cz;
        }
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[allow(clippy::too_many_arguments)]
fn block_avx2(
    px: &[f64],
    py: &[f64],
    pz: &[f64],
    u: &mut [f64],
    v: &mut [f64],
    w: &mut [f64],
    s: &Segments,
    delta2: f64,
) {
    block_body(px, py, pz, u, v, w, s, delta2);
}

#[allow(clippy::too_many_arguments)]
fn block_dispatch(
    px: &[f64],
    py: &[f64],
    pz: &[f64],
    u: &mut [f64],
    v: &mut [f64],
    w: &mut [f64],
    s: &Segments,
    delta2: f64,
    kernel: Kernel,
) {
    #[cfg(target_arch = "x86_64")]
    {
        if kernel == Kernel::Refined && std::arch::is_x86_feature_detected!("avx512f") {
            // SAFETY: the CPU supports AVX-512F (checked just above); equal lengths.
            unsafe { super::simd::block_refined(px, py, pz, u, v, w, s, delta2) };
            return;
        }
        // The exact kernel is bound by the divide/sqrt unit, which is faster on 256-bit
        // vectors than on 512-bit ones on this class of Xeon (measured 430 vs 390 M/s/core),
        // so it runs as AVX2 even where AVX-512 is available.
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU supports AVX2 (checked just above).
            unsafe { block_avx2(px, py, pz, u, v, w, s, delta2) };
            return;
        }
    }
    block_body(px, py, pz, u, v, w, s, delta2);
}

/// Add to `out[t]` the normal velocity `v(x_t) · n_t` induced at the targets by one segment
/// `a → b` with `Γ/(4π)` = `g` (exact arithmetic, vectorised over the targets). Used to
/// build influence-coefficient columns.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn normal_influence_body(
    px: &[f64],
    py: &[f64],
    pz: &[f64],
    nx: &[f64],
    ny: &[f64],
    nz: &[f64],
    a: [f64; 3],
    b: [f64; 3],
    g: f64,
    delta2: f64,
    out: &mut [f64],
) {
    let n = out.len();
    let (px, py, pz) = (&px[..n], &py[..n], &pz[..n]);
    let (nx, ny, nz) = (&nx[..n], &ny[..n], &nz[..n]);
    let (r0x, r0y, r0z) = (b[0] - a[0], b[1] - a[1], b[2] - a[2]);
    let core = delta2 * (r0x * r0x + r0y * r0y + r0z * r0z);
    for t in 0..n {
        let r1x = px[t] - a[0];
        let r1y = py[t] - a[1];
        let r1z = pz[t] - a[2];
        let r2x = px[t] - b[0];
        let r2y = py[t] - b[1];
        let r2z = pz[t] - b[2];
        let cx = r1y * r2z - r1z * r2y;
        let cy = r1z * r2x - r1x * r2z;
        let cz = r1x * r2y - r1y * r2x;
        let n1 = (r1x * r1x + r1y * r1y + r1z * r1z).sqrt();
        let n2 = (r2x * r2x + r2y * r2y + r2z * r2z).sqrt();
        let d1 = r0x * r1x + r0y * r1y + r0z * r1z;
        let d2 = r0x * r2x + r0y * r2y + r0z * r2z;
        let c2 = cx * cx + cy * cy + cz * cz;
        let f = g * (d1 * n2 - d2 * n1) / (n1 * n2 * (c2 + core) + TINY);
        out[t] += f * (cx * nx[t] + cy * ny[t] + cz * nz[t]);
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[allow(clippy::too_many_arguments)]
fn normal_influence_avx2(
    px: &[f64],
    py: &[f64],
    pz: &[f64],
    nx: &[f64],
    ny: &[f64],
    nz: &[f64],
    a: [f64; 3],
    b: [f64; 3],
    g: f64,
    delta2: f64,
    out: &mut [f64],
) {
    normal_influence_body(px, py, pz, nx, ny, nz, a, b, g, delta2, out);
}

/// Add to `out[t]` the normal velocity `v(x_t) · n_t` (m/s) induced at targets `x` (m) with
/// unit normals `nrm` by the segment `a → b` carrying circulation `gamma` (m²/s), core
/// radius `core_radius` (m). Exact arithmetic (same formula as [`segment_velocity`]).
pub fn normal_influence(
    x: Targets<'_>,
    nrm: Targets<'_>,
    a: [f64; 3],
    b: [f64; 3],
    gamma: f64,
    core_radius: f64,
    out: &mut [f64],
) {
    let g = gamma * FRAC_1_4PI;
    let d2 = core_radius * core_radius;
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU supports AVX2 (checked just above).
            unsafe { normal_influence_avx2(x.x, x.y, x.z, nrm.x, nrm.y, nrm.z, a, b, g, d2, out) };
            return;
        }
    }
    normal_influence_body(x.x, x.y, x.z, nrm.x, nrm.y, nrm.z, a, b, g, d2, out);
}

/// Targets as SoA slices (m), all of the same length.
#[derive(Debug, Clone, Copy)]
pub struct Targets<'a> {
    /// x coordinates (m).
    pub x: &'a [f64],
    /// y coordinates (m).
    pub y: &'a [f64],
    /// z coordinates (m).
    pub z: &'a [f64],
}

/// Output velocities as SoA slices (m/s), same length as the targets.
#[derive(Debug)]
pub struct VelocitiesMut<'a> {
    /// x components (m/s).
    pub u: &'a mut [f64],
    /// y components (m/s).
    pub v: &'a mut [f64],
    /// z components (m/s).
    pub w: &'a mut [f64],
}

/// Which block kernel evaluates the segments.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Kernel {
    /// IEEE square roots and division (divider-bound).
    Exact,
    /// AVX-512 reciprocal (square-root) estimates refined by two Newton steps: agrees with
    /// `Exact` to ~1e-15 relative per evaluation, about twice as fast; falls back to
    /// `Exact` on CPUs without AVX-512F.
    #[default]
    Refined,
}

/// Add to `out` the velocity induced at `targets` by all segments in `s`, with core radius
/// `core_radius` (m), using the exact kernel. See [`induce_with`].
pub fn induce(s: &Segments, targets: Targets<'_>, out: VelocitiesMut<'_>, core_radius: f64, parallel: bool) {
    induce_with(Kernel::Exact, s, targets, out, core_radius, parallel);
}

/// Add to `out` the velocity induced at `targets` by all segments in `s`, with core radius
/// `core_radius` (m). With `parallel`, target blocks of [`TARGET_BLOCK`] run on the rayon
/// pool (one level of parallelism). Allocates nothing.
pub fn induce_with(
    kernel: Kernel,
    s: &Segments,
    targets: Targets<'_>,
    out: VelocitiesMut<'_>,
    core_radius: f64,
    parallel: bool,
) {
    let n = targets.x.len();
    assert!(targets.y.len() == n && targets.z.len() == n, "target length");
    assert!(out.u.len() == n && out.v.len() == n && out.w.len() == n, "output length");
    let delta2 = core_radius * core_radius;
    if n == 0 || s.is_empty() {
        return;
    }
    type Block<'b> = (((usize, &'b mut [f64]), &'b mut [f64]), &'b mut [f64]);
    let run = |(((bi, u), v), w): Block<'_>| {
        let lo = bi * TARGET_BLOCK;
        let hi = lo + u.len();
        block_dispatch(
            &targets.x[lo..hi],
            &targets.y[lo..hi],
            &targets.z[lo..hi],
            u,
            v,
            w,
            s,
            delta2,
            kernel,
        );
    };
    if parallel {
        out.u
            .par_chunks_mut(TARGET_BLOCK)
            .enumerate()
            .zip(out.v.par_chunks_mut(TARGET_BLOCK))
            .zip(out.w.par_chunks_mut(TARGET_BLOCK))
            .for_each(run);
    } else {
        out.u
            .chunks_mut(TARGET_BLOCK)
            .enumerate()
            .zip(out.v.chunks_mut(TARGET_BLOCK))
            .zip(out.w.chunks_mut(TARGET_BLOCK))
            .for_each(run);
    }
}

/// Velocity (m/s) induced at one point by segment `a → b` with `Γ/(4π)` = `g`, the same
/// arithmetic as the vectorised kernel (used for influence coefficients).
#[inline]
pub fn segment_velocity(p: [f64; 3], a: [f64; 3], b: [f64; 3], g: f64, delta2: f64) -> [f64; 3] {
    let (r0x, r0y, r0z) = (b[0] - a[0], b[1] - a[1], b[2] - a[2]);
    let (r1x, r1y, r1z) = (p[0] - a[0], p[1] - a[1], p[2] - a[2]);
    let (r2x, r2y, r2z) = (p[0] - b[0], p[1] - b[1], p[2] - b[2]);
    let cx = r1y * r2z - r1z * r2y;
    let cy = r1z * r2x - r1x * r2z;
    let cz = r1x * r2y - r1y * r2x;
    let n1 = (r1x * r1x + r1y * r1y + r1z * r1z).sqrt();
    let n2 = (r2x * r2x + r2y * r2y + r2z * r2z).sqrt();
    let d1 = r0x * r1x + r0y * r1y + r0z * r1z;
    let d2 = r0x * r2x + r0y * r2y + r0z * r2z;
    let c2 = cx * cx + cy * cy + cz * cz;
    let core = delta2 * (r0x * r0x + r0y * r0y + r0z * r0z);
    let f = g * (d1 * n2 - d2 * n1) / (n1 * n2 * (c2 + core) + TINY);
    [f * cx, f * cy, f * cz]
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    #[test]
    fn infinite_line_limit() {
        // A long segment along x at distance 1: v = Γ/(2π d), direction by the right-hand rule.
        let v = segment_velocity_reference(
            &Vector3::new(0.0, 0.0, 1.0),
            &Vector3::new(-1e6, 0.0, 0.0),
            &Vector3::new(1e6, 0.0, 0.0),
            1.0,
            0.0,
        );
        assert!((v.y + 1.0 / (2.0 * std::f64::consts::PI)).abs() < 1e-9, "{v}");
    }

    #[test]
    fn end_point_and_on_line_give_zero() {
        let v = segment_velocity([0.0; 3], [0.0; 3], [1.0, 0.0, 0.0], 1.0, 1e-6);
        assert_eq!(v, [0.0; 3]);
        let v = segment_velocity([0.5, 0.0, 0.0], [0.0; 3], [1.0, 0.0, 0.0], 1.0, 1e-6);
        assert_eq!(v, [0.0; 3]);
        let v = segment_velocity([0.5, 0.0, 0.0], [0.5, 0.0, 0.0], [0.5, 0.0, 0.0], 1.0, 0.0);
        assert_eq!(v, [0.0; 3]);
    }
}
