#!/usr/bin/python3
"""slewing_lagrangian.py - the slewing crane's equations of motion derived symbolically
from the frame definitions, against the library's (docs/MODEL.md, Part III).

Usage: slewing_lagrangian.py PROBE, with PROBE the test build's slewing_probe (CTest
slewing.sympy_lagrangian). Needs Debian's python3-sympy (scripts/lib.sh).

The positions are built here from the frames alone: the boom plane of the planar model
(x from O along the reach, y up) turned by phi about the world's Z, O at radius `offset`;
the cargo at l3 (sin nu cos psi, sin psi, -cos nu cos psi) from the tip in the turned
frame. The kinetic energy is that of the point masses (m1, m2, m3 at the centres of the
sections and the telescope, m4 the cargo), of the sections as slender rods,
1/2 J_c |d_dot|^2 for a unit direction d, and of the column, 1/2 J0 phi_dot^2; the
potential energy m g z. Then by differentiation: M = d2T/dq_dot2, h = d(dT/dq_dot)/dq
q_dot - dT/dq, G = dV/dq; the bearing loads by Newton-Euler with accelerations d2r/dt2
and the rods' angular momenta J_c d x d_dot. Each is compared with the probe's output at
random states of two cranes, to 1e-10 relative.
"""

import json
import math
import random
import subprocess
import sys

try:
    import sympy as sp
except ImportError:
    sys.exit("slewing_lagrangian.py: sympy is not installed (Debian: python3-sympy, in scripts/lib.sh)")

REL = 1e-10  # two exact derivations in double precision agree far below this
STATES = 25  # random states per crane

# the paper's crane (defaults of include/jibsim/model/crane.hpp) and the 15 t m crane of
# scenarios/loader_crane_15tm.toml; J1 about O, J2 and J3 about the centres (slender rods)
CRANES = {
    "paper2020": dict(l1=4.0, l2=2.0, l3=0.8, m1=350.0, m2=155.0, m3=65.0, m4=500.0, g=9.81, j0=400.0,
                      offset=0.35, u_max=2.0),
    "loader_crane_15tm": dict(l1=6.0, l2=3.0, l3=1.5, m1=900.0, m2=400.0, m3=170.0, m4=1500.0, g=9.81,
                              j0=1500.0, offset=0.6, u_max=3.0),
}
for c in CRANES.values():
    c.update(J1=c["m1"] * c["l1"] ** 2 / 3, J2=c["m2"] * c["l2"] ** 2 / 12, J3=c["m3"] * c["l2"] ** 2 / 12)

PARAMS = "l1 l2 l3 m1 m2 m3 m4 J1 J2 J3 g j0 offset".split()


def derive():
    """Returns a function of (params, q, qd, qdd) giving every compared quantity."""
    P = tuple(sp.symbols(PARAMS, real=True))
    l1, l2, l3, m1, m2, m3, m4, J1, J2, J3, g, j0, r0 = P
    q = sp.symbols("alpha beta u3 nu phi psi", real=True)
    qd = sp.symbols("alpha_d beta_d u3_d nu_d phi_d psi_d", real=True)
    qdd = sp.symbols("alpha_dd beta_dd u3_dd nu_dd phi_dd psi_dd", real=True)
    alpha, beta, u3, nu, phi, psi = q

    def D(f):  # the total time derivative along q(t)
        return f.applyfunc(lambda e: sum(sp.diff(e, a) * b for a, b in zip(q + qd, qd + qdd)))

    Rz = sp.Matrix([[sp.cos(phi), -sp.sin(phi), 0], [sp.sin(phi), sp.cos(phi), 0], [0, 0, 1]])

    def plane(x, y):  # a point of the boom plane in the world
        return Rz * sp.Matrix([r0 + x, 0, y])

    E = (l1 * sp.cos(alpha), l1 * sp.sin(alpha))
    b = (sp.cos(beta), sp.sin(beta))
    O = plane(0, 0)
    c1 = plane(E[0] / 2, E[1] / 2)
    knuckle = plane(*E)
    c2 = plane(E[0] + l2 / 2 * b[0], E[1] + l2 / 2 * b[1])
    c3 = plane(E[0] + (l2 / 2 + u3) * b[0], E[1] + (l2 / 2 + u3) * b[1])
    tip = plane(E[0] + (l2 + u3) * b[0], E[1] + (l2 + u3) * b[1])
    cargo = tip + Rz * sp.Matrix([l3 * sp.sin(nu) * sp.cos(psi), l3 * sp.sin(psi), -l3 * sp.cos(nu) * sp.cos(psi)])
    points = [(m1, c1), (m2, c2), (m3, c3), (m4, cargo)]

    # unit directions of the sections and their inertias about their centres
    d1 = (knuckle - O) / l1
    d2 = (tip - knuckle) / (l2 + u3)
    rods = [(J1 - m1 * (l1 / 2) ** 2, d1), (J2 + J3, d2)]

    T = sum(m * D(r).dot(D(r)) for m, r in points) / 2
    T += sum(J * D(d).dot(D(d)) for J, d in rods) / 2 + j0 * qd[4] ** 2 / 2
    V = g * sum(m * r[2] for m, r in points)

    M = sp.Matrix(6, 6, lambda i, j: sp.diff(T, qd[i], qd[j]))
    p = [sp.diff(T, qd[i]) for i in range(6)]
    h = [sum(sp.diff(p[i], q[k]) * qd[k] for k in range(6)) - sp.diff(T, q[i]) for i in range(6)]
    G = [sp.diff(V, q[i]) for i in range(6)]

    # Newton-Euler of the parts beyond the column about the axis point at O's height
    gv = sp.Matrix([0, 0, -g])
    F = sp.zeros(3, 1)
    Mo = sp.zeros(3, 1)
    for m, r in points:
        f = m * (gv - D(D(r)))
        F += f
        Mo += r.cross(f)
    for J, d in rods:
        Mo -= D(J * d.cross(D(d)))
    er = sp.Matrix([sp.cos(phi), sp.sin(phi), 0])
    et = sp.Matrix([-sp.sin(phi), sp.cos(phi), 0])
    ez = sp.Matrix([0, 0, 1])
    bearing = [-F.dot(ez), F.dot(er), F.dot(et), Mo.dot(et), -Mo.dot(er), -Mo.dot(ez)]
    rope = (cargo - tip)
    horizontal = sp.sqrt(rope[0] ** 2 + rope[1] ** 2)

    outputs = list(M) + h + G + [T, V] + bearing + [horizontal, -rope[2]]
    outputs += [e for r in (c1, knuckle, c2, c3, tip, cargo) for e in r]
    return sp.lambdify(P + q + qd + qdd, outputs, modules="math", cse=True)


BEARING = ["axial_force", "radial_force", "lateral_force", "tilting_moment", "lateral_moment", "slewing_torque"]
POINTS = ["c1", "knuckle", "c2", "c3", "tip", "cargo"]


def norm(v):
    return math.sqrt(sum(x * x for x in v))


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: slewing_lagrangian.py PROBE")
    f = derive()
    rng = random.Random(2027)
    failures = 0
    compared = 0
    for name, c in CRANES.items():
        params = [c[k] for k in PARAMS]
        states = []
        for _ in range(STATES):
            a = rng.uniform(-0.9, 1.2)
            q = [a, a + rng.uniform(-1.3, 1.0), rng.uniform(0.0, c["u_max"]), rng.uniform(-1.2, 1.2),
                 rng.uniform(-3.1, 3.1), rng.uniform(-1.2, 1.2)]
            qd = [rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-3, 3),
                  rng.uniform(-1, 1), rng.uniform(-3, 3)]
            qdd = [rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-1, 1), rng.uniform(-5, 5),
                   rng.uniform(-2, 2), rng.uniform(-5, 5)]
            states.append((q, qd, qdd))
        text = " ".join(repr(x) for x in params) + "\n"
        text += "".join(" ".join(repr(x) for x in q + qd + qdd) + "\n" for q, qd, qdd in states)
        run = subprocess.run([sys.argv[1]], input=text, capture_output=True, text=True, check=False)
        if run.returncode != 0:
            sys.exit(f"slewing_lagrangian.py: {sys.argv[1]} failed ({run.returncode}): {run.stderr}")
        results = [json.loads(line) for line in run.stdout.splitlines()]
        if len(results) != len(states):
            sys.exit(f"slewing_lagrangian.py: {len(results)} results for {len(states)} states")

        for (q, qd, qdd), lib in zip(states, results):
            sym = f(*(params + q + qd + qdd))
            M, h, G = sym[:36], sym[36:42], sym[42:48]
            T, V = sym[48], sym[49]
            bearing = sym[50:56]
            horizontal, vertical = sym[56], sym[57]
            points = sym[58:]
            weight = c["g"] * (c["m1"] + c["m2"] + c["m3"] + c["m4"])
            reach = c["l1"] + c["l2"] + c["u_max"] + c["l3"] + c["offset"]
            checks = [
                ("M", [x for row in lib["M"] for x in row], M, norm(M)),
                ("h", lib["h"], h, norm(h)),
                ("G", lib["G"], G, norm(G)),
                ("T", [lib["T"]], [T], abs(T)),
                ("V", [lib["V"]], [V], weight * reach),
                ("bearing forces", [lib["bearing"][k] for k in BEARING[:3]], bearing[:3], norm(bearing[:3])),
                ("bearing moments", [lib["bearing"][k] for k in BEARING[3:]], bearing[3:], norm(bearing[3:])),
                ("world points", [x for k in POINTS for x in lib["points"][k]], points, reach),
                ("rope angle", [lib["rope_angle"]], [math.atan2(horizontal, vertical)], 1.0),
            ]
            for what, got, want, scale in checks:
                compared += 1
                err = norm([a - b for a, b in zip(got, want)])
                if not err <= REL * scale:
                    failures += 1
                    print(f"{name} q={q} qd={qd}: {what} differs by {err:.3g} (scale {scale:.3g})")
    print(f"slewing_lagrangian.py: {compared} comparisons at {STATES} states of each of {len(CRANES)} cranes, "
          f"{failures} beyond {REL:g} relative")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
