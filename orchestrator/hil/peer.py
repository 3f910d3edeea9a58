"""A MAVLink autopilot that flies the thesis' Chapter 3 controller, for the MavlinkBridge FMU (tests, and users
without PX4): ``python -m orchestrator.hil.peer --connect tcp:127.0.0.1:4560``.

It connects to the bridge (``--connect``, pymavlink connection syntax: the bridge's ``tcpin:...`` is our
``tcp:...``, its ``udpout:H:P`` our ``udpin:H:P``) and answers every HIL_SENSOR with one HIL_ACTUATOR_CONTROLS
stamped with the sensor's time_usec (lockstep flag set, mode armed | HIL). Estimation: none; it flies on the
true state it is given: position, velocity and attitude from the bridge's ODOMETRY (set the bridge's
``odometry_rate`` to its step rate; float32, as MAVLink carries it), body rates from HIL_SENSOR's gyro. Until the
first ODOMETRY arrives it answers disarmed (the bridge then holds its idle_throttle).

Control, the model math of fmus.models with the Section 3.4 parameters by default: the hover reference
(references.Hover), the body-frame nested saturation (3.6) with mapping (3.10) and smooth saturation (3.18),
Table 3.3 (outer_loop), the Section 3.4 PD with feed-forward k_eta = 4, k_omega = 1.2 (attitude_pid), and the
inverse mixer (2.7) (rotors) to rotor thrusts f_i, sent as u_i = f_i / (c_f Omega_max^2) (hil_sensors; rotor i
on controls[i-1], PX4's quad-x numbering). Each sensor message first advances the controllers' integrators over
the time since the last one, then computes the outputs from the new state, as the OuterLoop and
AttitudeController FMUs do on their steps.

It sends a HEARTBEAT every second until the bridge's first message arrives (a UDP bridge that is not bound yet
loses the first ones; PX4's simulator_mavlink likewise retries its connection), for at most
``--connect-timeout`` seconds. It exits 0 when the bridge closes the connection (the run ended), 1 when nothing
arrives for ``--idle-timeout`` seconds or the connection fails, 2 on bad arguments.
"""
from __future__ import annotations

import argparse
import math
import sys
import time

import numpy as np

from fmus.models.attitude_pid import AttitudePid
from fmus.models.hil_sensors import throttle_for_thrust
from fmus.models.mavlink_hil import ARMED
from fmus.models.mavlink_link import WAIT_MAX_S, LinkError, MavlinkLink
from fmus.models.outer_loop import OuterLoopInputs, make_controller
from fmus.models.references import Hover
from fmus.models.rigid_body import euler_from_rotation, euler_rates, rotation_from_quaternion
from fmus.models.rotors import Rotors

HIL_ENABLED = 32  # MAV_MODE_FLAG_HIL_ENABLED
LOCKSTEP = 1  # HIL_ACTUATOR_CONTROLS.flags bit 0
_M2 = 3.8163  # Table 3.3 (b = 0.1613, L = 0.99 M; see scenarios/chapter3/section_3_4_hover.yaml)


class Chapter3Autopilot:
    """Reference, outer loop, inner loop and mixer of Chapter 3 on the state the bridge reports."""

    def __init__(self, *, point=(0.0, 0.0, -1.2), yaw=math.radians(17.0), mass=1.6, g=9.8, inertia=(0.03, 0.03, 0.05),
                 arm_length=0.25, thrust_coefficient=8.5e-6, torque_ratio=0.016, rotor_speed_max=1000.0,
                 k1=0.9, k2=0.8, k_eta=4.0, k_omega=1.2):
        self.reference = Hover(point, yaw=yaw)
        m1 = 0.1613 * 0.99 * _M2
        self.outer = make_controller("body_nested", gains=[[k1] * 3, [k2] * 3], M=[[m1] * 3, [_M2] * 3],
                                     L=[[0.99 * m1] * 3, [0.99 * _M2] * 3], saturation="smooth", mass=mass, g=g)
        self.inner = AttitudePid([k_eta] * 3, [0.0] * 3, [k_omega] * 3, inertia, "pd_feedforward")
        self.rotors = Rotors(arm_length, thrust_coefficient, torque_ratio)
        self.c_f, self.speed_max = thrust_coefficient, rotor_speed_max
        self.last_time: float | None = None

    def controls(self, t: float, p, v, q_wxyz, omega) -> list:
        """Normalized thrusts u_1..u_4 for the state at time t [s]."""
        eta = euler_from_rotation(rotation_from_quaternion(np.asarray(q_wxyz, dtype=float)))
        ref = self.reference.sample(t)
        psi_dot = euler_rates(eta[0], eta[1], omega)[2]  # (2.8)
        x = OuterLoopInputs(p=np.asarray(p, dtype=float), v=np.asarray(v, dtype=float), eta=eta,
                            omega=np.asarray(omega, dtype=float), psi_dot=psi_dot, p_d=ref.p, v_d=ref.v,
                            a_d=ref.a, psi_d=ref.psi)
        if self.last_time is not None and t > self.last_time:
            self.outer.step(t - self.last_time, x)
        out = self.outer.output(x)
        eta_d = [out.phi_d, out.theta_d, out.psi_d]
        eta_d_dot, eta_d_ddot = [0.0, 0.0, ref.psi_dot], [0.0, 0.0, ref.psi_ddot]
        if self.last_time is not None and t > self.last_time:
            self.inner.advance(t - self.last_time, eta, omega, eta_d, eta_d_dot)
        self.last_time = t
        tau = self.inner.torque(eta, omega, eta_d, eta_d_dot, eta_d_ddot)
        speeds = self.rotors.speeds_for_floats(out.T, *tau)  # inverse mixer (2.7)
        # a motor output is within [0, 1], as PX4's mixer saturates it (the bridge refuses others)
        return [min(max(throttle_for_thrust(self.c_f * s * s, self.c_f, self.speed_max), 0.0), 1.0) for s in speeds]


HEARTBEAT_PERIOD_S = 1.0


def greet(link: MavlinkLink, connect_timeout: float) -> list:
    """Send HEARTBEATs every second until the bridge's first messages arrive (returned); a LinkError naming the
    bridge after ``connect_timeout`` seconds."""
    d = link.dialect
    deadline = time.monotonic() + connect_timeout
    while True:
        try:
            link.mav.heartbeat_send(d.MAV_TYPE_QUADROTOR, d.MAV_AUTOPILOT_GENERIC, ARMED | HIL_ENABLED, 0,
                                    d.MAV_STATE_ACTIVE)
            messages = link.receive(min(deadline, time.monotonic() + HEARTBEAT_PERIOD_S))
        except LinkError as exc:
            if link.kind.startswith("tcp"):
                raise
            # connected UDP: ICMP port unreachable, the bridge has not bound its port yet; try again
            time.sleep(min(HEARTBEAT_PERIOD_S, max(deadline - time.monotonic(), 0.0)))
            messages, last = [], exc
        else:
            last = None
        if messages:
            return messages
        if time.monotonic() >= deadline:
            why = f" ({last})" if last is not None else ""
            raise LinkError(f"{link.connection}: no message from the bridge within {connect_timeout:g} s of "
                            f"heartbeats{why}: is the run started, with a connection that is the peer of ours?")


def serve(link: MavlinkLink, autopilot: Chapter3Autopilot, idle_timeout: float, first=()) -> int:
    """Answer HIL_SENSOR messages (``first``: those already received) until the bridge closes the link (0) or
    stays silent for idle_timeout (1)."""
    mav = link.mav
    pose = None
    pending = list(first)
    while True:
        try:
            messages, pending = (pending, []) if pending else (link.receive(time.monotonic() + idle_timeout), [])
        except LinkError as exc:
            if "closed the connection" in str(exc):
                return 0
            print(f"hil_peer: {exc}", file=sys.stderr)
            return 1
        if not messages:
            print(f"hil_peer: nothing from the bridge at {link.connection} for {idle_timeout:g} s", file=sys.stderr)
            return 1
        for msg in messages:
            kind = msg.get_type()
            if kind == "ODOMETRY":
                pose = ((msg.x, msg.y, msg.z), (msg.vx, msg.vy, msg.vz), tuple(msg.q))
            elif kind == "HIL_SENSOR":
                omega = (msg.xgyro, msg.ygyro, msg.zgyro)
                if pose is None:
                    controls, mode = [0.0] * 4, HIL_ENABLED
                else:
                    controls, mode = autopilot.controls(msg.time_usec * 1e-6, pose[0], pose[1], pose[2], omega), \
                        ARMED | HIL_ENABLED
                mav.hil_actuator_controls_send(msg.time_usec, controls + [0.0] * 12, mode, LOCKSTEP)


def _triple(text: str) -> tuple:
    values = tuple(float(a) for a in text.split(","))
    if len(values) != 3:
        raise argparse.ArgumentTypeError(f"expected three comma-separated numbers, got {text!r}")
    return values


def _seconds(text: str) -> float:
    """A wait in seconds: positive and at most WAIT_MAX_S (a longer one would overflow select())."""
    value = float(text)
    if not 0.0 < value <= WAIT_MAX_S:
        raise argparse.ArgumentTypeError(f"expected seconds in (0, {WAIT_MAX_S:g}], got {text!r}")
    return value


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m orchestrator.hil.peer", description=__doc__.split("\n\n")[0])
    parser.add_argument("--connect", required=True, help="tcp:HOST:PORT | udpin:HOST:PORT | ... (the bridge's peer)")
    parser.add_argument("--point", type=_triple, default=(0.0, 0.0, -1.2), help="hover point p_d in NED [m]")
    parser.add_argument("--yaw", type=float, default=17.0, help="psi_d [deg]")
    parser.add_argument("--mass", type=float, default=1.6)
    parser.add_argument("--arm-length", type=float, default=0.25)
    parser.add_argument("--thrust-coefficient", type=float, default=8.5e-6)
    parser.add_argument("--torque-ratio", type=float, default=0.016)
    parser.add_argument("--rotor-speed-max", type=float, default=1000.0, help="the bridge's rotor_speed_max")
    parser.add_argument("--connect-timeout", type=_seconds, default=30.0, help="wait for the bridge [s]")
    parser.add_argument("--idle-timeout", type=_seconds, default=60.0, help="exit 1 after this long without a message")
    args = parser.parse_args(argv)
    try:
        link = MavlinkLink(args.connect, 1, 1, peer_name="the bridge")  # the autopilot's usual MAVLink address
    except (ValueError, LinkError) as exc:
        parser.error(str(exc))
    autopilot = Chapter3Autopilot(point=args.point, yaw=math.radians(args.yaw), mass=args.mass,
                                  arm_length=args.arm_length, thrust_coefficient=args.thrust_coefficient,
                                  torque_ratio=args.torque_ratio, rotor_speed_max=args.rotor_speed_max)
    try:
        link.open(args.connect_timeout)
        # the first datagram tells a udpin bridge where we are; a TCP bridge just sees an autopilot's heartbeat
        first = greet(link, args.connect_timeout)
    except LinkError as exc:
        print(f"hil_peer: {exc}", file=sys.stderr)
        link.close()
        return 1
    try:
        return serve(link, autopilot, args.idle_timeout, first)
    finally:
        link.close()


if __name__ == "__main__":
    sys.exit(main())
