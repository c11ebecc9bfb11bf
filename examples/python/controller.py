"""A controller written in Python closing the loop: it swings the first jib section from
alpha = -0.3 rad to a target with a proportional valve command and closes the valve when
the section is there, with the other two drives held. Beside it, the same move open
loop (the valve stepped shut at the time the controller closed it) for comparison.

    .venv/bin/python examples/python/controller.py

jibsim.Simulator.run calls controller(t, sample) every PERIOD seconds with every output
at t (the columns of trajectory.csv, SI units) and applies the openings it returns.
"""
import numpy as np

import jibsim

ALPHA_TARGET = 0.0  # [rad]
GAIN = 40.0  # valve opening per radian of error [1/rad]
PERIOD = 0.01  # control period [s]
CLOSE_WITHIN = 0.003  # error at which the valve is closed [rad]


def scenario():
    """The paper's crane with only cylinder 1's valve under command, 6 s."""
    sc = jibsim.Scenario.paper()
    for c in (1, 2, 3):
        sc[f"cylinder{c}.spool"] = [[0.0, 0.0]]
    sc["solver.t_end"] = 6.0
    return sc


def controller(t, sample):
    """Proportional command of cylinder 1's valve (index 0), closed near the target."""
    error = ALPHA_TARGET - sample["alpha"]
    if abs(error) < CLOSE_WITHIN:
        return {1: 0.0}
    return {1: float(np.clip(GAIN * error, -1.0, 1.0))}


def report(name, r):
    after = r.time > 4.0
    print(f"{name:12s} {r.status.reason}, alpha(6 s) = {r['alpha'][-1]:+.4f} rad, "
          f"largest |nu| = {np.max(np.abs(r['nu'])):.4f} rad, "
          f"|nu| after 4 s up to {np.max(np.abs(r['nu'][after])):.4f} rad")


def main():
    # closed loop
    closed = jibsim.Simulator(scenario()).run(controller, PERIOD)
    opening = closed["opening1"]
    report("closed loop", closed)
    if opening[-1] != 0.0:
        print(f"{'':12s} the controller did not close the valve within the run")
        return
    t_close = closed.time[np.nonzero(opening)[0][-1] + 1]
    print(f"{'':12s} the controller closed the valve at t = {t_close:.2f} s")

    # open loop: fully open, then a step shut at the same time
    sim = jibsim.Simulator(scenario())
    sim.set_valve(1, 1.0)
    sim.advance_to(t_close)
    sim.set_valve(1, 0.0)
    sim.advance_to(6.0)
    report("open loop", sim.result())


if __name__ == "__main__":
    main()
