"""Reference solutions of the continuous algebraic Riccati equation, from
scipy.linalg.solve_continuous_are.

Run from the crate directory:
    python3 tests/reference/riccati.py > tests/it/riccati_reference_data.rs && (main.rs marks the module rustfmt::skip)

The suite is seeded (numpy's default_rng(20261216)) and spans n = 2 … 50: random unstable
pairs with full and rank-one state weights, a nearly unstabilisable pair (an unstable mode
reached through an input coupling of 1e-4 and 1e-7), badly scaled states (a diagonal
similarity spanning 10^±4), a large weight ratio, lightly damped oscillators, and three
equations with no stabilising solution. For each case the script records scipy's X, its
relative residual (the same formula as vs_design's, in numpy float64), the largest real part
of the closed loop A − B R⁻¹ Bᵀ X, and whether scipy's answer is stabilising. With
`--timing` it prints scipy's median time on the n = 50 case instead (for docs/performance.md).
"""
import sys
import timeit

import numpy as np
import scipy
import scipy.linalg as sl


def spd(rng, k, shift):
    w = rng.standard_normal((k, k))
    return w @ w.T + shift * np.eye(k)


def cases():
    rng = np.random.default_rng(20261216)
    yield ("double_integrator", np.array([[0.0, 1.0], [0.0, 0.0]]), np.array([[0.0], [1.0]]),
           np.eye(2), np.eye(1))
    for n, m in [(2, 1), (3, 1), (5, 2), (8, 3), (12, 2), (20, 4), (30, 5), (50, 6)]:
        a = rng.standard_normal((n, n))
        b = rng.standard_normal((n, m))
        q = spd(rng, n, 0.0) / n
        r = spd(rng, m, 1.0) / m
        yield (f"random_n{n}_m{m}", a, b, q, r)
    n = 6
    a = rng.standard_normal((n, n))
    b = rng.standard_normal((n, 1))
    c = rng.standard_normal((1, n))
    yield ("rank_one_weight", a, b, c.T @ c, np.eye(1))
    for eps, tag in [(1e-4, "1e-4"), (1e-7, "1e-7")]:
        a0 = rng.standard_normal((5, 5)) - 3.0 * np.eye(5)
        t = rng.standard_normal((6, 6)) + 3.0 * np.eye(6)
        a = t @ sl.block_diag(a0, np.array([[0.5]])) @ np.linalg.inv(t)
        b0 = np.vstack([rng.standard_normal((5, 2)), eps * np.ones((1, 2))])
        b = t @ b0
        yield (f"near_unstabilisable_{tag}", a, b, np.eye(6), np.eye(2))
    n = 8
    d = np.diag(10.0 ** np.linspace(-4, 4, n))
    a0 = rng.standard_normal((n, n))
    b0 = rng.standard_normal((n, 2))
    yield ("badly_scaled_states", d @ a0 @ np.linalg.inv(d), d @ b0, np.eye(n), np.eye(2))
    n = 10
    a = rng.standard_normal((n, n))
    b = rng.standard_normal((n, 2))
    yield ("large_weight_ratio", a, b, 1e8 * np.eye(n), 1e-4 * np.eye(2))
    blocks = [np.array([[-1e-3 * w, w], [-w, -1e-3 * w]]) for w in (1.0, 3.0, 7.0, 15.0, 40.0)]
    a = sl.block_diag(*blocks)
    b = rng.standard_normal((10, 1))
    yield ("lightly_damped_oscillators", a, b, np.eye(10), np.eye(1))
    # No stabilising solution.
    yield ("unstabilisable_mode", np.diag([1.0, -2.0]), np.array([[0.0], [1.0]]),
           np.eye(2), np.eye(1))
    yield ("undamped_oscillator_unweighted", np.array([[0.0, 1.0], [-1.0, 0.0]]),
           np.array([[0.0], [1.0]]), np.zeros((2, 2)), np.eye(1))
    yield ("integrator_unweighted", np.array([[0.0]]), np.array([[1.0]]), np.zeros((1, 1)),
           np.eye(1))


def relative_residual(a, b, q, r, x):
    g = b @ np.linalg.solve(r, b.T)
    atx, xa, xgx = a.T @ x, x @ a, x @ g @ x
    res = atx + xa - xgx + q
    f = np.linalg.norm
    den = f(atx) + f(xa) + f(xgx) + f(q)
    return f(res) / den if den > 0.0 else float("nan")


def rust_float(x):
    x = float(x)
    return "f64::NAN" if np.isnan(x) else repr(x)


def rust_matrix(m):
    rows = ",\n".join("&[" + ", ".join(repr(float(x)) for x in row) + "]" for row in m)
    return "&[" + rows + "]"


def timing():
    for name, a, b, q, r in cases():
        if name == "random_n50_m6":
            t = timeit.repeat(lambda: sl.solve_continuous_are(a, b, q, r), number=20, repeat=7)
            print(f"scipy {scipy.__version__} solve_continuous_are, {name}: "
                  f"median {np.median(t) / 20 * 1e3:.3f} ms per solve")


def main():
    print("//! Reference values from `tests/reference/riccati.py` "
          f"(scipy {scipy.__version__}, numpy {np.__version__}). Generated; do not edit.")
    print()
    print("pub(crate) struct Case {")
    print("    pub name: &'static str,")
    print("    pub a: &'static [&'static [f64]],")
    print("    pub b: &'static [&'static [f64]],")
    print("    pub q: &'static [&'static [f64]],")
    print("    pub r: &'static [&'static [f64]],")
    print("    pub scipy: Scipy,")
    print("}")
    print()
    print("pub(crate) enum Scipy {")
    print("    /// scipy returned X; `stabilising` says whether A − B R⁻¹ Bᵀ X is stable.")
    print("    Solved {")
    print("        x: &'static [&'static [f64]],")
    print("        relative_residual: f64,")
    print("        max_closed_loop_real_part: f64,")
    print("        stabilising: bool,")
    print("    },")
    print("    /// scipy raised an error (its message).")
    print("    Failed(&'static str),")
    print("}")
    print()
    print("pub(crate) const CASES: &[Case] = &[")
    for name, a, b, q, r in cases():
        print("    Case {")
        print(f'        name: "{name}",')
        print(f"        a: {rust_matrix(a)},")
        print(f"        b: {rust_matrix(b)},")
        print(f"        q: {rust_matrix(q)},")
        print(f"        r: {rust_matrix(r)},")
        try:
            x = sl.solve_continuous_are(a, b, q, r)
            cl = a - b @ np.linalg.solve(r, b.T @ x)
            re = float(np.max(np.linalg.eigvals(cl).real))
            ok = bool(np.all(np.isfinite(x))) and re < 0.0
            print("        scipy: Scipy::Solved {")
            print(f"            x: {rust_matrix(x)},")
            print(f"            relative_residual: {rust_float(relative_residual(a, b, q, r, x))},")
            print(f"            max_closed_loop_real_part: {re!r},")
            print(f"            stabilising: {'true' if ok else 'false'},")
            print("        },")
        except (np.linalg.LinAlgError, ValueError) as e:
            msg = str(e).replace('"', "'").replace("\n", " ")
            print(f'        scipy: Scipy::Failed("{msg}"),')
        print("    },")
    print("];")


if __name__ == "__main__":
    if "--timing" in sys.argv:
        timing()
    else:
        main()
