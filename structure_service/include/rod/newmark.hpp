// Newmark time integration of M a + F_int(x) = F_ext (docs/method.md section 2, paper eq. 11):
//
//   x_n+1 = x_n + dt v_n + dt^2 [ (1/2 - beta) a_n + beta a_n+1 ],
//   v_n+1 = v_n + dt [ (1 - gamma) a_n + gamma a_n+1 ],
//   M a_n+1 + F_int(x_n+1) = F_ext.
//
// With a_n+1 = (x_n+1 - x~) / (beta dt^2), x~ = x_n + dt v_n + dt^2 (1/2 - beta) a_n, the step is
// the nonlinear system R(x) = M (x - x~) / (beta dt^2) + F_int(x) - F_ext = 0, solved by
// Newton-Raphson with the consistent Jacobian M / (beta dt^2) + K(x) from the predictor x = x~
// (a_n+1 = 0, the paper's eq. 12; robust when the load jumps, where a_n+1 = a_n would overshoot).
#pragma once

#include <vector>

namespace thinfsi::rod {

struct NewmarkParams {
  double beta =
      0.25;  // in (0, 1/2]; 1/4 with gamma = 1/2 is the energy-conserving trapezoidal rule
  double gamma = 0.5;  // >= 1/2; the paper's flexible case uses beta = 1/2, gamma = 1 (dissipative)
  double tol = 1e-10;  // Newton: stop when |R|_inf <= max(tol * scale, floor) (docs/rod.md)
  int max_iter = 25;   // Newton: iteration cap; a step that needs more throws ConvergenceError
};

// What the last step (or static solve) did.
struct StepReport {
  int iterations = 0;              // linear solves
  std::vector<double> residuals;   // |R|_inf before each solve and at the end (iterations + 1)
  std::vector<double> decrements;  // Newton decrement sqrt(R . J^-1 R) of each solve (iterations)
  double scale = 0;                // force scale of the tolerance
  double threshold = 0;            // the residual the step had to reach
};

}  // namespace thinfsi::rod