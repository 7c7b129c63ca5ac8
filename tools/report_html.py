#!/usr/bin/env python3
"""report.html for a hopslope result folder (Debian's /usr/bin/python3, standard library only).

  report_html.py DIR [--slope-deg PHI] [--heading-deg H]   -> DIR/report.html

One self-contained, offline page: nothing is fetched (a Content-Security-Policy forbids it;
the plots are inlined as data: URIs, the player is inline script). It holds

- an animation player of the hopper, one canvas per trajectory in the folder, side by side
  (play/pause, scrub, speed, a zoom that follows the foot, touchdowns, bounces and falls
  marked; side view x-z, top view x-y and a rotatable 3-D view for runs in space);
- the folder's tables (summary.csv, or a sweep's results.csv), its text reports and plots.

The trajectories are decimated for the player (at most --frames frames per run, default
600, positions in nm relative to the first sample); touchdowns and bounces are found on
every sample of the CSV, so none is lost to decimation. After drawing every run once the
page sets data-rendered="N" and data-runs="M" on <body> (and, once loaded, data-images and
data-images-loaded: the inlined plots that decoded) and writes "rendered N of M runs"
into #render-status (tests/report_html_test.sh reads them in headless Chromium).
Folder kinds: run (run.json + trajectory.csv or .h5), compare (runs.json + traj_*.csv or
traj_*.h5), paper (paper.json + traj_*.csv or .h5), sweep (sweep.json + results.csv, no trajectories).
"""
import argparse
import base64
import csv
import glob
import html
import json
import math
import os
import sys

from engine_colors import engine_color  # noqa: E402  (beside this script)
import trajectory_io  # noqa: E402  (beside this script: CSV or HDF5 trajectories)


def esc(s):
    return html.escape(str(s), quote=True)


def load_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def kind_of(d):
    for name, kind in (("run.json", "run"), ("runs.json", "compare"), ("paper.json", "paper"), ("sweep.json", "sweep")):
        if os.path.isfile(os.path.join(d, name)):
            return kind
    raise SystemExit(f"report_html.py: {d} holds no run.json, runs.json, paper.json or sweep.json")


def run_records(d, kind):
    """The run objects of the folder (for a bounce limit, status and labels), or []."""
    if kind == "run":
        j = load_json(os.path.join(d, "run.json"))
        return [j] if isinstance(j, dict) else []
    if kind == "compare":
        j = load_json(os.path.join(d, "runs.json"))
        return j if isinstance(j, list) else []
    return []


def summary_rows(d):
    p = os.path.join(d, "summary.csv")
    if not os.path.isfile(p):
        return []
    with open(p, newline="") as f:
        return list(csv.DictReader(trajectory_io.csv_lines(f)))


def truthy(v):
    return str(v).strip().lower() in ("1", "true", "yes")


def label_of(path):
    name = os.path.splitext(os.path.basename(path))[0]
    return name[5:] if name.startswith("traj_") else name


def trajectory(path, frames, bounce_limit_s):
    """Decimated frames and every contact of one trajectory CSV."""
    head, rows = trajectory_io.rows(path)  # CSV or HDF5
    col = {k: i for i, k in enumerate(head)}
    need = ["t_s", "body_x_m", "body_z_m", "foot_x_m", "foot_z_m", "stance"]
    for k in need:
        if k not in col:
            raise SystemExit(f"report_html.py: {path} has no column {k}")
    if not rows:
        raise SystemExit(f"report_html.py: {path} has no samples")
    has_y = "body_y_m" in col and "foot_y_m" in col
    ix = [col[k] for k in ("t_s", "body_x_m", "body_z_m", "foot_x_m", "foot_z_m")]
    iy = [col["body_y_m"], col["foot_y_m"]] if has_y else []
    ist = col["stance"]
    t0 = float(rows[0][ix[0]])
    ref = [float(rows[0][i]) for i in ix[1:]] + [float(rows[0][i]) for i in iy]
    in_space = has_y and any(float(row[i]) != 0.0 for row in rows for i in iy)
    # Contacts on every sample: [t_start, t_end, foot x, y, z at the start, is_bounce].
    contacts = []
    start = None
    for row in rows:
        s = float(row[ist]) > 0.5
        if s and start is None:
            start = row
        elif not s and start is not None:
            contacts.append((start, row))
            start = None
    if start is not None:
        contacts.append((start, None))
    ev = []
    for a, b in contacts:
        ta = float(a[ix[0]])
        tb = float(b[ix[0]]) if b is not None else None
        bounce = tb is not None and bounce_limit_s is not None and (tb - ta) < bounce_limit_s
        fy = float(a[iy[1]]) if has_y else 0.0
        ev.append([round(ta, 6), round(float(a[ix[3]]) - ref[2], 9), round(fy - (ref[5] if has_y else 0.0), 9),
                   round(float(a[ix[4]]) - ref[3], 9), 1 if bounce else 0])
    step = max(1, math.ceil(len(rows) / frames))
    picked = rows[::step]
    if picked[-1] is not rows[-1]:
        picked.append(rows[-1])
    nm = 1e9

    def q(v):
        return int(round(v * nm))

    cols = {"t": [round(float(row[ix[0]]) - t0, 6) for row in picked]}
    for name, i, k in (("bx", ix[1], 0), ("bz", ix[2], 1), ("fx", ix[3], 2), ("fz", ix[4], 3)):
        cols[name] = [q(float(row[i]) - ref[k]) for row in picked]
    if in_space:
        cols["by"] = [q(float(row[iy[0]]) - ref[4]) for row in picked]
        cols["fy"] = [q(float(row[iy[1]]) - ref[5]) for row in picked]
    cols["st"] = [1 if float(row[ist]) > 0.5 else 0 for row in picked]
    return {"ref": ref, "t0": t0, "frames": cols, "events": ev, "in_space": in_space, "samples": len(rows)}


def png_or_svg_inline(path):
    ext = os.path.splitext(path)[1].lower()
    with open(path, "rb") as f:
        data = f.read()
    if ext == ".svg":
        return '<img alt="{0}" src="data:image/svg+xml;base64,{1}">'.format(esc(os.path.basename(path)), base64.b64encode(data).decode())
    if ext == ".png":
        return '<img alt="{0}" src="data:image/png;base64,{1}">'.format(esc(os.path.basename(path)), base64.b64encode(data).decode())
    return '<p>{0}: a PDF, beside this page</p>'.format(esc(os.path.basename(path)))


def table_html(rows, limit=400):
    if not rows:
        return ""
    keys = list(rows[0].keys())
    out = ['<div class="tablewrap"><table><thead><tr>']
    out += ["<th>%s</th>" % esc(k) for k in keys]
    out.append("</tr></thead><tbody>")
    for r in rows[:limit]:
        out.append("<tr>" + "".join("<td>%s</td>" % esc(r.get(k, "")) for k in keys) + "</tr>")
    out.append("</tbody></table></div>")
    if len(rows) > limit:
        out.append("<p>the first %d of %d rows; every row is in the CSV beside this page</p>" % (limit, len(rows)))
    return "".join(out)


def runs_for_player(d, kind, frames):
    """The trajectories of the folder, each with engine, mode, status and fall."""
    files = sorted(f for g in trajectory_io.TRAJECTORY_GLOBS for f in glob.glob(os.path.join(d, g)))
    for name in ("trajectory.csv", "trajectory.h5"):
        if kind == "run" and os.path.isfile(os.path.join(d, name)):
            files = [os.path.join(d, name)]
    records = run_records(d, kind)
    summary = summary_rows(d)
    colors = {}
    runs = []
    for path in files:
        label = label_of(path)
        rec = None
        if kind == "run" and records:
            rec = records[0]
        else:
            for r in records:
                if "%s_%s" % (r.get("engine"), r.get("control")) == label and r.get("label", "").endswith(r.get("control", "")):
                    rec = r
                    break
        srow = None
        for s in summary:
            if kind == "paper" and "%s_%s" % (s.get("engine"), s.get("label", "").replace("(", "_").replace(")", "_").replace("*", "_")) == label:
                srow = s
            elif kind != "paper" and rec is not None and s.get("label") == rec.get("label") and rec.get("label"):
                srow = s
        if rec is not None:
            engine, mode = rec.get("engine", "?"), rec.get("control", "?")
        elif srow is not None:
            engine, mode = srow.get("engine", "?"), srow.get("label", srow.get("control", "?"))
        else:
            parts = label.split("_", 1)
            engine, mode = parts[0], parts[1] if len(parts) > 1 else ""
        bounce_limit = rec.get("bounce_limit_s") if rec else None
        status = (rec or {}).get("status") or (srow or {}).get("status") or "ok"
        if status == "crashed":
            continue  # its isolated worker crashed: no samples to animate (the tables show the row)
        t = trajectory(path, frames, bounce_limit)
        fell = bool((rec or {}).get("fell")) if rec is not None else truthy((srow or {}).get("fell", "0"))
        fall_t = (rec or {}).get("fall_time_s") if rec is not None else (srow or {}).get("fall_time_s") or None
        status_t = (rec or {}).get("status_time_s")
        drift = (rec or {}).get("drift_m") if rec is not None else (srow or {}).get("drift_m")
        runs.append({
            "file": os.path.basename(path), "engine": engine, "mode": mode,
            "color": engine_color(engine, colors),
            "status": status, "fell": fell,
            "fall_t": float(fall_t) - t["t0"] if fall_t not in (None, "") else None,
            "status_t": float(status_t) - t["t0"] if status_t not in (None, "") else None,
            "drift_m": float(drift) if drift not in (None, "") else None,
            "ref": t["ref"], "frames": t["frames"], "events": t["events"], "in_space": t["in_space"],
            "samples": t["samples"],
        })
    # Engines in the order the folder lists them (runs.json, summary.csv), modes none, step1,
    # both: one row per engine on a wide screen.
    order = []
    for r in records + summary:
        if r.get("engine") and r["engine"] not in order:
            order.append(r["engine"])
    modes = ["none", "step1", "both", "damping"]
    runs.sort(key=lambda r: (order.index(r["engine"]) if r["engine"] in order else len(order), r["engine"],
                             modes.index(r["mode"]) if r["mode"] in modes else len(modes), r["file"]))
    return runs


def folder_name(d):
    """The result folder's name (also while hopslope writes it, as .NAME.hopslope-new)."""
    n = os.path.basename(os.path.abspath(d))
    if n.startswith(".") and n.endswith(".hopslope-new"):
        n = n[1:-len(".hopslope-new")]
    return n


PLAYER_JS = r"""
window.addEventListener('load', function () {
  var imgs = document.images, ok = 0;
  for (var i = 0; i < imgs.length; i++) if (imgs[i].complete && imgs[i].naturalWidth > 0) ok++;
  document.body.dataset.images = String(imgs.length);
  document.body.dataset.imagesLoaded = String(ok);
});
(function () {
  'use strict';
  var D = JSON.parse(document.getElementById('hop-data').textContent);
  var runs = D.runs, body = document.body, status = document.getElementById('render-status');
  body.dataset.runs = String(runs.length);
  body.dataset.rendered = '0';
  window.addEventListener('error', function (e) { status.textContent = 'error: ' + e.message; body.dataset.error = e.message; });
  if (!runs.length) { status.textContent = 'rendered 0 of 0 runs (this folder holds no trajectories)'; return; }
  var NM = 1e-9, phi = D.slope_deg * Math.PI / 180, head = D.heading_deg * Math.PI / 180;
  var anySpace = runs.some(function (r) { return r.in_space; });
  var tEnd = 0;
  runs.forEach(function (r) { tEnd = Math.max(tEnd, r.frames.t[r.frames.t.length - 1]); });
  var $ = function (id) { return document.getElementById(id); };
  var play = $('play'), scrub = $('scrub'), speed = $('speed'), zoom = $('zoom'), follow = $('follow'),
      view = $('view'), tlabel = $('tlabel'), zlabel = $('zlabel');
  if (!anySpace) { view.querySelector('option[value=top]').disabled = true; view.querySelector('option[value=d3]').disabled = true; }
  else view.value = 'd3';
  var yaw = -0.6, pitch = 0.35, t = 0, playing = false, last = null;
  var canvases = [];
  var grid = $('players');
  runs.forEach(function (r, i) {
    var box = document.createElement('figure');
    var c = document.createElement('canvas');
    c.width = 380; c.height = 300; c.className = 'player';
    var cap = document.createElement('figcaption');
    cap.innerHTML = '<span class="sw" style="background:' + r.color + '"></span><b>' + r.engine + '</b> · ' + r.mode +
      ' · ' + (r.status !== 'ok' ? '<b class="bad">' + r.status + '</b>' : (r.fell ? '<b class="bad">fell</b>' : 'no fall')) +
      (r.drift_m !== null ? ' · drift ' + si(r.drift_m) : '');
    box.appendChild(c); box.appendChild(cap); grid.appendChild(box);
    canvases.push(c);
    var drag = null;
    c.addEventListener('mousedown', function (e) { drag = [e.clientX, e.clientY]; });
    window.addEventListener('mouseup', function () { drag = null; });
    c.addEventListener('mousemove', function (e) {
      if (!drag || view.value !== 'd3') return;
      yaw += (e.clientX - drag[0]) * 0.01; pitch = Math.max(-1.5, Math.min(1.5, pitch + (e.clientY - drag[1]) * 0.01));
      drag = [e.clientX, e.clientY]; drawAll();
    });
  });

  function si(m) {
    if (m === null || !isFinite(m)) return 'n/a';
    var a = Math.abs(m), u = [[1, 'm'], [1e-2, 'cm'], [1e-3, 'mm'], [1e-6, 'µm'], [1e-9, 'nm']];
    for (var k = 0; k < u.length; k++) if (a >= u[k][0] || k === u.length - 1) return (m / u[k][0]).toPrecision(3) + ' ' + u[k][1];
  }
  function spanOf() { return Math.pow(10, parseFloat(zoom.value)); }  // metres across the canvas
  function frameAt(r, time) {  // the last frame at or before time (binary search)
    var ts = r.frames.t, lo = 0, hi = ts.length - 1;
    if (time >= ts[hi]) return hi;
    while (hi - lo > 1) { var m = (lo + hi) >> 1; if (ts[m] <= time) lo = m; else hi = m; }
    return lo;
  }
  // World point (x, y, z relative to the first sample, metres) -> view coordinates (u right, v up).
  function project(x, y, z) {
    var v = view.value;
    if (v === 'side') return [x, z];
    if (v === 'top') return [x, y];
    var cx = Math.cos(yaw), sx = Math.sin(yaw), cp = Math.cos(pitch), sp = Math.sin(pitch);
    var u = cx * x - sx * y, w = sx * x + cx * y;
    return [u, cp * z - sp * w];
  }
  function slopeZ(r, x, y) {  // the slope through the first foot point, falling along the heading
    var h = Math.cos(head) * (x) + Math.sin(head) * (y);
    return h * Math.tan(phi);
  }
  function pos(r, k, i) {
    var f = r.frames;
    return [f[k + 'x'][i] * NM, f[k + 'y'] ? f[k + 'y'][i] * NM : 0, f[k + 'z'][i] * NM];
  }
  function draw(c, r) {
    var g = c.getContext('2d'), W = c.width, H = c.height;
    g.fillStyle = '#f3f6fa'; g.fillRect(0, 0, W, H);
    var i = frameAt(r, t), span = spanOf(), s = W / span;
    var foot = pos(r, 'f', i), bodyp = pos(r, 'b', i);
    var centre;
    if (follow.checked) centre = project(foot[0], foot[1], foot[2]);
    else { var b0 = project(0, 0, 0); centre = [b0[0], b0[1] + 0.25 * span * H / W]; }
    function P(p) { var q = project(p[0], p[1], p[2]); return [W / 2 + (q[0] - centre[0]) * s, H / 2 - (q[1] - centre[1]) * s]; }
    // The ground: a line in the side view, a grid of the slope plane in 3-D, the fall line on top.
    g.strokeStyle = '#7a7a7a'; g.lineWidth = 1.5;
    var gx = foot[0], gy = foot[1], L = span * 3;
    if (view.value === 'side') {
      var a = P([gx - L, 0, slopeZ(r, gx - L, 0) + groundOffset(r)]), b = P([gx + L, 0, slopeZ(r, gx + L, 0) + groundOffset(r)]);
      g.beginPath(); g.moveTo(a[0], a[1]); g.lineTo(b[0], b[1]); g.stroke();
    } else if (view.value === 'd3') {
      g.strokeStyle = '#c4c9d0'; g.lineWidth = 1;
      var n = 8, st = L / n;
      for (var k = -n; k <= n; k++) {
        var p1 = P([gx + k * st, gy - L, slopeZ(r, gx + k * st, gy - L) + groundOffset(r)]), p2 = P([gx + k * st, gy + L, slopeZ(r, gx + k * st, gy + L) + groundOffset(r)]);
        g.beginPath(); g.moveTo(p1[0], p1[1]); g.lineTo(p2[0], p2[1]); g.stroke();
        p1 = P([gx - L, gy + k * st, slopeZ(r, gx - L, gy + k * st) + groundOffset(r)]); p2 = P([gx + L, gy + k * st, slopeZ(r, gx + L, gy + k * st) + groundOffset(r)]);
        g.beginPath(); g.moveTo(p1[0], p1[1]); g.lineTo(p2[0], p2[1]); g.stroke();
      }
    }
    // The body's path so far (faint), the landing points (every touchdown so far).
    g.strokeStyle = r.color; g.globalAlpha = 0.35; g.lineWidth = 1; g.beginPath();
    for (var j = 0; j <= i; j++) { var q = P(pos(r, 'b', j)); if (j === 0) g.moveTo(q[0], q[1]); else g.lineTo(q[0], q[1]); }
    g.stroke(); g.globalAlpha = 1;
    var td = 0, bo = 0;
    r.events.forEach(function (e) {
      if (e[0] - r.t0rel > t) return;
      var q = P([e[1], e[2], e[3]]);
      if (e[4]) { bo++; g.strokeStyle = '#ff7f0e'; g.lineWidth = 1.5; g.beginPath(); g.arc(q[0], q[1], 5, 0, 7); g.stroke(); }
      else { td++; g.fillStyle = '#222'; g.beginPath(); g.moveTo(q[0], q[1] - 6); g.lineTo(q[0] - 4, q[1] + 3); g.lineTo(q[0] + 4, q[1] + 3); g.fill(); }
    });
    // The landing strip: every touchdown so far along x, at the canvas's scale, about the
    // foot's x now; at a um zoom it shows the drift between hops even while the foot flies.
    var sy = H - 34;
    g.fillStyle = 'rgba(255,255,255,0.85)'; g.fillRect(0, sy - 12, W, 24);
    g.strokeStyle = '#999'; g.lineWidth = 1; g.beginPath(); g.moveTo(0, sy); g.lineTo(W, sy); g.stroke();
    var cu = follow.checked ? foot[0] : centre[0];
    r.events.forEach(function (e, k) {
      if (e[0] > t) return;
      var u = W / 2 + (e[1] - cu) * s;
      if (u < -5 || u > W + 5) return;
      g.strokeStyle = e[4] ? '#ff7f0e' : r.color; g.lineWidth = 2;
      g.beginPath(); g.moveTo(u, sy - 9); g.lineTo(u, sy + 9); g.stroke();
    });
    g.fillStyle = '#555'; g.font = '10px sans-serif'; g.fillText('landings along x (same scale)', W - 150, sy - 2);

    // Leg, body, foot at time t.
    var pb = P(bodyp), pf = P(foot);
    g.strokeStyle = '#333'; g.lineWidth = 2; g.beginPath(); g.moveTo(pb[0], pb[1]); g.lineTo(pf[0], pf[1]); g.stroke();
    g.fillStyle = r.color; g.beginPath(); g.arc(pb[0], pb[1], 9, 0, 7); g.fill();
    g.fillStyle = r.frames.st[i] ? '#111' : '#888'; g.beginPath(); g.arc(pf[0], pf[1], 4, 0, 7); g.fill();
    // Fall or divergence: marked from its time on.
    var bad = null;
    // (at the last frame too: a run stops on the sample it fell, after the last recorded one)
    var tl = r.frames.t[r.frames.t.length - 1];
    if (r.status !== 'ok' && r.status_t !== null && t >= Math.min(r.status_t, tl)) bad = r.status + ' at ' + r.status_t.toFixed(3) + ' s';
    else if (r.fell && r.fall_t !== null && t >= Math.min(r.fall_t, tl)) bad = 'FELL at ' + r.fall_t.toFixed(3) + ' s';
    if (bad) { g.strokeStyle = '#d00'; g.lineWidth = 4; g.strokeRect(2, 2, W - 4, H - 4); g.fillStyle = '#d00'; g.font = 'bold 16px sans-serif'; g.fillText(bad, 10, 44); }
    // Scale bar and readout.
    var bar = niceBar(span / 4);
    g.fillStyle = '#222'; g.fillRect(10, H - 14, bar * s, 3); g.font = '12px sans-serif'; g.fillText(si(bar), 14 + bar * s, H - 9);
    g.fillText('t = ' + t.toFixed(3) + ' s   touchdowns ' + td + (bo ? '   bounces ' + bo : '') + '   foot x ' + si(foot[0]), 10, 18);
  }
  function groundOffset(r) { return r.groundOffset; }
  function niceBar(x) { var p = Math.pow(10, Math.floor(Math.log10(x))), m = x / p; return (m >= 5 ? 5 : m >= 2 ? 2 : 1) * p; }
  // Ground through the first touchdown (the foot centre sits one radius above it: the offset
  // is measured, not assumed), else through the first foot point.
  runs.forEach(function (r) {
    r.t0rel = 0;
    var e = r.events.length ? r.events[0] : null;
    var fx = e ? e[1] : 0, fy = e ? e[2] : 0, fz = e ? e[3] : 0;
    r.groundOffset = fz - slopeZ(r, fx, fy);
  });
  function drawAll() {
    for (var k = 0; k < runs.length; k++) draw(canvases[k], runs[k]);
    tlabel.textContent = t.toFixed(3) + ' s of ' + tEnd.toFixed(3) + ' s';
    zlabel.textContent = si(spanOf()) + ' across';
  }
  function tick(now) {
    if (!playing) { last = null; return; }
    if (last !== null) t += (now - last) / 1000 * parseFloat(speed.value);
    last = now;
    if (t >= tEnd) { t = tEnd; playing = false; play.textContent = 'play'; }
    scrub.value = String(t / tEnd * 1000);
    drawAll();
    if (playing) requestAnimationFrame(tick);
  }
  play.addEventListener('click', function () {
    playing = !playing; play.textContent = playing ? 'pause' : 'play';
    if (playing) { if (t >= tEnd) t = 0; last = null; requestAnimationFrame(tick); }
  });
  scrub.addEventListener('input', function () { t = parseFloat(scrub.value) / 1000 * tEnd; drawAll(); });
  [zoom, follow, view, speed].forEach(function (el) { el.addEventListener('input', drawAll); el.addEventListener('change', drawAll); });
  // Start at the end of the runs, zoomed on the last landing point: the drift is in view at once.
  t = tEnd; scrub.value = '1000';
  // The URL's #zoom=LOG10_SPAN&t=SECONDS&view=side|top|d3 opens the player there (a view to share).
  location.hash.replace(/^#/, '').split('&').forEach(function (kv) {
    var p = kv.split('='), v = parseFloat(p[1]);
    if (p[0] === 'zoom' && isFinite(v)) zoom.value = String(v);
    if (p[0] === 't' && isFinite(v)) { t = Math.max(0, Math.min(tEnd, v)); scrub.value = String(t / tEnd * 1000); }
    if (p[0] === 'view' && /^(side|top|d3)$/.test(p[1]) && !view.querySelector('option[value=' + p[1] + ']').disabled) view.value = p[1];
  });
  var rendered = 0;
  for (var k = 0; k < runs.length; k++) { draw(canvases[k], runs[k]); rendered++; }
  drawAll();
  body.dataset.rendered = String(rendered);
  status.textContent = 'rendered ' + rendered + ' of ' + runs.length + ' runs';
})();
"""

CSS = """
body{font:14px/1.4 system-ui,sans-serif;margin:1em 2em;color:#222}
h1{font-size:1.4em} h2{font-size:1.15em;margin-top:1.6em;border-bottom:1px solid #ddd}
#controls{display:flex;gap:1em;align-items:center;flex-wrap:wrap;margin:.5em 0}
#players{display:grid;grid-template-columns:repeat(auto-fill,384px);gap:8px}
figure{margin:0} figcaption{font-size:12px} canvas.player{border:1px solid #ccc;cursor:grab}
.sw{display:inline-block;width:10px;height:10px;margin-right:4px}
.bad{color:#c00} table{border-collapse:collapse;font-size:12px} td,th{border:1px solid #ddd;padding:2px 5px;text-align:left;vertical-align:top}
.tablewrap{overflow-x:auto;max-height:36em} img{max-width:100%;border:1px solid #eee;margin:4px 0}
.prov{font-size:12px;color:#555} pre{background:#f7f7f7;padding:.6em;overflow-x:auto;font-size:12px}
"""


def build(d, slope_deg, heading_deg, frames):
    kind = kind_of(d)
    runs = runs_for_player(d, kind, frames)
    title = {"run": "hopslope run", "compare": "hopslope compare", "paper": "hopslope paper", "sweep": "hopslope sweep"}[kind]
    meta = load_json(os.path.join(d, {"run": "run.json", "compare": "runs.json", "paper": "paper.json", "sweep": "sweep.json"}[kind]))
    if kind == "run" and isinstance(meta, dict):
        title += ": %s, %s, %s" % (meta.get("engine"), meta.get("scenario"), meta.get("control"))
    if kind == "sweep" and isinstance(meta, dict):
        title += ": %s" % meta.get("name", "")
    if slope_deg is None:
        slope_deg = 30.0
        rec = run_records(d, kind)
        if rec and isinstance(rec[0].get("params"), dict):
            slope_deg = float(rec[0]["params"].get("slope_deg", slope_deg))
    parts = ["<!DOCTYPE html><html lang=en><head><meta charset=utf-8>",
             "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; script-src 'unsafe-inline'; "
             "style-src 'unsafe-inline'; img-src data:\">",
             "<title>%s</title><style>%s</style></head><body>" % (esc(title), CSS),
             "<h1>%s</h1>" % esc(title),
             "<p>%s · %s. Every file named here is in the folder beside this page.</p>" % (esc(kind), esc(folder_name(d)))]
    prov = None
    if isinstance(meta, dict):
        prov = meta.get("provenance")
        if kind == "sweep":
            prov = {"schema": meta.get("format"), "hopslope_version": meta.get("version"), "plan_id": meta.get("plan_id")}
    elif isinstance(meta, list) and meta and isinstance(meta[0], dict):
        prov = meta[0].get("provenance")
    if isinstance(prov, dict):
        cmd = prov.get("command")
        if isinstance(cmd, list):
            prov = dict(prov, command=" ".join(cmd))
        parts.append('<p class="prov" id="provenance">' + " · ".join(
            "%s: <code>%s</code>" % (esc(k), esc(v)) for k, v in prov.items()) + "</p>")
    parts.append('<h2>The hops</h2><p id="render-status">not rendered (is JavaScript on?)</p>')
    if runs:
        parts.append(
            '<div id="controls"><button id="play">play</button>'
            '<label>t <input id="scrub" type="range" min="0" max="1000" value="0" style="width:22em"></label><span id="tlabel"></span>'
            '<label>speed <select id="speed"><option value="0.01">0.01×</option><option value="0.05">0.05×</option>'
            '<option value="0.2" selected>0.2×</option><option value="1">1×</option></select></label>'
            '<label>zoom <input id="zoom" type="range" min="-7" max="0.3" step="0.05" value="-0.4"></label><span id="zlabel"></span>'
            '<label><input id="follow" type="checkbox" checked> follow the foot</label>'
            '<label>view <select id="view"><option value="side">side (x-z)</option><option value="top">top (x-y)</option>'
            '<option value="d3">3-D (drag to turn)</option></select></label></div>'
            '<p>Triangles: touchdowns; orange rings: bounces (contacts shorter than the run\'s bounce limit); '
            'a red frame: the run fell or diverged, from that time on. Positions are relative to each run\'s first '
            'sample; the zoom spans 100 nm to 2 m, centred on the foot when it follows it. The page\'s address '
            'can open the player at a view: <code>report.html#zoom=-4.3&amp;t=3&amp;view=side</code> (zoom: log10 of '
            'the span in metres).</p>'
            '<div id="players"></div>')
    data = {"slope_deg": slope_deg, "heading_deg": heading_deg, "runs": runs}
    parts.append('<script type="application/json" id="hop-data">%s</script>' % json.dumps(data, separators=(",", ":")).replace("</", "<\\/"))
    # Tables.
    if kind == "run" and isinstance(meta, dict):
        scalars = {k: v for k, v in meta.items() if not isinstance(v, (dict, list))}
        parts.append("<h2>run.json</h2>" + table_html([{"key": k, "value": v} for k, v in scalars.items()]))
        if isinstance(meta.get("params"), dict):
            parts.append("<h3>parameters</h3>" + table_html([{"key": k, "value": v} for k, v in meta["params"].items()]))
        es = meta.get("engine_settings")
        if isinstance(es, dict) and es:
            parts.append("<h3>engine settings</h3>" + table_html(
                [{"key": k, "value": v.get("value", "") if isinstance(v, dict) else v,
                  "meaning": v.get("note", "") if isinstance(v, dict) else ""} for k, v in es.items()]))
    srows = summary_rows(d)
    if srows:
        parts.append("<h2>summary.csv</h2>" + table_html(srows))
    if kind == "sweep":
        p = os.path.join(d, "results.csv")
        if os.path.isfile(p):
            with open(p, newline="") as f:
                rrows = list(csv.DictReader(trajectory_io.csv_lines(f)))
            parts.append("<h2>results.csv (%d rows)</h2>" % len(rrows) + table_html(rrows, 200))
    # Plots.
    pics = [p for p in sorted(glob.glob(os.path.join(d, "*"))) if os.path.splitext(p)[1].lower() in (".png", ".svg", ".pdf")]
    if pics:
        parts.append("<h2>Plots</h2>")
        for p in pics:
            parts.append("<h3>%s</h3>%s" % (esc(os.path.basename(p)), png_or_svg_inline(p)))
    for name in ("report.md", "paper.txt", "PLOTS-FAILED.txt"):
        p = os.path.join(d, name)
        if os.path.isfile(p):
            with open(p, errors="replace") as f:
                parts.append("<h2>%s</h2><pre>%s</pre>" % (esc(name), esc(f.read())))
    parts.append("<script>%s</script></body></html>\n" % PLAYER_JS)
    return "".join(parts)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("dir", help="a hopslope result folder (or its temporary folder while it is written)")
    p.add_argument("--slope-deg", type=float, default=None, help="slope angle (default: the runs' slope_deg, else 30)")
    p.add_argument("--heading-deg", type=float, default=0.0, help="heading of the fall line (default 0)")
    p.add_argument("--frames", type=int, default=600, help="frames per run kept for the player (default 600)")
    p.add_argument("--out", default=None, help="the page's path (default DIR/report.html)")
    a = p.parse_args()
    if not os.path.isdir(a.dir):
        print(f"report_html.py: no such folder: {a.dir}", file=sys.stderr)
        return 2
    if a.frames < 2:
        print("report_html.py: --frames must be at least 2", file=sys.stderr)
        return 2
    text = build(a.dir, a.slope_deg, a.heading_deg, a.frames)
    out = a.out or os.path.join(a.dir, "report.html")
    with open(out + ".tmp", "w") as f:
        f.write(text)
    os.replace(out + ".tmp", out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
