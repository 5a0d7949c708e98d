"""A network camera for the tests: JPEG frames served as MJPEG over HTTP on 127.0.0.1.

Each connection plays one :class:`Play` of the plan: a range of frames, then the connection
closed (a camera's server restarting) or held open with nothing more sent (a network gone
quiet); connections past the plan get 503, as a camera that is down. Frames are paced at
``fps`` (0: as fast as the client reads).
"""

from __future__ import annotations

import socket
import threading
from dataclasses import dataclass
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

import cv2
import numpy as np

BOUNDARY = "cam"
#: JPEG quality of the served frames: a webcam's MJPEG mode.
QUALITY = 90


@dataclass(frozen=True)
class Play:
    """Frames ``start`` .. ``stop`` - 1 (indices modulo the clip's length), then ``close`` the
    connection or ``stall``: keep it open, silent, until the server closes."""

    start: int
    stop: int
    end: str = "close"


def jpegs(frames_rgb) -> list[bytes]:
    return [cv2.imencode(".jpg", np.ascontiguousarray(f[..., ::-1]),
                         [cv2.IMWRITE_JPEG_QUALITY, QUALITY])[1].tobytes() for f in frames_rgb]


class MjpegServer:
    def __init__(self, frames: list[bytes], plan: list[Play], fps: float = 0.0) -> None:
        self.frames, self.plan, self.fps = frames, plan, fps
        self.stopping = threading.Event()
        self.lock = threading.Lock()
        self.connections = 0
        #: set when connection i (of the plan) has finished playing
        self.played = [threading.Event() for _ in plan]
        server = self

        class Handler(BaseHTTPRequestHandler):
            def log_message(self, *args) -> None:
                pass

            def do_GET(self) -> None:
                with server.lock:
                    i, server.connections = server.connections, server.connections + 1
                if i >= len(server.plan):
                    self.send_error(503, "camera down")
                    return
                try:
                    server._play(self, server.plan[i])
                except (BrokenPipeError, ConnectionResetError):
                    pass
                finally:
                    server.played[i].set()

        self.httpd = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
        self.httpd.daemon_threads = True
        self.url = f"http://127.0.0.1:{self.httpd.server_address[1]}/video.mjpg"
        threading.Thread(target=self.httpd.serve_forever, daemon=True).start()

    def _play(self, handler: BaseHTTPRequestHandler, play: Play) -> None:
        handler.send_response(200)
        handler.send_header("Content-Type", f"multipart/x-mixed-replace; boundary={BOUNDARY}")
        handler.end_headers()
        for k in range(play.start, play.stop):
            if self.stopping.is_set():
                return
            jpeg = self.frames[k % len(self.frames)]
            handler.wfile.write(f"--{BOUNDARY}\r\nContent-Type: image/jpeg\r\n"
                                f"Content-Length: {len(jpeg)}\r\n\r\n".encode() + jpeg + b"\r\n")
            handler.wfile.flush()
            if self.fps:
                self.stopping.wait(1 / self.fps)  # a camera's frame interval
        if play.end == "stall":
            self.stopping.wait()
        handler.connection.shutdown(socket.SHUT_RDWR)

    def close(self) -> None:
        self.stopping.set()
        self.httpd.shutdown()
        self.httpd.server_close()
