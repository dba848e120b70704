"""Export a simulated :class:`~ppbook.sim.Run` as a ROS 2 bag (seed section 1.2's topics).

A user opens it in Foxglove, PlotJuggler or RViz next to a real robot's bag. Written with the
pure-Python ``rosbags`` library (optional extra: ``pip install ppbook[bag]``); no ROS install.

Topics (all with the Run's own time stamps, log column ``t`` [s] + ``start`` [s]):

=========================== ========================== =========================================
topic                       type                       content
=========================== ========================== =========================================
``/odom``                   nav_msgs/Odometry          the pose the controller saw (``odom_x,
                                                       odom_y, odom_yaw``) and the applied
                                                       speeds ``v_actual, w_actual``, per tick
``/cmd_vel``                geometry_msgs/Twist        the command ``v, w`` per tick
``/tf``                     tf2_msgs/TFMessage         ``odom -> base_link`` per tick
``/waypoints_local``        nav_msgs/Path              the local waypoints, once at the start
``/waypoints_planner_global`` nav_msgs/Path            the planner's waypoints (when the Run
                                                       came from a Plan), once at the start
``/scan``                   sensor_msgs/LaserScan      per tick, when the Run has ``scans``
                                                       (beam i at i degrees, inf = no return)
=========================== ========================== =========================================

Every pose is in the ``odom`` frame (the simulation has no drift between map and odom).
"""

from __future__ import annotations

import math
import os
import shutil
import tempfile
from pathlib import Path

import numpy as np

from .errors import PPBookError, require

ODOM_FRAME = "odom"
BASE_FRAME = "base_link"
SCAN_FRAME = "base_scan"
#: the replanner's events that append a segment to /waypoints_local
_APPENDING = ("mode1", "mode2", "mode3", "replanned")
"""The TurtleBot3 LDS-01's range limits [m], written as the LaserScan's range_min, range_max."""


class BagUnavailableError(PPBookError, ImportError):
    """The optional ``rosbags`` library is not installed."""


def _typestore():
    try:
        from rosbags.typesys import Stores, get_typestore
    except ImportError as exc:
        raise BagUnavailableError(
            "writing a ROS 2 bag needs the optional 'rosbags' library; install it with "
            "pip install ppbook[bag] (or: pip install rosbags)") from exc
    return get_typestore(Stores.ROS2_HUMBLE)


def _stamp(ts, seconds: float):
    sec = math.floor(seconds)
    return ts.types["builtin_interfaces/msg/Time"](sec=int(sec),
                                                   nanosec=int(round((seconds - sec) * 1e9)))


def _header(ts, seconds, frame):
    return ts.types["std_msgs/msg/Header"](stamp=_stamp(ts, seconds), frame_id=frame)


def _pose(ts, x, y, yaw):
    T = ts.types
    return T["geometry_msgs/msg/Pose"](
        position=T["geometry_msgs/msg/Point"](x=float(x), y=float(y), z=0.0),
        orientation=T["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=math.sin(yaw / 2.0),
                                                      w=math.cos(yaw / 2.0)))


def _twist(ts, v, w):
    V = ts.types["geometry_msgs/msg/Vector3"]
    return ts.types["geometry_msgs/msg/Twist"](linear=V(x=float(v), y=0.0, z=0.0),
                                               angular=V(x=0.0, y=0.0, z=float(w)))


def _path(ts, xy, seconds):
    T = ts.types
    header = _header(ts, seconds, ODOM_FRAME)
    xy = np.asarray(xy, dtype=float)
    heading = np.arctan2(np.diff(xy[:, 1], append=xy[-1, 1]), np.diff(xy[:, 0], append=xy[-1, 0]))
    if len(xy) > 1:
        heading[-1] = heading[-2]
    poses = [T["geometry_msgs/msg/PoseStamped"](header=header, pose=_pose(ts, x, y, a))
             for (x, y), a in zip(xy, heading)]
    return T["nav_msgs/msg/Path"](header=header, poses=poses)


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
    """(topic, msgtype, [(time [s], message), ...]) of every topic the Run has."""
    T = ts.types
    log = run.log
    t = log["t"].to_numpy(dtype=float) + start
    x, y, yaw = _pose_columns(log)
    va = log["v_actual"].to_numpy(dtype=float) if "v_actual" in log else log["v"].to_numpy(float)
    wa = log["w_actual"].to_numpy(dtype=float) if "w_actual" in log else log["w"].to_numpy(float)
    v, w = log["v"].to_numpy(dtype=float), log["w"].to_numpy(dtype=float)
    zeros36 = np.zeros(36)
    odom, cmd, tf = [], [], []
    for k in range(len(log)):
        header = _header(ts, t[k], ODOM_FRAME)
        pose = _pose(ts, x[k], y[k], yaw[k])
        odom.append((t[k], T["nav_msgs/msg/Odometry"](
            header=header, child_frame_id=BASE_FRAME,
            pose=T["geometry_msgs/msg/PoseWithCovariance"](pose=pose, covariance=zeros36),
            twist=T["geometry_msgs/msg/TwistWithCovariance"](twist=_twist(ts, va[k], wa[k]),
                                                             covariance=zeros36))))
        cmd.append((t[k], _twist(ts, v[k], w[k])))
        transform = T["geometry_msgs/msg/Transform"](
            translation=T["geometry_msgs/msg/Vector3"](x=float(x[k]), y=float(y[k]), z=0.0),
            rotation=pose.orientation)
        tf.append((t[k], T["tf2_msgs/msg/TFMessage"](transforms=[
            T["geometry_msgs/msg/TransformStamped"](header=header, child_frame_id=BASE_FRAME,
                                                    transform=transform)])))
    topics = [("/odom", "nav_msgs/msg/Odometry", odom),
              ("/cmd_vel", "geometry_msgs/msg/Twist", cmd),
              ("/tf", "tf2_msgs/msg/TFMessage", tf),
              ("/waypoints_local", "nav_msgs/msg/Path", _local_vector(ts, run, t[0], start))]
    if "replan" in log:            # the seed's replanner topics (Float64, as its nodes used)
        f64 = T["std_msgs/msg/Float64"]
        for topic, column in (("/replan", "replan"), ("/parada", "stop"),
                              ("/waypoint_return_index", "return_index")):
            values = log[column].to_numpy(dtype=float)
            topics.append((topic, "std_msgs/msg/Float64",
                           [(t[k], f64(data=float(values[k]))) for k in range(len(log))]))
    if getattr(run, "waypoints", None) is not None:
        topics.append(("/waypoints_planner_global", "nav_msgs/msg/Path",
                       [(t[0], _path(ts, run.waypoints, t[0]))]))
    scans = getattr(run, "scans", None)
    if scans is not None:
        scans = np.asarray(scans, dtype=np.float32)
        require(scans.ndim == 2 and len(scans) == len(log),
                f"run.scans must have one row of ranges per log row, shape ({len(log)}, beams); "
                f"got shape {scans.shape}")
        beams = scans.shape[1]
        lidar = run.params.lidar
        increment = 2.0 * math.pi / beams
        dt = float(np.median(np.diff(t))) if len(t) > 1 else 0.0
        scan = [(t[k], T["sensor_msgs/msg/LaserScan"](
            header=_header(ts, t[k], SCAN_FRAME), angle_min=0.0,
            angle_max=float((beams - 1) * increment), angle_increment=float(increment),
            time_increment=0.0, scan_time=dt, range_min=float(lidar.range_min),
            range_max=float(lidar.range_max), ranges=scans[k],
            intensities=np.zeros(0, np.float32)))
            for k in range(len(log))]
        topics.append(("/scan", "sensor_msgs/msg/LaserScan", scan))
    return topics


def to_rosbag(run, path, *, start: float = 0.0, version: int = 8) -> Path:
    """Write ``run`` as a ROS 2 bag folder at ``path`` (sqlite3 storage, CDR messages).

    Parameters
    ----------
    run : Run
        A simulated mission (:func:`ppbook.simulate`); ``run.scans`` (ticks, beams) [m], when
        present, is written to ``/scan``.
    path : str or Path
        The bag folder to create; it must not exist yet.
    start : float
        Offset [s] added to the log's ``t`` for the stamps (0: the bag starts at the epoch).
    version : {8, 9}
        rosbag2 metadata version (8 is read by Humble and later).

    Returns
    -------
    Path
        ``path``. The bag is written into a temporary folder beside it and renamed into place,
        so a reader never sees half a bag and a failure leaves nothing behind.
    """
    path = Path(path)
    require(not path.exists(), f"{path} already exists; a bag is a new folder: remove it or "
                               f"pick another path")
    require(math.isfinite(float(start)), f"start must be a finite number of seconds, got {start!r}")
    require(len(run.log) > 0, "the run's log is empty; nothing to write")
    ts = _typestore()
    from rosbags.rosbag2 import Writer

    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(dir=path.parent, prefix=f".{path.name}."))
    try:
        bag = tmp / path.name
        with Writer(bag, version=version) as writer:
            for topic, msgtype, messages in _messages(ts, run, float(start)):
                connection = writer.add_connection(topic, msgtype, typestore=ts)
                for seconds, message in messages:
                    writer.write(connection, int(round(seconds * 1e9)),
                                 ts.serialize_cdr(message, msgtype))
        os.rename(bag, path)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return path


__all__ = ["BagUnavailableError", "to_rosbag"]
