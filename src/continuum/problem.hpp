// A continuum problem = a geometry (mesh, kinematics, pressure, inertia number) + closure +
// diffusion, assembled into an FvSystem, plus what the runner needs to observe it. Output is
// not here: each geometry's writer registers itself (field_writer.hpp).
#pragma once
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "time/fv_system.hpp"

namespace segflow {

class ContinuumProblem {
 public:
  virtual ~ContinuumProblem() = default;
  virtual FvSystem& system() = 0;
  virtual std::vector<double> initial_state() const = 0;
  // A run starts at t = 0 from c0: forget any history the system keeps (the tumbler's bed).
  virtual void restart(const double* /*c0*/) {}
  // Mean concentration in each of the N equal IS boxes (§5), at time t for state c.
  virtual std::vector<double> box_concentrations(double t, const double* c) const = 0;
  // Slowest relaxation rate estimate (1/s) that scales the steady-state criterion.
  virtual double relaxation_rate() const = 0;
  // Largest time step that keeps observers exact (e.g. a delay history); 0 = none.
  virtual double max_step() const { return 0.0; }
  // Minimum and maximum of c over the whole domain (bed included where there is one).
  virtual std::pair<double, double> bounds(const double* c);
  // Relative error of total species mass against the initial state.
  virtual double mass_error(const double* c);
  // Steady problem for a Newton solve: G(c) = 0 exactly at the steady states of rhs. A system
  // with memory (the tumbler's delayed bed) replaces the delay by its steady limit. nullptr when
  // no steady state exists; steady_unavailable() then says why.
  virtual FvSystem* steady_system() { return &system(); }
  virtual std::string steady_unavailable() const { return {}; }
  // A row of G implied by the others through conservation (sum_i w_i G_i = 0); the Newton solve
  // replaces it by the mass constraint. Default: the cell with the largest weight.
  virtual std::size_t conserved_row();
  // Box concentrations when the state c has been held for all time (steady bed).
  virtual std::vector<double> steady_box_concentrations(const double* c) const { return box_concentrations(0.0, c); }
  // Switch to a monotone first-order variant of the same equations (same grid, no
  // reconstruction, smooth fluxes) and back. The steady solve uses its root as a continuation
  // start when Newton on the second-order scheme fails (its limiters' kinks). false: no variant.
  virtual bool set_low_order(bool /*on*/) { return false; }
  // The steady system of that first-order variant on its own, sparser pattern, whatever the
  // set_low_order state: its Jacobian's LU preconditions Newton-Krylov on the second-order
  // steady system at a fraction of the fill (nullptr: none; the second-order LU is used).
  virtual FvSystem* steady_preconditioner() { return nullptr; }
  // The time system linearised about the steady state c for modes e^{-sigma t}: a system whose
  // Jacobian at c is that linearisation (a delay tau becomes the gain e^{sigma tau} on the
  // departure from c). Default: the system itself (no memory). Valid until the next call.
  virtual FvSystem& mode_system(double /*sigma*/, const double* /*c*/) { return system(); }
  // The states whose delayed values the system reads, each with its delay (s): mode_system's
  // gain e^{sigma tau} acts on exactly these columns (time/delay_spectrum.hpp). Empty: no memory.
  virtual std::vector<std::pair<std::size_t, double>> delay_columns() const { return {}; }
  // From now on, observe c at time t as a state held for all time (for the writers).
  virtual void adopt_steady_state(double /*t*/, const double* /*c*/) {}
  // CVODE warm-up before the Newton solve, s: long enough for the transient to have the shape of
  // the steady state, so that Newton starts inside its basin. The time path's steady test is
  // not applied before it either.
  virtual double newton_warmup() const { return 2.0 / relaxation_rate(); }
  // s; > 0: the problem is time-periodic with this period (the baffled drum) and is solved to its
  // periodic state (continuum/baffle_periodic.hpp) instead of a steady one.
  virtual double period() const { return 0.0; }
  double initial_mass() const { return static_cast<double>(initial_mass_); }
  // Grid sequencing (runner.hpp): the number of cells across the domain that sets the grid
  // (0: the geometry has no such number), the same problem with n of them (nullptr when n does
  // not fit the grid's constraints; valid while the case this problem was loaded from lives), and
  // a state of this problem sampled from a steady state c of the same problem on another grid.
  virtual std::size_t resolution() const { return 0; }
  // With grid sequencing and t_steady: the grid whose time integration gives t_steady and IS(t)
  // when coarser than the companion (0: the companion's). t_steady is a time scale wanted to a
  // few per cent; the steady IS still comes from Newton on the finer grids.
  virtual std::size_t t_steady_resolution() const { return 0; }
  virtual std::unique_ptr<ContinuumProblem> at_resolution(std::size_t /*n*/) const { return nullptr; }
  virtual std::vector<double> prolong(const ContinuumProblem& /*other*/, const double* /*c*/) const { return {}; }
  virtual nlohmann::json regime() const = 0;  // I range, Pe, Fr, ... with units in the names
  virtual std::vector<std::string> warnings() const = 0;
  virtual std::vector<std::string> closure_terms() const = 0;
  virtual std::string name() const = 0;

 protected:
  long double initial_mass_ = 0.0L;  // set by the geometry from the initial state
};

}  // namespace segflow
