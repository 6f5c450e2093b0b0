//! Control-surface deflection: the vertices behind the hinge line of a control surface are
//! rotated about the hinge by β (positive trailing edge down, i.e. increasing lift), and
//! gain the hinge-rotation velocity β̇ a × (p − h).

use nalgebra::Vector3;

use super::lattice::Lattice;

/// Rotate `v` about the unit axis `a` by `angle` (rad), Rodrigues' formula.
///
/// Private helper; to be consolidated with `crate::math::rotation` later.
#[inline]
pub(crate) fn rotate_about(v: &Vector3<f64>, a: &Vector3<f64>, angle: f64) -> Vector3<f64> {
    let (s, c) = angle.sin_cos();
    v * c + a.cross(v) * s + a * (a.dot(v) * (1.0 - c))
}

/// Apply the deflections to the column-expanded surface grid.
///
/// * `station_pos`: undeflected surface vertices at the stations, `(M + 1) × (N + 1)` (m).
/// * `pos`, `vel`: column-expanded surface vertices and velocities, `(M + 1) × (C + 1)`,
///   already filled with the undeflected values; modified in place (m, m/s).
/// * `beta`, `beta_dot`: deflection (rad) and rate (rad/s) per control surface.
///
/// The vertex velocity of a deflected point is approximated as the undeflected vertex
/// velocity plus the hinge rotation term (the structural velocity is not rotated by β).
pub fn deflect(
    lat: &Lattice,
    station_pos: &[Vector3<f64>],
    pos: &mut [Vector3<f64>],
    vel: &mut [Vector3<f64>],
    beta: &[f64],
    beta_dot: &[f64],
) {
    let Some(h_row) = lat.hinge_row else {
        return;
    };
    let ns = lat.n_stations;
    let nc = lat.columns.len();
    let m = lat.m;
    for (c, col) in lat.columns.iter().enumerate() {
        let Some(k) = col.surface else { continue };
        let b = beta.get(k).copied().unwrap_or(0.0);
        let bd = beta_dot.get(k).copied().unwrap_or(0.0);
        if b == 0.0 && bd == 0.0 {
            continue;
        }
        let j = col.station;
        let h = station_pos[h_row * ns + j];
        let jm = j.saturating_sub(1);
        let jp = (j + 1).min(ns - 1);
        let s = station_pos[h_row * ns + jp] - station_pos[h_row * ns + jm];
        let e1 = (station_pos[j] - station_pos[m * ns + j]).normalize();
        let s_perp = s - e1 * e1.dot(&s);
        let a = s_perp.normalize() * lat.normal_sign;
        for i in (h_row + 1)..=m {
            let idx = i * nc + c;
            let r = rotate_about(&(pos[idx] - h), &a, b);
            pos[idx] = h + r;
            vel[idx] += a.cross(&r) * bd;
        }
    }
}
