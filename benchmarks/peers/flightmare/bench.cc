// Times Flightmare's quadrotor step, flightlib::Quadrotor::run(cmd, dt), for the
// side by side with Ridgeline's BM_BareDynamicsStep (compare.sh builds and runs it;
// README.md says what each step includes).
//
// Built against an unmodified Flightmare checkout (github.com/uzh-rpg/flightmare,
// measured at d4218aedac18, 2023-05-15): flightlib's sources are compiled next to
// this file, nothing of Flightmare is copied here.
//
// Setup: Quadrotor with its default dynamics (Quadrotor() -> QuadrotorDynamics(1.0, 0.25)),
// state at rest at z = 2 m, identity attitude; command = single-rotor thrusts, each
// m g / 4 (hover); motor speeds at hover (spun up through the motor model, see below);
// dt = 0.001 s per call.
//
// Usage: bench [seconds_per_rep=2] [reps=5]
// Output: comment lines (#), one line per repetition, then one "MEDIAN ..." line
// (parsed by compare.sh).

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "flightlib/common/command.hpp"
#include "flightlib/common/quad_state.hpp"
#include "flightlib/common/types.hpp"
#include "flightlib/dynamics/quadrotor_dynamics.hpp"
#include "flightlib/objects/quadrotor.hpp"

using namespace flightlib;

namespace {

double CpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

double WallSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The number of integrator steps Quadrotor::run(ctl_dt) makes: its own loop
// (src/objects/quadrotor.cpp, run(const Scalar)), replayed in Scalar arithmetic.
int IntegrationsPerRun(Scalar ctl_dt, Scalar max_dt) {
  int n = 0;
  Scalar remain = ctl_dt;
  while (remain > 0.0) {
    const Scalar sim_dt = std::min(remain, max_dt);
    remain -= sim_dt;
    ++n;
  }
  return n;
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds_per_rep = argc > 1 ? std::atof(argv[1]) : 2.0;
  const int reps = argc > 2 ? std::atoi(argv[2]) : 5;
  if (!(seconds_per_rep > 0.0) || reps < 1) {
    std::fprintf(stderr, "usage: bench [seconds_per_rep=2] [reps=5]\n");
    return 64;
  }
  const Scalar dt = 0.001;

  Quadrotor quad;  // default dynamics: QuadrotorDynamics(1.0, 0.25)
  const QuadrotorDynamics& dyn = quad.getDynamics();

  const Scalar hover_thrust = dyn.getMass() * -Gz / 4.0;  // N per rotor
  const Vector<4> hover_thrusts = Vector<4>::Constant(hover_thrust);
  const Vector<4> hover_omega = dyn.motorThrustToOmega(hover_thrusts);

  QuadState hover;
  hover.setZero();  // t = 0, x = 0, qw = 1
  hover.x(QS::POSZ) = 2.0;

  const Command cmd(0.0, hover_thrusts);
  if (!cmd.isSingleRotorThrusts()) {
    std::fprintf(stderr, "command is not single-rotor thrusts\n");
    return 1;
  }

  // Motor speeds at hover: Quadrotor has no setter for its motor speeds (reset() zeroes
  // them, setState() leaves them alone), so spin the motors up through run() for 5 s
  // (motor tau = 0.05 s -> residual e^-100), then put the state back at rest at 2 m.
  quad.reset(hover);
  for (int i = 0; i < 5000; ++i) quad.run(cmd, dt);
  quad.setState(hover);
  Vector<4> omega_now, thrust_now;
  quad.getMotorOmega(omega_now);
  quad.getMotorThrusts(thrust_now);

  const int integrations = IntegrationsPerRun(dt, 2.5e-3);  // 2.5e-3: quadrotor.cpp updateDynamics
  std::printf("# Flightmare Quadrotor::run(cmd, %.3g s), Scalar = %s (%zu bytes)\n", double(dt),
              sizeof(Scalar) == 4 ? "float" : "double", sizeof(Scalar));
  std::printf("# mass %.3f kg, hover thrust/rotor %.6f N, hover omega (motorThrustToOmega) %.4f rad/s\n",
              double(dyn.getMass()), double(hover_thrust), double(hover_omega[0]));
  std::printf("# motor omega after spin-up [%.4f %.4f %.4f %.4f], thrust [%.6f ...]\n", double(omega_now[0]),
              double(omega_now[1]), double(omega_now[2]), double(omega_now[3]), double(thrust_now[0]));
  std::printf("# RK4 integrations per run(cmd, dt): %d (max integration step 2.5 ms)\n", integrations);

  // Warm-up (~0.5 s) and calibration of the number of steps per repetition.
  std::uint64_t fails = 0;
  std::int64_t calib_steps = 0;
  const double w0 = WallSeconds();
  while (WallSeconds() - w0 < 0.5) {
    quad.setState(hover);
    for (int i = 0; i < 1000; ++i) fails += !quad.run(cmd, dt);
    calib_steps += 1000;
  }
  const double calib_ns = (WallSeconds() - w0) * 1e9 / calib_steps;
  constexpr int kBlock = 1000;  // steps between re-seats of the hover state (1 s of sim time)
  const std::int64_t n_blocks = std::max<std::int64_t>(10, std::int64_t(seconds_per_rep * 1e9 / calib_ns) / kBlock);
  const std::int64_t n_steps = n_blocks * kBlock;
  std::printf("# warm-up: %.1f ns/step; %lld steps per repetition\n", calib_ns, (long long)n_steps);

  std::vector<double> wall_ns, cpu_ns;
  double checksum = 0.0;
  for (int r = 0; r < reps; ++r) {
    double z_min = 1e30, z_max = -1e30;
    const double c0 = CpuSeconds();
    const double t0 = WallSeconds();
    for (std::int64_t b = 0; b < n_blocks; ++b) {
      // Keep it hovering: in float the motors' steady-state thrust is ~4e-6 N/rotor off
      // m g / 4, so left alone it sinks (tens of m per 2 s repetition) and reaches the world
      // box floor at z = -100 m, where constrainInWorldBox clamps z but not vz. So re-seat
      // the rigid-body state (motor speeds untouched) every kBlock steps (1 s of sim time),
      // inside the timed region: one 26-float copy per kBlock steps.
      quad.setState(hover);
      for (int i = 0; i < kBlock; ++i) fails += !quad.run(cmd, dt);
      const Scalar z = quad.getPosition().z();
      z_min = std::min(z_min, double(z));
      z_max = std::max(z_max, double(z));
    }
    const double t1 = WallSeconds();
    const double c1 = CpuSeconds();
    QuadState s;
    quad.getState(&s);  // read the state after: the loop's result is used (also z_min/z_max)
    checksum += s.x.cast<double>().sum() + z_min + z_max;
    const double w = (t1 - t0) * 1e9 / n_steps, c = (c1 - c0) * 1e9 / n_steps;
    wall_ns.push_back(w);
    cpu_ns.push_back(c);
    std::printf(
        "rep %d: wall %.2f ns/step (%.3f M steps/s), cpu %.2f ns/step (%.3f M steps/s), "
        "%.2f ns per RK4 (wall); z after each 1000 steps in [%.6f, %.6f] m; end vz %.2e m/s |q| %.7f\n",
        r, w, 1e3 / w, c, 1e3 / c, w / integrations, z_min, z_max, double(s.x(QS::VELZ)), double(s.qx.norm()));
  }
  const double mw = Median(wall_ns), mc = Median(cpu_ns);
  std::printf(
      "MEDIAN wall_ns_per_step %.3f wall_Msteps_per_s %.4f cpu_ns_per_step %.3f cpu_Msteps_per_s %.4f "
      "wall_ns_per_rk4 %.3f\n",
      mw, 1e3 / mw, mc, 1e3 / mc, mw / integrations);
  std::printf("# failed run() calls: %llu; checksum %.6g\n", (unsigned long long)fails, checksum);
  return fails == 0 ? 0 : 2;
}
