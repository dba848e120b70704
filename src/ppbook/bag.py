"""ROS 2 bags: a simulated :class:`~ppbook.sim.Run` written as a bag a ROS user opens, and a bag
(ppbook's or one recorded on a real TurtleBot3) loaded back as a Run.

Written and read with the pure-Python ``rosbags`` library (optional extra:
``pip install ppbook[bag]``); no ROS install. Storage ``"mcap"`` (Jazzy's default and
Foxglove's native format) or ``"sqlite3"``; rosbag2 metadata version 8 (Jazzy's; Humble's
rosbag2 writes version 5 and is not known to read 8: ppbook does not claim it).

Frames as TurtleBot3 names them: ``map -> odom`` (identity: the simulation has no drift
between them), ``odom -> base_footprint`` per tick on ``/tf``, and the static
``base_footprint -> base_link -> base_scan`` on ``/tf_static``. Topics (stamps: the log's
``t`` [s] + ``start`` [s]):

============================= ============================== =====================================
topic                         type                           content
============================= ============================== =====================================
``/clock``                    rosgraph_msgs/Clock            the simulated time, per tick
``/odom``                     nav_msgs/Odometry              the pose the controller saw
                                                             (``odom_x, odom_y, odom_yaw``) and the
                                                             applied ``v_actual, w_actual``
``/ground_truth``             nav_msgs/Odometry              the true pose (frame ``map``), only
                                                             when odometry noise is on
``/cmd_vel``                  geometry_msgs/Twist            the command ``v, w`` per tick
``/tf``, ``/tf_static``       tf2_msgs/TFMessage             the frames above
``/map``                      nav_msgs/OccupancyGrid         the map, once (transient local)
``/global_costmap/costmap``   nav_msgs/OccupancyGrid         the planner's costmap, once, when the
                                                             Run came from a costmap plan
``/obstacles``                visualization_msgs/MarkerArray the obstacles the planner did not know,
                                                             at the start and when one appears
``/plan``                     nav_msgs/Path                  the planner's global waypoints
``/waypoints_planner_global`` nav_msgs/Path                  the same (the seed's topic name)
``/waypoints_local``          nav_msgs/Path                  the local waypoints, at the start and
                                                             whenever the replanner appends
``/replan``, ``/parada``,     std_msgs/Float64               the seed's replanner topics, per tick
``/waypoint_return_index``
``/scan``                     sensor_msgs/LaserScan          per tick, when the Run has ``scans``
============================= ============================== =====================================
"""

from __future__ import annotations

import math
import os
import shutil
import tempfile
from pathlib import Path

import numpy as np

from .errors import PPBookError, require

MAP_FRAME = "map"
ODOM_FRAME = "odom"
BASE_FRAME = "base_footprint"
BODY_FRAME = "base_link"
SCAN_FRAME = "base_scan"
#: TurtleBot3 Burger's static transforms (turtlebot3_description): parent, child, x, z [m]
STATIC_FRAMES = ((BASE_FRAME, BODY_FRAME, 0.0, 0.010), (BODY_FRAME, SCAN_FRAME, -0.032, 0.172))
STORAGES = ("mcap", "sqlite3")
#: the replanner's events that append a segment to /waypoints_local
_APPENDING = ("mode1", "mode2", "mode3", "replanned")


class BagUnavailableError(PPBookError, ImportError):
    """The optional ``rosbags`` library is not installed."""


def _typestore():
    try:
        from rosbags.typesys import Stores, get_typestore
    except ImportError as exc:
        raise BagUnavailableError(
            "ROS 2 bags need the optional 'rosbags' library; install it with "
            "pip install ppbook[bag] (or: pip install rosbags)") from exc
    return get_typestore(Stores.ROS2_JAZZY)


def _stamp(ts, seconds: float):
    sec = math.floor(seconds)
    return ts.types["builtin_interfaces/msg/Time"](sec=int(sec),
                                                   nanosec=int(round((seconds - sec) * 1e9)))


def _header(ts, seconds, frame):
    return ts.types["std_msgs/msg/Header"](stamp=_stamp(ts, seconds), frame_id=frame)


def _quaternion(ts, yaw):
    return ts.types["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=math.sin(yaw / 2.0),
                                                    w=math.cos(yaw / 2.0))


def _pose(ts, x, y, yaw):
    T = ts.types
    return T["geometry_msgs/msg/Pose"](
        position=T["geometry_msgs/msg/Point"](x=float(x), y=float(y), z=0.0),
        orientation=_quaternion(ts, yaw))


def _twist(ts, v, w):
    V = ts.types["geometry_msgs/msg/Vector3"]
    return ts.types["geometry_msgs/msg/Twist"](linear=V(x=float(v), y=0.0, z=0.0),
                                               angular=V(x=0.0, y=0.0, z=float(w)))


def _transform(ts, seconds, parent, child, x, y, z, yaw):
    T = ts.types
    return T["geometry_msgs/msg/TransformStamped"](
        header=_header(ts, seconds, parent), child_frame_id=child,
        transform=T["geometry_msgs/msg/Transform"](
            translation=T["geometry_msgs/msg/Vector3"](x=float(x), y=float(y), z=float(z)),
            rotation=_quaternion(ts, yaw)))


def _path(ts, xy, seconds, frame=ODOM_FRAME):
    T = ts.types
    header = _header(ts, seconds, frame)
    xy = np.asarray(xy, dtype=float)
    heading = np.arctan2(np.diff(xy[:, 1], append=xy[-1, 1]), np.diff(xy[:, 0], append=xy[-1, 0]))
    if len(xy) > 1:
        heading[-1] = heading[-2]
    poses = [T["geometry_msgs/msg/PoseStamped"](header=header, pose=_pose(ts, x, y, a))
             for (x, y), a in zip(xy, heading)]
    return T["nav_msgs/msg/Path"](header=header, poses=poses)


def _odometry(ts, seconds, frame, x, y, yaw, v, w):
    T = ts.types
    zeros36 = np.zeros(36)
    return T["nav_msgs/msg/Odometry"](
        header=_header(ts, seconds, frame), child_frame_id=BASE_FRAME,
        pose=T["geometry_msgs/msg/PoseWithCovariance"](pose=_pose(ts, x, y, yaw),
                                                       covariance=zeros36),
        twist=T["geometry_msgs/msg/TwistWithCovariance"](twist=_twist(ts, v, w),
                                                         covariance=zeros36))


def _grid(ts, seconds, occupancy, resolution, origin):
    """nav_msgs/OccupancyGrid of ``occupancy`` (rows bottom-up, int8 -1..100) in ``map``."""
    T = ts.types
    occ = np.asarray(occupancy)
    info = T["nav_msgs/msg/MapMetaData"](
        map_load_time=_stamp(ts, seconds), resolution=float(resolution), width=int(occ.shape[1]),
        height=int(occ.shape[0]), origin=_pose(ts, origin[0], origin[1], origin[2]))
    return T["nav_msgs/msg/OccupancyGrid"](header=_header(ts, seconds, MAP_FRAME), info=info,
                                           data=np.ascontiguousarray(occ, dtype=np.int8).ravel())


def costmap_to_occupancy(cost) -> np.ndarray:
    """Nav2's cost -> OccupancyGrid value table: 0..252 -> 0..98, inscribed 253 -> 99, lethal
    254 -> 100, unknown 255 -> -1 (int8).

    Parameters
    ----------
    cost : array_like of uint8
        A :class:`ppbook.costmap.Costmap`'s ``cost``.

    >>> costmap_to_occupancy([0, 128, 253, 254, 255]).tolist()
    [0, 50, 99, 100, -1]
    """
    c = np.asarray(cost, dtype=np.int64)
    out = np.round(c * 98.0 / 252.0).astype(np.int64)
    out[c == 253], out[c == 254], out[c == 255] = 99, 100, -1
    return out.astype(np.int8)


def _markers(ts, seconds, obstacles, t):
    """visualization_msgs/MarkerArray of the obstacles present at ``t`` [s] (boxes, cylinders)."""
    from .world import Box

    T = ts.types
    out = []
    for i, ob in enumerate(obstacles):
        if ob.appear_at is not None and ob.appear_at > t + 1e-9:
            continue
        box = isinstance(ob, Box)
        sx, sy = (ob.size if box else (2 * ob.radius, 2 * ob.radius))
        out.append(T["visualization_msgs/msg/Marker"](
            header=_header(ts, seconds, MAP_FRAME), ns="obstacles", id=i,
            type=1 if box else 3, action=0,
            pose=T["geometry_msgs/msg/Pose"](
                position=T["geometry_msgs/msg/Point"](x=float(ob.center[0]), y=float(ob.center[1]),
                                                      z=0.25),
                orientation=_quaternion(ts, float(getattr(ob, "yaw", 0.0)))),
            scale=T["geometry_msgs/msg/Vector3"](x=float(sx), y=float(sy), z=0.5),
            color=T["std_msgs/msg/ColorRGBA"](r=0.8, g=0.2, b=0.1, a=0.8),
            lifetime=T["builtin_interfaces/msg/Duration"](sec=0, nanosec=0), frame_locked=False,
            points=[], colors=[], texture_resource="", texture=T["sensor_msgs/msg/CompressedImage"](
                header=_header(ts, seconds, MAP_FRAME), format="", data=np.zeros(0, np.uint8)),
            uv_coordinates=[], text="", mesh_resource="",
            mesh_file=T["visualization_msgs/msg/MeshFile"](filename="", data=np.zeros(0, np.uint8)),
            mesh_use_embedded_materials=False))
    return T["visualization_msgs/msg/MarkerArray"](markers=out)


def _local_vector(ts, run, t0, start):
    """/waypoints_local as the seed's node saw it: the original vector at the start, then the
    whole vector again each time the replanner appended a segment (figure 4.17)."""
    out = [(t0, _path(ts, run.path, t0))]
    segments = getattr(run, "segments", ())
    events = getattr(run, "events", None)
    if not segments or events is None:
        return out
    times = events.loc[events["event"].isin(_APPENDING), "t"].to_numpy(dtype=float) + start
    for (first, last), when in zip(segments, times):
        out.append((when, _path(ts, run.local_waypoints[:last + 1], when)))
    return out


def _pose_columns(log):
    cols = ("odom_x", "odom_y", "odom_yaw")
    if not all(c in log for c in cols):
        cols = ("x", "y", "yaw")
    return (log[c].to_numpy(dtype=float) for c in cols)


def _messages(ts, run, start):
    """(topic, msgtype, [(time [s], message), ...], latched) of every topic the Run has."""
    T = ts.types
    log = run.log
    t = log["t"].to_numpy(dtype=float) + start
    x, y, yaw = _pose_columns(log)
    va = log["v_actual"].to_numpy(dtype=float) if "v_actual" in log else log["v"].to_numpy(float)
    wa = log["w_actual"].to_numpy(dtype=float) if "w_actual" in log else log["w"].to_numpy(float)
    v, w = log["v"].to_numpy(dtype=float), log["w"].to_numpy(dtype=float)
    n = len(log)
    odom = [(t[k], _odometry(ts, t[k], ODOM_FRAME, x[k], y[k], yaw[k], va[k], wa[k]))
            for k in range(n)]
    cmd = [(t[k], _twist(ts, v[k], w[k])) for k in range(n)]
    tf = [(t[k], T["tf2_msgs/msg/TFMessage"](transforms=[
        _transform(ts, t[k], ODOM_FRAME, BASE_FRAME, x[k], y[k], 0.0, yaw[k])]))
        for k in range(n)]
    static = [(t[0], T["tf2_msgs/msg/TFMessage"](transforms=[
        _transform(ts, t[0], MAP_FRAME, ODOM_FRAME, 0.0, 0.0, 0.0, 0.0),
        *(_transform(ts, t[0], parent, child, dx, 0.0, dz, 0.0)
          for parent, child, dx, dz in STATIC_FRAMES)]))]
    clock = [(t[k], T["rosgraph_msgs/msg/Clock"](clock=_stamp(ts, t[k]))) for k in range(n)]
    topics = [("/clock", "rosgraph_msgs/msg/Clock", clock, False),
              ("/odom", "nav_msgs/msg/Odometry", odom, False),
              ("/cmd_vel", "geometry_msgs/msg/Twist", cmd, False),
              ("/tf", "tf2_msgs/msg/TFMessage", tf, False),
              ("/tf_static", "tf2_msgs/msg/TFMessage", static, True),
              ("/waypoints_local", "nav_msgs/msg/Path", _local_vector(ts, run, t[0], start), False)]
    if "odom_x" in log and not (np.array_equal(log["odom_x"], log["x"])
                                and np.array_equal(log["odom_y"], log["y"])):
        tx, ty, tyaw = (log[c].to_numpy(dtype=float) for c in ("x", "y", "yaw"))
        topics.append(("/ground_truth", "nav_msgs/msg/Odometry",
                       [(t[k], _odometry(ts, t[k], MAP_FRAME, tx[k], ty[k], tyaw[k], va[k], wa[k]))
                        for k in range(n)], False))
    gridmap = getattr(run, "gridmap", None)
    if gridmap is not None:
        topics.append(("/map", "nav_msgs/msg/OccupancyGrid",
                       [(t[0], _grid(ts, t[0], gridmap.occupancy, gridmap.resolution,
                                     gridmap.origin))], True))
    costmap = getattr(run, "costmap", None)
    if costmap is not None:
        g = costmap.gridmap
        topics.append(("/global_costmap/costmap", "nav_msgs/msg/OccupancyGrid",
                       [(t[0], _grid(ts, t[0], costmap_to_occupancy(costmap.cost), g.resolution,
                                     g.origin))], True))
    obstacles = tuple(getattr(run, "obstacles", ()) or ())
    if obstacles:
        times = sorted({0.0, *(float(o.appear_at) for o in obstacles if o.appear_at)})
        topics.append(("/obstacles", "visualization_msgs/msg/MarkerArray",
                       [(start + when, _markers(ts, start + when, obstacles, when))
                        for when in times], False))
    if "replan" in log:            # the seed's replanner topics (Float64, as its nodes used)
        f64 = T["std_msgs/msg/Float64"]
        for topic, column in (("/replan", "replan"), ("/parada", "stop"),
                              ("/waypoint_return_index", "return_index")):
            values = log[column].to_numpy(dtype=float)
            topics.append((topic, "std_msgs/msg/Float64",
                           [(t[k], f64(data=float(values[k]))) for k in range(n)], False))
    if getattr(run, "waypoints", None) is not None:
        for topic in ("/plan", "/waypoints_planner_global"):
            topics.append((topic, "nav_msgs/msg/Path",
                           [(t[0], _path(ts, run.waypoints, t[0], MAP_FRAME))], False))
    scans = getattr(run, "scans", None)
    if scans is not None:
        scans = np.asarray(scans, dtype=np.float32)
        require(scans.ndim == 2 and len(scans) == n,
                f"run.scans must have one row of ranges per log row, shape ({n}, beams); "
                f"got shape {scans.shape}")
        beams = scans.shape[1]
        lidar = run.params.lidar
        increment = 2.0 * math.pi / beams
        dt = float(np.median(np.diff(t))) if n > 1 else 0.0
        scan = [(t[k], T["sensor_msgs/msg/LaserScan"](
            header=_header(ts, t[k], SCAN_FRAME), angle_min=0.0,
            angle_max=float((beams - 1) * increment), angle_increment=float(increment),
            time_increment=0.0, scan_time=dt, range_min=float(lidar.range_min),
            range_max=float(lidar.range_max), ranges=scans[k],
            intensities=np.zeros(0, np.float32)))
            for k in range(n)]
        topics.append(("/scan", "sensor_msgs/msg/LaserScan", scan, False))
    return topics


def _latched_qos():
    """The transient-local, reliable, keep-last-1 QoS of a latched topic (/map, /tf_static)."""
    from rosbags.interfaces import (Qos, QosDurability, QosHistory, QosLiveliness,
                                    QosReliability, QosTime)

    zero = QosTime(sec=0, nsec=0)
    return [Qos(history=QosHistory.KEEP_LAST, depth=1, reliability=QosReliability.RELIABLE,
                durability=QosDurability.TRANSIENT_LOCAL, deadline=zero, lifespan=zero,
                liveliness=QosLiveliness.AUTOMATIC, liveliness_lease_duration=zero,
                avoid_ros_namespace_conventions=False)]


def to_rosbag(run, path, *, start: float = 0.0, storage: str = "mcap", version: int = 8) -> Path:
    """Write ``run`` as a ROS 2 bag folder at ``path`` (CDR messages; topics in the module docstring).

    Parameters
    ----------
    run : Run
        A simulated mission (:func:`ppbook.simulate`); ``run.scans`` (ticks, beams) [m], when
        present, is written to ``/scan``.
    path : str or Path
        The bag folder to create; it must not exist yet.
    start : float
        Offset [s] added to the log's ``t`` for the stamps (0: the bag starts at the epoch).
    storage : {"mcap", "sqlite3"}
        Storage plugin: mcap (Jazzy's default, Foxglove's native format) or sqlite3.
    version : {8, 9}
        rosbag2 metadata version (8: Jazzy's; 9: Kilted's).

    Returns
    -------
    Path
        ``path``. The bag is written into a temporary folder beside it and renamed into place,
        so a reader never sees half a bag and a failure leaves nothing behind.
    """
    path = Path(path)
    require(not path.exists(), f"{path} already exists; a bag is a new folder: remove it or "
                               f"pick another path")
    require(storage in STORAGES, f"storage must be one of {STORAGES}, got {storage!r}")
    require(version in (8, 9), f"version must be 8 or 9, got {version!r}")
    require(math.isfinite(float(start)), f"start must be a finite number of seconds, got {start!r}")
    require(len(run.log) > 0, "the run's log is empty; nothing to write")
    ancestor = path.absolute().parent
    while not ancestor.exists():
        ancestor = ancestor.parent
    require(ancestor.is_dir(), f"cannot write the bag {str(path)!r}: {str(ancestor)!r} is a file, "
                               f"not a folder; give a path in a folder")
    ts = _typestore()
    from rosbags.rosbag2 import StoragePlugin, Writer

    plugin = StoragePlugin.MCAP if storage == "mcap" else StoragePlugin.SQLITE3
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(dir=path.parent, prefix=f".{path.name}."))
    try:
        bag = tmp / path.name
        with Writer(bag, version=version, storage_plugin=plugin) as writer:
            for topic, msgtype, messages, latched in _messages(ts, run, float(start)):
                qos = _latched_qos() if latched else ()
                connection = writer.add_connection(topic, msgtype, typestore=ts,
                                                   offered_qos_profiles=qos)
                for seconds, message in messages:
                    writer.write(connection, int(round(seconds * 1e9)),
                                 ts.serialize_cdr(message, msgtype))
        os.rename(bag, path)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return path


def _hold(times, values, at, fill):
    """``values`` sampled and held at the times ``at`` (``fill`` before the first sample)."""
    values = np.asarray(values)
    if len(times) == 0:
        return np.full(len(at), fill, dtype=float if values.dtype.kind == "f" else values.dtype)
    k = np.searchsorted(np.asarray(times), at, side="right") - 1
    out = values[np.clip(k, 0, None)].astype(float)
    out[k < 0] = fill
    return out


def _yaw(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def _seconds(stamp):
    return stamp.sec + 1e-9 * stamp.nanosec


def _read_topics(path, wanted):
    """{topic: [(bag time [ns], message), ...]} of the ``wanted`` topics, and the bag's start [ns]."""
    _typestore()
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore

    out = {}
    with AnyReader([Path(path)], default_typestore=get_typestore(Stores.ROS2_JAZZY)) as reader:
        start = reader.start_time
        connections = [c for c in reader.connections if c.topic in wanted]
        for connection, stamp, raw in reader.messages(connections=connections):
            out.setdefault(connection.topic, []).append((stamp, reader.deserialize(raw, connection.msgtype)))
    return out, start


def _path_xy(msg):
    return np.array([[p.pose.position.x, p.pose.position.y] for p in msg.poses], dtype=float)


def load_rosbag(path, *, waypoints=None):
    """A ROS 2 (or ROS 1) bag as a :class:`~ppbook.sim.Run`: a real TurtleBot3's or ppbook's.

    The log comes from ``/odom`` (one row per message; ``t`` [s] from the bag's first message,
    ``odom_x, odom_y, odom_yaw`` and ``v_actual, w_actual`` from it; the true pose ``x, y,
    yaw`` from ``/ground_truth`` when present, else the odometry), with ``v, w`` from
    ``/cmd_vel``, ``/scan`` ranges and the seed's ``/replan``, ``/parada``,
    ``/waypoint_return_index`` held at each row when present. The path is ``waypoints`` when
    given, else the first ``/waypoints_local``, else the last ``/plan``; ``/map`` gives the
    gridmap. So ``.metrics``, ``.plot()`` and ``.animate()`` work as for a simulated run
    (controller internals such as the target are nan: a bag does not hold them).

    Parameters
    ----------
    path : str or Path
        The bag (a rosbag2 folder with mcap or sqlite3 storage, or a ROS 1 .bag file).
    waypoints : array_like (N, 2), optional
        The path the robot was to follow [m], when the bag has neither ``/waypoints_local``
        nor ``/plan``.

    Returns
    -------
    Run
        ``controller`` is ``"recorded"``; ``stop_reason`` is ``"goal"`` when the robot stopped
        (``/parada``, or came within ``goal_tolerance`` of the path's end), else
        ``"time_limit"`` (the recording ended).

    Raises
    ------
    PPBookFileNotFoundError
        No bag at ``path``.
    ParameterError
        The bag has no ``/odom``, or no path and no ``waypoints``.
    """
    import pandas as pd

    from .config import Params
    from .errors import PPBookFileNotFoundError
    from .maps import GridMap
    from .metrics import run_metrics
    from .sim import _BOOL_COLUMNS, _INT_COLUMNS, COLUMNS, EVENT_COLUMNS, Run
    from .world import World

    bag = Path(path)
    require(bag.exists(), f"no bag at {str(bag)!r}; give a rosbag2 folder or a .bag file",
            PPBookFileNotFoundError)
    topics, start = _read_topics(bag, {"/odom", "/ground_truth", "/cmd_vel", "/scan", "/map",
                                       "/plan", "/waypoints_local", "/replan", "/parada",
                                       "/waypoint_return_index"})
    odom = topics.get("/odom", [])
    require(len(odom) > 1, f"the bag {str(bag)!r} has no /odom messages (nav_msgs/Odometry); "
                           f"record /odom with the robot driving")
    ns = np.array([s for s, _ in odom], dtype=np.int64)
    t = (ns - start) * 1e-9
    pose = np.array([[m.pose.pose.position.x, m.pose.pose.position.y,
                      _yaw(m.pose.pose.orientation), m.twist.twist.linear.x,
                      m.twist.twist.angular.z] for _, m in odom], dtype=float)
    cols = {"t": t, "odom_x": pose[:, 0], "odom_y": pose[:, 1], "odom_yaw": pose[:, 2],
            "v_actual": pose[:, 3], "w_actual": pose[:, 4]}
    truth = topics.get("/ground_truth")
    if truth:
        tt = np.array([s for s, _ in truth], dtype=np.int64)
        gt = np.array([[m.pose.pose.position.x, m.pose.pose.position.y,
                        _yaw(m.pose.pose.orientation)] for _, m in truth], dtype=float)
        cols.update(x=_hold(tt, gt[:, 0], ns, gt[0, 0]), y=_hold(tt, gt[:, 1], ns, gt[0, 1]),
                    yaw=_hold(tt, gt[:, 2], ns, gt[0, 2]))
    else:
        cols.update(x=pose[:, 0], y=pose[:, 1], yaw=pose[:, 2])
    cmd = topics.get("/cmd_vel", [])
    ct = np.array([s for s, _ in cmd], dtype=np.int64)
    cols["v"] = _hold(ct, [m.linear.x for _, m in cmd], ns, 0.0)
    cols["w"] = _hold(ct, [m.angular.z for _, m in cmd], ns, 0.0)
    for topic, column, fill in (("/replan", "replan", 0.0), ("/parada", "stop", 0.0),
                                ("/waypoint_return_index", "return_index", -1.0)):
        msgs = topics.get(topic, [])
        cols[column] = _hold(np.array([s for s, _ in msgs], dtype=np.int64),
                             [m.data for _, m in msgs], ns, fill)

    p = Params()
    if waypoints is not None:
        local = np.asarray(waypoints, dtype=float)
    elif topics.get("/waypoints_local"):
        local = _path_xy(topics["/waypoints_local"][0][1])
    elif topics.get("/plan"):
        local = _path_xy(topics["/plan"][-1][1])
    else:
        raise PPBookError(f"the bag {str(bag)!r} has no /plan or /waypoints_local; pass "
                          f"waypoints=[[x, y], ...] (the path the robot was to follow)")
    require(local.ndim == 2 and local.shape[1] == 2 and len(local) >= 2,
            f"the path must be (N, 2) with N >= 2 waypoints [m], got shape {local.shape}")
    plan = _path_xy(topics["/plan"][-1][1]) if topics.get("/plan") else None
    end = local[-1]
    near = np.hypot(cols["x"] - end[0], cols["y"] - end[1]) <= p.pure_pursuit.goal_tolerance
    if "/parada" not in topics:
        cols["stop"] = np.maximum.accumulate(near.astype(float))
    stop = cols["stop"] > 0.5
    first_stop = int(np.argmax(stop)) if stop.any() else None
    reached = first_stop is not None and math.hypot(
        cols["x"][first_stop] - end[0], cols["y"][first_stop] - end[1]) <= max(
        p.pure_pursuit.goal_tolerance, 0.1)
    n = len(t)
    nan = np.full(n, np.nan)
    cols.update(target_index=np.full(n, -1.0), target_x=nan, target_y=nan, dy=nan,
                lookahead=nan, mode=np.zeros(n), saturated=np.zeros(n))
    log = pd.DataFrame({c: cols[c] for c in COLUMNS})
    for c in _INT_COLUMNS:
        log[c] = log[c].astype(np.int64)
    for c in _BOOL_COLUMNS:
        log[c] = log[c] > 0.5
    scans = None
    scan_msgs = topics.get("/scan", [])
    if scan_msgs and len({len(m.ranges) for _, m in scan_msgs}) == 1:
        st = np.array([s for s, _ in scan_msgs], dtype=np.int64)
        k = np.clip(np.searchsorted(st, ns, side="right") - 1, 0, None)
        ranges = np.array([m.ranges for _, m in scan_msgs], dtype=np.float32)
        scans = ranges[k]
    gridmap = None
    if topics.get("/map"):
        m = topics["/map"][-1][1]
        o = m.info.origin
        gridmap = GridMap(np.asarray(m.data, dtype=np.int8).reshape(m.info.height, m.info.width),
                          float(m.info.resolution), (o.position.x, o.position.y, _yaw(o.orientation)))
    dt = float(np.median(np.diff(t)))
    events = pd.DataFrame([], columns=EVENT_COLUMNS)
    world = World(gridmap, (), p.robot)
    metrics = run_metrics(log, local, "goal" if reached else "time_limit", dt=dt, world=world,
                          segments=[local], events=events)
    return Run(log=log, metrics=metrics, params=p, path=local, waypoints=plan,
               controller="recorded", start_pose=tuple(float(log[c].iat[0]) for c in ("x", "y", "yaw")),
               time_limit=float(t[-1]), gridmap=gridmap, obstacles=(), local_waypoints=local,
               segments=(), scans=scans, events=events)


__all__ = ["BagUnavailableError", "to_rosbag", "load_rosbag", "costmap_to_occupancy"]
