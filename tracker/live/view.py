"""A live view for headless machines: an MJPEG stream, the run's status and a page, over HTTP.

OpenCV's headless wheel has no windows, so ``handtrack track --view`` serves the annotated
frames with the standard library's ``http.server`` in a background thread, on the loopback
interface by default: ``/`` is a page showing the stream and the status
(:mod:`tracker.live.page`), ``/stream`` the MJPEG stream (multipart/x-mixed-replace),
``/frame.jpg`` the latest frame, ``/status.json`` what the loop knows (tracker, state, frames,
source, the last note such as a reconnect, and the frame rate over the last second).
"""

from __future__ import annotations

import json
import threading
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

import cv2
import numpy as np

from tracker.live.page import PAGE
from tracker.live.status import WAITING, FrameRate

BOUNDARY = "frame"
#: JPEG quality of the streamed frames (0-100): sharp enough to see features, ~40 kB a frame.
JPEG_QUALITY = 80
#: [s] how long /frame.jpg waits for a first frame, and a stream for the next one before it
#: checks whether the server is closing.
FRAME_WAIT_S, STREAM_WAIT_S = 5.0, 1.0


class ViewServer:
    """Serve the latest published frame and status; :meth:`publish` from the tracking loop."""

    def __init__(self, host: str = "127.0.0.1", port: int = 8765) -> None:
        self._jpeg: bytes | None = None
        self._seq = 0
        self._cond = threading.Condition()
        self._running = True
        self._rate = FrameRate()
        self._status = {"tracker": "", "source": "", "frames": 0, "state": WAITING,
                        "lost": True, "has_position": False, "on_true_hand": None, "note": ""}
        server = self

        class Handler(BaseHTTPRequestHandler):
            def log_message(self, *args) -> None:  # keep the terminal for the summary
                pass

            def do_GET(self) -> None:
                if self.path == "/":
                    self._send("text/html; charset=utf-8", PAGE)
                elif self.path == "/status.json":
                    self._send("application/json", json.dumps(server.status()).encode())
                elif self.path == "/frame.jpg":
                    jpeg = server.wait_frame(-1, timeout=FRAME_WAIT_S)
                    if jpeg is None:
                        self.send_error(503, "no frame yet")
                    else:
                        self._send("image/jpeg", jpeg[1])
                elif self.path == "/stream":
                    self._stream()
                else:
                    self.send_error(404)

            def _send(self, ctype: str, body: bytes) -> None:
                self.send_response(200)
                self.send_header("Content-Type", ctype)
                self.send_header("Content-Length", str(len(body)))
                self.send_header("Cache-Control", "no-store")
                self.end_headers()
                self.wfile.write(body)

            def _stream(self) -> None:
                self.send_response(200)
                self.send_header("Content-Type",
                                 f"multipart/x-mixed-replace; boundary={BOUNDARY}")
                self.end_headers()
                seq = -1
                try:
                    while server._running:
                        got = server.wait_frame(seq, timeout=STREAM_WAIT_S)
                        if got is None:
                            continue
                        seq, jpeg = got
                        self.wfile.write(f"--{BOUNDARY}\r\nContent-Type: image/jpeg\r\n"
                                         f"Content-Length: {len(jpeg)}\r\n\r\n".encode())
                        self.wfile.write(jpeg + b"\r\n")
                except (BrokenPipeError, ConnectionResetError):
                    pass

        self.httpd = ThreadingHTTPServer((host, port), Handler)
        self.httpd.daemon_threads = True
        self.url = f"http://{host}:{self.httpd.server_address[1]}"
        self._thread = threading.Thread(target=self.httpd.serve_forever, daemon=True)
        self._thread.start()

    def update(self, **fields) -> None:
        """Set status fields (``tracker``, ``source``, ``note``, ...) without a frame."""
        with self._cond:
            self._status.update(fields)

    def publish(self, rgb: np.ndarray, **fields) -> None:
        """Show frame ``rgb``; ``fields`` update the status (see
        :func:`tracker.live.status.frame_status`)."""
        ok, buf = cv2.imencode(".jpg", cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR),
                               [cv2.IMWRITE_JPEG_QUALITY, JPEG_QUALITY])
        with self._cond:
            self._rate.tick()
            self._status.update(fields)
            if ok:
                self._jpeg, self._seq = buf.tobytes(), self._seq + 1
                self._cond.notify_all()

    def status(self) -> dict:
        """The status fields, with ``fps`` measured now over the last second."""
        with self._cond:
            return {**self._status, "fps": round(self._rate.fps(), 1)}

    def wait_frame(self, after: int, timeout: float) -> tuple[int, bytes] | None:
        """The latest frame newer than sequence number ``after`` (-1: any), or None."""
        with self._cond:
            self._cond.wait_for(lambda: self._jpeg is not None and self._seq > after
                                or not self._running, timeout=timeout)
            if self._jpeg is None or self._seq <= after:
                return None
            return self._seq, self._jpeg

    def close(self) -> None:
        with self._cond:
            self._running = False
            self._cond.notify_all()
        self.httpd.shutdown()
        self.httpd.server_close()
