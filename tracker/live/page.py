"""The live view's page: the MJPEG stream and the run's status, polled from ``/status.json``.

A plain page with no external resources (it is served on loopback, often with no network): a
few lines of inline JavaScript fetch the status twice a second and fill the table (the truth
row only on ``--augment`` runs, the note only once there is one, such as a stream's
reconnect); when the run ends and the server with it, the page says so.
"""

from __future__ import annotations

#: [ms] how often the page asks for the status.
POLL_MS = 500

PAGE = f"""<!doctype html><html><head><meta charset="utf-8"><title>handtrack</title>
<style>body{{background:#222;color:#ddd;font-family:sans-serif;text-align:center;margin:8px}}
table{{margin:6px auto;border-collapse:collapse}}td{{padding:1px 10px;text-align:left}}
td:first-child{{color:#999;text-align:right}}#state{{font-weight:bold}}</style>
</head><body><h3 style="margin:4px">handtrack live view</h3>
<img src="/stream" alt="live view" width="640" height="480">
<table>
<tr><td>tracker</td><td id="tracker">-</td></tr>
<tr><td>state</td><td id="state">-</td></tr>
<tr id="truth" hidden><td>on the true hand</td><td id="on_true_hand">-</td></tr>
<tr><td>fps</td><td id="fps">-</td></tr>
<tr><td>frames</td><td id="frames">-</td></tr>
<tr><td>source</td><td id="source">-</td></tr>
<tr id="noted" hidden><td>note</td><td id="note"></td></tr>
</table>
<script>
const $ = id => document.getElementById(id);
async function poll() {{
  try {{
    const s = await (await fetch("/status.json", {{cache: "no-store"}})).json();
    for (const k of ["tracker", "state", "frames", "source", "note"]) $(k).textContent = s[k] ?? "";
    $("fps").textContent = s.fps.toFixed(1);
    $("truth").hidden = s.on_true_hand === null;
    $("noted").hidden = !s.note;
    $("on_true_hand").textContent = s.on_true_hand ? "yes" : "no";
    $("state").style.color = s.state === "on the hand" ? "#4e4" : "#f66";
  }} catch (e) {{
    $("state").textContent = "run ended (no answer from the tracker)";
  }}
  setTimeout(poll, {POLL_MS});
}}
poll();
</script></body></html>""".encode()
