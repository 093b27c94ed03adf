"""Seeded random placement suite against scipy.signal.place_poles, with 40-digit truth.

Run from the crate directory:
    python3 tests/reference/placement_suite.py > tests/reference/placement_suite.txt

Fifteen pairs with n = 10, m = 1 and fifteen with n = 50, m = 4: entries of A and B standard
normal rounded to three decimals (so the text is the exact data), requested poles real in
[-6, -0.5] and complex pairs with real part in [-6, -0.5] and imaginary part in [0.5, 4]. For
each case the file holds A, B, the poles, scipy's gain (method YT, default tolerance and
iterations), and the relative pole error of scipy's gain twice: from numpy's double-precision
eigenvalues of fl(A - B K) and from mpmath's eigenvalues of the exact A - B K (formed from the
double entries of A, B and K in 40-digit arithmetic; at the eigenvector conditions of these
closed loops the rounding of the product B K alone moves the poles by up to 1e-7), both relative to max(1, max |pole|) after an optimal matching. Format, one item a
line: `case NAME N M`, `A ...` (row major), `B ...`, `P re im ...`, `K ...` (row major),
`E double_error true_error`.

The 40-digit truth of a 50x50 eigenproblem takes minutes in mpmath, so it is computed for the
ten-state cases only; for the fifty-state ones `true_error` is `nan` (the Rust test then relies
on its own refined eigenvalues, which it checks against mpmath on the fifteen cases that have
the truth).
"""
import itertools

import mpmath
import numpy as np
import scipy
import scipy.signal as sg
from scipy.optimize import linear_sum_assignment

mpmath.mp.dps = 40


def poles(rng, n):
    out = []
    while len(out) < n:
        if n - len(out) >= 2 and rng.random() < 0.4:
            re, im = -rng.uniform(0.5, 6.0), rng.uniform(0.5, 4.0)
            out += [complex(re, im), complex(re, -im)]
        else:
            out.append(complex(-rng.uniform(0.5, 6.0), 0.0))
    return np.array(out)


def distance(achieved, requested):
    d = np.abs(np.subtract.outer(np.asarray(achieved), np.asarray(requested)))
    rows, cols = linear_sum_assignment(d)
    return d[rows, cols].max() / max(1.0, np.abs(requested).max())


def true_eigenvalues(a, b, k):
    closed = mpmath.matrix(a.tolist()) - mpmath.matrix(b.tolist()) * mpmath.matrix(k.tolist())
    ev = mpmath.eig(closed, left=False, right=False)
    return np.array([complex(x) for x in ev])


def fmt(xs):
    return " ".join(repr(float(x)) for x in xs)


print(f"# scipy {scipy.__version__}, numpy {np.__version__}, mpmath {mpmath.__version__}; generated, do not edit")
rng = np.random.default_rng(20261216)
for (n, m), k in itertools.product([(10, 1), (50, 4)], range(15)):
    a = np.round(rng.standard_normal((n, n)), 3)
    b = np.round(rng.standard_normal((n, m)), 3)
    p = poles(rng, n)
    fsf = sg.place_poles(a, b, p, method="YT")
    gain = fsf.gain_matrix
    closed = a - b @ gain
    double = distance(np.linalg.eigvals(closed), p)
    true = float("nan") if n == 50 else distance(true_eigenvalues(a, b, gain), p)
    print(f"case n{n}m{m}_{k} {n} {m}")
    print("A " + fmt(a.ravel()))
    print("B " + fmt(b.ravel()))
    print("P " + " ".join(f"{float(x.real)!r} {float(x.imag)!r}" for x in p))
    print("K " + fmt(gain.ravel()))
    print(f"E {float(double)!r} {float(true)!r}", flush=True)
