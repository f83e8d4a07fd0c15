"""Typed results and request bodies: one dataclass per schema of server/api/openapi.json.

Field names are the API's, units included (`force_N`, `time_s`, `heading_deg`). Every field
may be absent (None) so that an older or newer server never breaks decoding; fields the
client does not know yet are kept in `.extra`. tests/test_contract.py checks these classes
against openapi.json field by field.
"""

import dataclasses
from typing import Any, Dict, List, Optional

from .record import UNSET, Record, opt

POSES = ("stand", "single_support_left", "single_support_right")
SUPPORT_ACTIONS = ("none", "lift_left", "lift_right", "step_left", "step_right", "auto")
SIM_ACTIONS = ("pause", "resume", "step", "set_speed")
PROFILES = ("ideal", "nao_hardware")
PUSH_KINDS = ("force", "actuator")
FOOT_SHAPES = ("rectangular", "curved")
PHASES = ("balancing", "falling", "acting", "fallen")
TRIAL_SOURCES = ("api", "live", "cli", "sweep")
EVENTS = ("push_started", "fall_detected", "action_started", "fallen", "trial_done", "reset",
          "sim_diverged", "link_lost", "link_restored", "estop", "pose_reached")
SAFETY_STATES = ("active", "hold", "limp", "sitting", "off", "estop", "unknown")

# Fields the client sends although the server's openapi.json may not list them yet (work in
# progress on the server side). The contract check accepts them missing from the spec, and
# checks them like any other field once the spec has them.
# Pending fields of a class apply to its subclasses too.
PENDING_FIELDS = {
    "Push": ("kind", "speed_mps", "stroke_m"),
    "LivePush": ("reset_first",),
    "PushState": ("kind", "speed_mps"),
    "Health": ("capabilities",),
    "Model": ("capabilities",),
    "ControllerState": ("candidates", "clearance_m", "no_safe_action", "shaping_used"),
    "TrialResult": ("plan_candidates", "predicted_clearance_m", "shaping_used", "frames"),
}
# Fields whose enum the server is dropping (any string then): the check accepts the spec's
# enum while it is still there.
PENDING_ENUM_DROPS = {
    "Health": ("backend",),
}


def pending_fields(cls, table=None):
    """The pending field names of a Record class (its own and its bases')."""
    table = PENDING_FIELDS if table is None else table
    return {n for c in cls.__mro__ for n in table.get(c.__name__, ())}


@dataclasses.dataclass
class Capabilities(Record):
    """What the live backend is and can do (in Health, Model and the WebSocket Hello). An
    operation it cannot do answers 409 conflict naming the capability."""

    backend: Optional[str] = None
    has_ground_truth: Optional[bool] = None
    can_push: Optional[bool] = None
    can_reset: Optional[bool] = None
    can_pause: Optional[bool] = None
    objects_in_physics: Optional[bool] = None
    can_estop: Optional[bool] = None  # POST /robot/estop (robot backends)
    control_period_s: Optional[float] = None


@dataclasses.dataclass
class RobotLink(Record):
    """The server's link to the bridge on the robot (times in seconds)."""

    connected: Optional[bool] = None
    lost: Optional[bool] = None
    robot: Optional[str] = None  # V5 | V6
    body_id: Optional[str] = None
    cycle_period_s: Optional[float] = None
    rate_hz: Optional[float] = None
    frames: Optional[int] = None
    dropped: Optional[int] = None
    refused: Optional[int] = None
    commands_sent: Optional[int] = None
    bridge_refused_commands: Optional[int] = None
    transit_jitter_s: Optional[float] = None
    server_latency_s: Optional[float] = None  # the server's own work: frame in -> command out
    server_latency_max_s: Optional[float] = None
    last_error: Optional[str] = None


@dataclasses.dataclass
class Battery(Record):
    charge: Optional[float] = None  # 0..1
    current_A: Optional[float] = None
    temperature_C: Optional[float] = None


@dataclasses.dataclass
class TorsoPose(Record):
    pos: Optional[List[float]] = None
    quat: Optional[List[float]] = None  # w, x, y, z


@dataclasses.dataclass
class EstimatedPose(Record):
    """The controller's estimate (IMU + FSR), not ground truth."""

    torso: Optional[TorsoPose] = opt(nullable=True)
    com: Optional[List[float]] = None
    lean_deg: Optional[float] = None


@dataclasses.dataclass
class Robot(Record):
    """A robot backend's link and state (GET /robot, Health.robot, Snapshot.robot)."""

    link: Optional[RobotLink] = None
    safety: Optional[str] = opt(enum=SAFETY_STATES)  # the bridge's safety state
    estop: Optional[bool] = None
    armed: Optional[bool] = None  # the fall controller is enabled
    hot_joints: Optional[List[str]] = None
    chest_button: Optional[bool] = None
    battery: Optional[Battery] = None
    moving_to_pose: Optional[bool] = None
    warnings: Optional[List[str]] = None
    estimated_pose: Optional[EstimatedPose] = None


@dataclasses.dataclass
class RobotInfo(Record):
    """GET /robot: `robot` is None on the simulator."""

    backend: Optional[str] = None
    time_s: Optional[float] = None
    robot: Optional[Robot] = opt(nullable=True)


@dataclasses.dataclass
class Estop(Record):
    """POST /robot/estop takes no fields."""


@dataclasses.dataclass
class EstopResult(Record):
    estop: Optional[bool] = None
    robot: Optional[Robot] = opt(nullable=True)


@dataclasses.dataclass
class Health(Record):
    ok: Optional[bool] = None
    backend: Optional[str] = None  # sim, or the robot's kind
    profile: Optional[str] = None
    version: Optional[str] = None
    capabilities: Optional[Capabilities] = None
    controller_enabled: Optional[bool] = None  # the fall controller is armed
    robot: Optional[Robot] = opt(nullable=True)  # None on the simulator


@dataclasses.dataclass
class Object(Record):
    """A cylinder on the floor the fall should avoid (world frame, metres)."""

    name: Optional[str] = None
    x_m: Optional[float] = None
    y_m: Optional[float] = None
    radius_m: Optional[float] = None
    height_m: Optional[float] = None
    weight: Optional[float] = None


@dataclasses.dataclass
class Objects(Record):
    objects: Optional[List[Object]] = None


@dataclasses.dataclass
class Model(Record):
    """GET /model: the scene for a viewer; geoms in their body's frame, quat [w, x, y, z]."""

    bodies: Optional[List[dict]] = None
    geoms: Optional[List[dict]] = None
    joints: Optional[List[dict]] = None
    objects: Optional[List[Object]] = None
    capabilities: Optional[Capabilities] = None


@dataclasses.dataclass
class BodyPose(Record):
    name: Optional[str] = None
    pos: Optional[List[float]] = None
    quat: Optional[List[float]] = None


@dataclasses.dataclass
class PlanCandidate(Record):
    """One candidate the fall controller's planner weighed at the trigger."""

    action: Optional[str] = None
    inertia_shaping: Optional[bool] = None
    predicted_heading_deg: Optional[float] = None
    clearance_m: Optional[float] = opt(nullable=True)  # negative: overlap; None: no objects
    trusted: Optional[bool] = None
    chosen: Optional[bool] = None


@dataclasses.dataclass
class ControllerState(Record):
    """Snapshot.controller: the fall controller's phase and its current prediction."""

    phase: Optional[str] = opt(enum=PHASES)
    enabled: Optional[bool] = None
    support_action: Optional[str] = None
    action_used: Optional[str] = None
    inertia_shaping: Optional[bool] = None
    predicted_heading_deg: Optional[float] = opt(nullable=True)
    default_heading_deg: Optional[float] = opt(nullable=True)
    target_heading_deg: Optional[float] = opt(nullable=True)
    time_to_fall_s: Optional[float] = opt(nullable=True)
    trigger_time_s: Optional[float] = opt(nullable=True)
    trigger_lean_deg: Optional[float] = None
    candidates: Optional[List[PlanCandidate]] = None
    clearance_m: Optional[float] = opt(nullable=True)
    no_safe_action: Optional[bool] = None
    shaping_used: Optional[bool] = None


@dataclasses.dataclass
class PushState(Record):
    """Snapshot.push: the push in progress (None when there is none)."""

    active: Optional[bool] = None
    heading_deg: Optional[float] = None
    force_N: Optional[float] = None
    p_W_application: Optional[List[float]] = None
    kind: Optional[str] = opt(enum=PUSH_KINDS)
    speed_mps: Optional[float] = None


@dataclasses.dataclass
class Snapshot(Record):
    """GET /state and every WebSocket state frame. Positions are world frame (x forward,
    y left, z up, metres); `joints` maps NAOqi joint names to radians."""

    time_s: Optional[float] = None
    paused: Optional[bool] = None
    speed: Optional[float] = None
    backend: Optional[str] = None
    profile: Optional[str] = None
    bodies: Optional[List[BodyPose]] = None
    joints: Optional[Dict[str, float]] = None
    com: Optional[List[float]] = None
    cop: Optional[List[float]] = opt(nullable=True)
    capture_point: Optional[List[float]] = None
    support_polygon: Optional[List[List[float]]] = None
    lean_deg: Optional[float] = None
    fsr_N: Optional[Dict[str, float]] = None
    controller: Optional[ControllerState] = None
    push: Optional[PushState] = opt(nullable=True)
    objects: Optional[List[Object]] = None
    robot: Optional[Robot] = opt(nullable=True)  # robot backends only


@dataclasses.dataclass
class Push(Record):
    """A push (POST /push, or the `push` of a trial). `heading_deg` is the direction the
    push goes toward: 0 = from behind, +90 = toward the robot's right.

    kind "force" (the default): `force_N` for `duration_s`. kind "actuator": a rod moving at
    `speed_mps` for at most `stroke_m`, out for `duration_s` (docs/api.md lists the fields
    the server accepts).
    """

    heading_deg: Optional[float] = None
    force_N: Optional[float] = None
    duration_s: Optional[float] = None
    kind: Optional[str] = opt(enum=PUSH_KINDS)
    speed_mps: Optional[float] = None
    stroke_m: Optional[float] = None
    body: Optional[str] = None
    height_m: Optional[float] = None
    release_on_trigger: Optional[bool] = None


@dataclasses.dataclass
class LivePush(Push):
    """POST /push (the live robot): a Push, plus `reset_first` (reset the robot into its
    pose before pushing; servers that have it refuse a push on a fallen robot without it)."""

    reset_first: Optional[bool] = None


@dataclasses.dataclass
class PushResult(Record):
    push_id: Optional[int] = None
    applied_at_s: Optional[float] = None


@dataclasses.dataclass
class ControllerConfig(Record):
    """GET/PUT /controller. For PUT only the fields you set are sent (partial update);
    `target_heading_deg=None` is sent as null ("avoid the objects / none")."""

    enabled: Optional[bool] = None
    support_action: Optional[str] = opt(enum=SUPPORT_ACTIONS)
    inertia_shaping: Optional[bool] = None
    target_heading_deg: Optional[float] = opt(nullable=True, default=UNSET)
    trigger_lean_deg: Optional[float] = None


@dataclasses.dataclass
class Profile(Record):
    """GET/PUT /profile: a base profile and overrides (the reply has every field)."""

    profile: Optional[str] = opt(enum=PROFILES)
    control_period_s: Optional[float] = None
    command_latency_s: Optional[float] = None
    joint_velocities: Optional[bool] = None
    ground_truth_pose: Optional[bool] = None
    has_yaw: Optional[bool] = None
    joint_angle_noise_rad: Optional[float] = None
    imu_angle_noise_rad: Optional[float] = None
    yaw_drift_rad_s: Optional[float] = None
    fsr_noise_N: Optional[float] = None
    torque_scale: Optional[float] = None
    foot_shape: Optional[str] = opt(enum=FOOT_SHAPES)


@dataclasses.dataclass
class Reset(Record):
    pose: Optional[str] = opt(enum=POSES)
    seed: Optional[int] = None


@dataclasses.dataclass
class SimCommand(Record):
    action: Optional[str] = opt(enum=SIM_ACTIONS)
    steps: Optional[int] = None
    speed: Optional[float] = None


@dataclasses.dataclass
class SimStatus(Record):
    paused: Optional[bool] = None
    speed: Optional[float] = None
    time_s: Optional[float] = None


@dataclasses.dataclass
class TrialRequest(Record):
    """POST /trials: one headless trial. `profile` is a profile name or a `Profile`."""

    pose: Optional[str] = opt(enum=POSES)
    push: Optional[Push] = None
    controller: Optional[ControllerConfig] = None
    objects: Optional[List[Object]] = None
    profile: Any = None
    seed: Optional[int] = None
    max_time_s: Optional[float] = None
    push_delay_s: Optional[float] = None


@dataclasses.dataclass
class TrackPoint(Record):
    """TrialResult.track: support quantities parallel to com_track."""

    t: Optional[float] = None
    cop: Optional[List[float]] = opt(nullable=True)
    capture_point: Optional[List[float]] = None
    support_polygon: Optional[List[List[float]]] = None
    lean_deg: Optional[float] = None


@dataclasses.dataclass
class TrialEvent(Record):
    t: Optional[float] = None
    event: Optional[str] = None
    detail: Optional[str] = None


@dataclasses.dataclass
class Frame(Record):
    """TrialResult.frames: the body poses at one instant (for replay)."""

    t: Optional[float] = None
    bodies: Optional[List[BodyPose]] = None


@dataclasses.dataclass
class TrialResult(Record):
    """A finished trial (POST /trials, GET /trials[/id]). `com_track` rows are
    [t_s, x_m, y_m, z_m] every 10 ms; summaries (GET /trials without full) have no tracks."""

    id: Optional[int] = None
    source: Optional[str] = opt(enum=TRIAL_SOURCES)
    fell: Optional[bool] = None
    diverged: Optional[bool] = None
    fall_heading_deg: Optional[float] = opt(nullable=True)
    predicted_heading_deg: Optional[float] = opt(nullable=True)
    default_heading_deg: Optional[float] = opt(nullable=True)
    time_to_fall_s: Optional[float] = opt(nullable=True)
    predicted_time_to_fall_s: Optional[float] = opt(nullable=True)
    support_action_used: Optional[str] = None
    inertia_shaping: Optional[bool] = None
    objects_hit: Optional[List[str]] = None
    trigger_time_s: Optional[float] = opt(nullable=True)
    fall_end_time_s: Optional[float] = opt(nullable=True)
    com_track: Optional[List[List[float]]] = None
    track: Optional[List[TrackPoint]] = None
    events: Optional[List[TrialEvent]] = None
    request: Optional[TrialRequest] = None
    plan_candidates: Optional[List[PlanCandidate]] = None
    predicted_clearance_m: Optional[float] = opt(nullable=True)
    shaping_used: Optional[bool] = None
    frames: Optional[List[Frame]] = None


@dataclasses.dataclass
class TrialList(Record):
    trials: Optional[List[TrialResult]] = None


@dataclasses.dataclass
class Hello(Record):
    """The first WebSocket message (type "hello")."""

    session_id: Any = None
    server_id: Any = None
    model_url: Optional[str] = None
    version: Optional[str] = None
    backend: Optional[str] = None
    capabilities: Optional[Capabilities] = None
    rate_hz: Optional[float] = None
    max_message_bytes: Optional[int] = None


@dataclasses.dataclass
class Event(Record):
    """A WebSocket event: `event` is one of EVENTS, `t` the simulation time (s)."""

    event: Optional[str] = None
    t: Optional[float] = None
    detail: Any = None
    trial_id: Optional[int] = None
