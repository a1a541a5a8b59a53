# The locality law: up to which Lambda does u = -d w_t stay within 1 % of the LQR's cost?
import beamlqr

spec = beamlqr.LocalityLawSpec(locality_numbers=[1.0, 3.0, 10.0, 20.0], costs=["l2"],
                               damping_models=[beamlqr.parse_damping_model("none"),
                                               beamlqr.DampingModel.modal(5e-5)],
                               initial_states=["equal-amplitude"], thresholds=[0.01])
result = beamlqr.run_locality_law(spec)         # FEM, refined FEM, analytic and infinite beam
table = result.points_table()                   # the points as a dict of NumPy arrays
for damping, lam, excess in zip(table["damping"], table["lambda"], table["fem_damping_excess"]):
    print(f"{damping:12} Lambda = {lam:4g}: J/J* - 1 = {excess:.3g}")
for t in result.thresholds:
    if t.law == "damping":
        print(f"{t.damping}: Lambda* = {t.fem_upper:.4g} (FEM), {t.analytic_upper:.4g} (analytic)")
matched = beamlqr.calibrate_decay_rate()        # the c whose LQR decays at 10 1/s
print(f"decay rate {matched.decay_rate:.6g} 1/s at Lambda = {matched.locality_number:.4g}")
assert all(10 < t.fem_upper < 20 for t in result.thresholds if t.law == "damping")
