"""Reference values for the Assumption 2.1 checks of paper B on the Boeing 747 lateral model.

Invariant zeros are the finite generalised eigenvalues of the Rosenbrock pencil, computed
with scipy's QZ; CB directly. Run: python3 paper_b_zeros.py
"""
import numpy as np
import scipy.linalg as sl

A = np.array([[-0.0558, -0.9968, 0.0802, 0.0415],
              [0.598, -0.115, -0.0318, 0.0],
              [-3.05, 0.388, -0.4650, 0.0],
              [0.0, 0.0805, 1.0, 0.0]])
B = np.array([[0.00729, 0.0], [-0.475, 0.00775], [0.153, 0.143], [0.0, 0.0]])


def zeros(b, c):
    n, m = A.shape[0], b.shape[1]
    pencil = np.block([[A, b], [c, np.zeros((c.shape[0], m))]])
    e = np.block([[np.eye(n), np.zeros((n, m))], [np.zeros((m, n + m))]])
    w = sl.eigvals(pencil, e)
    return np.sort_complex(w[np.isfinite(w)])


cases = {
    "rudder -> yaw rate": (B[:, :1], np.array([[0, 1, 0, 0.0]])),
    "aileron -> sideslip": (B[:, 1:], np.array([[1, 0, 0, 0.0]])),
    "rudder -> roll rate": (B[:, :1], np.array([[0, 0, 1, 0.0]])),
    "both -> [r, p + phi]": (B, np.array([[0, 1, 0, 0], [0, 0, 1, 1.0]])),
}
for name, (b, c) in cases.items():
    print(name, "CB =", (c @ b).tolist(), "zeros =", zeros(b, c).tolist())
