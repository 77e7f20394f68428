#!/usr/bin/env python3
"""Independent reference implementation of the 22-state full-car plant
(Moradi & Fekih 2014, as reconstructed in /work/shared/paper/model.md).

Standard library only. Written from model.md sections 2, 3, 6, 8.1 and 8.2
without looking at the project's C++ plant, so that the two can be
cross-checked (see compare_traces.py).

State (model.md section 2), 0-based index in brackets:
  corner k = 0..3 in order fr, fl, rr, rl, block x[4k .. 4k+3] =
      z_u (m), z_u_dot (m/s), P (Pa), x_v (m)
  x[16], x[17] = z, z_dot           body heave
  x[18], x[19] = theta, theta_dot   pitch (I_yy), positive raises the front
  x[20], x[21] = phi, phi_dot       roll (I_xx), positive raises the left side
  x(0) = 0.

Output: OUT/trace.csv, header t,x1,...,x22, one row per millisecond
(t = 0, 0.001, ..., duration), the state after round(t/h) RK4 steps.
t is written with Python repr (shortest exact form), states with '%.17g'.
"""
import argparse
import csv
import math
import os
import sys

# ---------------------------------------------------------------- parameters
# model.md section 6 (nominal Table I substitute), SI units.
M = 1500.0          # sprung mass, kg
IXX = 460.0         # roll inertia, kg m^2
IYY = 2160.0        # pitch inertia, kg m^2
A = 1.4             # CG -> front axle, m
B = 1.7             # CG -> rear axle, m
C = 1.5             # CG -> right wheels, m
D = 1.5             # CG -> left wheels, m
MU = (59.0, 59.0, 59.0, 59.0)                    # unsprung masses fr, fl, rr, rl
KS = (35000.0, 35000.0, 38000.0, 38000.0)        # suspension springs, N/m
CS = (1000.0, 1000.0, 1100.0, 1100.0)            # suspension dampers, N s/m
KU = (190000.0, 190000.0, 190000.0, 190000.0)    # tyre stiffness, N/m (no tyre damping)
AP = 3.35e-4        # piston area, m^2
PS = 10342500.0     # supply pressure, Pa
ALPHA = 4.515e13    # N/m^5
BETA = 1.0          # 1/s
GAMMA = 1.545e9     # N/(m^(5/2) kg^(1/2))
TAU = 1.0 / 30.0    # spool time constant, s

# Corner lever arms (model.md section 2): lx = [+a, +a, -b, -b], ly = [-c, +d, -c, +d].
LX = (A, A, -B, -B)
LY = (-C, D, -C, D)

# Road (model.md section 8.1): rear wheels see the front road delayed by tau_c.
V_C = 22.0                       # vehicle speed, m/s
TAU_C = (A + B) / V_C            # rear delay, s
PI = math.pi


def sgn(v):
    """Sign function with sgn(0) = 0 (model.md section 3 pressure law)."""
    return (v > 0.0) - (v < 0.0)


def front_road(t):
    """(z_ffr, z_ffl) at time t, model.md section 8.1 (pi form); zero for t < 0."""
    if t < 0.0:
        return 0.0, 0.0
    s_slow = 0.02 * math.sin(0.2 * PI * t)
    s_main = math.sin(2.0 * PI * t)
    zfr = 0.01 * s_main + 0.005 * math.sin(10.0 * PI * t) + s_slow
    zfl = 0.015 * s_main + 0.009 * math.sin(11.0 * PI * t) + s_slow
    return zfr, zfl


def road(t):
    """Road heights under the tyres [fr, fl, rr, rl] at time t (section 8.1)."""
    zfr, zfl = front_road(t)
    zrr, zrl = front_road(t - TAU_C)
    return (zfr, zfl, zrr, zrl)


def zero_road(t):
    return (0.0, 0.0, 0.0, 0.0)


# ---------------------------------------------------------------- dynamics
def derivative(x, u, zr):
    """dx/dt of the 22-state model, model.md section 3 ("clean form").

    x: 22 floats, u: 4 spool commands (m), zr: 4 road heights (m).
    """
    z, zd, th, thd, ph, phd = x[16], x[17], x[18], x[19], x[20], x[21]
    sth, cth = math.sin(th), math.cos(th)
    sph, cph = math.sin(ph), math.cos(ph)
    dx = [0.0] * 22
    sum_f = 0.0      # sum F_i
    sum_lx_f = 0.0   # sum lx_i F_i
    sum_ly_f = 0.0   # sum ly_i F_i
    for i in range(4):
        k = 4 * i
        zu, zud, p, xv = x[k], x[k + 1], x[k + 2], x[k + 3]
        lx, ly = LX[i], LY[i]
        # body point above corner i and its velocity
        zs = z + lx * sth + ly * sph
        zsd = zd + lx * cth * thd + ly * cph * phd
        # spring + damper force, compression positive
        fsd = KS[i] * (zs - zu) + CS[i] * (zsd - zud)
        # wheel: actuator force A_p P acts down on the wheel; road via + k_u/m_u z_r
        dx[k] = zud
        dx[k + 1] = (fsd - AP * p - KU[i] * zu) / MU[i] + (KU[i] / MU[i]) * zr[i]
        # load pressure: leak, piston motion, literal valve flow (incl. reverse flow)
        dp = PS - sgn(xv) * p
        dx[k + 2] = (-BETA * p - ALPHA * AP * (zsd - zud)
                     + GAMMA * sgn(dp) * math.sqrt(abs(dp)) * xv)
        # spool: first-order lag
        dx[k + 3] = -xv / TAU + u[i] / TAU
        # net vertical force on the body at corner i
        f = -fsd + AP * p
        sum_f += f
        sum_lx_f += lx * f
        sum_ly_f += ly * f
    dx[16] = zd
    dx[17] = sum_f / M
    dx[18] = thd
    dx[19] = (cth / IYY) * sum_lx_f
    dx[20] = phd
    dx[21] = (cph / IXX) * sum_ly_f
    return dx


def rk4_step(x, u, t, h, road_fn):
    """One classical RK4 step from t to t+h (model.md section 8.2).

    u is held constant over the step; the road is evaluated at each stage time.
    """
    zr0 = road_fn(t)
    zr_half = road_fn(t + 0.5 * h)
    zr1 = road_fn(t + h)
    k1 = derivative(x, u, zr0)
    k2 = derivative([xi + 0.5 * h * ki for xi, ki in zip(x, k1)], u, zr_half)
    k3 = derivative([xi + 0.5 * h * ki for xi, ki in zip(x, k2)], u, zr_half)
    k4 = derivative([xi + h * ki for xi, ki in zip(x, k3)], u, zr1)
    h6 = h / 6.0
    return [xi + h6 * (a + 2.0 * b + 2.0 * c + d)
            for xi, a, b, c, d in zip(x, k1, k2, k3, k4)]


# ---------------------------------------------------------------- valve input
VALVE_COLUMNS = ("t", "u_fr", "u_fl", "u_rr", "u_rl")


def read_valves(path):
    """Read the valve CSV (header t,u_fr,u_fl,u_rr,u_rl) into a sorted list of rows."""
    rows = []
    with open(path, newline="") as fh:
        reader = csv.reader(fh)
        try:
            header = [h.strip() for h in next(reader)]
        except StopIteration:
            raise ValueError("%s: empty file" % path)
        missing = [c for c in VALVE_COLUMNS if c not in header]
        if missing:
            raise ValueError("%s: missing column(s) %s" % (path, ",".join(missing)))
        idx = [header.index(c) for c in VALVE_COLUMNS]
        for lineno, rec in enumerate(reader, start=2):
            if not rec or all(not f.strip() for f in rec):
                continue
            try:
                vals = tuple(float(rec[j]) for j in idx)
            except (ValueError, IndexError):
                raise ValueError("%s:%d: bad row %r" % (path, lineno, rec))
            if rows and vals[0] < rows[-1][0]:
                raise ValueError("%s:%d: t not non-decreasing" % (path, lineno))
            rows.append(vals)
    return rows


class ZeroOrderHold:
    """u(t_n) = last row with t <= t_n + 1e-12; zero before the first row."""

    def __init__(self, rows):
        self.rows = rows
        self.next = 0
        self.u = (0.0, 0.0, 0.0, 0.0)

    def at(self, t):  # t must be non-decreasing between calls
        rows = self.rows
        while self.next < len(rows) and rows[self.next][0] <= t + 1e-12:
            self.u = rows[self.next][1:]
            self.next += 1
        return self.u


# ---------------------------------------------------------------- simulation
def simulate(valve_rows, duration=1.0, h=1e-4, use_road=True, x0=None):
    """Run the plant; return a list of (t, state) every 1 ms, t = 0 included.

    The state at output time t is the one after round(t/h) steps (no drift).
    """
    road_fn = road if use_road else zero_road
    hold = ZeroOrderHold(valve_rows)
    x = [0.0] * 22 if x0 is None else list(x0)
    n_out = int(round(duration * 1000.0))
    out = [(0.0, list(x))]
    n = 0
    for j in range(1, n_out + 1):
        t_out = j / 1000.0
        n_target = int(round(t_out / h))
        while n < n_target:
            t_n = n * h
            x = rk4_step(x, hold.at(t_n), t_n, h, road_fn)
            n += 1
        out.append((t_out, list(x)))
    return out


def write_trace(path, trace):
    with open(path, "w") as fh:
        fh.write("t," + ",".join("x%d" % i for i in range(1, 23)) + "\n")
        for t, x in trace:
            fh.write(repr(t) + "," + ",".join("%.17g" % v for v in x) + "\n")


def main(argv=None):
    ap = argparse.ArgumentParser(
        description="Reference 22-state plant (model.md sections 2, 3, 6, 8.1, 8.2): "
                    "RK4, fixed step, valve commands from CSV; writes OUT/trace.csv.")
    ap.add_argument("--valves", help="CSV with header t,u_fr,u_fl,u_rr,u_rl (spool "
                    "commands, m), zero-order hold; omit for u = 0")
    ap.add_argument("--no-road", action="store_true", help="road input identically zero")
    ap.add_argument("--duration", type=float, default=1.0, help="simulated time, s (default 1.0)")
    ap.add_argument("--out", default=".", help="output directory (default .)")
    ap.add_argument("--step", type=float, default=1e-4, help="RK4 step h, s (default 1e-4)")
    args = ap.parse_args(argv)
    try:
        rows = read_valves(args.valves) if args.valves else []
    except (OSError, ValueError) as exc:
        print("error: %s" % exc, file=sys.stderr)
        return 2
    trace = simulate(rows, duration=args.duration, h=args.step, use_road=not args.no_road)
    os.makedirs(args.out, exist_ok=True)
    path = os.path.join(args.out, "trace.csv")
    write_trace(path, trace)
    print("wrote %s (%d rows)" % (path, len(trace)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
