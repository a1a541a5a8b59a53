# The paper's 50-element point-force LQR (Sec. 3.4.2) from Python, beside SciPy's solver.
import numpy as np, scipy.linalg
import beamlqr

p = beamlqr.make_lqr_problem("point", beamlqr.BeamParameters(elements=50))
result = beamlqr.solve_care(p.A, p.B, p.Q, p.R)       # P, gain, poles and diagnostics
P_scipy = scipy.linalg.solve_continuous_are(p.A, p.B, p.Q, p.R)
print(result.report())
print("SciPy's relative residual:", beamlqr.care_relative_residual(p.A, p.B, p.Q, p.R, P_scipy))
K, S, E = beamlqr.lqr(p.A, p.B, p.Q, p.R)              # python-control's order: u = -K x
print("J_LQR =", p.x0 @ S @ p.x0, "slowest closed-loop pole:", E.real.max())
assert result.info == "success" and result.relative_residual < 1e-14 and np.all(E.real < 0)
