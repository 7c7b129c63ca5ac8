"""The paper's compensator (step 1, eq. 14's damping, step 2's pre-takeoff couple) written
in Python as a hopslope.Controller, for planar scenarios: the arithmetic of
core/src/compensator.cpp and core/include/hopslope/detail/compensator_lane.hpp operation for
operation, in the same order, on Python floats (IEEE doubles, as the C++ built with
-ffp-contract=off), the leg angle through hopslope.leg_atan2. With its defaults it gives the
built-in compensator's runs bit for bit (python/tests/test_env.py checks the drift on every
engine); two per-flight knobs on top of it are what hopslope.env's per-hop decisions set:

- ``touchdown_offset_deg``: added to the touchdown angle eq. (11) plans for a flight;
- ``couple_gain``: multiplies step 2's pre-takeoff couple (eq. 13) of the stance that follows.

Override ``on_flight_start(obs)`` to change them at each flight's start (the run's start,
when in flight, and every liftoff), before the flight is planned.
"""

import math

from . import Controller, leg_atan2


def _deg_to_rad(deg):
    return deg * math.pi / 180.0


class PaperCompensator(Controller):
    """The compensator in mode `mode` (none | step1 | damping | both; default the
    scenario's) with the scenario's settings and beliefs, at its control_rate_hz."""

    name = "paper_py"

    def __init__(self, scenario, mode=None):
        p = scenario.params
        if p["slope_heading_deg"] != 0.0 or p["tilt_azimuth_deg"] != 0.0 or p["scene_3d"] != 0.0:
            raise ValueError("scenario: PaperCompensator is the planar law (slope_heading_deg = tilt_azimuth_deg = scene_3d = 0)")
        if p["slope_estimator"] != 0.0:
            raise ValueError("slope_estimator: PaperCompensator has no slope estimator (set it to 0)")
        mode = p["control"] if mode is None else mode
        parts = {"none": (False, False, False), "step1": (True, False, False), "damping": (False, True, False),
                 "both": (True, True, True)}
        if mode not in parts:
            raise ValueError(f"mode: must be none | step1 | damping | both (got {mode!r})")
        self.mode = mode
        self.flight_on, self.stance_on, self.window_on = parts[mode]
        self.rate_hz = p["control_rate_hz"]
        mb = p["assumed_body_mass_kg"] if p["assumed_body_mass_kg"] > 0.0 else p["body_mass_kg"]
        mf = p["assumed_foot_mass_kg"] if p["assumed_foot_mass_kg"] > 0.0 else p["foot_mass_kg"]
        k = p["assumed_spring_k_N_per_m"] if p["assumed_spring_k_N_per_m"] > 0.0 else p["spring_k_N_per_m"]
        self.mb, self.mf, self.k = mb, mf, k
        self.m = mb + mf
        self.mu = mb * mf / (mb + mf)
        self.foot_radius = p["foot_radius_m"]
        self.d0 = p["rest_length_m"]
        self.g = p["gravity_m_s2"]
        self.max_force = p["max_force_N"]
        self.arrive_early = p["arrive_early_s"]
        self.min_horizon = p["min_horizon_s"]
        self.servo_time = p["servo_time_s"]
        self.gamma = p["gamma_kg_per_s"]
        self.window = p["stance_window_s"]
        self.friction_c = p["friction_use"] * p["assumed_mu"]
        self.alpha_d = _deg_to_rad(p["touchdown_angle_deg"])
        self.flight_weight = p["eq11_flight_weight"]
        self.sticking = p["impact_model"] == "sticking"
        self.restitution = p["restitution"]
        phi = _deg_to_rad(p["slope_deg"] + p["assumed_slope_error_deg"])
        sp, cp = math.sin(phi), math.cos(phi)
        self.nx, self.ny, self.nz = -sp * 1.0, -sp * 0.0, cp      # Slope::from_degrees, heading 0
        self.tx, self.ty, self.tz = cp * 1.0, cp * 0.0, sp
        self.fall_nx, self.fall_nz = -math.sin(phi), math.cos(phi)  # fall_line_normal
        self.gn = self.g * cp
        self.bounce_max = 0.25 * math.pi * math.sqrt(mb / k)
        self.touchdown_offset_deg = 0.0
        self.couple_gain = 1.0
        self.reset()

    def reset(self):
        self.started = False
        self.in_contact = False
        self.in_stance = False
        self.contact_start = 0.0
        self.alpha_target = 0.0
        self.ab_a = 0.0
        self.touchdown_time = 0.0
        self.window_started = False
        self.pre_couple = 0.0
        kk = 1e-12 if self.k < 1e-12 else self.k
        self.predicted_stance = math.pi * math.sqrt(self.mb / kk)
        self.flights = 0

    def on_flight_start(self, obs):
        """Called at each flight's start, before it is planned: set touchdown_offset_deg and
        couple_gain here. Does nothing by default."""

    def _flight_time(self, s):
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
        return t if 0.0 < t else 0.0

    def _begin_flight(self, obs, s):
        self.on_flight_start(obs)
        self.flights += 1
        bpx, bpy, bpz, bvx, bvy, bvz, fpx, fpy, fpz, fvx, fvy, fvz = s
        alpha0 = leg_atan2(bpx - fpx, bpz - fpz)
        tf = self._flight_time(s)
        t_flight = self.min_horizon if tf < self.min_horizon else tf
        vx = (self.mb * bvx + self.mf * fvx) / self.m
        vz = (self.mb * bvz + self.mf * fvz) / self.m
        vtd_x, vtd_z = vx, vz + -self.g * t_flight
        a = self.alpha_d
        ex, ez = math.sin(a), math.cos(a)
        dex, dez = math.cos(a), -math.sin(a)
        if self.sticking:
            A = (ez * vtd_x - ex * vtd_z) / self.d0
            B = (dez * vtd_x - dex * vtd_z) / self.d0
        else:
            nx, nz = self.fall_nx, self.fall_nz
            vn = nx * vtd_x + nz * vtd_z
            A = (1.0 + self.restitution) * vn * (ez * nx - ex * nz) / self.d0
            B = (1.0 + self.restitution) * vn * (dez * nx - dex * nz) / self.d0
        self.ab_a = A
        t_eff = t_flight / self.flight_weight if self.flight_weight > 0.0 else 1e300
        inv_t = 1.0 / (1e-9 if t_eff < 1e-9 else t_eff)
        self.alpha_target = a if not (B > 0.0) else (a * B - A + alpha0 * inv_t) / (B + inv_t)
        if self.touchdown_offset_deg != 0.0:
            self.alpha_target = self.alpha_target + _deg_to_rad(self.touchdown_offset_deg)

    def _limit(self, fx, fy, fz):
        mag = math.sqrt((fx * fx + fy * fy) + fz * fz)
        if mag > self.max_force and mag > 0.0:
            shrink = self.max_force / mag
            return (fx * shrink, fy * shrink, fz * shrink)
        return (fx, fy, fz)

    def command(self, obs):
        if self.mode == "none":
            return (0.0, 0.0, 0.0)
        t = obs.time_s
        contact = obs.stance
        s = obs.state
        first = not self.started
        # The hop cycle (HopCycle::update) and Compensator::control_tick's events.
        if first:
            self.started = True
            self.in_contact = contact
            if contact:
                self.contact_start = t
        elif contact and not self.in_contact:                        # touchdown
            self.in_contact = True
            self.contact_start = t
            self.touchdown_time = t
            self.window_started = False
            self.pre_couple = 0.0
        elif not contact and self.in_contact:
            self.in_contact = False
            last_contact = t - self.contact_start
            if self.in_stance or last_contact >= self.bounce_max:     # liftoff
                self.in_stance = False
                self.predicted_stance = last_contact
                self._begin_flight(obs, s)
            else:                                                      # bounce
                self.window_started = False
                self.pre_couple = 0.0
        elif contact and not self.in_stance and t - self.contact_start >= self.bounce_max:
            self.in_stance = True                                      # loaded
        if first:
            if self.in_contact:
                self.touchdown_time = t
            else:
                self._begin_flight(obs, s)
        bpx, bpy, bpz, bvx, bvy, bvz, fpx, fpy, fpz, fvx, fvy, fvz = s
        if not self.in_contact:
            if not self.flight_on:
                return (0.0, 0.0, 0.0)
            ft = self._flight_time(s) - self.arrive_early
            t_rem = self.min_horizon if ft < self.min_horizon else ft
            dx, dz = bpx - fpx, bpz - fpz
            angle = leg_atan2(dx, dz)
            ddx, ddz = bvx - fvx, bvz - fvz
            d2 = dx * dx + dz * dz
            length = math.sqrt(d2)
            omega = (self.alpha_target - angle) / t_rem
            inertia = self.mu * d2
            rate = (dz * ddx - dx * ddz) / d2
            couple = inertia * (omega - rate) / self.servo_time
            return self._limit((couple / length) * (dz / length), 0.0, (couple / length) * (-dx / length))
        if not self.stance_on:
            return (0.0, 0.0, 0.0)
        dx, dz = bpx - fpx, bpz - fpz
        if self.window_on:
            since_td = t - self.touchdown_time
            if not self.window_started and since_td >= self.predicted_stance - self.window:
                self.window_started = True
                ddx, ddz = bvx - fvx, bvz - fvz
                l_now = self.mu * (dz * ddx - dx * ddz)
                inertia0 = self.mu * self.d0 * self.d0
                dl_impact = inertia0 * self.ab_a
                self.pre_couple = (-l_now - dl_impact) / self.window
                if self.couple_gain != 1.0:
                    self.pre_couple = self.pre_couple * self.couple_gain
        # stance_push_lanes: eq. (14), plus step 2's couple across the leg in its window.
        gx = -self.gamma * bvx
        if self.window_on and self.window_started:
            length = math.sqrt(dx * dx + dz * dz)
            px = (self.pre_couple / length) * (dz / length)
            pz = (self.pre_couple / length) * (-dx / length)
            fx, fy, fz = gx + px, 0.0 + 0.0, 0.0 + pz
        else:
            fx, fy, fz = gx, 0.0, 0.0
        # within_friction_cone, planar: cone_terms_lanes and cone_scale_lanes.
        dy = bpy - fpy
        ln = math.sqrt((dx * dx + dy * dy) + dz * dz)
        if ln > 0.0:
            scale = (-self.k * (ln - self.d0)) / ln
            sbx, sby, sbz = scale * dx, scale * dy, scale * dz
        else:
            sbx, sby, sbz = 0.0, 0.0, 0.0
        f0x = self.mf * 0.0 + (-sbx - 0.0)
        f0y = self.mf * 0.0 + (-sby - 0.0)
        f0z = self.mf * -self.g + (-sbz - 0.0)
        n0 = -((self.nx * f0x + self.ny * f0y) + self.nz * f0z)
        t0 = (self.tx * f0x + self.ty * f0y) + self.tz * f0z
        a = (self.nx * fx + self.ny * fy) + self.nz * fz
        b = (self.tx * fx + self.ty * fy) + self.tz * fz
        c = self.friction_c
        ps0, ps1 = t0 - c * n0, -t0 - c * n0
        qs0, qs1 = -b - c * a, b - c * a
        kk = 1.0
        if qs0 > 0.0:
            x = -ps0 / qs0
            kk = x if x < 1.0 else 1.0
        if qs1 > 0.0:
            x = -ps1 / qs1
            kk = x if x < kk else kk
        if ps0 > 0.0 or ps1 > 0.0:
            kk = 0.0
        return self._limit(kk * fx, kk * fy, kk * fz)
