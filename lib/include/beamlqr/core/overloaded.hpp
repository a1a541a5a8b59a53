#pragma once
/// @file
/// The visitor of lambdas for std::visit over a variant, one overload per alternative:
/// visiting with it is a compile error until every alternative is handled.
/// @code
///   std::visit(beamlqr::Overloaded{[](const NodalLoads&) { ... },
///                                  [](const ControlField&) { ... },
///                                  [](const PointForces& point) { ... }},
///              layout);
/// @endcode

namespace beamlqr {

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

}  // namespace beamlqr
