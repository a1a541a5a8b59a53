"""Frequency error of the uniform consistent-mass Hermite beam mesh (Bloch-wave analysis).

Node j carries (w_j, theta_j) = (W, T) exp(i j q), q = k h. The assembled equations of one
node give a 2x2 pencil; its acoustic branch, expanded in q, is
    omega_h^2 / omega^2 = 1 + q^4 / 720 - q^6 / 25200 + O(q^8)   (EI = rho A = 1),
so omega_h / omega - 1 = q^4 / 1440 - q^6 / 50400 + O(q^8). tests/fem/modal_model_test.cpp
checks the finite element frequencies against this expansion.
Run: /usr/bin/python3 fem_dispersion.py (needs python3-sympy).
"""
import sympy as sp

h, q = sp.symbols("h q", positive=True)
a, b, x = sp.symbols("a b x")
stiffness = sp.Matrix([[12, 6 * h, -12, 6 * h], [6 * h, 4 * h**2, -6 * h, 2 * h**2],
                       [-12, -6 * h, 12, -6 * h], [6 * h, 2 * h**2, -6 * h, 4 * h**2]]) / h**3
mass = sp.Matrix([[156, 22 * h, 54, -13 * h], [22 * h, 4 * h**2, 13 * h, -3 * h**2],
                  [54, 13 * h, 156, -22 * h], [-13 * h, -3 * h**2, -22 * h, 4 * h**2]]) * h / 420


def bloch(element):
    """Rows of node j: right node of element j-1 and left node of element j."""
    shift = sp.exp(sp.I * q)
    return (element[2:4, 0:2] / shift + element[2:4, 2:4] + element[0:2, 0:2] +
            element[0:2, 2:4] * shift)


# omega_h^2 = (q/h)^4 (1 + x); x = a q^4 + b q^6 + ...
determinant = sp.simplify((bloch(stiffness) - (q / h)**4 * (1 + x) * bloch(mass)).det() * h**6)
expansion = sp.series(sp.series(determinant, q, 0, 12).removeO().subs(x, a * q**4 + b * q**6),
                      q, 0, 16).removeO()
coefficients = [c for c in sp.Poly(sp.expand(expansion), q).all_coeffs()[::-1] if sp.simplify(c) != 0]
print(sp.solve(coefficients[:2], [a, b], dict=True))  # [{a: 1/720, b: -1/25200}]
