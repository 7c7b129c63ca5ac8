#!/usr/bin/env python3
"""The paper's step 1 (eqs. 6-11: plan the touchdown angle at liftoff, servo the leg to it
in flight) written again in Python as a hopslope.Controller, for a planar scenario, and run
beside the built-in compensator's step 1 on every engine: the drifts agree to 1e-12 m.

It is the compensator's arithmetic (core/src/compensator.cpp and the per-sample functions
of core/include/hopslope/detail/compensator_lane.hpp) operation for operation, in the same
order, on Python floats (IEEE doubles, as the C++ with -ffp-contract=off); the leg angle
uses hopslope.leg_atan2, the project's own atan2.

    PYTHONPATH=<prefix>/lib/python3/dist-packages python3 step1_controller.py [--engines core,ode] [--duration S]
"""
import argparse
import math
import sys

import hopslope


def deg_to_rad(deg):
    return deg * math.pi / 180.0


class Step1(hopslope.Controller):
    """Step 1 of the paper's compensator for a planar scenario (slope_heading_deg = 0),
    called every sample (rate_hz = 0), with the compensator's beliefs (assumed_* settings)
    and its hop cycle (touchdown, bounce, liftoff)."""

    rate_hz = 0.0

    def __init__(self, scenario):
        super().__init__()
        p = scenario.params
        if p["slope_heading_deg"] != 0.0 or p["tilt_azimuth_deg"] != 0.0 or p["scene_3d"] != 0.0:
            raise ValueError("scenario: Step1 is the planar law (slope_heading_deg = tilt_azimuth_deg = scene_3d = 0)")
        mb = p["assumed_body_mass_kg"] if p["assumed_body_mass_kg"] > 0.0 else p["body_mass_kg"]
        mf = p["assumed_foot_mass_kg"] if p["assumed_foot_mass_kg"] > 0.0 else p["foot_mass_kg"]
        k = p["assumed_spring_k_N_per_m"] if p["assumed_spring_k_N_per_m"] > 0.0 else p["spring_k_N_per_m"]
        self.mb, self.mf = mb, mf
        self.m = mb + mf
        self.mu = mb * mf / (mb + mf)                       # reduced_mass_kg
        self.foot_radius = p["foot_radius_m"]
        self.rest_length = p["rest_length_m"]
        self.g = p["gravity_m_s2"]
        self.max_force = p["max_force_N"]
        self.arrive_early = p["arrive_early_s"]
        self.min_horizon = p["min_horizon_s"]
        self.servo_time = p["servo_time_s"]
        self.alpha_d = deg_to_rad(p["touchdown_angle_deg"])
        self.flight_weight = p["eq11_flight_weight"]
        self.sticking = p["impact_model"] == "sticking"
        self.restitution = p["restitution"]
        # The believed slope (Slope::from_degrees at heading 0): n = (-sin phi * 1, -sin phi * 0, cos phi).
        phi = deg_to_rad(p["slope_deg"] + p["assumed_slope_error_deg"])
        sp, cp = math.sin(phi), math.cos(phi)
        self.nx, self.ny, self.nz = -sp * 1.0, -sp * 0.0, cp
        self.fall_nx, self.fall_nz = -math.sin(phi), math.cos(phi)  # fall_line_normal
        self.gn = self.g * cp                                 # gravity_normal_m_s2 = g * n_z
        # The hop cycle's bounce time: a quarter of the believed body's half-period on the spring.
        self.bounce_max = 0.25 * math.pi * math.sqrt(mb / k)
        self.reset()

    def reset(self):
        self.started = False
        self.in_contact = False
        self.in_stance = False
        self.contact_start = 0.0
        self.alpha_target = 0.0
        self.flights = 0

    def flight_time(self, s):
        """lanes::flight_time_lanes: time until the foot reaches the slope on a ballistic arc
        at the centre of mass's velocity (0 if that arc does not leave the surface)."""
        bpx, bpy, bpz, bvx, bvy, bvz, fpx, fpy, fpz, fvx, fvy, fvz = s
        c0 = ((self.nx * fpx + self.ny * fpy) + self.nz * fpz) - self.foot_radius
        vcx = (self.mb * bvx + self.mf * fvx) / self.m
        vcy = (self.mb * bvy + self.mf * fvy) / self.m
        vcz = (self.mb * bvz + self.mf * fvz) / self.m
        vn = (self.nx * vcx + self.ny * vcy) + self.nz * vcz
        disc = vn * vn + 2.0 * self.gn * c0
        if disc <= 0.0:
            return 0.0
        t = (vn + math.sqrt(disc)) / self.gn
        return t if 0.0 < t else 0.0  # vmax(0, t) = (0 < t) ? t : 0

    def begin_flight(self, s):
        """Compensator::begin_flight: eq. (11)'s touchdown angle for the flight starting now."""
        self.flights += 1
        bpx, bpy, bpz, bvx, bvy, bvz, fpx, fpy, fpz, fvx, fvy, fvz = s
        alpha0 = hopslope.leg_atan2(bpx - fpx, bpz - fpz)
        tf = self.flight_time(s)
        t_flight = self.min_horizon if tf < self.min_horizon else tf  # std::max(tf, min_horizon)
        vx = (self.mb * bvx + self.mf * fvx) / self.m                # com_vel, x and z
        vz = (self.mb * bvz + self.mf * fvz) / self.m
        vtd_x, vtd_z = vx, vz + -self.g * t_flight
        a = self.alpha_d
        ex, ez = math.sin(a), math.cos(a)
        dex, dez = math.cos(a), -math.sin(a)
        d0 = self.rest_length
        # cross(a, b) = a_z * b_x - a_x * b_z (Vec2 = (x, z))
        if self.sticking:
            A = (ez * vtd_x - ex * vtd_z) / d0
            B = (dez * vtd_x - dex * vtd_z) / d0
        else:
            nx, nz = self.fall_nx, self.fall_nz
            vn = nx * vtd_x + nz * vtd_z
            A = (1.0 + self.restitution) * vn * (ez * nx - ex * nz) / d0
            B = (1.0 + self.restitution) * vn * (dez * nx - dex * nz) / d0
        t_eff = t_flight / self.flight_weight if self.flight_weight > 0.0 else 1e300
        # touchdown_angle_eq11
        inv_t = 1.0 / (1e-9 if t_eff < 1e-9 else t_eff)
        if not (B > 0.0):
            self.alpha_target = a
        else:
            self.alpha_target = (a * B - A + alpha0 * inv_t) / (B + inv_t)

    def command(self, obs):
        t = obs.time_s
        contact = obs.stance
        s = obs.state  # (body x, y, z, body vx, vy, vz, foot x, y, z, foot vx, vy, vz)
        # The hop cycle (HopCycle::update): only what step 1 needs of it.
        first = not self.started
        if first:
            self.started = True
            self.in_contact = contact
            if contact:
                self.contact_start = t
        elif contact and not self.in_contact:
            self.in_contact = True
            self.contact_start = t
        elif not contact and self.in_contact:
            self.in_contact = False
            if self.in_stance or t - self.contact_start >= self.bounce_max:
                self.in_stance = False
                self.begin_flight(s)  # liftoff: plan the flight
            # else a bounce: the flight's plan goes on
        elif contact and not self.in_stance and t - self.contact_start >= self.bounce_max:
            self.in_stance = True
        if first and not self.in_contact:
            self.begin_flight(s)
        if self.in_contact:
            return (0.0, 0.0, 0.0)  # step 1 has no stance command
        # Compensator::flight_command, planar: flight_horizon_lanes and flight_servo_lanes.
        ft = self.flight_time(s) - self.arrive_early
        t_rem = self.min_horizon if ft < self.min_horizon else ft   # vmax(ft, min_horizon)
        bpx, bpy, bpz, bvx, bvy, bvz, fpx, fpy, fpz, fvx, fvy, fvz = s
        dx, dz = bpx - fpx, bpz - fpz
        angle = hopslope.leg_atan2(dx, dz)
        ddx, ddz = bvx - fvx, bvz - fvz
        d2 = dx * dx + dz * dz
        length = math.sqrt(d2)
        omega = (self.alpha_target - angle) / t_rem
        inertia = self.mu * d2
        rate = (dz * ddx - dx * ddz) / d2
        couple = inertia * (omega - rate) / self.servo_time
        fx, fy, fz = (couple / length) * (dz / length), 0.0, (couple / length) * (-dx / length)
        # limit_lanes: scaled down to max_force_N
        mag = math.sqrt((fx * fx + fy * fy) + fz * fz)
        if mag > self.max_force and mag > 0.0:
            shrink = self.max_force / mag
            fx, fy, fz = fx * shrink, fy * shrink, fz * shrink
        return (fx, fy, fz)

    def telemetry(self):
        return {"flights": self.flights, "last_alpha_target_deg": self.alpha_target * 180.0 / math.pi}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--engines", default=",".join(e["name"] for e in hopslope.engines()), help="comma-separated")
    ap.add_argument("--duration", type=float, default=3.0, help="simulated time per run, s (default 3)")
    ap.add_argument("--tilt", type=float, default=0.006, help="alpha0, deg (default 0.006)")
    args = ap.parse_args()
    sc = hopslope.Scenario("slope30").update({"tilt_deg": args.tilt, "duration_s": args.duration})
    worst = 0.0
    print(f"{'engine':8} {'C++ step1 drift (m)':>22} {'Python step1 drift (m)':>24} {'difference (m)':>15}")
    for engine in args.engines.split(","):
        cpp = hopslope.run(sc, engine, control="step1")
        py = hopslope.run(sc, engine, controller=Step1(sc))
        if cpp.drift_m is None or py.drift_m is None:
            print(f"{engine:8} C++ {cpp.status}, Python {py.status}: {py.status_reason}")
            worst = math.inf
            continue
        diff = abs(py.drift_m - cpp.drift_m)
        worst = max(worst, diff)
        print(f"{engine:8} {cpp.drift_m:22.15g} {py.drift_m:24.15g} {diff:15.3g}")
    print(f"largest difference: {worst:.3g} m (target 1e-12 m)")
    return 0 if worst <= 1e-12 else 1


if __name__ == "__main__":
    sys.exit(main())
