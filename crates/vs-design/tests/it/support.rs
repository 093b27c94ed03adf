//! Shared helpers: random systems and an eigenvalue check independent of the crate (nalgebra's
//! Schur decomposition instead of faer's, and a matching written here).

use faer::{Mat, MatRef};
use nalgebra::{DMatrix, Schur};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use vs_design::Complex64;

/// Eigenvalues of `m` from nalgebra's Schur decomposition (an implementation independent of
/// faer's). nalgebra's unbounded QR iteration can stall on some matrices, so the iteration is
/// bounded, and on failure retried on an orthogonally similar matrix (same eigenvalues).
pub(crate) fn independent_eigenvalues(m: MatRef<'_, f64>) -> Vec<Complex64> {
    let n = m.nrows();
    let d = DMatrix::from_fn(n, n, |i, j| m[(i, j)]);
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut candidate = d.clone();
    for _ in 0..4 {
        if let Some(schur) = Schur::try_new(candidate.clone(), f64::EPSILON, 20_000) {
            return schur.complex_eigenvalues().iter().copied().collect();
        }
        let q = random_orthogonal(&mut rng, n);
        let q = DMatrix::from_fn(n, n, |i, j| q[(i, j)]);
        candidate = &q * &d * q.transpose();
    }
    panic!("nalgebra's Schur decomposition did not converge");
}

/// Largest distance from a target to its nearest unused achieved eigenvalue (targets taken in
/// order of increasing best distance), over `max(1, max |target|)`.
pub(crate) fn relative_error(achieved: &[Complex64], targets: &[Complex64]) -> f64 {
    assert_eq!(achieved.len(), targets.len());
    let mut used = vec![false; achieved.len()];
    let mut order: Vec<usize> = (0..targets.len()).collect();
    let nearest = |t: Complex64| {
        achieved
            .iter()
            .map(|a| (a - t).norm())
            .fold(f64::INFINITY, f64::min)
    };
    order.sort_by(|&i, &j| nearest(targets[i]).total_cmp(&nearest(targets[j])));
    let mut worst = 0.0_f64;
    for i in order {
        let (k, d) = achieved
            .iter()
            .enumerate()
            .filter(|(k, _)| !used[*k])
            .map(|(k, a)| (k, (a - targets[i]).norm()))
            .min_by(|x, y| x.1.total_cmp(&y.1))
            .unwrap();
        used[k] = true;
        worst = worst.max(d);
    }
    worst / targets.iter().map(|t| t.norm()).fold(1.0, f64::max)
}

/// `A − B K`.
pub(crate) fn closed_loop(a: MatRef<'_, f64>, b: MatRef<'_, f64>, k: MatRef<'_, f64>) -> Mat<f64> {
    a - b * k
}

pub(crate) fn uniform_matrix(rng: &mut ChaCha8Rng, rows: usize, cols: usize) -> Mat<f64> {
    Mat::from_fn(rows, cols, |_, _| rng.random_range(-1.0..1.0))
}

/// A random orthogonal matrix (Q factor of a random square matrix).
pub(crate) fn random_orthogonal(rng: &mut ChaCha8Rng, n: usize) -> Mat<f64> {
    uniform_matrix(rng, n, n).qr().compute_Q()
}

/// `count` poles: some conjugate pairs (Re ∈ [−10, −0.5], Im ∈ [0.5, 5]), the rest real
/// (∈ [−10, −0.5]).
pub(crate) fn random_poles(rng: &mut ChaCha8Rng, count: usize) -> Vec<Complex64> {
    let pairs = rng.random_range(0..=count / 2);
    let mut out = Vec::with_capacity(count);
    for _ in 0..pairs {
        let p = Complex64::new(rng.random_range(-10.0..-0.5), rng.random_range(0.5..5.0));
        out.push(p);
        out.push(p.conj());
    }
    while out.len() < count {
        out.push(Complex64::new(rng.random_range(-10.0..-0.5), 0.0));
    }
    out
}

/// Eigenvalues of `A − B K` accurate to about ε relative whatever the eigenvector condition
/// (κ ε ≪ 1): the closed loop formed with fused multiply-adds as hi + lo, nalgebra's
/// eigenvalues and eigenvectors of hi as the start, then Newton on `(M − λ I) x = 0`,
/// `x_s = 1`, with the residual summed in doubled precision and the corrections solved by
/// nalgebra's LU. Written independently of the crate's check (which uses faer); checked against
/// 40-digit mpmath eigenvalues on the committed suite (`placement_suite.rs`). A start that does
/// not converge is kept as it is.
pub(crate) fn accurate_closed_loop_eigenvalues(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    k: MatRef<'_, f64>,
) -> Vec<Complex64> {
    let n = a.nrows();
    let two_sum = |x: f64, y: f64| {
        let s = x + y;
        let z = s - x;
        (s, (x - (s - z)) + (y - z))
    };
    let mut hi = DMatrix::<f64>::zeros(n, n);
    let mut lo = DMatrix::<f64>::zeros(n, n);
    for i in 0..n {
        for j in 0..n {
            // a − Σ b k, exactly as a sum of the terms and their rounding errors.
            let (mut s, mut c) = (a[(i, j)], 0.0);
            for q in 0..b.ncols() {
                let p = -b[(i, q)] * k[(q, j)];
                let e = (-b[(i, q)]).mul_add(k[(q, j)], -p);
                let (t, r) = two_sum(s, p);
                s = t;
                c += r + e;
            }
            let (h, l) = two_sum(s, c);
            hi[(i, j)] = h;
            lo[(i, j)] = l;
        }
    }
    let starts = independent_eigenvalues(Mat::from_fn(n, n, |i, j| hi[(i, j)]).as_ref());
    let hc = hi.map(|x| Complex64::new(x, 0.0));
    starts
        .iter()
        .map(|&mu| {
            // Start vector: inverse iteration from ones on (M − μ I), slightly shifted.
            let shift = mu + Complex64::new(1e-10, 1e-10) * mu.norm().max(1.0);
            let lu = (&hc - DMatrix::<Complex64>::identity(n, n) * shift).lu();
            let mut x = nalgebra::DVector::<Complex64>::from_element(n, Complex64::new(1.0, 0.0));
            for _ in 0..3 {
                x = lu.solve(&x).unwrap_or(x.clone());
                let m = x.iter().map(|v| v.norm()).fold(0.0, f64::max);
                x /= Complex64::new(m, 0.0);
            }
            let s = x
                .iter()
                .enumerate()
                .max_by(|p, q| p.1.norm().total_cmp(&q.1.norm()))
                .unwrap()
                .0;
            let piv = x[s];
            x /= piv;
            let mut lambda = mu;
            for _ in 0..8 {
                let r = nalgebra::DVector::<Complex64>::from_fn(n, |i, _| {
                    let (mut re, mut im, mut c_re, mut c_im) = (0.0, 0.0, 0.0, 0.0);
                    let add = |acc: &mut f64, comp: &mut f64, u: f64, v: f64| {
                        let p = u * v;
                        let e = u.mul_add(v, -p);
                        let (t, q) = two_sum(*acc, p);
                        *acc = t;
                        *comp += q + e;
                    };
                    for j in 0..n {
                        for m in [hi[(i, j)], lo[(i, j)]] {
                            add(&mut re, &mut c_re, m, x[j].re);
                            add(&mut im, &mut c_im, m, x[j].im);
                        }
                    }
                    add(&mut re, &mut c_re, -lambda.re, x[i].re);
                    add(&mut re, &mut c_re, lambda.im, x[i].im);
                    add(&mut im, &mut c_im, -lambda.re, x[i].im);
                    add(&mut im, &mut c_im, -lambda.im, x[i].re);
                    Complex64::new(re + c_re, im + c_im)
                });
                let mut j = DMatrix::<Complex64>::zeros(n + 1, n + 1);
                j.view_mut((0, 0), (n, n))
                    .copy_from(&(&hc - DMatrix::<Complex64>::identity(n, n) * lambda));
                for i in 0..n {
                    j[(i, n)] = -x[i];
                }
                j[(n, s)] = Complex64::new(1.0, 0.0);
                let rhs = nalgebra::DVector::<Complex64>::from_fn(n + 1, |i, _| {
                    if i < n {
                        -r[i]
                    } else {
                        Complex64::new(0.0, 0.0)
                    }
                });
                let Some(d) = j.lu().solve(&rhs) else {
                    return mu;
                };
                if !d[n].re.is_finite() {
                    return mu;
                }
                for i in 0..n {
                    x[i] += d[i];
                }
                lambda += d[n];
                if d[n].norm() <= 2.0 * f64::EPSILON * lambda.norm() {
                    return lambda;
                }
            }
            mu
        })
        .collect()
}
