// antnav replay: one page for a plan (with its colony), a run, or a batch. No framework and
// no network: everything it shows is the JSON in #replay-data.
(function () {
  "use strict";
  var errors = [];
  function showErrors() {
    var e = document.getElementById("errors");
    e.hidden = errors.length === 0;
    e.textContent = errors.join("\n");
    writeState();
  }
  window.onerror = function (msg, src, line, col) {
    errors.push(String(msg) + " (line " + line + ":" + col + ")");
    showErrors();
  };
  window.addEventListener("unhandledrejection", function (ev) {
    errors.push("unhandled rejection: " + ev.reason);
    showErrors();
  });

  var D = JSON.parse(document.getElementById("replay-data").textContent);
  var HASH = parseHash();
  var STATE = {}; // what the test hook reports
  var app = document.getElementById("app");

  function parseHash() {
    var out = {};
    location.hash.replace(/^#/, "").split("&").forEach(function (kv) {
      if (!kv) return;
      var p = kv.split("=");
      out[decodeURIComponent(p[0])] = p.length > 1 ? decodeURIComponent(p[1]) : "1";
    });
    return out;
  }

  function writeState() {
    if (!HASH.test) return;
    var pre = document.getElementById("test-state");
    STATE.errors = errors.slice();
    pre.hidden = false;
    pre.textContent = JSON.stringify(STATE);
  }

  function el(tag, attrs, children) {
    var e = document.createElement(tag);
    if (attrs) for (var k in attrs) {
      if (k === "text") e.textContent = attrs[k];
      else if (k === "class") e.className = attrs[k];
      else e.setAttribute(k, attrs[k]);
    }
    (children || []).forEach(function (c) { if (c) e.appendChild(c); });
    return e;
  }
  function fmt(x, d) {
    if (x === null || x === undefined || !isFinite(x)) return "-";
    return Number(x).toFixed(d === undefined ? 2 : d);
  }
  function plural(n, one, many) { return n + " " + (n === 1 ? one : many); }

  document.getElementById("title").textContent = D.title;

  // ---------------------------------------------------------------------------------------
  // Colours: dark obstacles, pale derived layers, strong hues for results (as the PNG).
  var C = {
    obstacle: "#464646", grown: "rgba(236,150,60,0.28)", blocked: "#ececec",
    smell: "rgba(120,160,230,0.35)", area: "rgba(250,200,0,0.22)", areaLine: "#b08800",
    walkValid: "rgba(60,60,60,0.75)", walkInvalid: "rgba(150,150,150,0.45)",
    path0: "#009688", path1: "#e67800", path2: "#aa00a0", adjusted: "#7a3db8",
    plan: "#1446c8", old: "rgba(20,70,200,0.35)", track: "#00783c", robot: "#00783c",
    hit: "#dc0000", start: "#1a1a1a", mover: "#7828be", moverFill: "rgba(120,40,190,0.55)",
    sensed: "rgba(230,60,60,0.45)", unmapped: "#8c5014"
  };

  if (D.kind === "batch") batchPage(); else mapPage();
  writeState();

  // ---------------------------------------------------------------------------------------
  // Map pages: a plan, or a run.
  function mapPage() {
    var W = D.world, track = D.track, colony = D.colony;
    var tEnd = track && track.t.length ? track.t[track.t.length - 1] : 0;
    var radius = W.radius, grownR = W.radius + W.safety;
    // A footprint robot's outline in its own frame (x forward, y left), or null: a disc.
    var footprint = W.footprint && W.footprint.length >= 3 ? W.footprint : null;
    var cell = D.grid_cell || W.cell;
    var summary = document.getElementById("summary");
    var sm = [];
    if (D.summary && D.summary.plan) {
      var p = D.summary.plan;
      sm.push(p.algo + (p.found ? ": length " + fmt(p.length) : ": no path") +
        ", " + fmt(p.plan_ms, 1) + " ms, " + plural(p.iterations, "iteration", "iterations"));
    }
    if (D.summary && D.summary.run) {
      var r = D.summary.run;
      sm.push("run " + r.end_reason + " after " + fmt(r.time_s) + " s, " +
        plural(r.collisions, "collision", "collisions") + ", min clearance " + fmt(r.min_clearance) +
        " (radius " + fmt(radius) + ")");
    }
    sm.push("world " + W.name + ", " + fmt(W.width, 1) + " x " + fmt(W.height, 1) +
      (footprint ? ", robot footprint of " + footprint.length + " corners (radius round it " +
        fmt(radius) + ")" : ", robot radius " + fmt(radius)) + " + safety " + fmt(W.safety));
    summary.textContent = sm.join(" · ");

    // Layout: map and side panel, controls, plots, colony.
    var canvas = el("canvas", { class: "map", id: "map" });
    var cursorBox = el("div", { class: "cursor", id: "cursor" });
    var mapbox = el("div", { class: "mapbox" }, [canvas, cursorBox]);
    var side = el("div", { class: "side" });
    app.appendChild(el("div", { class: "row" }, [mapbox, side]));

    var layers = {};
    var layerBox = el("div", { class: "box layers" }, [el("h3", { text: "Layers" })]);
    function layer(key, label, colour, on) {
      var cb = el("input", { type: "checkbox", id: "layer-" + key });
      cb.checked = on;
      layers[key] = on;
      cb.addEventListener("change", function () { layers[key] = cb.checked; draw(); });
      var sw = el("span", { class: "swatch" });
      sw.style.background = colour;
      layerBox.appendChild(el("label", null, [cb, sw, document.createTextNode(label)]));
    }
    layer("grown", "obstacles grown by radius + safety", C.grown, true);
    if (D.obstacles.some(function (o) { return o.unmapped; })) {
      var sw0 = el("span", { class: "swatch" });
      sw0.style.background = C.unmapped;
      layerBox.appendChild(el("label", null, [el("span", { text: "\u00a0\u00a0\u00a0\u00a0" }), sw0, document.createTextNode("obstacles not in the robot's map")]));
    }
    layer("blocked", "blocked grid cells", C.blocked, false);
    layer("paths", "planned and replanned paths", C.plan, true);
    if (D.movers.length) layer("movers", "moving obstacles and their tracks", C.mover, true);
    if (D.sensed_cells.length) layer("sensed", "robot's sensed map (at the end)", C.sensed, true);
    if (track) layer("track", "robot, trail and collisions", C.track, true);
    if (colony) {
      var onColony = D.kind === "plan";
      layer("walks", "ant walks of the iteration", C.walkValid, onColony);
      layer("best", "iteration's best ant: path0, path1, path2", C.path1, onColony);
      layer("adjusted", "its adjusted path", C.adjusted, onColony);
      layer("area", "neighbouring area and ants' starts", C.area, onColony);
      layer("smell", "smell area", C.smell, onColony);
    }
    side.appendChild(layerBox);
    var info = el("div", { class: "box mono", id: "info" });
    side.appendChild(info);
    var tl = el("div", { class: "box" }, [el("h3", { text: "Timeline" })]);
    var tlList = el("div", { class: "timeline" });
    tl.appendChild(tlList);
    side.appendChild(tl);
    side.appendChild(el("div", { class: "box note" }, [el("span", { text:
      "Drag to pan, wheel to zoom, double-click to fit. " +
      (track ? "Space: play/pause; arrows: step (shift: 1 s); Home/End. " : "") +
      (colony ? "[ and ]: iteration." : "") })]));

    // --- view transform --------------------------------------------------------------------
    var view = { s: 1, ox: 0, oy: 0, w: 0, h: 0, dpr: 1 };
    function fit() {
      view.s = Math.min(view.w / W.width, view.h / W.height) * 0.97;
      view.ox = W.origin[0] - (view.w / view.s - W.width) / 2;
      view.oy = W.origin[1] - (view.h / view.s - W.height) / 2;
    }
    function toWorld(px, py) { return [px / view.s + view.ox, (view.h - py) / view.s + view.oy]; }
    function resize() {
      view.dpr = window.devicePixelRatio || 1;
      var r = canvas.getBoundingClientRect();
      var first = view.w === 0;
      view.w = Math.max(r.width, 100); view.h = Math.max(r.height, 100);
      canvas.width = Math.round(view.w * view.dpr);
      canvas.height = Math.round(view.h * view.dpr);
      if (first) fit();
      plots.forEach(function (p) { p.resize(); });
      if (conv) conv.resize();
      draw();
    }
    var drag = null;
    canvas.addEventListener("pointerdown", function (e) {
      drag = { x: e.clientX, y: e.clientY, ox: view.ox, oy: view.oy };
      canvas.setPointerCapture(e.pointerId);
      canvas.classList.add("dragging");
    });
    canvas.addEventListener("pointermove", function (e) {
      var r = canvas.getBoundingClientRect();
      var w = toWorld(e.clientX - r.left, e.clientY - r.top);
      cursorBox.textContent = "x " + fmt(w[0], 2) + "  y " + fmt(w[1], 2);
      if (!drag) return;
      view.ox = drag.ox - (e.clientX - drag.x) / view.s;
      view.oy = drag.oy + (e.clientY - drag.y) / view.s;
      draw();
    });
    function endDrag() { drag = null; canvas.classList.remove("dragging"); }
    canvas.addEventListener("pointerup", endDrag);
    canvas.addEventListener("pointercancel", endDrag);
    canvas.addEventListener("wheel", function (e) {
      e.preventDefault();
      var r = canvas.getBoundingClientRect();
      var px = e.clientX - r.left, py = e.clientY - r.top;
      var before = toWorld(px, py);
      view.s *= Math.exp(-e.deltaY * 0.0015);
      view.s = Math.min(Math.max(view.s, 1e-4), 1e6);
      var after = toWorld(px, py);
      view.ox += before[0] - after[0];
      view.oy += before[1] - after[1];
      draw();
    }, { passive: false });
    canvas.addEventListener("dblclick", function () { fit(); draw(); });

    // --- geometry, built once ----------------------------------------------------------------
    function polyPath(pts) {
      var p = new Path2D();
      for (var i = 0; i + 1 < pts.length; i += 2) {
        if (i === 0) p.moveTo(pts[0], pts[1]); else p.lineTo(pts[i], pts[i + 1]);
      }
      return p;
    }
    var obstacles = D.obstacles.map(function (o) {
      var shape = new Path2D();
      if (o.kind === "circle") shape.arc(o.center[0], o.center[1], o.radius, 0, 2 * Math.PI);
      else { shape = polyPath(o.points); shape.closePath(); }
      var grown = new Path2D();
      if (o.kind === "circle") grown.arc(o.center[0], o.center[1], o.radius + grownR, 0, 2 * Math.PI);
      return { o: o, shape: shape, grown: grown };
    });
    var blocked = new Path2D();
    for (var b = 0; b + 3 < D.blocked.length; b += 4) {
      blocked.rect(D.blocked[b], D.blocked[b + 1], D.blocked[b + 2] - D.blocked[b], D.blocked[b + 3] - D.blocked[b + 1]);
    }
    var smellPath = new Path2D();
    if (colony) for (var k = 0; k + 3 < colony.smell.length; k += 4) {
      var sm4 = colony.smell;
      smellPath.rect(sm4[k], sm4[k + 1], sm4[k + 2] - sm4[k], sm4[k + 3] - sm4[k + 1]);
    }
    var paths = D.paths.map(function (p) { return { p: p, path: polyPath(p.points) }; });
    var sensedPath = new Path2D();
    for (var sc = 0; sc + 3 < D.sensed_cells.length; sc += 4) {
      var q4 = D.sensed_cells;
      sensedPath.rect(q4[sc], q4[sc + 1], q4[sc + 2] - q4[sc], q4[sc + 3] - q4[sc + 1]);
    }
    var movers = D.movers.map(function (m) {
      var o = m.shape, shape = new Path2D();
      if (o.kind === "circle") shape.arc(o.center[0], o.center[1], o.radius, 0, 2 * Math.PI);
      else { shape = polyPath(o.points); shape.closePath(); }
      var c = o.kind === "circle" ? o.center : centroid(o.points);
      return { m: m, shape: shape, c: c };
    });
    function centroid(pts) {
      var x = 0, y = 0, n = pts.length / 2;
      for (var i = 0; i + 1 < pts.length; i += 2) { x += pts[i]; y += pts[i + 1]; }
      return [x / n, y / n];
    }
    function moverOffset(m, rob) {
      if (!rob || !m.dx.length) return [0, 0];
      var k = rob.k, f = rob.f, k1 = Math.min(k + 1, m.dx.length - 1);
      return [m.dx[k] + f * (m.dx[k1] - m.dx[k]), m.dy[k] + f * (m.dy[k1] - m.dy[k])];
    }

    // --- time --------------------------------------------------------------------------------
    var state = { t: 0, playing: false, speed: 1, iter: colony ? colony.iterations.length - 1 : 0 };
    function sampleIndex(t) { // last sample at or before t
      var ts = track.t, lo = 0, hi = ts.length - 1;
      if (t <= ts[0]) return 0;
      if (t >= ts[hi]) return hi;
      while (hi - lo > 1) { var mid = (lo + hi) >> 1; if (ts[mid] <= t) lo = mid; else hi = mid; }
      return lo;
    }
    function robotAt(t) {
      if (!track || !track.t.length) return null;
      var k = sampleIndex(t), ts = track.t;
      if (k + 1 >= ts.length || ts[k + 1] <= ts[k] || t <= ts[k]) {
        return { x: track.x[k], y: track.y[k], heading: track.heading[k], k: k, f: 0 };
      }
      var f = (t - ts[k]) / (ts[k + 1] - ts[k]);
      var dh = track.heading[k + 1] - track.heading[k];
      dh = Math.atan2(Math.sin(dh), Math.cos(dh));
      return {
        x: track.x[k] + f * (track.x[k + 1] - track.x[k]),
        y: track.y[k] + f * (track.y[k + 1] - track.y[k]),
        heading: track.heading[k] + f * dh, k: k, f: f
      };
    }
    function visible(o, t) { return o.from <= t + 1e-9 && (o.to === null || t < o.to - 1e-9); }
    function currentPath(t) {
      var cur = -1;
      D.paths.forEach(function (p, i) { if (p.found && p.t <= t + 1e-9) cur = i; });
      return cur;
    }

    // --- colony decoding ---------------------------------------------------------------------
    var walkCache = {};
    function centre(i, j) {
      return [D.grid_origin[0] + (i + 0.5) * cell, D.grid_origin[1] + (j + 0.5) * cell];
    }
    function walkPoints(w) {
      var i = w.i, j = w.j, pts = centre(i, j);
      for (var s = 0; s < w.steps.length; s++) {
        var c = w.steps.charCodeAt(s) - 48;
        i += Math.floor(c / 3) - 1; j += (c % 3) - 1;
        var p = centre(i, j);
        pts.push(p[0], p[1]);
      }
      return pts;
    }
    function iterationWalks(n) {
      if (walkCache[n]) return walkCache[n];
      var it = colony.iterations[n];
      var out = it.walks.map(function (w) { var pts = walkPoints(w); return { w: w, pts: pts, path: polyPath(pts) }; });
      walkCache[n] = out;
      return out;
    }

    // --- drawing -----------------------------------------------------------------------------
    var ctx = canvas.getContext("2d");
    function worldTransform() {
      var a = view.dpr * view.s;
      ctx.setTransform(a, 0, 0, -a, -a * view.ox, view.dpr * (view.h + view.s * view.oy));
    }
    function px(n) { return n / view.s; }
    function draw() {
      if (!view.w) return;
      var t = state.t;
      ctx.setTransform(1, 0, 0, 1, 0, 0);
      ctx.fillStyle = "#fff";
      ctx.fillRect(0, 0, canvas.width, canvas.height);
      worldTransform();
      // The world's frame.
      ctx.fillStyle = "#fcfcfc";
      ctx.fillRect(W.origin[0], W.origin[1], W.width, W.height);
      ctx.lineWidth = px(1);
      ctx.strokeStyle = "#999";
      ctx.strokeRect(W.origin[0], W.origin[1], W.width, W.height);
      if (layers.blocked) { ctx.fillStyle = C.blocked; ctx.fill(blocked); }
      if (colony && layers.smell) { ctx.fillStyle = C.smell; ctx.fill(smellPath); }
      var shown = obstacles.filter(function (ob) { return visible(ob.o, t); });
      if (layers.grown && grownR > 0) {
        // The Minkowski sum of a polygon and a disc: the polygon, and its outline stroked
        // with round joins as wide as the disc.
        ctx.fillStyle = C.grown; ctx.strokeStyle = C.grown;
        ctx.lineJoin = "round"; ctx.lineCap = "round";
        shown.forEach(function (ob) {
          if (ob.o.kind === "circle") ctx.fill(ob.grown);
          else { ctx.lineWidth = 2 * grownR; ctx.stroke(ob.shape); }
        });
      }
      shown.forEach(function (ob) { ctx.fillStyle = ob.o.unmapped ? C.unmapped : C.obstacle; ctx.fill(ob.shape); });
      STATE.obstacles_drawn = shown.length;
      if (D.sensed_cells.length && layers.sensed) { ctx.fillStyle = C.sensed; ctx.fill(sensedPath); }
      if (colony) drawColony();
      var pathsDrawn = 0;
      if (layers.paths) {
        var cur = currentPath(t);
        paths.forEach(function (p, i) {
          if (!p.p.found || p.p.t > t + 1e-9) return;
          ctx.setLineDash(i === cur ? [] : [px(8), px(5)]);
          ctx.strokeStyle = i === cur ? C.plan : C.old;
          ctx.lineWidth = px(i === cur ? 3 : 2);
          ctx.lineJoin = "round";
          ctx.stroke(p.path);
          pathsDrawn++;
        });
        ctx.setLineDash([]);
      }
      STATE.paths_drawn = pathsDrawn;
      marker(D.start, "A"); marker(D.goal, "B");
      var rob = null, hits = 0;
      if (track && layers.track) {
        rob = robotAt(t);
        // Trail.
        ctx.beginPath();
        ctx.moveTo(track.x[0], track.y[0]);
        for (var k = 1; k <= rob.k; k++) ctx.lineTo(track.x[k], track.y[k]);
        ctx.lineTo(rob.x, rob.y);
        ctx.strokeStyle = C.track; ctx.lineWidth = px(2); ctx.stroke();
        // Footprint and heading: a footprint robot's polygon turned to its heading, else
        // the disc.
        ctx.beginPath();
        var hr = Math.max(radius, px(6)) * 1.4;
        if (footprint) {
          var ch = Math.cos(rob.heading), sh = Math.sin(rob.heading), front = 0;
          rob.corners = footprint.map(function (p, i) {
            var wx = rob.x + ch * p[0] - sh * p[1], wy = rob.y + sh * p[0] + ch * p[1];
            if (i === 0) ctx.moveTo(wx, wy); else ctx.lineTo(wx, wy);
            front = Math.max(front, p[0]);
            return [wx, wy];
          });
          ctx.closePath();
          hr = Math.max(front, px(6)) * 1.2;
        } else {
          ctx.arc(rob.x, rob.y, Math.max(radius, px(3)), 0, 2 * Math.PI);
        }
        ctx.fillStyle = "rgba(0,120,60,0.25)"; ctx.fill();
        ctx.strokeStyle = C.robot; ctx.lineWidth = px(2); ctx.stroke();
        ctx.beginPath();
        ctx.moveTo(rob.x, rob.y);
        ctx.lineTo(rob.x + hr * Math.cos(rob.heading), rob.y + hr * Math.sin(rob.heading));
        ctx.stroke();
        D.collisions.forEach(function (c) {
          if (c.t > t + 1e-9) return;
          hits++;
          var d = px(7);
          ctx.beginPath();
          ctx.moveTo(c.x - d, c.y - d); ctx.lineTo(c.x + d, c.y + d);
          ctx.moveTo(c.x - d, c.y + d); ctx.lineTo(c.x + d, c.y - d);
          ctx.strokeStyle = C.hit; ctx.lineWidth = px(3); ctx.stroke();
        });
      }
      var moversDrawn = 0;
      if (movers.length && layers.movers && track) {
        var rb = robotAt(t);
        movers.forEach(function (mv) {
          var m = mv.m, k;
          // Its track so far, then its shape where it is now.
          ctx.beginPath();
          for (k = 0; k <= rb.k && k < m.dx.length; k++) {
            var x = mv.c[0] + m.dx[k], y = mv.c[1] + m.dy[k];
            if (k === 0) ctx.moveTo(x, y); else ctx.lineTo(x, y);
          }
          ctx.setLineDash([px(6), px(4)]);
          ctx.strokeStyle = C.mover; ctx.lineWidth = px(1.5); ctx.stroke();
          ctx.setLineDash([]);
          var off = moverOffset(m, rb);
          ctx.save();
          ctx.translate(off[0], off[1]);
          ctx.fillStyle = C.moverFill; ctx.fill(mv.shape);
          ctx.strokeStyle = C.mover; ctx.lineWidth = px(1.5); ctx.stroke(mv.shape);
          ctx.restore();
          moversDrawn++;
        });
      }
      STATE.movers_drawn = moversDrawn;
      STATE.mover_positions = movers.map(function (mv) {
        var off = moverOffset(mv.m, track ? robotAt(t) : null);
        return [mv.c[0] + off[0], mv.c[1] + off[1]];
      });
      STATE.collisions_drawn = hits;
      STATE.robot = rob ? {
        x: rob.x, y: rob.y, heading: rob.heading, corners: rob.corners || null
      } : null;
      scaleBar();
      STATE.t = t;
      STATE.kind = D.kind;
      STATE.t_end = tEnd;
      STATE.obstacles_total = D.obstacles.length;
      STATE.canvas = [canvas.width, canvas.height];
      updateInfo(rob);
      plots.forEach(function (p) { p.cursor(t); });
      if (conv) conv.cursor(state.iter);
      writeState();
    }
    function marker(p, label) {
      ctx.beginPath();
      ctx.arc(p[0], p[1], px(5), 0, 2 * Math.PI);
      ctx.fillStyle = C.start; ctx.fill();
      var s = toScreenPx(p);
      ctx.save();
      ctx.setTransform(view.dpr, 0, 0, view.dpr, 0, 0);
      ctx.font = "bold 13px system-ui, sans-serif";
      ctx.fillStyle = C.start;
      ctx.fillText(label, s[0] + 7, s[1] - 7);
      ctx.restore();
    }
    function toScreenPx(p) { return [(p[0] - view.ox) * view.s, view.h - (p[1] - view.oy) * view.s]; }
    function scaleBar() {
      var target = 120 / view.s, pow = Math.pow(10, Math.floor(Math.log10(target)));
      var len = [1, 2, 5, 10].map(function (m) { return m * pow; }).filter(function (l) { return l <= target; }).pop() || pow;
      var w = len * view.s;
      ctx.save();
      ctx.setTransform(view.dpr, 0, 0, view.dpr, 0, 0);
      var x0 = 14, y0 = view.h - 16;
      ctx.fillStyle = "rgba(255,255,255,0.8)";
      ctx.fillRect(x0 - 6, y0 - 20, w + 12, 28);
      ctx.strokeStyle = "#222"; ctx.lineWidth = 2;
      ctx.beginPath();
      ctx.moveTo(x0, y0 - 5); ctx.lineTo(x0, y0); ctx.lineTo(x0 + w, y0); ctx.lineTo(x0 + w, y0 - 5);
      ctx.stroke();
      ctx.fillStyle = "#222"; ctx.font = "12px system-ui, sans-serif";
      ctx.fillText(String(+len.toPrecision(3)) + (D.world.units ? " " + D.world.units : " units"), x0, y0 - 8);
      ctx.restore();
    }
    function drawColony() {
      var it = colony.iterations[state.iter];
      var walks = it && it.kept ? iterationWalks(state.iter) : [];
      var valid = 0, invalid = 0;
      if (layers.area) {
        var a = colony.area, h = a.heading, half = a.opening_deg * Math.PI / 360;
        ctx.beginPath();
        ctx.moveTo(a.apex[0], a.apex[1]);
        if (a.shape === "triangle") {
          var side = a.radius / Math.cos(half);
          ctx.lineTo(a.apex[0] + side * Math.cos(h - half), a.apex[1] + side * Math.sin(h - half));
          ctx.lineTo(a.apex[0] + side * Math.cos(h + half), a.apex[1] + side * Math.sin(h + half));
        } else {
          ctx.arc(a.apex[0], a.apex[1], a.radius, h - half, h + half);
        }
        ctx.closePath();
        ctx.fillStyle = C.area; ctx.fill();
        ctx.strokeStyle = C.areaLine; ctx.lineWidth = px(1); ctx.stroke();
        ctx.fillStyle = C.areaLine;
        a.positions.forEach(function (p) {
          ctx.beginPath(); ctx.arc(p[0], p[1], px(3), 0, 2 * Math.PI); ctx.fill();
        });
      }
      if (layers.walks) {
        ctx.lineWidth = px(1);
        [false, true].forEach(function (v) {
          ctx.strokeStyle = v ? C.walkValid : C.walkInvalid;
          walks.forEach(function (w) {
            if (w.w.valid !== v) return;
            ctx.stroke(w.path);
            if (v) valid++; else invalid++;
          });
        });
      }
      if (layers.best && it && it.best !== null && walks[it.best]) {
        var bw = walks[it.best].pts, n = bw.length;
        line([D.start[0], D.start[1], bw[0], bw[1]], C.path0, 2);
        ctx.lineWidth = px(2); ctx.strokeStyle = C.path1; ctx.stroke(walks[it.best].path);
        line([bw[n - 2], bw[n - 1], D.goal[0], D.goal[1]], C.path2, 2);
      }
      if (layers.adjusted && it && it.adjusted.length >= 4) line(it.adjusted, C.adjusted, 2.5);
      STATE.iteration = it ? it.iteration : null;
      STATE.iterations = colony.iterations.length;
      STATE.walks_drawn = valid + invalid;
      STATE.valid_walks_drawn = valid;
      STATE.invalid_walks_drawn = invalid;
    }
    function line(pts, colour, width) {
      ctx.strokeStyle = colour; ctx.lineWidth = px(width);
      ctx.stroke(polyPath(pts));
    }
    function updateInfo(rob) {
      var lines = [];
      if (track) {
        lines.push("t      " + fmt(state.t, 2) + " / " + fmt(tEnd, 2) + " s");
        if (rob) {
          var k = rob.k;
          lines.push("x, y   " + fmt(rob.x) + ", " + fmt(rob.y));
          lines.push("head   " + fmt(rob.heading * 180 / Math.PI, 1) + " deg");
          lines.push("v      " + fmt(track.v[k]) + "   omega " + fmt(track.omega[k]));
          lines.push("clear  " + fmt(track.clearance[k]) + "   err " + fmt(track.error[k]));
        }
      }
      if (colony) {
        var it = colony.iterations[state.iter];
        if (it) {
          lines.push("iter   " + it.iteration + " / " + colony.iterations.length +
            (it.kept ? "" : " (walks not kept)"));
          lines.push("best   " + fmt(it.best_length) + "   this " + fmt(it.iteration_best));
          lines.push("valid  " + it.valid_ants + " ants");
        }
      }
      info.textContent = lines.join("\n");
      info.style.whiteSpace = "pre";
    }

    // --- controls ----------------------------------------------------------------------------
    var slider = null, timeLabel = null, playBtn = null;
    function seek(t) {
      state.t = Math.min(Math.max(t, 0), tEnd);
      if (slider) slider.value = String(state.t);
      if (timeLabel) timeLabel.textContent = fmt(state.t, 2) + " s";
      draw();
    }
    function setPlaying(on) {
      state.playing = on && tEnd > 0;
      if (playBtn) playBtn.textContent = state.playing ? "Pause" : "Play";
      if (state.playing) { last = null; requestAnimationFrame(tick); }
    }
    var last = null;
    function tick(now) {
      if (!state.playing) return;
      if (last !== null) {
        var nt = state.t + (now - last) / 1000 * state.speed;
        if (nt >= tEnd) { seek(tEnd); setPlaying(false); return; }
        seek(nt);
      }
      last = now;
      requestAnimationFrame(tick);
    }
    function stepSample(dir) {
      if (!track) return;
      var k = sampleIndex(state.t);
      if (dir > 0) seek(track.t[Math.min(k + 1, track.t.length - 1)]);
      else seek(track.t[track.t[k] < state.t - 1e-9 ? k : Math.max(k - 1, 0)]);
    }
    if (track) {
      playBtn = el("button", { id: "play", text: "Play" });
      playBtn.addEventListener("click", function () { setPlaying(!state.playing); });
      var back = el("button", { id: "back", text: "\u25c0", title: "step back" });
      back.addEventListener("click", function () { setPlaying(false); stepSample(-1); });
      var fwd = el("button", { id: "forward", text: "\u25b6", title: "step forward" });
      fwd.addEventListener("click", function () { setPlaying(false); stepSample(1); });
      var speed = el("select", { id: "speed", title: "replay speed" });
      [0.25, 0.5, 1, 2, 4, 8, 16].forEach(function (s) {
        var o = el("option", { value: String(s), text: s + "x" });
        if (s === 1) o.selected = true;
        speed.appendChild(o);
      });
      speed.addEventListener("change", function () { state.speed = Number(speed.value); });
      slider = el("input", { type: "range", id: "time", min: "0", max: String(tEnd), step: "any", value: "0" });
      slider.addEventListener("input", function () { setPlaying(false); seek(Number(slider.value)); });
      timeLabel = el("span", { class: "mono", id: "time-label", text: "0.00 s" });
      app.appendChild(el("div", { class: "controls" }, [playBtn, back, fwd, speed, slider, timeLabel]));
    }

    // --- plots -------------------------------------------------------------------------------
    var plots = [];
    if (track && track.t.length > 1) {
      app.appendChild(el("h2", { text: "Against time" }));
      plots.push(plot("plot-speed", "speed v (units/s) and turn rate omega (rad/s)",
        [{ y: track.v, colour: "#1446c8", name: "v" }, { y: track.omega, colour: "#e67800", name: "omega" }], null));
      plots.push(plot("plot-clearance", "clearance of the robot centre (line: robot radius)",
        [{ y: track.clearance, colour: "#00783c", name: "clearance" }], radius));
      plots.push(plot("plot-error", "tracking error: distance to the path followed",
        [{ y: track.error, colour: "#aa00a0", name: "error" }], null));
    }
    function plot(id, title, series, level) {
      var cv = el("canvas", { class: "plot", id: id });
      app.appendChild(el("div", { class: "note", text: title }));
      app.appendChild(cv);
      var off = document.createElement("canvas");
      var lo = Infinity, hi = -Infinity;
      series.forEach(function (s) { s.y.forEach(function (v) { if (v < lo) lo = v; if (v > hi) hi = v; }); });
      if (level !== null) { lo = Math.min(lo, level, 0); hi = Math.max(hi, level); }
      if (!(hi > lo)) { hi = lo + 1; }
      var pad = (hi - lo) * 0.06; lo -= pad; hi += pad;
      var w = 0, h = 0, dpr = 1, L = 46;
      function X(t) { return L + (w - L - 8) * (tEnd > 0 ? t / tEnd : 0); }
      function Y(v) { return 6 + (h - 22) * (1 - (v - lo) / (hi - lo)); }
      function render() {
        off.width = cv.width; off.height = cv.height;
        var c = off.getContext("2d");
        c.setTransform(dpr, 0, 0, dpr, 0, 0);
        c.fillStyle = "#fff"; c.fillRect(0, 0, w, h);
        c.strokeStyle = "#ddd"; c.lineWidth = 1; c.font = "11px system-ui, sans-serif"; c.fillStyle = "#666";
        [lo + pad, (lo + hi) / 2, hi - pad].forEach(function (v) {
          c.beginPath(); c.moveTo(L, Y(v)); c.lineTo(w - 8, Y(v)); c.stroke();
          c.fillText(String(+v.toPrecision(3)), 2, Y(v) + 4);
        });
        c.fillText("0", L, h - 3);
        c.fillText(fmt(tEnd, 1) + " s", w - 50, h - 3);
        if (level !== null) {
          c.strokeStyle = "#c00"; c.setLineDash([4, 3]);
          c.beginPath(); c.moveTo(L, Y(level)); c.lineTo(w - 8, Y(level)); c.stroke();
          c.setLineDash([]);
        }
        series.forEach(function (s) {
          c.strokeStyle = s.colour; c.lineWidth = 1.3; c.beginPath();
          for (var k = 0; k < track.t.length; k++) {
            var x = X(track.t[k]), y = Y(s.y[k]);
            if (k === 0) c.moveTo(x, y); else c.lineTo(x, y);
          }
          c.stroke();
        });
        var lx = L + 6;
        series.forEach(function (s) {
          c.fillStyle = s.colour; c.fillText(s.name, lx, 16); lx += 60;
        });
        D.collisions.forEach(function (col) {
          c.strokeStyle = C.hit; c.beginPath(); c.moveTo(X(col.t), 6); c.lineTo(X(col.t), h - 16); c.stroke();
        });
      }
      cv.addEventListener("click", function (e) {
        var r = cv.getBoundingClientRect();
        var f = (e.clientX - r.left - L) / (w - L - 8);
        setPlaying(false);
        seek(Math.min(Math.max(f, 0), 1) * tEnd);
      });
      return {
        resize: function () {
          dpr = window.devicePixelRatio || 1;
          var r = cv.getBoundingClientRect();
          w = Math.max(r.width, 100); h = Math.max(r.height, 60);
          cv.width = Math.round(w * dpr); cv.height = Math.round(h * dpr);
          render();
        },
        cursor: function (t) {
          if (!w) return;
          var c = cv.getContext("2d");
          c.setTransform(1, 0, 0, 1, 0, 0);
          c.drawImage(off, 0, 0);
          c.setTransform(dpr, 0, 0, dpr, 0, 0);
          c.strokeStyle = "#111"; c.lineWidth = 1;
          c.beginPath(); c.moveTo(X(t), 4); c.lineTo(X(t), h - 14); c.stroke();
        }
      };
    }

    // --- colony controls and convergence -----------------------------------------------------
    var conv = null, iterSlider = null, iterLabel = null;
    function setIter(n) {
      if (!colony) return;
      state.iter = Math.min(Math.max(n, 0), colony.iterations.length - 1);
      if (iterSlider) iterSlider.value = String(state.iter);
      if (iterLabel) iterLabel.textContent = "iteration " + colony.iterations[state.iter].iteration;
      draw();
    }
    if (colony && colony.iterations.length) {
      app.appendChild(el("h2", { text: "The colony (" + (D.kind === "run" ? "first plan, " : "") +
        "moves " + colony.moves_used + ")" }));
      var prevIt = el("button", { id: "iter-back", text: "\u25c0" });
      prevIt.addEventListener("click", function () { setIter(state.iter - 1); });
      var nextIt = el("button", { id: "iter-forward", text: "\u25b6" });
      nextIt.addEventListener("click", function () { setIter(state.iter + 1); });
      iterSlider = el("input", { type: "range", id: "iteration", min: "0",
        max: String(colony.iterations.length - 1), step: "1", value: String(state.iter) });
      iterSlider.addEventListener("input", function () { setIter(Number(iterSlider.value)); });
      iterLabel = el("span", { class: "mono", id: "iteration-label" });
      var showAll = el("button", { text: "show colony layers" });
      showAll.addEventListener("click", function () {
        ["walks", "best", "adjusted", "area", "smell"].forEach(function (k) {
          layers[k] = true;
          var cb = document.getElementById("layer-" + k);
          if (cb) cb.checked = true;
        });
        draw();
      });
      app.appendChild(el("div", { class: "controls" }, [prevIt, nextIt, iterSlider, iterLabel, showAll]));
      var kept = colony.iterations.filter(function (i) { return i.kept; }).length;
      if (kept < colony.iterations.length) {
        app.appendChild(el("div", { class: "note", text: "Walks kept for " + kept + " of " +
          colony.iterations.length + " iterations (the others show their figures only)." }));
      }
      app.appendChild(el("div", { class: "note", text: "convergence: best length so far (line) and each iteration's best (dots); click to pick an iteration" }));
      conv = convergence();
    }
    function convergence() {
      var cv = el("canvas", { class: "plot", id: "convergence" });
      app.appendChild(cv);
      var its = colony.iterations, n = its.length;
      var vals = [];
      its.forEach(function (i) {
        if (i.best_length !== null) vals.push(i.best_length);
        if (i.iteration_best !== null) vals.push(i.iteration_best);
      });
      var lo = vals.length ? Math.min.apply(null, vals) : 0, hi = vals.length ? Math.max.apply(null, vals) : 1;
      if (!(hi > lo)) hi = lo + 1;
      var pad = (hi - lo) * 0.08; lo -= pad; hi += pad;
      var w = 0, h = 0, dpr = 1, L = 56;
      function X(k) { return L + (w - L - 10) * (n > 1 ? k / (n - 1) : 0.5); }
      function Y(v) { return 6 + (h - 22) * (1 - (v - lo) / (hi - lo)); }
      function render(cur) {
        var c = cv.getContext("2d");
        c.setTransform(dpr, 0, 0, dpr, 0, 0);
        c.fillStyle = "#fff"; c.fillRect(0, 0, w, h);
        c.font = "11px system-ui, sans-serif"; c.fillStyle = "#666";
        c.fillText(String(+(hi - pad).toPrecision(5)), 2, Y(hi - pad) + 4);
        c.fillText(String(+(lo + pad).toPrecision(5)), 2, Y(lo + pad) + 4);
        c.fillText("iteration 1", L, h - 3);
        c.fillText(String(its[n - 1].iteration), w - 30, h - 3);
        c.strokeStyle = "#111"; c.lineWidth = 1;
        c.beginPath(); c.moveTo(X(cur), 4); c.lineTo(X(cur), h - 14); c.stroke();
        c.strokeStyle = C.plan; c.lineWidth = 1.6; c.beginPath();
        var started = false;
        its.forEach(function (i, k) {
          if (i.best_length === null) return;
          if (!started) { c.moveTo(X(k), Y(i.best_length)); started = true; } else c.lineTo(X(k), Y(i.best_length));
        });
        c.stroke();
        c.fillStyle = C.path1;
        its.forEach(function (i, k) {
          if (i.iteration_best === null) return;
          c.beginPath(); c.arc(X(k), Y(i.iteration_best), 2.5, 0, 2 * Math.PI); c.fill();
        });
      }
      cv.addEventListener("click", function (e) {
        var r = cv.getBoundingClientRect();
        var f = (e.clientX - r.left - L) / (w - L - 10);
        setIter(Math.round(Math.min(Math.max(f, 0), 1) * (n - 1)));
      });
      return {
        resize: function () {
          dpr = window.devicePixelRatio || 1;
          var r = cv.getBoundingClientRect();
          w = Math.max(r.width, 100); h = Math.max(r.height, 60);
          cv.width = Math.round(w * dpr); cv.height = Math.round(h * dpr);
        },
        cursor: function (k) { if (w) render(k); }
      };
    }

    // --- timeline ----------------------------------------------------------------------------
    var items = [];
    D.paths.forEach(function (p, i) {
      items.push({ t: p.t, text: (i === 0 ? "plan: " : p.label + ": ") +
        (p.found ? "length " + fmt(p.length) : "no path"), cls: "" });
    });
    D.events.forEach(function (e) {
      items.push({ t: e.t, text: e.kind + " " + e.obstacle +
        (e.on_robot ? ", lands on the robot" : "") + (e.blocked_path ? ", blocks the path" : ", path unaffected"), cls: "" });
    });
    D.collisions.forEach(function (c) {
      items.push({ t: c.t, text: "collision with " + c.obstacle + " at (" + fmt(c.x) + ", " + fmt(c.y) + ")", cls: "hit" });
    });
    D.sensed.forEach(function (s) {
      items.push({ t: s.t, text: "sensed " + s.obstacle + " (" + s.kind + ") at (" + fmt(s.x) + ", " + fmt(s.y) + ")", cls: "" });
    });
    D.stops.forEach(function (s) {
      items.push({ t: s.t, text: "stop for " + fmt(s.duration) + " s: " + s.reason.replace("_", " "), cls: "" });
    });
    if (D.summary && D.summary.run) items.push({ t: tEnd, text: "end: " + D.summary.run.end_reason, cls: "" });
    items.sort(function (a, b) { return a.t - b.t; });
    items.forEach(function (it) {
      var d = el("div", { class: it.cls, text: fmt(it.t, 2) + " s  " + it.text });
      d.addEventListener("click", function () { setPlaying(false); seek(it.t); });
      tlList.appendChild(d);
    });
    STATE.timeline_items = items.length;

    // --- keys, start -------------------------------------------------------------------------
    document.addEventListener("keydown", function (e) {
      if (e.target && (e.target.tagName === "SELECT" || (e.target.tagName === "INPUT" && e.target.type !== "range" && e.target.type !== "checkbox"))) return;
      if (e.key === " " && track) { e.preventDefault(); setPlaying(!state.playing); }
      else if (e.key === "ArrowRight" && track) { e.preventDefault(); setPlaying(false); if (e.shiftKey) seek(state.t + 1); else stepSample(1); }
      else if (e.key === "ArrowLeft" && track) { e.preventDefault(); setPlaying(false); if (e.shiftKey) seek(state.t - 1); else stepSample(-1); }
      else if (e.key === "Home" && track) { setPlaying(false); seek(0); }
      else if (e.key === "End" && track) { setPlaying(false); seek(tEnd); }
      else if (e.key === "]" && colony) setIter(state.iter + 1);
      else if (e.key === "[" && colony) setIter(state.iter - 1);
    });
    window.addEventListener("resize", resize);
    if (HASH.t !== undefined) state.t = Math.min(Math.max(Number(HASH.t) || 0, 0), tEnd);
    if (colony && HASH.iter !== undefined) {
      // #iter=N: the colony's iteration N (from 1), shown on the map.
      var want = Number(HASH.iter), idx = colony.iterations.length - 1;
      colony.iterations.forEach(function (i, k) { if (i.iteration <= want) idx = k; });
      if (want < colony.iterations[0].iteration) idx = 0;
      state.iter = idx;
      ["walks", "best", "adjusted", "area", "smell"].forEach(function (k) {
        layers[k] = true;
        var cb = document.getElementById("layer-" + k);
        if (cb) cb.checked = true;
      });
    }
    if (slider) { slider.value = String(state.t); timeLabel.textContent = fmt(state.t, 2) + " s"; }
    if (iterSlider) { iterSlider.value = String(state.iter); iterLabel.textContent = "iteration " + colony.iterations[state.iter].iteration; }
    resize();
    STATE.ready = true;
    if (HASH.play) setPlaying(true);
  }

  // ---------------------------------------------------------------------------------------
  // The batch page.
  function batchPage() {
    var recs = D.records, sum = D.summary;
    document.getElementById("summary").textContent = plural(recs.length, "run", "runs") + " over " +
      plural(sum.length, "input", "inputs") + " · antnav " + D.antnav;
    app.appendChild(el("h2", { text: "Per input" }));
    var st = el("table", { id: "inputs" });
    var head = ["input", "runs", "success", "collisions (runs)", "length mean", "p50", "p95", "plan ms p50", "p95", "replans", "errors"];
    st.appendChild(el("tr", null, head.map(function (h) { return el("th", { text: h }); })));
    sum.forEach(function (s) {
      var cells = [s.input, s.runs, fmt(100 * s.success_rate, 1) + " %", s.collisions + " (" + s.runs_with_collisions + ")",
        fmt(s.length_mean), fmt(s.length_p50), fmt(s.length_p95), fmt(s.plan_ms_p50, 1), fmt(s.plan_ms_p95, 1), s.replans, s.errors];
      var tr = el("tr", { class: s.success_rate < 1 || s.collisions > 0 ? "bad" : "" },
        cells.map(function (c) { return el("td", { text: String(c) }); }));
      st.appendChild(tr);
    });
    app.appendChild(st);

    app.appendChild(el("h2", { text: "Histograms" }));
    var inputSel = el("select", { id: "hist-input" });
    inputSel.appendChild(el("option", { value: "", text: "all inputs" }));
    sum.forEach(function (s) { inputSel.appendChild(el("option", { value: s.input, text: s.input })); });
    app.appendChild(el("div", { class: "controls" }, [el("span", { text: "input: " }), inputSel]));
    var hists = el("div", { class: "hist" });
    app.appendChild(hists);
    var hl = el("canvas", { id: "hist-length" }), hp = el("canvas", { id: "hist-plan-ms" });
    hists.appendChild(el("div", null, [el("div", { class: "note", text: "length of the first plan" }), hl]));
    hists.appendChild(el("div", null, [el("div", { class: "note", text: "plan time, ms" }), hp]));
    function drawHists() {
      var sel = inputSel.value;
      var rs = recs.filter(function (r) { return !sel || r.input === sel; });
      histogram(hl, rs.map(function (r) { return r.length; }).filter(function (v) { return v !== null && isFinite(v); }), "#1446c8");
      histogram(hp, rs.filter(function (r) { return !r.error; }).map(function (r) { return r.plan_ms; }), "#e67800");
    }
    inputSel.addEventListener("change", drawHists);

    app.appendChild(el("h2", { text: "Runs, the worst first (click a heading to sort)" }));
    var cols = [
      { key: "input", name: "input" }, { key: "seed", name: "seed" }, { key: "end_reason", name: "end" },
      { key: "collisions", name: "collisions" }, { key: "length", name: "length", d: 2 },
      { key: "time_s", name: "time s", d: 2 }, { key: "distance", name: "driven", d: 2 },
      { key: "min_clearance", name: "min clearance", d: 3 }, { key: "replans", name: "replans" },
      { key: "plan_ms", name: "plan ms", d: 1 }, { key: "replay", name: "replay" }
    ];
    function badness(r) { return (r.error ? 8 : 0) + (r.collisions > 0 ? 4 : 0) + (r.reached_goal ? 0 : 2); }
    var order = recs.slice().sort(function (a, b) {
      return badness(b) - badness(a) || b.collisions - a.collisions || (b.time_s || 0) - (a.time_s || 0) ||
        (a.input < b.input ? -1 : a.input > b.input ? 1 : a.seed - b.seed);
    });
    var table = el("table", { id: "runs" });
    var sortKey = null, sortDir = 1;
    var hr = el("tr", null, cols.map(function (c) {
      var th = el("th", { text: c.name });
      th.addEventListener("click", function () {
        if (c.key === "replay") return;
        sortDir = sortKey === c.key ? -sortDir : 1;
        sortKey = c.key;
        order.sort(function (a, b) {
          var x = a[c.key], y = b[c.key];
          if (x === y) return 0;
          if (x === null || x === undefined) return 1;
          if (y === null || y === undefined) return -1;
          return (x < y ? -1 : 1) * sortDir;
        });
        fill();
      });
      return th;
    }));
    var body = el("tbody");
    table.appendChild(el("thead", null, [hr]));
    table.appendChild(body);
    app.appendChild(table);
    function fill() {
      body.textContent = "";
      order.forEach(function (r) {
        var tr = el("tr", { class: badness(r) > 0 ? "bad" : "" });
        cols.forEach(function (c) {
          // The record's own command (every flag, its sweeps); older records: the seed and jitter.
          var v = c.key === "replay" ? (r.replay || "antnav simulate " + r.input + " --seed " + r.seed + (r.jitter ? " --jitter " + r.jitter : ""))
            : c.key === "end_reason" && r.error ? "error: " + r.error : r[c.key];
          tr.appendChild(el("td", { class: c.key === "replay" ? "mono" : "",
            text: c.d !== undefined ? fmt(v, c.d) : (v === null || v === undefined ? "-" : String(v)) }));
        });
        body.appendChild(tr);
      });
      STATE.rows = order.length;
      STATE.first_row = order.length ? { input: order[0].input, seed: order[0].seed, end_reason: order[0].end_reason, collisions: order[0].collisions } : null;
      writeState();
    }
    fill();
    drawHists();
    window.addEventListener("resize", drawHists);
    STATE.kind = "batch";
    STATE.inputs = sum.length;
    STATE.ready = true;
  }

  function histogram(cv, values, colour) {
    var dpr = window.devicePixelRatio || 1;
    var r = cv.getBoundingClientRect();
    var w = Math.max(r.width, 100), h = Math.max(r.height, 60);
    cv.width = Math.round(w * dpr); cv.height = Math.round(h * dpr);
    var c = cv.getContext("2d");
    c.setTransform(dpr, 0, 0, dpr, 0, 0);
    c.fillStyle = "#fff"; c.fillRect(0, 0, w, h);
    c.font = "11px system-ui, sans-serif"; c.fillStyle = "#666";
    if (!values.length) { c.fillText("no values", 10, 20); return; }
    var lo = Math.min.apply(null, values), hi = Math.max.apply(null, values);
    var bins = Math.min(30, Math.max(5, Math.ceil(Math.sqrt(values.length))));
    if (!(hi > lo)) { hi = lo + 1; bins = 1; }
    var counts = new Array(bins).fill(0);
    values.forEach(function (v) { counts[Math.min(bins - 1, Math.floor((v - lo) / (hi - lo) * bins))]++; });
    var top = Math.max.apply(null, counts), bw = (w - 20) / bins;
    c.fillStyle = colour;
    counts.forEach(function (n, k) {
      var bh = (h - 30) * n / top;
      c.fillRect(10 + k * bw + 1, h - 18 - bh, bw - 2, bh);
    });
    c.fillStyle = "#444";
    c.fillText(String(+lo.toPrecision(4)), 10, h - 4);
    c.fillText(String(+hi.toPrecision(4)), w - 50, h - 4);
    c.fillText("max " + top, w - 60, 12);
  }
})();
