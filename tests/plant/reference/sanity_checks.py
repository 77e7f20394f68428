#!/usr/bin/env python3
"""Self-checks of plant_reference.py (u = 0 throughout, so x_v stays 0 and every
actuator is a hydraulically locked strut, model.md section 3 end / section 6).

1. no road: the state stays exactly 0.
2. road: peak |z| (x17) and peak |P| per actuator over the run.
3. locked-strut invariant: with x_v = 0 the pressure law gives
       P_i + alpha*A_p*(z_s,i - z_u,i) + beta * integral(P_i) = 0,
   i.e. a strut of stiffness alpha*A_p^2 (~5.07e6 N/m) with a slow leak; checked on the
   road run, and the stiffness is fitted as -A_p*P / deflection (leak term removed).
4. (needs numpy) eigenvalues of the numerical Jacobian of the 22-state model at x = 0
   vs those of a linear 7-DOF car whose corner stiffness is k_s + alpha*A_p^2
   (exact up to rounding with beta = 0; the leak beta = 1 shifts them by ~1e-3).
Usage: python3 sanity_checks.py [--duration S]   (use /usr/bin/python3 for check 4)
"""
import argparse
import math
import sys

import plant_reference as pr


def corner_deflections(x):
    """(z_s,i - z_u,i) for the four corners (model.md section 3)."""
    out = []
    for i in range(4):
        zs = x[16] + pr.LX[i] * math.sin(x[18]) + pr.LY[i] * math.sin(x[20])
        out.append(zs - x[4 * i])
    return out


def check_invariant(trace):
    """Max |P + alpha A_p defl + beta int P| / max|P| per corner, and fitted stiffness."""
    names = ("fr", "fl", "rr", "rl")
    integ = [0.0] * 4
    worst = [0.0] * 4
    pmax = [0.0] * 4
    num = [0.0] * 4
    den = [0.0] * 4
    prev = None
    for t, x in trace:
        if prev is not None:
            dt = t - prev[0]
            for i in range(4):   # trapezoid integral of P
                integ[i] += 0.5 * dt * (x[4 * i + 2] + prev[1][4 * i + 2])
        defl = corner_deflections(x)
        for i in range(4):
            p = x[4 * i + 2]
            res = p + pr.ALPHA * pr.AP * defl[i] + pr.BETA * integ[i]
            worst[i] = max(worst[i], abs(res))
            pmax[i] = max(pmax[i], abs(p))
            # force of the strut on the body A_p (P + beta int P) = -k_lock * defl
            f = pr.AP * (p + pr.BETA * integ[i])
            num[i] += -f * defl[i]
            den[i] += defl[i] * defl[i]
        prev = (t, x)
    for i in range(4):
        print("  %s: max residual %.3e Pa (%.2e of max|P|), fitted strut stiffness %.6e N/m"
              % (names[i], worst[i], worst[i] / pmax[i], num[i] / den[i]))


def check_eigen():
    try:
        import numpy as np
    except ImportError:
        print("  skipped (numpy not available to this interpreter; try /usr/bin/python3)")
        return
    n = 22
    x0 = [0.0] * n
    steps = [1e-7 if (j % 4 != 2 or j >= 16) else 1.0 for j in range(n)]  # Pa for P

    def jacobian():   # central differences at x = 0, u = 0, no road
        jac = np.zeros((n, n))
        for j in range(n):
            xp, xm = list(x0), list(x0)
            xp[j] += steps[j]
            xm[j] -= steps[j]
            fp = pr.derivative(xp, (0.0,) * 4, (0.0,) * 4)
            fm = pr.derivative(xm, (0.0,) * 4, (0.0,) * 4)
            jac[:, j] = (np.array(fp) - np.array(fm)) / (2 * steps[j])
        return jac

    ev22 = np.linalg.eigvals(jacobian())

    def seven_dof(k_extra):
        mass = np.diag(list(pr.MU) + [pr.M, pr.IYY, pr.IXX])
        kmat = np.zeros((7, 7))
        cmat = np.zeros((7, 7))
        for i in range(4):
            e = np.zeros(7)
            e[i], e[4], e[5], e[6] = -1.0, 1.0, pr.LX[i], pr.LY[i]
            kmat += (pr.KS[i] + k_extra) * np.outer(e, e)
            cmat += pr.CS[i] * np.outer(e, e)
            kmat[i, i] += pr.KU[i]
        minv = np.linalg.inv(mass)
        a = np.block([[np.zeros((7, 7)), np.eye(7)], [-minv @ kmat, -minv @ cmat]])
        return np.linalg.eigvals(a)

    k_lock = pr.ALPHA * pr.AP ** 2
    ev7 = seven_dof(k_lock)
    print("  alpha*A_p^2 = %.6e N/m" % k_lock)
    for beta in (pr.BETA, 0.0):
        saved, pr.BETA = pr.BETA, beta
        ev = np.linalg.eigvals(jacobian())
        pr.BETA = saved
        worst = max(min(abs(ev - e)) / abs(e) for e in ev7)
        print("  beta = %g: max rel. distance of 7-DOF(k_s + alpha A_p^2) eigenvalues to "
              "22-state Jacobian ones: %.2e" % (beta, worst))
    f_lock = sorted(set(round(abs(e.imag) / (2 * math.pi), 3) for e in ev7 if e.imag > 0))
    f_pass = sorted(set(round(abs(e.imag) / (2 * math.pi), 3) for e in seven_dof(0.0) if e.imag > 0))
    print("  locked damped frequencies, Hz:", f_lock)
    print("  passive (no strut) frequencies, Hz:", f_pass)
    rest = list(ev22)
    for e in ev7:   # drop the nearest match of every 7-DOF eigenvalue
        rest.pop(min(range(len(rest)), key=lambda j: abs(rest[j] - e)))
    rest.sort(key=lambda e: e.real)
    print("  remaining 22-state eigenvalues (spool -1/tau, leak):",
          ", ".join("%.4g" % e.real for e in rest))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--duration", type=float, default=1.0)
    args = ap.parse_args()

    print("1. u = 0, no road")
    trace = pr.simulate([], duration=args.duration, use_road=False)
    nonzero = sum(1 for _, x in trace for v in x if v != 0.0)
    print("  nonzero state values: %d of %d" % (nonzero, 22 * len(trace)))

    print("2. u = 0, road")
    trace = pr.simulate([], duration=args.duration, use_road=True)
    zmax = max((abs(x[16]), t) for t, x in trace)
    print("  peak |z| (x17) = %.6g m at t = %g" % zmax)
    for i, name in enumerate(("fr", "fl", "rr", "rl")):
        pmax = max((abs(x[4 * i + 2]), t) for t, x in trace)
        print("  peak |P_%s| (x%d) = %.6g Pa at t = %g" % ((name, 4 * i + 3) + pmax))
    print("  max |x_v| = %g" % max(abs(x[4 * i + 3]) for _, x in trace for i in range(4)))

    print("3. locked-strut invariant on the road run")
    check_invariant(trace)

    print("4. linearisation vs 7-DOF car with locked struts")
    check_eigen()
    return 0 if nonzero == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
