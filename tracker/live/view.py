"""A live view for headless machines: an MJPEG stream and a small page over HTTP.

OpenCV's headless wheel has no windows, so ``handtrack track --view`` serves the annotated
frames with the standard library's ``http.server`` in a background thread, on the loopback
interface by default: ``/`` is a page showing the stream, ``/stream`` the MJPEG stream
(multipart/x-mixed-replace), ``/frame.jpg`` the latest frame.
"""

from __future__ import annotations

import threading
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

import cv2
import numpy as np

PAGE = b"""<!doctype html><html><head><title>handtrack</title>
<style>body{background:#222;color:#ddd;font-family:sans-serif;text-align:center}</style>
</head><body><h3>handtrack live view</h3><img src="/stream" alt="live view"></body></html>"""
BOUNDARY = "frame"
JPEG_QUALITY = 80


class ViewServer:
    """Serve the latest published frame; :meth:`publish` from the tracking loop."""

    def __init__(self, host: str = "127.0.0.1", port: int = 8765) -> None:
        self._jpeg: bytes | None = None
        self._seq = 0
        self._cond = threading.Condition()
        self._running = True
        server = self

        class Handler(BaseHTTPRequestHandler):
            def log_message(self, *args) -> None:  # keep the terminal for the summary
                pass

            def do_GET(self) -> None:
                if self.path == "/":
                    self._send(b"text/html; charset=utf-8", PAGE)
                elif self.path == "/frame.jpg":
                    jpeg = server.wait_frame(-1, timeout=5.0)
                    if jpeg is None:
                        self.send_error(503, "no frame yet")
                    else:
                        self._send(b"image/jpeg", jpeg[1])
                elif self.path == "/stream":
                    self._stream()
                else:
                    self.send_error(404)

            def _send(self, ctype: bytes, body: bytes) -> None:
                self.send_response(200)
                self.send_header("Content-Type", ctype.decode())
                self.send_header("Content-Length", str(len(body)))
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
                        got = server.wait_frame(seq, timeout=1.0)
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

    def publish(self, rgb: np.ndarray) -> None:
        ok, buf = cv2.imencode(".jpg", cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR),
                               [cv2.IMWRITE_JPEG_QUALITY, JPEG_QUALITY])
        if ok:
            with self._cond:
                self._jpeg, self._seq = buf.tobytes(), self._seq + 1
                self._cond.notify_all()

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
