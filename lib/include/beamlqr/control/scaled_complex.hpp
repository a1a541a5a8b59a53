#pragma once
/// @file
/// Complex moduli and divisions on a real pair (alpha, delta), scaled so that no square can
/// overflow or underflow: the closed-form Lyapunov block solves use them.

#include <cmath>

namespace beamlqr::control::detail {

/// alpha + i delta as scale * (a + i d) with scale = max(|alpha|, |delta|), so that
/// a^2 + d^2 lies in [1, 2]: no square below can overflow or underflow.
template <class Scalar>
struct ScaledComplex {
  Scalar scale, a, d;
  ScaledComplex(Scalar alpha, Scalar delta) {
    using std::abs;
    scale = abs(alpha) > abs(delta) ? abs(alpha) : abs(delta);
    a = scale > Scalar(0) ? alpha / scale : Scalar(0);
    d = scale > Scalar(0) ? delta / scale : Scalar(0);
  }
  [[nodiscard]] Scalar modulus() const {
    using std::sqrt;
    return scale * sqrt(a * a + d * d);
  }
};

/// |alpha + i delta| without overflow or underflow.
template <class Scalar>
Scalar complex_modulus(Scalar alpha, Scalar delta) {
  return ScaledComplex<Scalar>(alpha, delta).modulus();
}

/// Overwrites (re, im) by (re + i im) / (alpha + i delta), alpha + i delta != 0.
template <class Scalar>
void divide_complex(Scalar alpha, Scalar delta, Scalar& re, Scalar& im) {
  const ScaledComplex<Scalar> divisor(alpha, delta);
  const Scalar denominator = (divisor.a * divisor.a + divisor.d * divisor.d) * divisor.scale;
  const Scalar quotient_re = (re * divisor.a + im * divisor.d) / denominator;
  im = (im * divisor.a - re * divisor.d) / denominator;
  re = quotient_re;
}

}  // namespace beamlqr::control::detail
