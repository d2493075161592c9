// Properties every numerical flux must have: consistency, mirror symmetry, tangential-velocity
// (Galilean) behaviour, agreement with the exact Godunov flux for weak waves, robustness.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <string>
#include <tuple>
#include <type_traits>

#include "fluid/exact_riemann.hpp"
#include "fluid/fluxes.hpp"

namespace thinfsi::fluid {
namespace {

const Gas kAir{1.4};

template <class F>
class FluxTest : public ::testing::Test {};

// The registry's fluxes as gtest type lists: every flux, and those that declare they resolve a
// stationary contact exactly.
template <class List>
struct AsTestTypes;
template <class... F>
struct AsTestTypes<FluxList<F...>> {
  using All = ::testing::Types<F...>;
  template <class... G>
  static ::testing::Types<G...> from(std::tuple<G...>);
  using Contact = decltype(from(
      std::tuple_cat(std::conditional_t<F::resolves_contacts, std::tuple<F>, std::tuple<>>{}...)));
};
using AllFluxes = AsTestTypes<Fluxes>::All;
using ContactFluxes = AsTestTypes<Fluxes>::Contact;

class FluxNames {
 public:
  template <class T>
  static std::string GetName(int) {
    return std::string(T::name);
  }
};
TYPED_TEST_SUITE(FluxTest, AllFluxes, FluxNames);

template <class F>
class ContactTest : public ::testing::Test {};
TYPED_TEST_SUITE(ContactTest, ContactFluxes, FluxNames);

Primitive random_state(std::mt19937_64& gen) {
  std::uniform_real_distribution<double> logd(-2.0, 2.0), vel(-3.0, 3.0);
  return {std::pow(10.0, logd(gen)), vel(gen), vel(gen), std::pow(10.0, logd(gen))};
}

Primitive mirror(Primitive w) {
  return {w.rho, -w.u, w.v, w.p};
}

// Size of a flux vector for relative comparisons: rho c, rho c^2, rho c^3 scale the components.
double flux_scale(const Primitive& w) {
  const double c = kAir.sound_speed(w.rho, w.p) + std::abs(w.u) + std::abs(w.v);
  return w.rho * c * c * c + w.rho * c * c + w.rho * c;
}

double max_diff(const Conserved& a, const Conserved& b) {
  return std::max(
      {std::abs(a.rho - b.rho), std::abs(a.mu - b.mu), std::abs(a.mv - b.mv), std::abs(a.E - b.E)});
}

TYPED_TEST(FluxTest, ConsistentWithThePhysicalFlux) {
  const TypeParam flux;
  std::mt19937_64 gen(12345);
  for (int k = 0; k < 2000; ++k) {
    const Primitive w = random_state(gen);
    const Conserved r = flux(w, w, kAir);
    const Conserved f = physical_flux(w, kAir);
    const double tol = 1e-14 * flux_scale(w);
    EXPECT_NEAR(r.rho, f.rho, tol);
    EXPECT_NEAR(r.mu, f.mu, tol);
    EXPECT_NEAR(r.mv, f.mv, tol);
    EXPECT_NEAR(r.E, f.E, tol);
  }
}

// x -> -x maps the problem (L, R) to (mirror R, mirror L), u -> -u, and the flux of every
// component odd in u (mass, tangential momentum, energy) changes sign. Bit for bit: every flux is
// written so that its mirror image performs the same operations on swapped operands, which holds
// as long as the build does not contract a*b + c*d into FMAs (the project builds with
// -ffp-contract=off; the solver's own mirror-symmetry test relies on this too).
TYPED_TEST(FluxTest, MirrorSymmetricBitForBit) {
  const TypeParam flux;
  std::mt19937_64 gen(777);
  for (int k = 0; k < 4000; ++k) {
    const Primitive L = random_state(gen);
    Primitive R = random_state(gen);
    if (k % 2) R = {L.rho * 1.01, L.u + 0.01, L.v, L.p * 0.99};  // weak waves too
    const Conserved a = flux(L, R, kAir);
    const Conserved b = flux(mirror(R), mirror(L), kAir);
    ASSERT_EQ(a.rho, -b.rho) << k;
    ASSERT_EQ(a.mu, b.mu) << k;
    ASSERT_EQ(a.mv, -b.mv) << k;
    ASSERT_EQ(a.E, -b.E) << k;
  }
}

// A common tangential velocity w is carried passively: with v -> v + w on both sides,
// F_mv -> F_mv + w F_rho and F_E -> F_E + w F_mv + w^2 F_rho / 2, F_rho and F_mu unchanged.
TYPED_TEST(FluxTest, CommonTangentialVelocityIsCarriedPassively) {
  const TypeParam flux;
  std::mt19937_64 gen(99);
  for (int k = 0; k < 500; ++k) {
    Primitive L = random_state(gen), R = random_state(gen);
    L.v = R.v = 0.0;
    const double w = 2.5;
    const Conserved a = flux(L, R, kAir);
    L.v = R.v = w;
    const Conserved b = flux(L, R, kAir);
    const double tol = 1e-12 * std::max(flux_scale(L), flux_scale(R));
    EXPECT_NEAR(b.rho, a.rho, tol);
    EXPECT_NEAR(b.mu, a.mu, tol);
    EXPECT_NEAR(b.mv, a.mv + w * a.rho, tol);
    EXPECT_NEAR(b.E, a.E + w * a.mv + 0.5 * w * w * a.rho, tol);
  }
}

// A stationary contact with shear, equal p and u = 0: no mass crosses, exactly.
TYPED_TEST(ContactTest, StationaryShearContactHasZeroMassFlux) {
  const TypeParam flux;
  std::mt19937_64 gen(4242);
  for (int k = 0; k < 500; ++k) {
    Primitive L = random_state(gen), R = random_state(gen);
    L.u = R.u = 0.0;
    R.p = L.p;
    const Conserved r = flux(L, R, kAir);
    EXPECT_EQ(r.rho, 0.0);
    EXPECT_EQ(r.mv, 0.0);
    EXPECT_NEAR(r.E, 0.0, 1e-13 * flux_scale(L));  // HLLC: E/rho*rho rounds
    EXPECT_NEAR(r.mu, L.p, 1e-14 * L.p);
  }
}

// A moving contact with shear (equal p, u): the flux is the upwind physical flux.
TYPED_TEST(ContactTest, MovingShearContactIsUpwinded) {
  const TypeParam flux;
  std::mt19937_64 gen(4343);
  for (int k = 0; k < 500; ++k) {
    Primitive L = random_state(gen), R = random_state(gen);
    R.u = L.u, R.p = L.p;
    const Conserved r = flux(L, R, kAir);
    const Conserved f = physical_flux(L.u > 0.0 ? L : R, kAir);
    EXPECT_LE(max_diff(r, f), 1e-12 * std::max(flux_scale(L), flux_scale(R)));
  }
}

// EFM's own exp and erf (written out so that the row loops vectorise) against the library.
TEST(EfmFlux, ExpAndErfMatchTheLibrary) {
  double worst_exp = 0, worst_erf = 0;
  for (int k = 0; k <= 200000; ++k) {
    const double x = -745.0 * k / 200000.0, s = -9.0 + 18.0 * k / 200000.0;
    if (x >= -700.0) {
      const double e = std::exp(x);
      worst_exp = std::max(worst_exp, std::abs(efm_detail::exp_nonpositive(x) - e) / e);
    }
    const double e = std::exp(-s * s);
    worst_erf = std::max(worst_erf, std::abs(efm_detail::erf_from(s, e) - std::erf(s)));
  }
  EXPECT_LT(worst_exp, 1e-15);
  EXPECT_LT(worst_erf, 4e-15);
  EXPECT_GT(efm_detail::exp_nonpositive(-1e6), 0.0);  // clamped, not NaN
  EXPECT_EQ(efm_detail::erf_from(40.0, efm_detail::exp_nonpositive(-1600.0)), 1.0);
  std::printf("[ efm math ] max rel error exp %.2e, max abs error erf %.2e\n", worst_exp,
              worst_erf);
}

TEST(EfmFlux, LeaksMassThroughAStationaryContact) {
  // EFM is a flux-vector splitting: it keeps a uniform flow, but through a stationary density jump
  // it lets the mass flux sqrt(p / (2 pi)) (sqrt(rho_L) - sqrt(rho_R)) pass. Documented here.
  const EfmFlux flux;
  const Primitive L{1.0, 0.0, 0.0, 1.0}, R{0.25, 0.0, 0.0, 1.0};
  const double expected = std::sqrt(1.0 / (2.0 * std::acos(-1.0))) * (1.0 - 0.5);
  EXPECT_NEAR(flux(L, R, kAir).rho, expected, 1e-15);
}

// Weak waves: |F(L, R) - F_Godunov(L, R)| = O(eps^2) for Roe and HLLC (both linearise to the
// exact upwind flux |A|); EFM's dissipation differs from |A|, so its difference is O(eps).
TYPED_TEST(FluxTest, WeakWavesAgreeWithTheExactGodunovFlux) {
  const TypeParam flux;
  const GodunovFlux godunov;
  std::mt19937_64 gen(2024);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const bool second_order = !std::is_same_v<TypeParam, EfmFlux>;
  double worst_ratio = 1e300, worst_e1 = 0;
  for (int k = 0; k < 200; ++k) {
    const Primitive q = random_state(gen);
    const double c = kAir.sound_speed(q.rho, q.p);
    const Primitive d{q.rho * unit(gen), c * unit(gen), c * unit(gen), q.p * unit(gen)};
    auto diff = [&](double eps) {
      const Primitive L{q.rho - eps * d.rho, q.u - eps * d.u, q.v - eps * d.v, q.p - eps * d.p};
      const Primitive R{q.rho + eps * d.rho, q.u + eps * d.u, q.v + eps * d.v, q.p + eps * d.p};
      return max_diff(flux(L, R, kAir), godunov(L, R, kAir)) / flux_scale(q);
    };
    const double e1 = diff(1e-2), e2 = diff(5e-3);
    worst_e1 = std::max(worst_e1, e1);
    EXPECT_LT(e1, second_order ? 1e-3 : 2e-2);
    // skip pairs where the difference is at round-off (e.g. sonic points where both are exact)
    if (e1 > 1e-12) worst_ratio = std::min(worst_ratio, e1 / e2);
  }
  std::printf(
      "[ weak waves ] %s: |F - F_Godunov| / scale <= %.2e at eps = 1e-2, worst ratio %.2f\n",
      FluxNames::GetName<TypeParam>(0).c_str(), worst_e1, worst_ratio < 1e300 ? worst_ratio : 0.0);
  // halving the jump divides the difference by ~4 (second order) or ~2 (first order)
  if (second_order) {
    EXPECT_GT(worst_ratio, 3.0);
  } else {
    EXPECT_GT(worst_ratio, 1.7);
  }
}

// Strong rarefactions (Toro test 2 and stronger, up to vacuum) must not give NaN or infinities.
TYPED_TEST(FluxTest, StrongRarefactionsStayFinite) {
  const TypeParam flux;
  const double c = kAir.sound_speed(1.0, 0.4);
  for (double u : {2.0, 0.9 * 2.0 * c / 0.4, 0.999 * 2.0 * c / 0.4, 1.5 * 2.0 * c / 0.4}) {
    SCOPED_TRACE(u);
    for (double shift : {0.0, 0.3, -1.0}) {
      const Primitive L{1.0, shift - u, 0.5, 0.4}, R{1.0, shift + u, -0.5, 0.4};
      const Conserved r = flux(L, R, kAir);
      EXPECT_TRUE(std::isfinite(r.rho) && std::isfinite(r.mu) && std::isfinite(r.mv) &&
                  std::isfinite(r.E));
    }
  }
  // Toro tests 3 to 5: strong shocks
  const Conserved r = flux(Primitive{1.0, 0.0, 0.0, 1000.0}, Primitive{1.0, 0.0, 0.0, 0.01}, kAir);
  EXPECT_TRUE(std::isfinite(r.E));
}

// Godunov's flux is the flux of the exact solution at x/t = 0.
TEST(GodunovFlux, IsThePhysicalFluxOfTheExactSolutionOnTheFace) {
  const GodunovFlux flux;
  std::mt19937_64 gen(31);
  for (int k = 0; k < 500; ++k) {
    const Primitive L = random_state(gen), R = random_state(gen);
    const RiemannSolution s = solve_riemann(L, R, kAir);
    if (s.vacuum) continue;
    const ExactRiemann rs(L, R, kAir);
    EXPECT_LE(max_diff(flux(L, R, kAir), physical_flux(rs.sample(0.0), kAir)),
              1e-14 * std::max(flux_scale(L), flux_scale(R)));
  }
}

// Toro's test 2 at its first step: the linearisation leaves the intermediate states with a
// negative density (rho*L = 1 - 2 / c~), whose momentum is 0 in exact arithmetic. Their speed
// once was that momentum's round-off over the density floor 1e-300, so states a few units in the
// last place apart got fluxes of different sizes (the fix acting or not); now the flux there is
// HLLE's (RoeFlux::fallback), and it moves with its states by round-off only.
TEST(RoeFlux, AVacuumIntermediateStateLeavesNoRoundOffLottery) {
  const Gas gas;
  const RoeFlux roe;
  const Conserved ref = roe({1.0, -2.0, 0.0, 0.4}, {1.0, 2.0, 0.0, 0.4}, gas);
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> ulps(-40, 40);
  const auto nudge = [&](double x) {
    for (int k = ulps(rng); k != 0; k += k > 0 ? -1 : 1)
      x = std::nextafter(x, k > 0 ? INFINITY : -INFINITY);
    return x;
  };
  double worst = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Primitive l{nudge(1.0), nudge(-2.0), 0.0, nudge(0.4)};
    const Primitive r{nudge(1.0), nudge(2.0), 0.0, nudge(0.4)};
    const Conserved f = roe(l, r, gas);
    worst = std::max(
        {worst, std::abs(f.rho - ref.rho), std::abs(f.mu - ref.mu), std::abs(f.E - ref.E)});
  }
  EXPECT_LT(worst, 1e-12) << "the flux jumps between states 40 units in the last place apart";
}

// Where the intermediate states are not physical the flux is HLLE's, written out here from Toro
// eq. 10.21 with Einfeldt's speeds; where they are, Roe's, which differs from it.
TEST(RoeFlux, FallsBackToHlleWhereTheLinearisationIsNotPhysical) {
  const Gas gas;
  const auto hlle = [&](const Primitive& l, const Primitive& r) {
    const Conserved ul = to_conserved(l, gas), ur = to_conserved(r, gas);
    const Conserved fl = physical_flux(l, gas), fr = physical_flux(r, gas);
    const double cl = gas.sound_speed(l.rho, l.p), cr = gas.sound_speed(r.rho, r.p);
    const double sl = std::sqrt(l.rho), sr = std::sqrt(r.rho);
    const double u = (sl * l.u + sr * r.u) / (sl + sr);
    const double H = (sl * (ul.E + l.p) / l.rho + sr * (ur.E + r.p) / r.rho) / (sl + sr);
    const double c = std::sqrt((gas.gamma - 1) * (H - 0.5 * u * u));
    const double bl = std::min({l.u - cl, u - c, 0.0}), br = std::max({r.u + cr, u + c, 0.0});
    return (1.0 / (br - bl)) * (br * fl - bl * fr + (bl * br) * (ur - ul));
  };
  const RoeFlux roe;
  const Primitive l{1.0, -2.0, 0.0, 0.4}, r{1.0, 2.0, 0.0, 0.4};  // Toro 2: rho*L < 0
  const Conserved got = roe(l, r, gas), want = hlle(l, r);
  EXPECT_NEAR(got.rho, want.rho, 1e-13);
  EXPECT_NEAR(got.mu, want.mu, 1e-13);
  EXPECT_NEAR(got.mv, want.mv, 1e-13);
  EXPECT_NEAR(got.E, want.E, 1e-13);
  const Primitive sl{1.0, 0.75, 0.0, 1.0}, sr{0.125, 0.0, 0.0, 0.1};  // Sod: physical
  EXPECT_GT(std::abs(roe(sl, sr, gas).E - hlle(sl, sr).E), 1e-3);
}

}  // namespace
}  // namespace thinfsi::fluid