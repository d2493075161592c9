// The flux registry (fluid/fluxes.hpp): names, parsing and dispatch of the project's list, and the
// same machinery on a list with a flux that exists only here (what a new flux needs: its functor
// and one entry in a list).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "fluid/fluxes.hpp"

namespace thinfsi::fluid {
namespace {

const Gas kAir{1.4};

double max_diff(const Conserved& a, const Conserved& b) {
  return std::max(
      {std::abs(a.rho - b.rho), std::abs(a.mu - b.mu), std::abs(a.mv - b.mv), std::abs(a.E - b.E)});
}

TEST(FluxRegistry, ParsesAndNamesEveryKind) {
  ASSERT_EQ(kAllFluxKinds.size(), kFluxCount);
  for (FluxKind k : kAllFluxKinds) {
    EXPECT_EQ(parse_flux_kind(flux_name(k)), k);
    EXPECT_EQ(with_flux(k, [](auto f) { return decltype(f)::name; }), flux_name(k));
  }
  EXPECT_EQ(flux_name(flux_kind<RoeFlux>), "roe");
  EXPECT_EQ(parse_flux_kind("hllc"), flux_kind<HllcFlux>);
  EXPECT_EQ(flux_names(), "efm, godunov, roe, hllc");
  try {
    parse_flux_kind("ausm");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'ausm'"), std::string::npos) << what;
    EXPECT_NE(what.find("efm, godunov, roe, hllc"), std::string::npos) << what;
  }
  EXPECT_THROW(flux_name(static_cast<FluxKind>(kFluxCount)), std::invalid_argument);
  EXPECT_THROW(with_flux(static_cast<FluxKind>(kFluxCount), [](auto) {}), std::invalid_argument);
}

// The registry's names are unique, lower case, and each flux's dispatch calls that flux.
TEST(FluxRegistry, NamesAreUniqueAndDispatchCallsTheNamedFlux) {
  for (std::size_t i = 0; i < kFluxCount; ++i) {
    for (std::size_t j = 0; j < i; ++j)
      EXPECT_NE(Fluxes::names[i], Fluxes::names[j]);
    for (char c : Fluxes::names[i])
      EXPECT_TRUE((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_') << c;
  }
  const Primitive L{1.0, 0.3, -0.2, 1.0}, R{0.5, -0.1, 0.4, 0.6};
  const Conserved roe = RoeFlux{}(L, R, kAir), efm = EfmFlux{}(L, R, kAir);
  EXPECT_EQ(max_diff(with_flux(flux_kind<RoeFlux>, [&](auto f) { return f(L, R, kAir); }), roe),
            0.0);
  EXPECT_EQ(max_diff(with_flux(flux_kind<EfmFlux>, [&](auto f) { return f(L, R, kAir); }), efm),
            0.0);
  EXPECT_GT(max_diff(roe, efm), 0.0);
}

// Rusanov's flux, F = (f(W_L) + f(W_R))/2 - s (U_R - U_L)/2 with s the larger |u| + c: a flux
// that is in no list of the project, to show what the registry asks of a new one.
struct RusanovFlux {
  static constexpr std::string_view name = "rusanov";
  static constexpr bool resolves_contacts = false;
  Conserved operator()(const Primitive& l, const Primitive& r, const Gas& gas) const {
    const double s = std::max(std::abs(l.u) + gas.sound_speed(l.rho, l.p),
                              std::abs(r.u) + gas.sound_speed(r.rho, r.p));
    return 0.5 * ((physical_flux(l, gas) + physical_flux(r, gas)) -
                  s * (to_conserved(r, gas) - to_conserved(l, gas)));
  }
};
static_assert(NumericalFlux<RusanovFlux>);

TEST(FluxRegistry, ANewFluxNeedsItsFunctorAndOneListEntry) {
  using List = FluxList<RoeFlux, RusanovFlux>;
  static_assert(List::size == 2);
  static_assert(flux_detail::index_of<RusanovFlux>(List{}) == 1);
  static_assert(flux_detail::index_of<HllcFlux>(List{}) == 2);  // not in the list: its size
  EXPECT_EQ(List::names[1], "rusanov");
  const Primitive L{1.0, 0.3, -0.2, 1.0}, R{0.5, -0.1, 0.4, 0.6};
  auto call = [&](auto f) { return f(L, R, kAir); };
  EXPECT_EQ(max_diff(flux_detail::dispatch(List{}, static_cast<FluxKind>(1), call),
                     RusanovFlux{}(L, R, kAir)),
            0.0);
  EXPECT_EQ(max_diff(flux_detail::dispatch(List{}, static_cast<FluxKind>(0), call),
                     RoeFlux{}(L, R, kAir)),
            0.0);
  EXPECT_THROW(flux_detail::dispatch(List{}, static_cast<FluxKind>(2), call),
               std::invalid_argument);
  // consistent: F(W, W) = f(W)
  EXPECT_LT(max_diff(RusanovFlux{}(L, L, kAir), physical_flux(L, kAir)), 1e-15);
}

}  // namespace
}  // namespace thinfsi::fluid