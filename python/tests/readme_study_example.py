# The control study of Sec. 3.4 as spec -> run -> result: a control field with the consistent
# L2 cost on 20 elements, the LQR and the band trade-off of its nodal gains.
import beamlqr

setup = beamlqr.BeamStudyOptions(parameters=beamlqr.BeamParameters(elements=20),
                                 layout="field", cost=beamlqr.FieldCostSpec(kind="l2"))
spec = beamlqr.LqrStudySpec(setup=setup, controller="lqr", care=beamlqr.CareOptions())
result = beamlqr.run_lqr_study(spec)                   # releases the GIL while it runs
print(f"J = {result.J:.6g}, ARE relative residual {result.lqr.relative_residual:.2g}, "
      f"slowest pole {result.performance.closed_loop_max_real:.4g} 1/s")
bands = result.bands_table()                            # the trade-off as NumPy arrays
for k, ratio in zip(bands["half_width"], bands["cost_ratio"]):
    print(f"gains kept within {k:2d} nodes: J / J_LQR = {ratio:.6f}")
fem = beamlqr.run_fem_validation_study(beamlqr.FemValidationSpec(convergence_modes=3))
print("FEM frequency convergence orders (Hermite elements: 4):", fem.convergence_order)
assert result.lqr.info == "success" and abs(bands["cost_ratio"][-1] - 1) < 1e-9
