//! FFT-accelerated influence products for large grids.
//!
//! The influence coefficients depend only on the offset between elements (a block-Toeplitz
//! matrix), so u = A·p is a two-dimensional linear convolution. Embedding it in a circular
//! convolution of size 2nx × 2ny and using the FFT costs O(N log N) instead of the O(N²) of the
//! direct sum (the classical approach of Ju & Farris, *J. Tribology* 118 (1996), and of
//! Polonsky & Keer's solver). Transforms by the `rustfft` crate.

use rustfft::num_complex::Complex;
use rustfft::{Fft, FftPlanner};
use std::sync::Arc;

/// A convolution with one coefficient array on an nx × ny grid. Keeps its buffers: after
/// [`Convolution::new`], [`Convolution::set_kernel`] and [`Convolution::apply`] do not allocate.
pub struct Convolution {
    nx: usize,
    ny: usize,
    n1: usize,
    n2: usize,
    kernel: Vec<Complex<f64>>,
    buf: Vec<Complex<f64>>,
    col: Vec<Complex<f64>>,
    scratch: Vec<Complex<f64>>,
    fwd1: Arc<dyn Fft<f64>>,
    inv1: Arc<dyn Fft<f64>>,
    fwd2: Arc<dyn Fft<f64>>,
    inv2: Arc<dyn Fft<f64>>,
}

impl Convolution {
    /// Prepare the transform of `coef`, indexed by `offset(di, dj)` = (dj + ny − 1)(2nx − 1) +
    /// di + nx − 1 for di = iₜ − iₛ, dj = jₜ − jₛ.
    pub fn new(nx: usize, ny: usize, coef: &[f64]) -> Self {
        let (n1, n2) = (2 * nx, 2 * ny);
        let mut planner = FftPlanner::new();
        let fwd1 = planner.plan_fft_forward(n1);
        let inv1 = planner.plan_fft_inverse(n1);
        let fwd2 = planner.plan_fft_forward(n2);
        let inv2 = planner.plan_fft_inverse(n2);
        let need = [&fwd1, &inv1, &fwd2, &inv2]
            .iter()
            .map(|f| f.get_inplace_scratch_len())
            .max()
            .unwrap_or(0);
        let zero = Complex::new(0.0, 0.0);
        let mut c = Convolution {
            nx,
            ny,
            n1,
            n2,
            kernel: vec![zero; n1 * n2],
            buf: vec![zero; n1 * n2],
            col: vec![zero; n2],
            scratch: vec![zero; need],
            fwd1,
            inv1,
            fwd2,
            inv2,
        };
        c.set_kernel(coef);
        c
    }

    /// Grid size (nx, ny) this convolution was made for.
    pub fn size(&self) -> (usize, usize) {
        (self.nx, self.ny)
    }

    /// Replace the coefficient array (same grid size, same indexing as [`Convolution::new`]).
    pub fn set_kernel(&mut self, coef: &[f64]) {
        let (nx, ny, n1, n2) = (self.nx, self.ny, self.n1, self.n2);
        let mut kernel = std::mem::take(&mut self.kernel);
        kernel.iter_mut().for_each(|k| *k = Complex::new(0.0, 0.0));
        let w = 2 * nx - 1;
        for dj in -(ny as isize - 1)..=(ny as isize - 1) {
            for di in -(nx as isize - 1)..=(nx as isize - 1) {
                let o = ((dj + ny as isize - 1) as usize) * w + (di + nx as isize - 1) as usize;
                let i = di.rem_euclid(n1 as isize) as usize;
                let j = dj.rem_euclid(n2 as isize) as usize;
                kernel[j * n1 + i] = Complex::new(coef[o], 0.0);
            }
        }
        self.transform(&mut kernel, true);
        let scale = 1.0 / (n1 * n2) as f64;
        kernel.iter_mut().for_each(|k| *k *= scale);
        self.kernel = kernel;
    }

    fn transform(&mut self, data: &mut [Complex<f64>], forward: bool) {
        let (n1, n2) = (self.n1, self.n2);
        let (f1, f2) = if forward {
            (&self.fwd1, &self.fwd2)
        } else {
            (&self.inv1, &self.inv2)
        };
        let s1 = f1.get_inplace_scratch_len();
        f1.process_with_scratch(data, &mut self.scratch[..s1]);
        let s2 = f2.get_inplace_scratch_len();
        for i in 0..n1 {
            for j in 0..n2 {
                self.col[j] = data[j * n1 + i];
            }
            f2.process_with_scratch(&mut self.col, &mut self.scratch[..s2]);
            for j in 0..n2 {
                data[j * n1 + i] = self.col[j];
            }
        }
    }

    /// u = A·p on the nx × ny grid (row-major, index j·nx + i).
    pub fn apply(&mut self, p: &[f64], u: &mut [f64]) {
        let (nx, ny, n1) = (self.nx, self.ny, self.n1);
        let mut buf = std::mem::take(&mut self.buf);
        buf.iter_mut().for_each(|b| *b = Complex::new(0.0, 0.0));
        for j in 0..ny {
            for i in 0..nx {
                buf[j * n1 + i] = Complex::new(p[j * nx + i], 0.0);
            }
        }
        self.transform(&mut buf, true);
        for (b, k) in buf.iter_mut().zip(&self.kernel) {
            *b *= k;
        }
        self.transform(&mut buf, false);
        for j in 0..ny {
            for i in 0..nx {
                u[j * nx + i] = buf[j * n1 + i].re;
            }
        }
        self.buf = buf;
    }
}

/// The smallest 2^a·3^b·5^c ≥ n (sizes for which the FFT is fast).
fn smooth_size(n: usize) -> usize {
    let mut m = n.max(1);
    loop {
        let mut r = m;
        for f in [2, 3, 5] {
            while r.is_multiple_of(f) {
                r /= f;
            }
        }
        if r == 1 {
            return m;
        }
        m += 1;
    }
}

/// One cached block transform: the tangential kernel for sources on `s` consecutive rows and
/// targets on `t` rows starting `t0` rows after the first source row.
struct Block {
    /// False after [`TangentialFft::invalidate`]: the kernels are recomputed on next use.
    valid: bool,
    s: usize,
    t: usize,
    t0: usize,
    ly: usize,
    fwd_y: Arc<dyn Fft<f64>>,
    inv_y: Arc<dyn Fft<f64>>,
    /// Transforms of (A_xx + A_yy)/2 and (A_xx − A_yy)/2 + i·A_xy, layout \[ix·ly + jy\], scaled
    /// by 1/(n1·ly).
    ka: Vec<Complex<f64>>,
    kb: Vec<Complex<f64>>,
}

/// FFT products of the tangential influence coefficients between row blocks of the grid.
///
/// With the traction and displacement written as complex numbers z = p_x + i p_y and
/// u = u_x + i u_y, the 2 × 2 kernel (A_xx, A_xy; A_xy, A_yy) acts as
/// u = a ⊛ z + b ⊛ z̄ with a = (A_xx + A_yy)/2 and b = (A_xx − A_yy)/2 + i A_xy, so one forward
/// and one inverse complex transform give both components: U(k) = a(k) Z(k) + b(k) conj(Z(−k)).
/// The block-to-block products (sources on some rows, targets on others) embed the linear
/// convolution in a circular one of n1 × ly with n1 ≥ 2nx − 1 and ly ≥ s + t − 1 (sizes with
/// the factors 2, 3, 5 only); only the source rows are
/// transformed forward in x and only the target rows back.
pub struct TangentialFft {
    nx: usize,
    n1: usize,
    fwd_x: Arc<dyn Fft<f64>>,
    inv_x: Arc<dyn Fft<f64>>,
    planner: FftPlanner<f64>,
    blocks: Vec<Block>,
    buf: Vec<Complex<f64>>,
    tbuf: Vec<Complex<f64>>,
    wbuf: Vec<Complex<f64>>,
    scratch: Vec<Complex<f64>>,
}

impl TangentialFft {
    /// Grid width nx this was made for.
    pub fn width(&self) -> usize {
        self.nx
    }

    /// Mark the cached kernel transforms stale (the influence coefficients changed); they are
    /// recomputed in place, without allocating, when next used.
    pub fn invalidate(&mut self) {
        self.blocks.iter_mut().for_each(|b| b.valid = false);
    }

    /// Prepare for an nx-element-wide grid.
    pub fn new(nx: usize) -> Self {
        let n1 = smooth_size(2 * nx - 1);
        let mut planner = FftPlanner::new();
        let fwd_x = planner.plan_fft_forward(n1);
        let inv_x = planner.plan_fft_inverse(n1);
        TangentialFft {
            nx,
            n1,
            fwd_x,
            inv_x,
            planner,
            blocks: Vec::new(),
            buf: Vec::new(),
            tbuf: Vec::new(),
            wbuf: Vec::new(),
            scratch: Vec::new(),
        }
    }

    fn run(fft: &Arc<dyn Fft<f64>>, data: &mut [Complex<f64>], scratch: &mut Vec<Complex<f64>>) {
        let need = fft.get_inplace_scratch_len();
        if scratch.len() < need {
            scratch.resize(need, Complex::new(0.0, 0.0));
        }
        fft.process_with_scratch(data, &mut scratch[..need]);
    }

    /// Forward 2-D transform of `buf` (row-major n1 × ly, rows ≥ `rows` zero) into `tbuf`
    /// (transposed, \[ix·ly + jy\]).
    fn forward(&mut self, bi: usize, rows: usize) {
        let (n1, ly) = (self.n1, self.blocks[bi].ly);
        Self::run(&self.fwd_x, &mut self.buf[..rows * n1], &mut self.scratch);
        self.tbuf.clear();
        self.tbuf.resize(n1 * ly, Complex::new(0.0, 0.0));
        for jy in 0..rows {
            for ix in 0..n1 {
                self.tbuf[ix * ly + jy] = self.buf[jy * n1 + ix];
            }
        }
        let f = self.blocks[bi].fwd_y.clone();
        Self::run(&f, &mut self.tbuf, &mut self.scratch);
    }

    fn block(&mut self, inf: &super::influence::Influence, s: usize, t: usize, t0: usize) -> usize {
        let found = self
            .blocks
            .iter()
            .position(|b| b.s == s && b.t == t && b.t0 == t0);
        let bi = match found {
            Some(i) if self.blocks[i].valid => return i,
            Some(i) => i,
            None => {
                let ly = smooth_size(s + t - 1);
                let fwd_y = self.planner.plan_fft_forward(ly);
                let inv_y = self.planner.plan_fft_inverse(ly);
                self.blocks.push(Block {
                    valid: false,
                    s,
                    t,
                    t0,
                    ly,
                    fwd_y,
                    inv_y,
                    ka: Vec::new(),
                    kb: Vec::new(),
                });
                self.blocks.len() - 1
            }
        };
        let (nx, n1, ly) = (self.nx, self.n1, self.blocks[bi].ly);
        let scale = 1.0 / (n1 * ly) as f64;
        let (lo, hi) = (t0 as isize - (s as isize - 1), (t0 + t) as isize - 1);
        // Two passes through the forward transform: a = (A_xx + A_yy)/2, b = (A_xx − A_yy)/2 +
        // i A_xy, each spread on the n1 × ly circle.
        for pass in 0..2 {
            self.buf.clear();
            self.buf.resize(n1 * ly, Complex::new(0.0, 0.0));
            for dj in lo..=hi {
                let jy = dj.rem_euclid(ly as isize) as usize;
                for di in -(nx as isize - 1)..=(nx as isize - 1) {
                    let ix = di.rem_euclid(n1 as isize) as usize;
                    let o = inf.offset(di, dj);
                    let (xx, yy, xy) = (inf.xx[o], inf.yy[o], inf.xy[o]);
                    self.buf[jy * n1 + ix] = if pass == 0 {
                        Complex::new(0.5 * (xx + yy) * scale, 0.0)
                    } else {
                        Complex::new(0.5 * (xx - yy) * scale, xy * scale)
                    };
                }
            }
            self.forward(bi, ly);
            let dst = if pass == 0 {
                &mut self.blocks[bi].ka
            } else {
                &mut self.blocks[bi].kb
            };
            dst.clear();
            dst.extend_from_slice(&self.tbuf);
        }
        self.blocks[bi].valid = true;
        bi
    }

    /// Add the displacements at rows `dst..dst + t` caused by the tractions (`px`, `py`, full
    /// grid arrays, row-major j·nx + i) on rows `src..src + s` to `ux`, `uy`.
    #[allow(clippy::too_many_arguments)]
    pub fn add(
        &mut self,
        inf: &super::influence::Influence,
        src: usize,
        s: usize,
        dst: usize,
        t: usize,
        px: &[f64],
        py: &[f64],
        ux: &mut [f64],
        uy: &mut [f64],
    ) {
        if s == 0 || t == 0 {
            return;
        }
        debug_assert!(dst >= src);
        let bi = self.block(inf, s, t, dst - src);
        let (nx, n1, ly) = (self.nx, self.n1, self.blocks[bi].ly);
        self.buf.clear();
        self.buf.resize(n1 * ly, Complex::new(0.0, 0.0));
        for js in 0..s {
            let r = (src + js) * nx;
            for i in 0..nx {
                self.buf[js * n1 + i] = Complex::new(px[r + i], py[r + i]);
            }
        }
        self.forward(bi, s);
        // U(k) = a(k) Z(k) + b(k) conj(Z(−k)).
        self.wbuf.clear();
        self.wbuf.resize(n1 * ly, Complex::new(0.0, 0.0));
        {
            let blk = &self.blocks[bi];
            for ix in 0..n1 {
                let mx = (n1 - ix) % n1;
                for jy in 0..ly {
                    let my = (ly - jy) % ly;
                    let k = ix * ly + jy;
                    let z = self.tbuf[k];
                    let zm = self.tbuf[mx * ly + my].conj();
                    self.wbuf[k] = blk.ka[k] * z + blk.kb[k] * zm;
                }
            }
        }
        let f = self.blocks[bi].inv_y.clone();
        Self::run(&f, &mut self.wbuf, &mut self.scratch);
        let t0 = self.blocks[bi].t0;
        // Gather the target rows and transform them back in x.
        self.buf.clear();
        self.buf.resize(t * n1, Complex::new(0.0, 0.0));
        for jt in 0..t {
            let m = (t0 + jt) % ly;
            for ix in 0..n1 {
                self.buf[jt * n1 + ix] = self.wbuf[ix * ly + m];
            }
        }
        Self::run(&self.inv_x, &mut self.buf[..t * n1], &mut self.scratch);
        for jt in 0..t {
            let r = (dst + jt) * nx;
            for i in 0..nx {
                let w = self.buf[jt * n1 + i];
                ux[r + i] += w.re;
                uy[r + i] += w.im;
            }
        }
    }
}
