// The work of one cell-update (one full RK2 step of one interior cell), counted by hand from the
// source, for the roofline counters of bench_fluid (docs/performance.md "Roofline").
//
// Flops: every +, -, *, /, sqrt of the code counts 1 (the build has no FMA contraction); fabs,
// max, min, selects and comparisons count 0; a sub-expression the compiler computes once (the
// same operands in one loop, e.g. rho_L u_L in Roe's intermediate state and in its physical
// flux) counts once; a constant of the loop (1/(gamma - 1)) counts 0. Per stage and cell:
//   primitive conversion (solver.cpp)                          10   (1 division)
//   limited_slope (muscl.hpp), x and y: 2 x 65                130   (5 divisions, 1 sqrt each)
//   face states W +- dW/2, one x and one y face, computed
//     in each of the flux's two halves: 2 x 2 x 16               64
//   numerical flux, one x and one y face: 2 x F              2F
//   residual (F_{i-1/2} - F_{i+1/2}) / dx + ..., 4 components   20
//   stage update U0 + c dt R and the positivity check         15   (1 division)
// with F = 183 for Roe with the Harten-Hyman fix in its two halves (flux_roe.hpp, since
// 2026-12-18 with six divisions a face: waves() 69 flops, 2 divisions and 5 square roots;
// from_waves() 114, 4 divisions and 2 square roots, the first half's energies reused in the
// physical fluxes; the HLLE fallback's test is min and comparisons, 0, and the fallback itself
// runs only for the rare blocks that need it, not counted). In all, a Roe cell-update
// is about 1210 flops, of them 48 divisions and 32 square roots (the objdump's vdivpd and
// vsqrtpd: 1 + 2 x 5 + 2 x 6 + 1 divisions a stage; with 18 divisions a face, before, 96).
// A cell-update is two stages: 2 x (239 + 2 F) flops; the halo's conversions (2 % at 400^2) and
// the two extra x slopes a row are not counted. (Before the limiter's divisions were cut and the
// flux split: 1052 flops, 114 divisions, 32 square roots, F = 166 and a slope 59.)
//
// Bytes: the compulsory traffic of the field arrays, each read or written once per pass (the
// row windows stay in cache), write-allocate not counted (as STREAM counts it). Without a stage
// hook (the benchmark) the conversion to primitives and the update are fused into the sweep
// (solver.cpp): per stage, read U (converted into the window of five primitive rows; the row is
// still in cache when it is updated two rows later), read U0 and write U; the first stage reads
// U^n from U and writes its copy U0 instead of reading U0. 4 doubles a cell each: 3 x 32 B a
// stage, 192 B a cell-update. (With a hook W and R are fields: 4 x 32 B more a stage.)
#pragma once

namespace thinfsi_bench {

inline constexpr double kRoeFluxFlops = 183;
inline constexpr double kSlopeFlops = 65;  // one limited_slope
// The divider's work of a Roe cell-update (the objdump's vdivpd and vsqrtpd of the loops).
inline constexpr double kRoeDivisions = 48, kRoeSqrts = 32;
inline constexpr double flops_per_cell_update(double flux_flops) {
  return 2 * (239 + 2 * flux_flops);
}
inline constexpr double kBytesPerCellUpdate = 96 + 96;

}  // namespace thinfsi_bench
