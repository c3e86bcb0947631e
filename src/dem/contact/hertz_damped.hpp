// The restitution-damping relations of the `hertz_damped` law (hertz_damped.cpp), for tests and
// for writing a LAMMPS input with the same physics.
#pragma once

namespace segflow::dem {

struct TsujiCollision {
  double restitution = 0.0;  // e = -v(t_c)/v(0)
  double duration = 0.0;     // t_c in units of (m*^2 / (K^2 v_0))^{1/5}, K = (4/3) E* sqrt(R*)
};
// The damped Hertz oscillator x'' = -x^{3/2} - A x^{1/4} x' from x = 0, x' = 1 (RK4).
TsujiCollision tsuji_collision(double A);
double tsuji_alpha_exact(double e);       // A with tsuji_collision(A).restitution = e
double tsuji_alpha_polynomial(double e);  // Tsuji's fit, as LAMMPS 20220106 `damping tsuji`
// The e to give LAMMPS `damping tsuji` so that it runs A = tsuji_alpha_exact(e).
double lammps_restitution_for(double e);

}  // namespace segflow::dem
