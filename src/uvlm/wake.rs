//! Wake convection and shedding on the combined ring grid.
//!
//! The state's grid holds the bound rings in vertex rows `0..=M` and the wake in rows
//! `M..=M + n_wake` (row M, the bound rings' trailing edge, is shared). Ring circulations
//! are stored with the same row numbering (`M` bound rows, then wake rows).

use super::panels::VertexGrid;

/// Move wake vertex rows `M ..= M + n_wake` by `velocity · dt` (SoA velocities of those
/// rows, m/s; dt in s).
pub fn convect(grid: &mut VertexGrid, m: usize, n_wake: usize, u: &[f64], v: &[f64], w: &[f64], dt: f64) {
    let lo = m * grid.cols;
    let hi = (m + n_wake + 1) * grid.cols;
    for (k, p) in (lo..hi).enumerate() {
        grid.x[p] += u[k] * dt;
        grid.y[p] += v[k] * dt;
        grid.z[p] += w[k] * dt;
    }
}

/// Shed one row: wake rows move one row downstream (the oldest is dropped beyond
/// `max_wake` rows), the new first wake ring takes the trailing-edge circulation.
/// Returns the new number of wake rows. Vertex row M is left for the caller to set to the
/// new trailing edge.
pub fn shed(grid: &mut VertexGrid, gamma: &mut [f64], m: usize, n_wake: usize, max_wake: usize) -> usize {
    let nvc = grid.cols;
    let nc = nvc - 1;
    let new_n = (n_wake + 1).min(max_wake);
    // vertex rows M .. M + new_n  →  M + 1 .. M + 1 + new_n
    let src = m * nvc..(m + new_n) * nvc;
    let dst = (m + 1) * nvc;
    grid.x.copy_within(src.clone(), dst);
    grid.y.copy_within(src.clone(), dst);
    grid.z.copy_within(src, dst);
    // ring rows M .. M + new_n − 1  →  M + 1 ..
    if new_n > 1 {
        gamma.copy_within(m * nc..(m + new_n - 1) * nc, (m + 1) * nc);
    }
    gamma.copy_within((m - 1) * nc..m * nc, m * nc);
    new_n
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shed_shifts_rows_and_truncates() {
        // M = 1 bound row, 2 ring columns, up to 2 wake rows.
        let (m, max_wake) = (1, 2);
        let mut grid = VertexGrid::new(m + 1 + max_wake, 3);
        let mut gamma = vec![0.0; (m + max_wake) * 2];
        let mark = |g: &mut VertexGrid, row: usize, v: f64| {
            for j in 0..3 {
                g.y[row * 3 + j] = v;
            }
        };
        mark(&mut grid, 1, -1.0); // trailing edge row
        gamma[0..2].copy_from_slice(&[5.0, 6.0]);
        let n = shed(&mut grid, &mut gamma, m, 0, max_wake);
        assert_eq!(n, 1);
        assert_eq!(grid.y[2 * 3], -1.0);
        assert_eq!(&gamma[2..4], &[5.0, 6.0]);
        gamma[0..2].copy_from_slice(&[7.0, 8.0]);
        mark(&mut grid, 1, -0.5);
        let n = shed(&mut grid, &mut gamma, m, n, max_wake);
        assert_eq!(n, 2);
        assert_eq!((grid.y[2 * 3], grid.y[3 * 3]), (-0.5, -1.0));
        assert_eq!(&gamma[2..6], &[7.0, 8.0, 5.0, 6.0]);
        // Full: the oldest row (Γ = 5, 6) is dropped.
        gamma[0..2].copy_from_slice(&[9.0, 10.0]);
        let n = shed(&mut grid, &mut gamma, m, n, max_wake);
        assert_eq!(n, 2);
        assert_eq!(&gamma[2..6], &[9.0, 10.0, 7.0, 8.0]);
    }
}
