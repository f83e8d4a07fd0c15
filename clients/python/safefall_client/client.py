"""`Client`: one method per operation of the safefall API v1 (docs/api.md).

    from safefall_client import Client
    c = Client("http://127.0.0.1:8080")
    c.set_controller(support_action="lift_right")
    c.push(heading_deg=0, force_N=40, duration_s=0.2)
    r = c.trial(push={"heading_deg": 0, "force_N": 40, "duration_s": 0.2},
                controller={"support_action": "lift_right"})
    print(r.fall_heading_deg)

Arguments are the API's field names. A field you do not pass is not sent (the server keeps or
defaults it); `**extra` passes fields this client does not know yet unchecked. Wrong Python
types raise TypeError before anything is sent; the server's range checks come back as ApiError.
"""

import collections

from . import schemas as s
from .errors import ProtocolError, VersionMismatchError
from .record import UNSET, Record, check_value
from .transport import Transport

API_VERSION = "1"

# name -> (HTTP method, path, request body schema class or None, reply class or None).
# tests/test_contract.py checks this table and the method signatures against openapi.json.
Operation = collections.namedtuple("Operation", "method path request reply")
OPERATIONS = {
    "health": Operation("GET", "/health", None, s.Health),
    "model": Operation("GET", "/model", None, s.Model),
    "state": Operation("GET", "/state", None, s.Snapshot),
    "reset": Operation("POST", "/reset", s.Reset, s.Snapshot),
    "push": Operation("POST", "/push", s.LivePush, s.PushResult),
    "controller": Operation("GET", "/controller", None, s.ControllerConfig),
    "set_controller": Operation("PUT", "/controller", s.ControllerConfig, s.ControllerConfig),
    "objects": Operation("GET", "/objects", None, s.Objects),
    "set_objects": Operation("PUT", "/objects", s.Objects, s.Objects),
    "sim": Operation("POST", "/sim", s.SimCommand, s.SimStatus),
    "robot": Operation("GET", "/robot", None, s.RobotInfo),
    "estop": Operation("POST", "/robot/estop", s.Estop, s.EstopResult),
    "profile": Operation("GET", "/profile", None, s.Profile),
    "set_profile": Operation("PUT", "/profile", s.Profile, s.Profile),
    "trial": Operation("POST", "/trials", s.TrialRequest, s.TrialResult),
    "trials": Operation("GET", "/trials", None, s.TrialList),
    "get_trial": Operation("GET", "/trials/{id}", None, s.TrialResult),
    "openapi": Operation("GET", "/openapi.json", None, None),
    "subscribe": Operation("GET", "/ws", None, None),
}


def _body(cls, operation, fields, extra):
    """Build and type-check a request body from keyword arguments (UNSET ones dropped)."""
    given = {k: v for k, v in fields.items() if v is not UNSET}
    rec = cls(**given, extra=dict(extra))
    rec.validate(operation)
    return rec.to_dict()


class Client:
    """A safefall server at `url` (e.g. ``http://127.0.0.1:8080``). `token` is the
    server's ``--token`` (sent as ``Authorization: Bearer`` on POST/PUT and the WebSocket).
    `timeout` bounds every request except trials, which get `trial_timeout`."""

    def __init__(self, url="http://127.0.0.1:8080", token=None, timeout=10.0,
                 trial_timeout=120.0):
        self._t = Transport(url, token, timeout)
        check_value("trial_timeout", float, trial_timeout)
        self.trial_timeout = float(trial_timeout)

    @property
    def url(self):
        return self._t.base_url

    def __repr__(self):
        return f"Client({self.url!r})"

    def _call(self, name, body=None, path_args=None, query=None, timeout=None):
        op = OPERATIONS[name]
        path = op.path.format(**(path_args or {}))
        reply = self._t.request(op.method, path, body, query, timeout, operation=name)
        if op.reply is None:
            return reply
        if not isinstance(reply, dict):
            raise ProtocolError(f"{name}: expected a JSON object, got {type(reply).__name__}")
        return op.reply.from_dict(reply)

    # --- read-only -----------------------------------------------------------------------
    def health(self):
        """GET /health -> Health (ok, backend, profile, version, and any capability fields
        the server adds in `.extra`)."""
        return self._call("health")

    def capabilities(self):
        """What the live backend can do (Capabilities from GET /health; None from a server
        that does not report them)."""
        return self.health().capabilities

    def model(self):
        """GET /model -> Model (bodies, geoms, joints, objects of the scene)."""
        return self._call("model")

    def state(self):
        """GET /state -> the latest Snapshot."""
        return self._call("state")

    def openapi(self):
        """GET /openapi.json -> the server's OpenAPI document (dict)."""
        return self._call("openapi")

    def check_version(self):
        """Raise VersionMismatchError unless the server speaks API version API_VERSION."""
        got = str((self.openapi().get("info") or {}).get("version"))
        if got.split(".")[0] != API_VERSION:
            raise VersionMismatchError(f"server API version {got!r}, client speaks "
                                       f"{API_VERSION!r}")
        return got

    # --- a robot backend (serve --robot) --------------------------------------------------
    def robot(self):
        """GET /robot -> RobotInfo: the robot's link health (rate, latency, dropped frames),
        the bridge's safety state, hot joints, chest button, battery and estimated pose.
        `.robot` is None on the simulator."""
        return self._call("robot")

    def estop(self, **extra):
        """POST /robot/estop -> EstopResult: cuts the robot's stiffness at once (latched at the
        robot until reset()). On the simulator: ApiError conflict naming can_estop."""
        return self._call("estop", _body(s.Estop, "estop", {}, extra))

    # --- live robot ------------------------------------------------------------------------
    def reset(self, pose="stand", seed=UNSET, **extra):
        """POST /reset -> Snapshot. pose: stand | single_support_left | single_support_right."""
        return self._call("reset", _body(s.Reset, "reset", dict(pose=pose, seed=seed), extra))

    def push(self, heading_deg=UNSET, force_N=UNSET, duration_s=UNSET, *, kind=UNSET,
             speed_mps=UNSET, stroke_m=UNSET, body=UNSET, height_m=UNSET,
             release_on_trigger=UNSET, reset_first=UNSET, **extra):
        """POST /push -> PushResult (push_id, applied_at_s).

        heading_deg: direction the push goes toward (0 = from behind, +90 = toward the
        robot's right). kind "force" (default): force_N for duration_s. kind "actuator": a rod
        at speed_mps for at most stroke_m, out for duration_s. release_on_trigger ends it when the fall
        controller triggers; reset_first resets the robot into its pose before the push."""
        fields = dict(heading_deg=heading_deg, force_N=force_N, duration_s=duration_s,
                      kind=kind, speed_mps=speed_mps, stroke_m=stroke_m, body=body,
                      height_m=height_m, release_on_trigger=release_on_trigger,
                      reset_first=reset_first)
        return self._call("push", _body(s.LivePush, "push", fields, extra))

    def controller(self):
        """GET /controller -> ControllerConfig."""
        return self._call("controller")

    def set_controller(self, *, enabled=UNSET, support_action=UNSET, inertia_shaping=UNSET,
                       target_heading_deg=UNSET, trigger_lean_deg=UNSET, **extra):
        """PUT /controller (partial update) -> the full ControllerConfig.
        support_action: none | lift_left | lift_right | step_left | step_right | auto;
        target_heading_deg=None sends null ("avoid the objects / none")."""
        fields = dict(enabled=enabled, support_action=support_action,
                      inertia_shaping=inertia_shaping, target_heading_deg=target_heading_deg,
                      trigger_lean_deg=trigger_lean_deg)
        return self._call("set_controller",
                          _body(s.ControllerConfig, "set_controller", fields, extra))

    def objects(self):
        """GET /objects -> list of Object."""
        return self._call("objects").objects or []

    def set_objects(self, objects, **extra):
        """PUT /objects: replace the whole list (the robot is reset) -> list of Object.
        Each item is an Object or a dict with name, x_m, y_m, radius_m[, height_m, weight]."""
        if not isinstance(objects, (list, tuple)):
            raise TypeError(f"set_objects: objects must be a list, got {type(objects).__name__}")
        items = [s.Object.from_dict(o) if isinstance(o, dict) else o for o in objects]
        for i, o in enumerate(items):
            if not isinstance(o, s.Object):
                raise TypeError(f"set_objects: objects[{i}] must be an Object or dict, got "
                                f"{type(o).__name__}")
        body = _body(s.Objects, "set_objects", dict(objects=items), extra)
        return self._call("set_objects", body).objects or []

    def sim(self, action, steps=UNSET, speed=UNSET, **extra):
        """POST /sim -> SimStatus. action: pause | resume | step (steps, paused only) |
        set_speed (speed)."""
        return self._call("sim", _body(s.SimCommand, "sim",
                                       dict(action=action, steps=steps, speed=speed), extra))

    def pause(self):
        return self.sim("pause")

    def resume(self):
        return self.sim("resume")

    def step(self, steps=1):
        """Advance a paused simulation by `steps` control periods."""
        return self.sim("step", steps=steps)

    def set_speed(self, speed):
        return self.sim("set_speed", speed=speed)

    def profile(self):
        """GET /profile -> Profile in force."""
        return self._call("profile")

    def set_profile(self, profile, *, control_period_s=UNSET, command_latency_s=UNSET,
                    joint_velocities=UNSET, ground_truth_pose=UNSET, has_yaw=UNSET,
                    joint_angle_noise_rad=UNSET, imu_angle_noise_rad=UNSET,
                    yaw_drift_rad_s=UNSET, fsr_noise_N=UNSET, torque_scale=UNSET,
                    foot_shape=UNSET, **extra):
        """PUT /profile: base profile (ideal | nao_hardware) plus overrides -> Profile."""
        fields = dict(profile=profile, control_period_s=control_period_s,
                      command_latency_s=command_latency_s, joint_velocities=joint_velocities,
                      ground_truth_pose=ground_truth_pose, has_yaw=has_yaw,
                      joint_angle_noise_rad=joint_angle_noise_rad,
                      imu_angle_noise_rad=imu_angle_noise_rad, yaw_drift_rad_s=yaw_drift_rad_s,
                      fsr_noise_N=fsr_noise_N, torque_scale=torque_scale,
                      foot_shape=foot_shape)
        return self._call("set_profile", _body(s.Profile, "set_profile", fields, extra))

    # --- trials ----------------------------------------------------------------------------
    def trial(self, push=UNSET, *, pose=UNSET, controller=UNSET, objects=UNSET,
              profile=UNSET, seed=UNSET, max_time_s=UNSET, push_delay_s=UNSET,
              timeout=None, **extra):
        """POST /trials: run one headless trial and wait for it -> TrialResult.

        push: Push or dict (required); controller: ControllerConfig or dict (partial, merged
        onto the defaults); objects: list of Object/dict; profile: a name or Profile/dict."""
        fields = dict(pose=pose, push=push, controller=controller, objects=objects,
                      profile=profile, seed=seed, max_time_s=max_time_s,
                      push_delay_s=push_delay_s)
        return self.run_trial(fields, timeout=timeout, **extra)

    def run_trial(self, request, timeout=None, **extra):
        """POST /trials with a whole request (TrialRequest or dict) -> TrialResult."""
        if isinstance(request, s.TrialRequest):
            fields = {f: getattr(request, f) for f in request.__dataclass_fields__
                      if f != "extra"}
            extra = {**request.extra, **extra}
        elif isinstance(request, dict):
            known = set(s.TrialRequest.__dataclass_fields__) - {"extra"}
            fields = {k: v for k, v in request.items() if k in known}
            extra = {**{k: v for k, v in request.items() if k not in known}, **extra}
        else:
            raise TypeError(f"trial request must be a TrialRequest or dict, got "
                            f"{type(request).__name__}")
        fields = {k: _as_record(k, v) for k, v in fields.items()}
        if fields.get("push") in (UNSET, None):
            raise TypeError("trial: push is required (a Push or a dict with heading_deg, ...)")
        body = _body(s.TrialRequest, "trial", fields, extra)
        return self._call("trial", body, timeout=timeout or self.trial_timeout)

    def trials(self, limit=None, full=False):
        """GET /trials -> list of TrialResult, most recent first (summaries unless full)."""
        query = {}
        if limit is not None:
            check_value("trials: limit", int, limit)
            query["limit"] = limit
        check_value("trials: full", bool, full)
        if full:
            query["full"] = "1"
        return self._call("trials", query=query).trials or []

    def get_trial(self, id):
        """GET /trials/{id} -> TrialResult (with tracks)."""
        check_value("get_trial: id", int, id)
        return self._call("get_trial", path_args={"id": id})

    # --- WebSocket -------------------------------------------------------------------------
    def subscribe(self, rate_hz=30, *, states=True, events=True, reconnect=True,
                  max_retries=5, open_timeout=5.0, on_reconnect=None):
        """Stream over the WebSocket: iterate (``for m in ...``) or async-iterate
        (``async for m in ...``) Snapshot (type "state") and Event objects. See stream.py."""
        from .stream import Subscription
        return Subscription(self._t, rate_hz, states=states, events=events,
                            reconnect=reconnect, max_retries=max_retries,
                            open_timeout=open_timeout, on_reconnect=on_reconnect)


_RECORD_ARGS = {"push": s.Push, "controller": s.ControllerConfig, "profile": s.Profile}


def _as_record(name, value):
    if name in _RECORD_ARGS and isinstance(value, dict):
        return _RECORD_ARGS[name].from_dict(value)
    if name == "objects" and isinstance(value, (list, tuple)):
        return [s.Object.from_dict(o) if isinstance(o, dict) else o for o in value]
    return value
