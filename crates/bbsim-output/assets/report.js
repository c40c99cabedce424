// report.html's interactive plots (bbsim): the orbits, speeds and contact forces of the drop,
// drawn with the embedded uPlot from the JSON in <script id="bbsim-data">.
//
// One time range is shown at a time: the speed and force plots show it, every orbit draws only
// its samples. Drag across a time plot to pick a range; shift-drag pans it; a double-click, the
// reset button or "whole record" brings back the whole drop; a segment of a regime band picks
// that segment's times; `#range=t0,t1` in the address picks a range on load. An orbit zooms on a
// dragged box (equal axes kept), pans with shift-drag and resets on a double-click.
//
// For tests: window.bbsimReport.selectRange(t0, t1) and .reset(); each orbit element carries
// data-points (the samples drawn) and data-range ("t0,t1"); <html> carries
// data-report-interactive ("ok orbits=N plots=M") and data-report-range once the plots are up.
(function () {
  'use strict';
  var root = document.documentElement;
  var dataEl = document.getElementById('bbsim-data');
  if (!dataEl) return;
  if (typeof uPlot === 'undefined') {
    root.setAttribute('data-report-error', 'uPlot did not load');
    return;
  }
  var D = JSON.parse(dataEl.textContent);
  var O = D.orbit;
  var T = O.t;
  var whole = [D.record.start_s, D.record.end_s];
  var range = whole.slice();
  var orbits = [];
  var plots = [];
  var ratio = function () { return uPlot.pxRatio || window.devicePixelRatio || 1; };

  // the first index with T[i] >= t, and the last with T[i] <= t
  function lower(t) {
    var a = 0, b = T.length;
    while (a < b) { var m = (a + b) >> 1; if (T[m] < t) a = m + 1; else b = m; }
    return a;
  }
  function upper(t) {
    var a = 0, b = T.length;
    while (a < b) { var m = (a + b) >> 1; if (T[m] <= t) a = m + 1; else b = m; }
    return a - 1;
  }
  function digits() {
    var span = range[1] - range[0];
    return span > 0 ? Math.min(6, Math.max(3, Math.ceil(-Math.log10(span)) + 2)) : 3;
  }
  function seconds(t) { return t.toFixed(digits()) + ' s'; }
  function isWhole() { return range[0] <= whole[0] && range[1] >= whole[1]; }

  // --- the range -----------------------------------------------------------------------------
  function update() {
    plots.forEach(function (u) { u.setScale('x', { min: range[0], max: range[1] }); });
    var lo = lower(range[0]), hi = upper(range[1]);
    var n = Math.max(0, hi - lo + 1);
    orbits.forEach(function (o) {
      o.lo = lo;
      o.hi = hi;
      o.el.setAttribute('data-points', String(n));
      o.el.setAttribute('data-range', range[0] + ',' + range[1]);
      o.u.redraw(false, false);
    });
    var text = (isWhole() ? 'orbit of the whole record, from ' : 'orbit from ') + seconds(range[0]) + ' to ' +
      seconds(range[1]) + ' (' + n.toLocaleString('en-US') + ' samples per bearing)';
    var el = document.getElementById('range-text');
    if (el) el.textContent = text;
    var from = document.getElementById('range-from'), to = document.getElementById('range-to');
    if (from) from.value = range[0].toFixed(digits());
    if (to) to.value = range[1].toFixed(digits());
    root.setAttribute('data-report-range', range[0] + ',' + range[1]);
  }
  // Shows [t0, t1] (clipped to the record) in the time plots and the orbits; false if the range
  // is empty or not numbers.
  function selectRange(t0, t1) {
    t0 = Number(t0);
    t1 = Number(t1);
    if (!isFinite(t0) || !isFinite(t1)) return false;
    if (t1 < t0) { var s = t0; t0 = t1; t1 = s; }
    t0 = Math.max(t0, whole[0]);
    t1 = Math.min(t1, whole[1]);
    if (!(t1 > t0)) return false;
    range = [t0, t1];
    update();
    return true;
  }
  function reset() {
    range = whole.slice();
    update();
  }

  // shift-drag: `move(dxCss, dyCss)` from the press on, until the button is let go
  function panner(move) {
    return function (u, targ, handler) {
      return function (e) {
        if (!e.shiftKey || e.button !== 0) return handler(e);
        e.preventDefault();
        var x0 = e.clientX, y0 = e.clientY, start = move(u, null);
        var onMove = function (ev) { move(u, start, ev.clientX - x0, ev.clientY - y0); };
        var onUp = function () {
          document.removeEventListener('mousemove', onMove);
          document.removeEventListener('mouseup', onUp);
        };
        document.addEventListener('mousemove', onMove);
        document.addEventListener('mouseup', onUp);
        return null;
      };
    };
  }
  function clearSelect(u) { u.setSelect({ left: 0, top: 0, width: 0, height: 0 }, false); }
  function onDblclick(f) {
    return function (u) { return function () { f(u); return null; }; };
  }

  // --- time plots ----------------------------------------------------------------------------
  function timePlot(el, p) {
    var tables = p.series.map(function (s) { return [s.t, s.y]; });
    var data = tables.length ? uPlot.join(tables) : [[]];
    var series = [{ label: 'time (s)', value: function (u, v) { return v == null ? '—' : v.toFixed(4); } }];
    p.series.forEach(function (s) {
      series.push({ label: s.label, stroke: s.colour, width: 1, spanGaps: true, dash: s.dashed ? [6, 4] : undefined,
        value: function (u, v) { return v == null ? '—' : v.toFixed(s.digits); } });
    });
    var u = new uPlot({
      width: el.clientWidth || 1040,
      height: 300,
      scales: { x: { time: false } },
      series: series,
      axes: [{ label: 'time (s)' }, { label: p.unit, size: 70 }],
      cursor: {
        drag: { x: true, y: false, setScale: false },
        bind: {
          mousedown: panner(function (u, start, dx) {
            if (start == null) return range.slice();
            var per = (start[1] - start[0]) / (u.bbox.width / ratio());
            var w = start[1] - start[0];
            var a = Math.min(Math.max(start[0] - dx * per, whole[0]), whole[1] - w);
            selectRange(a, a + w);
          }),
          dblclick: onDblclick(reset),
        },
      },
      hooks: {
        setSelect: [function (u) {
          if (u.select.width > 2) {
            selectRange(u.posToVal(u.select.left, 'x'), u.posToVal(u.select.left + u.select.width, 'x'));
          }
          clearSelect(u);
        }],
      },
    }, data, el);
    plots.push(u);
  }

  // --- orbits --------------------------------------------------------------------------------
  // the view of an orbit: centre (cx, cy) and µm per CSS pixel k, the same on both axes
  function setView(o, v) {
    var u = o.u, w = u.bbox.width / ratio(), h = u.bbox.height / ratio();
    o.view = v;
    u.batch(function () {
      u.setScale('x', { min: v.cx - v.k * w / 2, max: v.cx + v.k * w / 2 });
      u.setScale('y', { min: v.cy - v.k * h / 2, max: v.cy + v.k * h / 2 });
    });
  }
  function homeView(o) {
    var u = o.u, w = u.bbox.width / ratio(), h = u.bbox.height / ratio();
    return { cx: 0, cy: 0, k: 2 * o.b.extent_um / Math.max(1, Math.min(w, h)) };
  }
  function colourOf(t, c0, c1) {
    if (O.failure_s != null && t < O.failure_s) return O.levitated_colour;
    var f = c1 > c0 ? (t - c0) / (c1 - c0) : 0;
    var n = O.colours.length;
    return O.colours[Math.min(n - 1, Math.max(0, Math.floor(f * n)))];
  }
  function drawOrbit(o) {
    var u = o.u, ctx = u.ctx, bb = u.bbox, r = ratio(), b = o.b;
    var X = function (v) { return u.valToPos(v, 'x', true); };
    var Y = function (v) { return u.valToPos(v, 'y', true); };
    ctx.save();
    ctx.beginPath();
    ctx.rect(bb.left, bb.top, bb.width, bb.height);
    ctx.clip();
    // the clearance circle
    ctx.strokeStyle = '#333';
    ctx.lineWidth = r;
    ctx.setLineDash([5 * r, 4 * r]);
    ctx.beginPath();
    ctx.arc(X(0), Y(0), Math.abs(X(b.clearance_um) - X(0)), 0, 2 * Math.PI);
    ctx.stroke();
    ctx.setLineDash([]);
    // the orbit, coloured by time over the range (grey while levitated), one stroke per colour run
    var c0 = O.failure_s != null ? Math.max(range[0], O.failure_s) : range[0], c1 = range[1];
    var xs = b.x, ys = b.y, open = false, colour = null, last = null, first = null;
    ctx.lineWidth = r;
    ctx.lineJoin = 'round';
    for (var i = o.lo; i <= o.hi; i++) {
      if (xs[i] == null || ys[i] == null) {
        if (open) ctx.stroke();
        open = false;
        continue;
      }
      var px = X(xs[i]), py = Y(ys[i]), c = colourOf(T[i], c0, c1);
      if (first == null) first = [px, py];
      if (!open || c !== colour) {
        if (open) ctx.stroke();
        ctx.strokeStyle = colour = c;
        ctx.beginPath();
        if (open && last) ctx.moveTo(last[0], last[1]); else ctx.moveTo(px, py);
        open = true;
      }
      ctx.lineTo(px, py);
      last = [px, py];
    }
    if (open) ctx.stroke();
    // the range's first sample (hollow) and last (filled)
    if (first) {
      ctx.lineWidth = 1.5 * r;
      ctx.strokeStyle = '#000';
      ctx.beginPath();
      ctx.arc(first[0], first[1], 4 * r, 0, 2 * Math.PI);
      ctx.stroke();
      ctx.fillStyle = '#000';
      ctx.beginPath();
      ctx.arc(last[0], last[1], 3.5 * r, 0, 2 * Math.PI);
      ctx.fill();
    }
    ctx.restore();
  }
  function orbitPlot(el, b) {
    var o = { el: el, b: b, lo: 0, hi: T.length - 1, view: null };
    var size = Math.min(el.clientWidth || 500, 500);
    var readout = el.parentNode && el.parentNode.querySelector('.readout');
    var fixed = function (key) {
      return function () {
        var v = o.view || { cx: 0, cy: 0, k: 2 * b.extent_um / 400 };
        var c = key === 'x' ? v.cx : v.cy;
        return [c - 200 * v.k, c + 200 * v.k];
      };
    };
    o.u = new uPlot({
      mode: 2,
      width: size,
      height: size,
      legend: { show: false },
      scales: { x: { time: false, range: fixed('x') }, y: { range: fixed('y') } },
      series: [{}, { label: b.name, facets: [{ scale: 'x', auto: false }, { scale: 'y', auto: false }],
        paths: function () { return null; }, points: { show: false } }],
      axes: [{ scale: 'x', label: 'x (µm)' }, { scale: 'y', label: 'y (µm)', size: 60 }],
      cursor: {
        drag: { x: true, y: true, setScale: false },
        points: { show: false },
        bind: {
          mousedown: panner(function (u, start, dx, dy) {
            if (start == null) return o.view;
            setView(o, { cx: start.cx - dx * start.k, cy: start.cy + dy * start.k, k: start.k });
          }),
          dblclick: onDblclick(function () { setView(o, homeView(o)); }),
        },
      },
      hooks: {
        draw: [function () { drawOrbit(o); }],
        setSelect: [function (u) {
          var s = u.select;
          if (s.width > 3 && s.height > 3) {
            var x0 = u.posToVal(s.left, 'x'), x1 = u.posToVal(s.left + s.width, 'x');
            var y0 = u.posToVal(s.top + s.height, 'y'), y1 = u.posToVal(s.top, 'y');
            var w = u.bbox.width / ratio(), h = u.bbox.height / ratio();
            setView(o, { cx: (x0 + x1) / 2, cy: (y0 + y1) / 2, k: Math.max((x1 - x0) / w, (y1 - y0) / h) });
          }
          clearSelect(u);
        }],
        setCursor: [function (u) {
          if (!readout) return;
          var l = u.cursor.left, t = u.cursor.top;
          if (l == null || l < 0 || t == null || t < 0) { readout.textContent = '\u00a0'; return; }
          var x = u.posToVal(l, 'x'), y = u.posToVal(t, 'y');
          readout.textContent = 'x ' + x.toFixed(1) + ' µm, y ' + y.toFixed(1) + ' µm, r ' +
            Math.hypot(x, y).toFixed(1) + ' µm (clearance ' + b.clearance_um.toFixed(1) + ' µm)';
        }],
      },
    }, [null, [[], []]], el);
    setView(o, homeView(o));
    orbits.push(o);
  }

  // --- the page ------------------------------------------------------------------------------
  O.bearings.forEach(function (b, i) {
    var el = document.getElementById('orbit-' + i);
    if (el) orbitPlot(el, b);
    // a regime band's segment picks its times (the band has one segment per timeline span)
    var band = document.querySelector('#iorbit-' + i + ' .band');
    if (band && b.timeline) {
      Array.prototype.forEach.call(band.children, function (seg, k) {
        var s = b.timeline[k];
        if (!s) return;
        seg.style.cursor = 'pointer';
        seg.addEventListener('click', function () { selectRange(s[0], s[1]); });
      });
    }
  });
  D.plots.forEach(function (p) {
    var el = document.getElementById('plot-' + p.id);
    if (el) timePlot(el, p);
  });
  var btn = document.getElementById('range-reset');
  if (btn) btn.addEventListener('click', reset);
  var form = document.getElementById('range-form');
  if (form) {
    form.addEventListener('submit', function (e) {
      e.preventDefault();
      selectRange(document.getElementById('range-from').value, document.getElementById('range-to').value);
    });
  }
  function fromHash() {
    var m = /(?:^#|&)range=([^,&]+),([^&]+)/.exec(window.location.hash);
    if (m) selectRange(decodeURIComponent(m[1]), decodeURIComponent(m[2]));
  }
  window.addEventListener('hashchange', fromHash);
  window.bbsimReport = { selectRange: selectRange, reset: reset, range: function () { return range.slice(); } };
  update();
  fromHash();
  root.setAttribute('data-report-interactive', 'ok orbits=' + orbits.length + ' plots=' + plots.length);
})();
