#!/usr/bin/env python3
"""A straightforward scipy shooting of the drops in a scene list: the peer
that elastocap's timings are compared with (docs/performance.md, "Side by
side with the peers"; issue 23).

Deliberately plain: each curve is one `solve_ivp(method="DOP853")` call at
rtol 1e-11 with a Python right-hand side, the shooting unknowns are found by
MINPACK's hybrid Powell method (`scipy.optimize.root`, finite-difference
Jacobian), and the drops of a list are solved one after another, each
starting from the previous one's answer (natural continuation). The first
drop of a list starts from the zero-gravity closed form (docs/theory.md §2),
solved at full gravity from there (and, should that fail, with gravity
switched on in four steps).

Equations (the paper, Appendix C with ERRATA item 1; lengths by r0,
tensions by the liquid's gamma; z up, the clamp at z = 0):
  meridian in arc length s:  r' = cos psi, z' = sin psi,
                             psi' = f0 + f1 (z - z0) - sin(psi) / r
  drop (2.19):        z0 = z_apex, f0 = -2 j beta,          f1 = j omega2
  wet membrane (2.23): z0 = z_c,   f0 = j (p - omega2 z_c) / T_wm, f1 = -j omega2 / T_wm
                       with p = 2 beta + omega2 z_apex (the pressure at z = 0)
  dry membrane (B3): the catenoid r sin(psi) = a sin(theta_dm)
  triple point (2.27), uniform T^m (5.13):
    T_wm = T^m + gamma_sl + gamma_sv, T_dm = T^m + 2 gamma_sv
    theta_k = -j theta_d + j arccos(c_k) (ERRATA 1)
  unknowns beta, s_d, z_apex, z_c, T^m, s_w; residuals: the wet end meets the
  drop's end (r and z), theta_wm as the closure asks, the catenoid reaches
  the clamp z(1) = 0, the volume (B4) and the pre-tension (3.15).
A rigid plane (`[substrate] rigid = true`): the Bashforth-Adams drop, unknowns
beta and s_d, residuals psi(s_d) = -j theta_Y and the volume.

    python scipy_shoot.py SCENE.toml...   # one JSON object on stdout
    python scipy_shoot.py --rtol 1e-7 SCENE.toml...   # looser (atol = rtol / 100)

The JSON has per drop the angles (deg), contact radius, apex height and the
number of shots, and the list's total solve time (`solve_ms` wall, `cpu_ms`,
after the imports and the reading of the files).
"""

import json
import math
import sys
import time
import tomllib

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq, root

RTOL = 1e-11
ATOL = 1e-13
# The first point off the axis: the leading terms of the series there are
# exact to O(S0^3) ~ 1e-15.
S0 = 1e-5


def meridian(z0, f0, f1, s_end):
    """Integrate a meridian from the axis at height z0 to arc length s_end.
    Returns [r, z, psi, area/(2 pi), volume by discs] at s_end."""

    def rhs(_s, y):
        r, z, psi = y[0], y[1], y[2]
        sn = math.sin(psi)
        return [
            math.cos(psi),
            sn,
            f0 + f1 * (z - z0) - sn / r,
            r,
            math.pi * r * r * sn,
        ]

    c1 = 0.5 * f0
    y0 = [S0, z0 + 0.5 * c1 * S0 * S0, c1 * S0, 0.5 * S0 * S0, math.pi * c1 * S0**4 / 4]
    sol = solve_ivp(rhs, (S0, s_end), y0, method="DOP853", rtol=RTOL, atol=ATOL)
    if sol.status != 0:
        raise ValueError(sol.message)
    return sol.y[:, -1]


class Membrane:
    """A drop on the pre-stretched I2 membrane (Appendix C)."""

    def __init__(self, scene):
        self.j = 1.0 if scene["kind"] == "sessile" else -1.0
        self.volume = scene["drop"]["volume"]
        self.t0 = scene["membrane"]["pretension"]
        surf = scene.get("surface", {})
        self.gsv = surf.get("gamma_sv", 0.0)
        if "young_angle_deg" in surf:
            self.gsl = self.gsv - math.cos(math.radians(surf["young_angle_deg"]))  # (6.1)
        else:
            self.gsl = surf.get("gamma_sl", 0.0)
        self.omega2 = scene.get("gravity", {}).get("omega2", 0.0)

    def shape(self, x, omega2):
        j = self.j
        beta, s_d, z_apex, z_c, t_m, s_w = x
        t_wm = t_m + self.gsl + self.gsv
        t_dm = t_m + 2.0 * self.gsv
        d = meridian(z_apex, -2.0 * j * beta, j * omega2, s_d)
        a, z_t, theta_d = d[0], d[1], -j * d[2]
        p = 2.0 * beta + omega2 * z_apex
        w = meridian(z_c, j * (p - omega2 * z_c) / t_wm, -j * omega2 / t_wm, s_w)
        c_wm = (t_dm**2 - t_wm**2 - 1.0) / (2.0 * t_wm)
        c_dm = (t_dm**2 + 1.0 - t_wm**2) / (2.0 * t_dm)
        theta_wm_closure = -j * theta_d + j * math.acos(c_wm)
        theta_dm = -j * theta_d + j * math.acos(c_dm)
        # the dry catenoid (B3) from (a, z_t) at theta_dm
        c, q = a * math.sin(theta_dm), a * math.cos(theta_dm)
        root1 = math.sqrt(1.0 - c * c)
        z_clamp = z_t + c * math.log((1.0 + root1) / (a + q))
        omega_dm = 0.5 * (root1 + c * c * math.log(1.0 + root1)) - 0.5 * (
            a * q + c * c * math.log(a + q)
        )
        volume = j * (w[4] - d[4])  # (B4)
        t0 = 1.0 / (2.0 * w[3] / t_m + 2.0 * omega_dm / t_m) + 2.0 * self.gsv  # (3.15)
        return {
            "residual": [
                w[1] - z_t,
                w[2] - theta_wm_closure,
                z_clamp,
                (volume - self.volume) / self.volume,
                (t0 - self.t0) / self.t0,
                w[0] - a,
            ],
            "theta_d_deg": math.degrees(theta_d),
            "theta_wm_deg": math.degrees(w[2]),
            "theta_dm_deg": math.degrees(theta_dm),
            "contact_radius": a,
            "apex_height": z_apex,
            "apex_curvature": beta,
            "t_m": t_m,
        }

    def zero_gravity(self):
        """The closed form without gravity: spherical caps, flat dry membrane."""
        j, gsv, gsl, v = self.j, self.gsv, self.gsl, self.volume
        t0m = self.t0 - 2.0 * gsv

        def caps(t_m):
            t_wm, t_dm = t_m + gsv + gsl, t_m + 2.0 * gsv
            c = (t_dm**2 + 1.0 - t_wm**2) / (2.0 * t_dm)  # theta_dm = 0 in (2.27)
            theta_d = math.acos(c)
            theta_wm = math.atan2(j * math.sin(theta_d), t_dm - c)
            f = lambda th: (1 - math.cos(th)) ** 2 * (2 + math.cos(th)) / (3 * math.sin(th) ** 3)
            a = (v / (math.pi * (f(theta_d) + f(abs(theta_wm))))) ** (1.0 / 3.0)
            return theta_d, theta_wm, a

        def g(t_m):  # (3.15) for two caps and a flat dry membrane
            _, theta_wm, a = caps(t_m)
            return t_m - t0m * (1.0 + (a * math.tan(0.5 * theta_wm)) ** 2)

        t_m = brentq(g, t0m, 10.0 * t0m + 10.0, xtol=1e-15)
        theta_d, theta_wm, a = caps(t_m)
        beta = math.sin(theta_d) / a
        s_w = a * theta_wm / math.sin(theta_wm) if abs(theta_wm) > 1e-8 else a
        return [
            beta,
            theta_d / beta,
            j * a * math.tan(0.5 * theta_d),
            -a * math.tan(0.5 * theta_wm),
            t_m,
            s_w,
        ]


class Rigid:
    """A drop on a rigid plane with Young's angle (Bashforth-Adams)."""

    def __init__(self, scene):
        self.j = 1.0 if scene["kind"] == "sessile" else -1.0
        self.volume = scene["drop"]["volume"]
        self.theta = math.radians(scene["surface"]["young_angle_deg"])
        self.omega2 = scene.get("gravity", {}).get("omega2", 0.0)

    def shape(self, x, omega2):
        j = self.j
        beta, s_d = x
        d = meridian(0.0, -2.0 * j * beta, j * omega2, s_d)
        return {
            "residual": [d[2] + j * self.theta, (-j * d[4] - self.volume) / self.volume],
            "theta_d_deg": -j * math.degrees(d[2]),
            "contact_radius": d[0],
            "apex_height": abs(d[1]),
            "apex_curvature": beta,
        }

    def zero_gravity(self):
        th = self.theta
        f = (1 - math.cos(th)) ** 2 * (2 + math.cos(th)) / (3 * math.sin(th) ** 3)
        a = (self.volume / (math.pi * f)) ** (1.0 / 3.0)
        beta = math.sin(th) / a
        return [beta, th / beta]


def solve(system, x0, omega2):
    sol = root(lambda x: system.shape(x, omega2)["residual"], x0, method="hybr", tol=min(1e-13, RTOL))
    out = system.shape(sol.x, omega2)
    res = max(abs(r) for r in out["residual"])
    if not res < max(1e-9, 100 * RTOL):
        raise RuntimeError(f"no convergence at omega2 = {omega2}: {sol.message} (residual {res:.2e})")
    return sol.x, out, sol.nfev


def family(scene):
    return (
        scene["kind"],
        bool(scene.get("substrate", {}).get("rigid", False)),
        json.dumps(scene.get("membrane"), sort_keys=True),
        json.dumps(scene.get("surface"), sort_keys=True),
        json.dumps(scene.get("gravity"), sort_keys=True),
    )


def main(paths):
    global RTOL, ATOL
    if paths[:1] == ["--rtol"]:
        RTOL = float(paths[1])
        ATOL = RTOL / 100
        paths = paths[2:]
    scenes = []
    for path in paths:
        with open(path, "rb") as f:
            scenes.append((path, tomllib.load(f)))
    start, cpu = time.perf_counter(), time.process_time()
    drops, prev, x = [], None, None
    for path, scene in scenes:
        rigid = scene.get("substrate", {}).get("rigid", False)
        system = Rigid(scene) if rigid else Membrane(scene)
        nfev = 0
        if prev != family(scene):
            # a new family: from the zero-gravity closed form
            x0 = system.zero_gravity()
            try:
                x, out, nfev = solve(system, x0, system.omega2)
            except (RuntimeError, ValueError):
                x = x0
                for w in np.linspace(0.0, system.omega2, 5)[1:]:
                    x, out, n = solve(system, x, w)
                    nfev += n
        else:
            x, out, n = solve(system, x, system.omega2)
            nfev += n
        prev = family(scene)
        out.pop("residual")
        out.update(scene=path, volume=system.volume, shots=nfev)
        drops.append(out)
    ms = 1e3 * (time.perf_counter() - start)
    cpu_ms = 1e3 * (time.process_time() - cpu)
    json.dump(
        {
            "peer": "scipy solve_ivp DOP853 + root(hybr)",
            "rtol": RTOL,
            "atol": ATOL,
            "solve_ms": ms,
            "cpu_ms": cpu_ms,
            "drops": drops,
        },
        sys.stdout,
        indent=1,
    )
    print()


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit("usage: scipy_shoot.py SCENE.toml...")
    main(sys.argv[1:])
