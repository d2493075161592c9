// The checking interface of the exact Riemann solver (exact_riemann.hpp): the error messages.
#include "fluid/exact_riemann.hpp"

#include <sstream>
#include <stdexcept>
#include <string>

namespace thinfsi::fluid {
namespace {

std::string describe(const Primitive& w) {
  std::ostringstream os;
  os.precision(17);
  os << "(rho=" << w.rho << ", u=" << w.u << ", v=" << w.v << ", p=" << w.p << ")";
  return os.str();
}

}  // namespace

ExactRiemann::ExactRiemann(const Primitive& left, const Primitive& right, const Gas& gas)
    : gas_(gas) {
  const auto physical = [](const Primitive& w) { return w.rho > 0.0 && w.p > 0.0; };
  if (!physical(left) || !physical(right)) {
    throw std::domain_error(
        "exact Riemann solver: non-physical data (rho and p must be > 0): "
        "left " +
        describe(left) + ", right " + describe(right));
  }
  sol_ = solve_riemann(left, right, gas);
  if (sol_.vacuum) {
    const double cL = gas.sound_speed(left.rho, left.p), cR = gas.sound_speed(right.rho, right.p);
    std::ostringstream os;
    os.precision(17);
    os << "exact Riemann solver: the data generate vacuum (u_R - u_L = " << right.u - left.u
       << " >= 2 (c_L + c_R)/(gamma - 1) = " << 2.0 * (cL + cR) / (gas.gamma - 1.0)
       << ", Toro eq. 4.40): left " << describe(left) << ", right " << describe(right);
    throw std::domain_error(os.str());
  }
}

}  // namespace thinfsi::fluid