#!/usr/bin/python3
"""Linear margins of one position axis under the flight configuration (docs/derivation.md 21.8).

Usage: tools/barrier_loop_margins.py   (needs scipy: tools/bootstrap analysis)
The axis: e'' = a, the law a_cmd = -d_hat - kp e - kd e' at 200 Hz (zero-order hold), the
HDO with its constant mode (pole p = 6 rad/s, w = 0.3 pi, explicit Euler, fed a_cmd: the
setpoint feed), and the actuator: on z the rotors' first-order lag tau; on x/y the command
filter (40 rad/s, zeta 1) and the input gain 1/mass_scale. Prints, for NDI (kp, kd) and the
barrier law's stiffness beyond the edge (2 kp, sqrt2 kd) and just inside lambda_max = 0.7071
(6 kp, sqrt2 kd): the rotor lag and mass scale where the largest eigenvalue of the 200 Hz
transition matrix reaches the unit circle, and the phase margin (loop broken at the
actuator's input, highest crossover) at 80 ms and at x1.85. Exit status 0.
"""

import numpy as np
import scipy.linalg as sl
import scipy.signal as ss

DT_S = 0.005
W_RAD_S = 0.3 * np.pi
KP, KD = 4.0, 4.0
LAWS = (("NDI (kp, kd)", KP, KD), ("barrier beyond the edge (2 kp, sqrt2 kd)", 2 * KP, np.sqrt(2) * KD),
        ("barrier at lambda_max (6 kp, sqrt2 kd)", 6 * KP, np.sqrt(2) * KD))


def hdo_gains(p):
    l4 = p**4 / W_RAD_S**2
    return 4 * p, 6 * p * p - W_RAD_S**2 - l4, 4 * p * (p * p - W_RAD_S**2) / W_RAD_S, l4


def plant(tau_s, gain, lateral):
    """(e, e', actuator states) over one period with a_cmd held: Ad, Bd."""
    num, den = [1.0], [1.0]
    if lateral:
        num, den = [1600.0], [1.0, 80.0, 1600.0]
    if tau_s > 0:
        den = np.polymul(den, [tau_s, 1.0])
    aa, ba, ca, _ = ss.tf2ss(num, den)
    n = 2 + aa.shape[0]
    a = np.zeros((n, n))
    a[0, 1] = 1
    a[1, 2:] = gain * ca[0]
    a[2:, 2:] = aa
    b = np.zeros((n, 1))
    b[2:, 0] = ba[:, 0]
    m = np.zeros((n + 1, n + 1))
    m[:n, :n], m[:n, n:] = a, b
    e = sl.expm(m * DT_S)
    return e[:n, :n], e[:n, n:]


def controller(kp, kd, p=6.0):
    """HDO (z1..z4) with its own a_cmd fed back; inputs (e, e'), output a_cmd."""
    l1, l2, l3, l4 = hdo_gains(p)
    cz = np.array([[0, -1, 0, -1.0]])
    dy = np.array([[-kp, -kd]])
    a0 = np.array([[-l1, 1, 0, 1], [-l2, 0, W_RAD_S, 0], [-l3, -W_RAD_S, 0, 0], [-l4, 0, 0, 0]])
    b0 = np.array([[0, l1], [0, l2], [0, l3], [0, l4]])
    g = np.array([[1.0], [0], [0], [0]])
    return np.eye(4) + DT_S * (a0 + g @ cz), DT_S * (b0 + g @ dy), cz, dy


def spectral_radius(kp, kd, tau_s=0.0, gain=1.0, lateral=False):
    ad, bd = plant(tau_s, gain, lateral)
    ac, bc, cc, dc = controller(kp, kd)
    npl = ad.shape[0]
    f = np.zeros((npl + 4, npl + 4))
    f[:npl, :npl] = ad + bd @ dc @ np.eye(npl)[:2]
    f[:npl, npl:] = bd @ cc
    f[npl:, :npl] = bc @ np.eye(npl)[:2]
    f[npl:, npl:] = ac
    return np.abs(np.linalg.eigvals(f)).max()


def critical(kp, kd, lo, hi, radius):
    for _ in range(50):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if radius(kp, kd, mid) < 1 else (lo, mid)
    return lo


def phase_margin_deg(kp, kd, tau_s=0.0, gain=1.0, lateral=False):
    ad, bd = plant(tau_s, gain, lateral)
    ac, bc, cc, dc = controller(kp, kd)
    npl = ad.shape[0]
    oms = np.logspace(-1, np.log10(0.99 * np.pi / DT_S), 6000)
    loop = []
    for om in oms:
        z = np.exp(1j * om * DT_S)
        p = np.linalg.solve(z * np.eye(npl) - ad, bd)[:2]
        c = cc @ np.linalg.solve(z * np.eye(4) - ac, bc) + dc
        loop.append(-(c @ p)[0, 0])
    loop = np.array(loop)
    cross = np.where(np.diff(np.sign(np.abs(loop) - 1)))[0]
    i = cross[-1]
    return oms[i], (np.degrees(np.angle(loop[i])) + 360) % 360 - 180


def main():
    for name, kp, kd in LAWS:
        tau = critical(kp, kd, 0.001, 0.5, lambda a, b, t: spectral_radius(a, b, tau_s=t))
        mass = critical(kp, kd, 1.0, 4.0, lambda a, b, m: spectral_radius(a, b, gain=1 / m, lateral=True))
        wz, pmz = phase_margin_deg(kp, kd, tau_s=0.08)
        wxy, pmxy = phase_margin_deg(kp, kd, gain=1 / 1.85, lateral=True)
        print(f"{name}: critical lag {tau * 1e3:.1f} ms, critical mass x{mass:.2f}; "
              f"PM z at 80 ms {pmz:+.1f} deg at {wz:.2f} rad/s; PM x/y at x1.85 {pmxy:+.1f} deg at {wxy:.2f} rad/s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
