//! Dense complex LU factorisation with partial pivoting of a shifted real matrix A − σI, for
//! inverse iteration on eigenvectors.

use faer::complex::Complex;

type C64 = Complex<f64>;

/// LU factorisation with partial pivoting of A − σI (row-major); false if exactly singular.
pub fn lu_factor(a: &[f64], m: usize, sigma: C64, lu: &mut [C64], piv: &mut [usize]) -> bool {
    for i in 0..m {
        for j in 0..m {
            lu[i * m + j] = C64::new(a[i * m + j], 0.0);
        }
        lu[i * m + i] -= sigma;
    }
    for k in 0..m {
        let p = (k..m)
            .max_by(|&x, &y| lu[x * m + k].norm().total_cmp(&lu[y * m + k].norm()))
            .unwrap_or(k);
        piv[k] = p;
        if lu[p * m + k].norm() == 0.0 {
            return false;
        }
        if p != k {
            for j in 0..m {
                lu.swap(k * m + j, p * m + j);
            }
        }
        let inv = C64::new(1.0, 0.0) / lu[k * m + k];
        for i in k + 1..m {
            let f = lu[i * m + k] * inv;
            lu[i * m + k] = f;
            for j in k + 1..m {
                let t = lu[k * m + j];
                lu[i * m + j] -= f * t;
            }
        }
    }
    true
}

/// Solve (LU) x = b in place, with the pivots of [`lu_factor`].
pub fn lu_solve(lu: &[C64], piv: &[usize], m: usize, x: &mut [C64]) {
    for (k, &p) in piv.iter().enumerate().take(m) {
        x.swap(k, p);
    }
    for i in 0..m {
        let mut s = x[i];
        for j in 0..i {
            s -= lu[i * m + j] * x[j];
        }
        x[i] = s;
    }
    for i in (0..m).rev() {
        let mut s = x[i];
        for j in i + 1..m {
            s -= lu[i * m + j] * x[j];
        }
        x[i] = s / lu[i * m + i];
    }
}
