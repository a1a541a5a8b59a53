// A research program linking the installed beamlqr: prints the first clamped-clamped
// root and fails unless it matches the published value 4.730040744862704.
#include <beamlqr/beamlqr.hpp>
#include <cmath>
#include <iostream>

int main() {
  const double k1 = beamlqr::analytic::clamped_clamped_root(1);
  std::cout.precision(17);
  std::cout << "k_1 = " << k1 << "\n";
  return std::abs(k1 - 4.730040744862704) <= 4e-15 * k1 ? 0 : 1;
}
