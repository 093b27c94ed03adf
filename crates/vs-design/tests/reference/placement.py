"""Reference gains for the pole-placement tests, from scipy.signal.place_poles.

Run from the crate directory:  python3 tests/reference/placement.py > tests/it/placement_reference_data.rs

For one input the gain is unique, so the tests compare gains. For several inputs the gain is
not unique (KNV0 and YT choose different eigenvectors), so the tests compare the achieved poles
and the eigenvector condition number that scipy reaches.
"""
import numpy as np
import scipy
import scipy.signal as sg


def cases():
    yield ("third_order_companion",
           np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-6.0, -11.0, -6.0]]),
           np.array([[0.0], [0.0], [1.0]]),
           [-2.0, -3.0, -4.0], "YT")
    yield ("fourth_order_complex_siso",
           np.array([[0.0, 1.0, 0.0, 0.0], [-2.0, -0.5, 1.0, 0.0],
                     [0.0, 0.0, 0.0, 1.0], [1.0, 0.0, -3.0, -0.2]]),
           np.array([[0.0], [1.0], [0.0], [0.5]]),
           [-1.0 + 2.0j, -1.0 - 2.0j, -3.0, -5.0], "YT")
    # The armature/speed block of the DC motor of paper A: stiff (entries from 0.355 to 6666).
    yield ("stiff_motor_block",
           np.array([[0.0, -1.0, 0.0, 0.0], [0.0, -11.76, 11.3, 0.0],
                     [0.0, -0.355, 0.0, 6.197], [0.0, -120.0, 0.0, -133.33]]),
           np.array([[0.0], [0.0], [0.0], [111.11]]),
           [-4.0, -6.0, -8.0, -10.0], "YT")
    # The example of Kautsky, Nichols and Van Dooren (1985), as in scipy's documentation.
    yield ("knv_example",
           np.array([[1.380, -0.2077, 6.715, -5.676], [-0.5814, -4.290, 0, 0.6750],
                     [1.067, 4.273, -6.654, 5.893], [0.0480, 4.273, 1.343, -2.104]]),
           np.array([[0, 5.679], [1.136, 1.136], [0, 0], [-3.146, 0]]),
           [-0.2, -0.5, -5.0566, -8.6659], "KNV0")
    rng = np.random.default_rng(20240601)
    a = np.round(rng.standard_normal((6, 6)), 3)
    b = np.round(rng.standard_normal((6, 3)), 3)
    yield ("random_complex_mimo", a, b,
           [-1.0 + 1.0j, -1.0 - 1.0j, -2.0 + 3.0j, -2.0 - 3.0j, -4.0, -5.0], "YT")
    yield ("repeated_mimo", a, b, [-2.0, -2.0, -2.0, -3.0, -3.0, -6.0], "YT")


def rust_matrix(m):
    rows = ", ".join("&[" + ", ".join(repr(float(x)) for x in row) + "]" for row in m)
    return "&[" + rows + "]"


def rust_poles(p):
    return "&[" + ", ".join(f"({float(np.real(x))!r}, {float(np.imag(x))!r})" for x in p) + "]"


print("//! Reference values from `tests/reference/placement.py` "
      f"(scipy {scipy.__version__}, numpy {np.__version__}). Generated; do not edit.")
print()
print("pub(crate) struct Case {")
print("    pub name: &'static str,")
print("    pub a: &'static [&'static [f64]],")
print("    pub b: &'static [&'static [f64]],")
print("    pub poles: &'static [(f64, f64)],")
print("    /// scipy's gain (meaningful to compare only for one input).")
print("    pub gain: &'static [&'static [f64]],")
print("    /// scipy's closed-loop poles, recomputed with numpy.linalg.eigvals.")
print("    pub achieved: &'static [(f64, f64)],")
print("    /// 2-norm condition number of numpy's unit-column eigenvector matrix of A − B K.")
print("    pub eigenvector_condition: f64,")
print("}")
print()
print("pub(crate) const CASES: &[Case] = &[")
for name, a, b, poles, method in cases():
    res = sg.place_poles(a, b, np.array(poles), method=method, maxiter=100)
    k = res.gain_matrix
    w, v = np.linalg.eig(a - b @ k)
    order = np.lexsort((w.imag, w.real))
    print("    Case {")
    print(f"        name: {name!r},".replace("'", '"'))
    print(f"        a: {rust_matrix(a)},")
    print(f"        b: {rust_matrix(b)},")
    print(f"        poles: {rust_poles(poles)},")
    print(f"        gain: {rust_matrix(k)},")
    print(f"        achieved: {rust_poles(w[order])},")
    print(f"        eigenvector_condition: {float(np.linalg.cond(v))!r},")
    print("    },")
print("];")
