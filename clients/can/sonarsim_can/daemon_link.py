"""The bridge's native connection to sonarsimd (sonarsim.Client): the vehicle pose, read and set."""

from __future__ import annotations

import logging
from typing import Sequence

from sonarsim import Client
from sonarsim.client import vehicle_from_sonar
from sonarsim.wire import CodedError

from sonarsim_can.pose import quaternion_rpy

logger = logging.getLogger(__name__)

# What a call raises when the daemon is away or refuses: the link then connects again on the next call.
DaemonError = (OSError, CodedError)


class DaemonLink:
    """One connection, opened on first use and again after a failure. Not thread-safe: the bridge
    calls it from one worker at a time."""

    def __init__(self, url: str, token: str | None = None, timeout: float = 5.0):
        self.url = url
        self.token = token  # the daemon's, if it has one: setting the pose is control
        self.timeout = timeout
        self._client: Client | None = None

    def _connected(self) -> Client:
        if self._client is None:
            self._client = Client(self.url, timeout=self.timeout, name="sonarsim-can", token=self.token)
            logger.info("daemon %s connected", self.url)
        return self._client

    def _call(self, method, *args, **kwargs):
        try:
            return method(self._connected(), *args, **kwargs)
        except DaemonError:
            self.close()
            raise

    def vehicle_pose(self) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
        """The daemon's vehicle pose now, (x, y, z) and roll, pitch, yaw (ENU/FLU, m and rad).

        The native protocol reports poses only in frames, so this renders one lockstep ping of the
        first sonar and takes its mount off the sonar's pose."""

        def read(client: Client):
            frame = client.ping()
            mount = client.config(frame.sonar).mount
            position, q = vehicle_from_sonar(
                frame.position,
                frame.orientation_wxyz,
                (mount.position.x, mount.position.y, mount.position.z),
                (mount.orientation.w, mount.orientation.x, mount.orientation.y, mount.orientation.z),
            )
            return position, quaternion_rpy(q)

        return self._call(read)

    def set_pose(self, position: Sequence[float], rpy: Sequence[float], stamp: float) -> None:
        self._call(Client.set_pose, position, rpy, stamp)

    def close(self) -> None:
        if self._client is not None:
            self._client.close()
            self._client = None
