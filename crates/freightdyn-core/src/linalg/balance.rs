//! Diagonal balancing of a real matrix before an eigen decomposition.

/// Diagonal balancing scales d (powers of 2) that make the rows and columns of B = D⁻¹AD of
/// similar norm (Parlett & Reinsch, Numer. Math. 13 (1969) 293–304; the scaling step of LAPACK's
/// dgebal). `d` receives the scales and `b` the balanced matrix (scaled in place: by powers of 2,
/// so exactly).
pub fn balance(a: &[f64], m: usize, d: &mut Vec<f64>, b: &mut Vec<f64>) {
    d.clear();
    d.resize(m, 1.0);
    b.clear();
    b.extend_from_slice(a);
    let radix = 2.0_f64;
    for _sweep in 0..100 {
        let mut converged = true;
        for i in 0..m {
            let (mut c, mut r) = (0.0, 0.0);
            for j in 0..m {
                if j != i {
                    c += b[j * m + i].abs();
                    r += b[i * m + j].abs();
                }
            }
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let (mut f, s) = (1.0, c + r);
            let (mut cc, mut rr) = (c, r);
            while cc < rr / radix {
                cc *= radix;
                rr /= radix;
                f *= radix;
            }
            while cc >= rr * radix {
                cc /= radix;
                rr *= radix;
                f /= radix;
            }
            if (cc + rr) < 0.95 * s {
                converged = false;
                d[i] *= f;
                let g = 1.0 / f;
                for x in &mut b[i * m..(i + 1) * m] {
                    *x *= g;
                }
                for j in 0..m {
                    b[j * m + i] *= f;
                }
            }
        }
        if converged {
            break;
        }
    }
}
