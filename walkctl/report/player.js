// The walk player of walkctl's HTML pages (walkctl/report/run_page.py): the stick figure of every frame drawn
// on a canvas from the joint positions stored in the page, with play/pause, a frame slider and the speed.
// No network, no library: the page must open offline. The drawing follows walkctl/report/animation.py (ground
// with its slope, stance feet, swing-foot trace of the last steps, time and step counter).
(function () {
  "use strict";
  const source = document.getElementById("walk-data");
  const canvas = document.getElementById("walk-canvas");
  if (!source || !canvas) return;
  const d = JSON.parse(source.textContent);
  const ctx = canvas.getContext("2d");
  const slider = document.getElementById("walk-frame");
  const button = document.getElementById("walk-play");
  const speedBox = document.getElementById("walk-speed");
  const nFrames = d.t.length;
  const nPoints = d.names.length;
  const colors = ["#1f78b4", "#d62728"];
  let frame = 0, playing = nFrames > 1, clock = null, walkTime = d.t[0];

  const point = (k, i) => [d.points[2 * (k * nPoints + i)], d.points[2 * (k * nPoints + i) + 1]];

  // the fixed view of a short walk, or the window of walkctl.report.animation.follow_window following the hip:
  // sized from every point of every sample, so it holds the whole robot at every instant
  function view(k) {
    if (d.view) return d.view;
    const hip = point(k, d.hip);
    const [width, height, below] = d.follow;
    const bottom = -Math.tan(d.slope) * hip[0] - below;
    return [hip[0] - width / 2, hip[0] + width / 2, bottom, bottom + height];
  }

  // a round length (1, 2 or 5 times a power of ten) near a sixth of the view's width, as the GIF's
  function barLength(width) {
    const target = width / 6, power = Math.pow(10, Math.floor(Math.log10(target)));
    let best = power;
    for (const m of [1, 2, 5]) if (m * power <= target) best = m * power;
    return best;
  }

  function draw(k) {
    const [x0, x1, y0, y1] = view(k);
    const sx = canvas.width / (x1 - x0), sy = canvas.height / (y1 - y0);
    const px = (p) => [(p[0] - x0) * sx, canvas.height - (p[1] - y0) * sy];
    ctx.clearRect(0, 0, canvas.width, canvas.height);
    ctx.lineCap = "round";
    // the ground, through the origin with the slope (downhill to the right for a positive slope)
    ctx.strokeStyle = "#555"; ctx.lineWidth = 1.5; ctx.beginPath();
    let a = px([x0, -Math.tan(d.slope) * x0]), b = px([x1, -Math.tan(d.slope) * x1]);
    ctx.moveTo(a[0], a[1]); ctx.lineTo(b[0], b[1]); ctx.stroke();
    // the swing foot's trace over the current step and the ones before it
    ctx.strokeStyle = "#999"; ctx.lineWidth = 1; ctx.beginPath();
    let pen = false;
    for (let j = 0; j <= k; j++) {
      if (d.step[j] < d.step[k] - d.trace_steps) continue;
      if (j > 0 && d.step[j] !== d.step[j - 1]) pen = false;  // a new swing foot after every impact
      const p = px(point(j, d.swing_foot));
      if (pen) ctx.lineTo(p[0], p[1]); else ctx.moveTo(p[0], p[1]);
      pen = true;
    }
    ctx.stroke();
    // the stance feet of every step so far
    ctx.fillStyle = "#333";
    for (let s = 0; s <= d.step[k] && s < d.stance_feet.length; s++) {
      const p = px(d.stance_feet[s]);
      ctx.fillRect(p[0] - 2, p[1] - 2, 4, 4);
    }
    // the robot: stance side and swing side in two colours; its bounding box [px] for the browser test
    ctx.lineWidth = 3;
    const box = [Infinity, Infinity, -Infinity, -Infinity];
    d.segments.forEach(([i, j], n) => {
      const p = px(point(k, i)), q = px(point(k, j));
      ctx.strokeStyle = colors[d.swing[n] ? 1 : 0];
      ctx.beginPath(); ctx.moveTo(p[0], p[1]); ctx.lineTo(q[0], q[1]); ctx.stroke();
      for (const r of [p, q]) {
        box[0] = Math.min(box[0], r[0]); box[1] = Math.min(box[1], r[1]);
        box[2] = Math.max(box[2], r[0]); box[3] = Math.max(box[3], r[1]);
      }
    });
    // the scale bar, lower left
    const bar = barLength(x1 - x0), bx = 0.04 * canvas.width, by = 0.96 * canvas.height;
    ctx.strokeStyle = "#000"; ctx.lineWidth = 3; ctx.lineCap = "butt"; ctx.beginPath();
    ctx.moveTo(bx, by); ctx.lineTo(bx + bar * sx, by); ctx.stroke();
    ctx.fillStyle = "#000"; ctx.font = "13px sans-serif"; ctx.textAlign = "center";
    ctx.fillText(`${bar} m`, bx + bar * sx / 2, by - 6);
    ctx.textAlign = "left";
    ctx.fillStyle = "#000"; ctx.font = "13px sans-serif";
    // the step counter of walkctl.report.animation.clock_step: "step 2 of 20", or "step 2; fell in step 3 after 2
    // completed steps"
    const counter = d.fell ? `step ${d.step[k] + 1}; ${d.fell}` : `step ${d.step[k] + 1} of ${d.steps}`;
    ctx.fillText(`t = ${d.t[k].toFixed(3)} s   ${counter}`, 10, 18);
    slider.value = String(k);
    canvas.dataset.frame = String(k);  // read by the browser test
    canvas.dataset.bbox = box.map((v) => v.toFixed(1)).join(",");
  }

  function tick(now) {
    if (playing) {
      if (clock === null) clock = now;
      walkTime += (now - clock) / 1000 * Number(speedBox.value);
      clock = now;
      while (frame < nFrames - 1 && d.t[frame + 1] <= walkTime) frame++;
      if (frame >= nFrames - 1) { playing = false; button.textContent = "play"; }
      draw(frame);
    }
    requestAnimationFrame(tick);
  }

  function setPlaying(on) {
    playing = on; clock = null;
    if (on && frame >= nFrames - 1) { frame = 0; walkTime = d.t[0]; }
    button.textContent = on ? "pause" : "play";
  }

  slider.max = String(nFrames - 1);
  slider.addEventListener("input", () => { frame = Number(slider.value); walkTime = d.t[frame]; draw(frame); });
  button.addEventListener("click", () => setPlaying(!playing));
  draw(0);
  setPlaying(playing);
  requestAnimationFrame(tick);
})();
