"""The reader's name of a damping model given in beamlqr's text form (core/damping_model.hpp:
none, modal:ZETA, external:ALPHA, kelvin-voigt:BETA, rayleigh:ALPHA,BETA), shared by the law
figures and the report's tables."""


def damping_label(text):
    kind, _, values = text.partition(":")
    numbers = [float(v) for v in values.split(",")] if values else []
    if kind == "none":
        return "no damping"
    if kind == "modal":
        return f"constant modal ζ = {numbers[0]:.3g}"
    if kind == "external":
        return f"external α M, α = {numbers[0]:.3g} 1/s"
    if kind == "kelvin-voigt":
        return f"Kelvin–Voigt β K, β = {numbers[0]:.3g} s"
    if kind == "rayleigh":
        return f"Rayleigh α M + β K, α = {numbers[0]:.3g} 1/s, β = {numbers[1]:.3g} s"
    return text
