"""Reference quadratic-minimisation surfaces: the reduced Riccati equation of the regular form
solved by scipy.linalg.solve_continuous_are.

Run from the crate directory:
    python3 tests/reference/quadratic_surface.py > tests/it/quadratic_surface_reference_data.rs

The plants have B = [0; B2], so the regular-form transformation is M = I and the blocks
A11, A12, Q11, Q12, Q22 are read off directly (no QR sign convention to match). For each case:
Â = A11 − A12 Q22⁻¹ Q21, Q̂ = Q11 − Q12 Q22⁻¹ Q21, P from the CARE (Â, A12, Q̂, Q22),
K = Q22⁻¹ (A12ᵀ P + Q21), C = [K I], and the sliding eigenvalues eig(A11 − A12 K).
"""
import numpy as np
import scipy
import scipy.linalg as sl


def cases():
    yield ("chain_4_states_1_input",
           np.array([[0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0],
                     [0.0, 0.0, 0.0, 1.0], [-1.0, 2.0, -3.0, 0.5]]),
           np.array([[0.0], [0.0], [0.0], [2.0]]), np.eye(4))
    rng = np.random.default_rng(20261217)
    a = rng.standard_normal((6, 6))
    b = np.vstack([np.zeros((4, 2)), rng.standard_normal((2, 2)) + 2.0 * np.eye(2)])
    w = rng.standard_normal((6, 6))
    yield ("random_6_states_2_inputs", a, b, w @ w.T / 6.0 + 0.1 * np.eye(6))


def rust_matrix(m):
    rows = ", ".join("&[" + ", ".join(repr(float(x)) for x in row) + "]" for row in m)
    return "&[" + rows + "]"


print("//! Reference values from `tests/reference/quadratic_surface.py` "
      f"(scipy {scipy.__version__}, numpy {np.__version__}). Generated; do not edit.")
print()
print("pub(crate) struct Case {")
print("    pub name: &'static str,")
print("    pub a: &'static [&'static [f64]],")
print("    pub b: &'static [&'static [f64]],")
print("    pub q: &'static [&'static [f64]],")
print("    /// C = [K I] (M = I).")
print("    pub c: &'static [&'static [f64]],")
print("    /// Sliding eigenvalues eig(A11 − A12 K), sorted by real then imaginary part.")
print("    pub sliding_eigenvalues: &'static [(f64, f64)],")
print("}")
print()
print("pub(crate) const CASES: &[Case] = &[")
for name, a, b, q in cases():
    n, m = b.shape
    k = n - m
    a11, a12 = a[:k, :k], a[:k, k:]
    q11, q12, q21, q22 = q[:k, :k], q[:k, k:], q[k:, :k], q[k:, k:]
    q22_inv_q21 = np.linalg.solve(q22, q21)
    a_hat = a11 - a12 @ q22_inv_q21
    q_hat = q11 - q12 @ q22_inv_q21
    p = sl.solve_continuous_are(a_hat, a12, q_hat, q22)
    kk = np.linalg.solve(q22, a12.T @ p) + q22_inv_q21
    c = np.hstack([kk, np.eye(m)])
    ev = np.linalg.eigvals(a11 - a12 @ kk)
    ev = ev[np.lexsort((ev.imag, ev.real))]
    print("    Case {")
    print(f'        name: "{name}",')
    print(f"        a: {rust_matrix(a)},")
    print(f"        b: {rust_matrix(b)},")
    print(f"        q: {rust_matrix(q)},")
    print(f"        c: {rust_matrix(c)},")
    print("        sliding_eigenvalues: &[" + ", ".join(
        f"({float(x.real)!r}, {float(x.imag)!r})" for x in ev) + "],")
    print("    },")
print("];")
