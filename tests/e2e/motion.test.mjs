// End-to-end: recording a pin's motion by dragging, playback by wall time with the model
// following and depth live, trajectories drawn on the GPU, pause, offset, copy/paste, undo,
// reload; rubber-band pin selection; double-click duplicate and its toggle.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { startServer, openApp, waitSettled, waitView, colorsAt, sketchJson, drawMouse, clientAt, clickAt, QUADRUPED } from './browser.mjs';

let server, base;
before(async () => ({ server, base } = await startServer()));
after(() => server.close());

const C = [300, 210], R = 40; // the recorded circle (sketch px); it starts and ends at the head pin
const onCircle = (a) => [C[0] + R * Math.sin(a), C[1] + R * Math.cos(a)];
const green = (c) => c[1] > c[0] + 50 && c[1] > c[2] + 30;

/** Opens the quadruped fixture without pins and, given a mode key, switches to it and waits for
 *  the settled model and the end of the view transition. */
async function loadQuadruped(page, modeKey) {
  await page.setInputFiles('#openfile', { name: 'q.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify({ ...QUADRUPED, pins: [] })) });
  await page.waitForFunction(() => window.__mm.parts.length === 6);
  if (!modeKey) return;
  await page.keyboard.press(modeKey);
  await waitSettled(page, 5000);
  await waitView(page);
}

for (const backend of ['webgpu', 'webgl2']) {
  const query = backend === 'webgl2' ? '&backend=webgl2' : '';

  test(`${backend}: record a motion, play it with the model following, edit it, keep it`, { timeout: 600_000 }, async () => {
    const { browser, page, errors } = await openApp(base, query);
    const mm = (f, arg) => page.evaluate(f, arg);
    const client = (x, y) => clientAt(page, x, y);
    const click = (x, y) => clickAt(page, x, y);
    try {
      assert.equal(await mm(() => window.__mm.backend), backend);
      await loadQuadruped(page, '3');
      for (const [x, y] of [[400, 590], [600, 590], [360, 575], [560, 575]]) await click(x, y);

      // Rubber band from off the model around the four feet selects exactly them.
      const [b0, b1] = [await client(330, 700), await client(620, 560)];
      await page.mouse.move(b0.x, b0.y);
      await page.mouse.down();
      for (let k = 1; k <= 8; k++) await page.mouse.move(b0.x + ((b1.x - b0.x) * k) / 8, b0.y + ((b1.y - b0.y) * k) / 8);
      await page.mouse.up();
      assert.deepEqual(await mm(() => window.__mm.selectedPins), [0, 1, 2, 3]);
      await page.keyboard.press('Escape');

      // Arm recording, press on the head (a new pin) and go round a circle.
      await page.keyboard.press('e');
      assert.equal((await mm(() => window.__mm.motion)).armed, true);
      const start = await client(...onCircle(0));
      await page.mouse.move(start.x, start.y);
      await page.mouse.down();
      const t0 = Date.now();
      for (let k = 1; k <= 72; k++) {
        const p = await client(...onCircle((k / 72) * 2 * Math.PI));
        await page.mouse.move(p.x, p.y);
        await page.waitForTimeout(20);
        if (k === 36) assert.equal((await mm(() => window.__mm.motion)).recording, true);
      }
      await page.mouse.up();
      const seconds = (Date.now() - t0) / 1000;
      let m = await mm(() => window.__mm.motion);
      assert.equal(m.recording, false);
      assert.equal(m.armed, false, 'recording disarms on release');
      let pins = await mm(() => window.__mm.pins);
      assert.equal(pins.length, 5);
      const head = 4;
      assert.ok(pins[head].animated);
      assert.equal(m.master, head);
      // Sampled at 60 Hz of wall time, whatever the frame rate was.
      const recorded = pins[head].samples / 60;
      assert.ok(recorded > 0.75 * seconds && recorded < 1.2 * seconds, `${recorded.toFixed(2)} s recorded in ${seconds.toFixed(2)} s`);
      assert.ok(Math.abs(m.cycleMs - (pins[head].samples / 60) * 1000) < 1e-6);

      // Playing: the pin goes round the recorded circle, the model follows, depth stays live.
      const a = (await mm(() => window.__mm.pins))[head].to;
      const sa = await mm(() => window.__mm.surfacePointNow('head', 'front', 300, 250));
      await page.waitForTimeout(Math.max(400, m.cycleMs / 4));
      const b = (await mm(() => window.__mm.pins))[head].to;
      const sb = await mm(() => window.__mm.surfacePointNow('head', 'front', 300, 250));
      assert.ok(Math.hypot(b[0] - a[0], b[1] - a[1]) > 5, `the pin plays: ${a} → ${b}`);
      for (const p of [a, b]) assert.ok(Math.abs(Math.hypot(p[0] - C[0], p[1] - C[1]) - R) < 4, `on the recorded path: ${p}`);
      assert.ok(Math.hypot(sb[0] - sa[0], sb[1] - sa[1]) > 3, `the head follows: ${sa} → ${sb}`);
      const stats = await mm(() => window.__mm.frameStats);
      assert.ok(stats.zFps > 5, `depth solved while playing: ${stats.zFps} fps`);
      assert.ok(stats.maxViolationPx < 0.5, `depth order violated while playing by ${stats.maxViolationPx} px`);

      // Pause: the pose stands still.
      await page.keyboard.press(' ');
      assert.equal((await mm(() => window.__mm.motion)).playing, false);
      const p0 = (await mm(() => window.__mm.pins))[head].to;
      await page.waitForTimeout(300);
      const p1 = (await mm(() => window.__mm.pins))[head].to;
      assert.ok(Math.hypot(p1[0] - p0[0], p1[1] - p0[1]) < 1e-6, 'paused');
      // And once the solver has come to rest, nothing more is solved or drawn: a paused model
      // costs no CPU (each drawn result used to ask for another step, for ever). Worker z's last
      // result (and the frame that draws it) may land in the second after xy's last, so the
      // quiet second is looked for on all three counts.
      let quiet = null;
      const counts = [];
      for (let i = 0; i < 10 && !quiet; i++) {
        const a = await mm(() => window.__mm.activity);
        await page.waitForTimeout(1000);
        const b = await mm(() => window.__mm.activity);
        counts.push(b);
        if (b.xyResults === a.xyResults && b.zResults === a.zResults && b.framesDrawn === a.framesDrawn) quiet = [a, b];
      }
      assert.ok(quiet, `at rest within 10 s of pausing: no frames drawn, no xy or z results for a second (${JSON.stringify(counts)})`);

      // The trajectory is drawn (the master's green) away from the pin; H hides it.
      const far = [Math.PI / 2, Math.PI, 1.5 * Math.PI].map(onCircle).sort((u, v) => Math.hypot(v[0] - p1[0], v[1] - p1[1]) - Math.hypot(u[0] - p1[0], u[1] - p1[1]))[0];
      const around = [];
      for (let dy = -1; dy <= 1; dy++) for (let dx = -1; dx <= 1; dx++) around.push([far[0] + dx, far[1] + dy]);
      await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
      const shown = await colorsAt(page, around);
      assert.ok(shown.some(green), `trajectory drawn at ${far}: ${JSON.stringify(shown)}`);
      await page.keyboard.press('h');
      await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
      const hidden = await colorsAt(page, around);
      assert.ok(!hidden.some(green), `trajectory hidden: ${JSON.stringify(hidden)}`);
      await page.keyboard.press('h');

      // A second motion in the default (overwrite) mode takes the master's length.
      await page.keyboard.press(' ');
      await page.keyboard.press('e');
      const foot = await client(400, 590);
      await page.mouse.move(foot.x, foot.y);
      await page.mouse.down();
      for (let k = 1; k <= 20; k++) { await page.mouse.move(foot.x + k, foot.y - k); await page.waitForTimeout(25); }
      await page.mouse.up();
      pins = await mm(() => window.__mm.pins);
      assert.ok(pins[0].animated);
      assert.equal(pins[0].samples, pins[head].samples, 'phase-aligned with the master');
      assert.equal((await mm(() => window.__mm.motion)).master, head);

      // Offset, copy and paste, delete (motion first, then the pin).
      await click(...pins[head].to);
      await page.keyboard.press('+');
      assert.equal(JSON.parse(await sketchJson(page)).pins[head].motion.offset, 1);
      await page.keyboard.press('Control+c');
      const target = (await mm(() => window.__mm.pins))[1].to;
      await click(...target);
      assert.deepEqual(await mm(() => window.__mm.selectedPins), [1]);
      await page.keyboard.press('Control+v');
      let saved = JSON.parse(await sketchJson(page));
      assert.ok(saved.pins[1].motion, 'pasted');
      assert.equal(saved.pins[1].motion.samples.length, pins[head].samples);
      await page.keyboard.press('Delete');
      saved = JSON.parse(await sketchJson(page));
      assert.equal(saved.pins.length, 5, 'the first Delete removes the motion only');
      assert.ok(!saved.pins[1].motion);

      // Undo takes back the paste's deletion, then the paste; redo brings it back.
      await page.keyboard.press('Control+z');
      assert.ok(JSON.parse(await sketchJson(page)).pins[1].motion);
      await page.keyboard.press('Control+z');
      assert.ok(!JSON.parse(await sketchJson(page)).pins[1].motion);
      await page.keyboard.press('Control+Shift+z');
      assert.ok(JSON.parse(await sketchJson(page)).pins[1].motion);

      // A reload restores the motions (autosave), and they play.
      // (An animated pin's `to` is wherever playback had it: compare the rest.)
      const still = (json) => { const d = JSON.parse(json); d.pins.forEach((p) => { if (p.motion) delete p.to; }); return JSON.stringify(d); };
      const before = still(await sketchJson(page));
      await page.reload();
      await page.waitForFunction(() => window.__mm && window.__mm.backend);
      assert.ok(still(await sketchJson(page)) === before, 'the autosaved sketch and motions are restored');
      await page.keyboard.press('3');
      await waitSettled(page, 5000);
      await page.waitForFunction(() => window.__mm.pins.length === 5);
      const r0 = (await mm(() => window.__mm.pins))[head].to;
      // A quarter of the loop (its length is the time the recording took, which depends on how
      // fast this machine draws).
      await page.waitForTimeout(Math.max(400, (await mm(() => window.__mm.motion)).cycleMs / 4));
      const r1 = (await mm(() => window.__mm.pins))[head].to;
      assert.ok(Math.hypot(r1[0] - r0[0], r1[1] - r0[1]) > 5, 'plays after a reload');
      assert.deepEqual(errors, []);
      assert.equal(await mm(() => window.__mm.lastError), null);

      // The recorded animation as a link, opened in a fresh browser that has work of its own:
      // the same parts and motions (samples within the link's 1/16 px), already playing, and
      // the recipient's own project still there afterwards.
      const url = await mm(() => window.__mm.shareUrl());
      const sent = JSON.parse(await sketchJson(page));
      const other = await openApp(base, query);
      try {
        const r = other.page;
        await drawMouse(r, [[200, 200], [300, 200], [300, 300], [200, 300], [200, 200]]);
        await r.waitForFunction(() => window.__mm.parts.length === 1);
        await r.evaluate(() => window.__mm.stored());
        const own = await sketchJson(r);
        await r.goto(`${base}/?test${query}${new URL(url).hash}`);
        await r.waitForFunction(() => window.__mm && window.__mm.backend && window.__mm.viewer && window.__mm.motion.playing, null, { timeout: 60_000 });
        const got = JSON.parse(await sketchJson(r));
        assert.deepEqual(got.parts.map((p) => p.name), sent.parts.map((p) => p.name));
        assert.equal(got.pins.length, sent.pins.length);
        let worst = 0;
        sent.pins.forEach((p, i) => {
          const q = got.pins[i];
          worst = Math.max(worst, Math.hypot(q.at[0] - p.at[0], q.at[1] - p.at[1]));
          assert.equal(!!q.motion, !!p.motion, `pin ${i} motion`);
          if (!p.motion) return;
          assert.equal(q.motion.samples.length, p.motion.samples.length);
          p.motion.samples.forEach((a, k) => { worst = Math.max(worst, Math.hypot(q.motion.samples[k][0] - a[0], q.motion.samples[k][1] - a[1])); });
        });
        assert.ok(worst <= 0.5, `samples within ${worst} px`);
        await waitSettled(r, 5000);
        const q0 = (await r.evaluate(() => window.__mm.pins))[head].to;
        await r.waitForTimeout(Math.max(400, (await r.evaluate(() => window.__mm.motion)).cycleMs / 4));
        const q1 = (await r.evaluate(() => window.__mm.pins))[head].to;
        assert.ok(Math.hypot(q1[0] - q0[0], q1[1] - q0[1]) > 5, 'the shared animation plays');
        await r.goto(`${base}/?test${query}`);
        await r.waitForFunction(() => window.__mm && window.__mm.backend);
        assert.equal(await sketchJson(r), own, "the recipient's own work is still there");
        assert.deepEqual(other.errors, []);
      } finally {
        await other.browser.close();
      }
    } finally {
      await browser.close();
    }
  });
}

test('double-click duplicates a part behind everything; again removes the copy', { timeout: 120_000 }, async () => {
  const { browser, page, errors } = await openApp(base, '&backend=webgl2');
  try {
    await loadQuadruped(page);
    // The workers build the model ahead of time while the user is still drawing.
    await page.waitForFunction(() => window.__mm.mode === 'draw' && window.__mm.vertexCount > 5000, null, { timeout: 60_000 });
    const c = await page.evaluate(() => window.__mm.clientFromSketch(280, 230));
    await page.mouse.dblclick(c.x, c.y);
    let doc = JSON.parse(await sketchJson(page));
    assert.equal(doc.parts.length, 7);
    assert.deepEqual(doc.parts[0].points, doc.parts[6].points, 'a copy of the head at the back');
    assert.notEqual(doc.parts[0].name, doc.parts[6].name);
    await page.waitForTimeout(500);
    await page.mouse.dblclick(c.x, c.y);
    doc = JSON.parse(await sketchJson(page));
    assert.equal(doc.parts.length, 6, 'the second double-click removes the copy');
    assert.equal(doc.parts[5].name, 'head');
    // N starts over; undo brings the work back.
    await page.keyboard.press('n');
    assert.equal(await page.evaluate(() => window.__mm.parts.length), 0);
    assert.match(await page.textContent('#message'), /Started over/);
    await page.keyboard.press('Control+z');
    assert.equal(JSON.parse(await sketchJson(page)).parts.length, 6);

    // A sketch that cannot be built says so when the model is asked for, not while drawing.
    await page.keyboard.press('n');
    await drawMouse(page, [[100, 100], [160, 100], [220, 100], [160, 100], [100, 100], [160, 100]]);
    assert.equal(await page.evaluate(() => window.__mm.parts.length), 1);
    await page.waitForTimeout(1500);
    assert.doesNotMatch(await page.textContent('#message'), /Could not build/);
    assert.equal(await page.evaluate(() => window.__mm.lastError), null);
    await page.keyboard.press('2');
    await page.waitForFunction(() => /Could not build the model/.test(document.getElementById('message').textContent), null, { timeout: 30_000 });
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
  }
});

test('inflate: a pull in the turned view grabs the part seen under the pointer', { timeout: 120_000 }, async () => {
  const { browser, page, errors } = await openApp(base, '&backend=webgl2');
  try {
    await loadQuadruped(page, '2');
    // The near right leg (drawn in front of the body, magenta) seen at its left edge in the
    // turned view: the first magenta pixel of a scan across it.
    const row = Array.from({ length: 120 }, (_, k) => [540 + k, 560]);
    const cols = await colorsAt(page, row);
    const magenta = (c) => c[0] > 120 && c[2] > 120 && c[1] < c[0] - 40;
    const k = cols.findIndex(magenta);
    assert.ok(k >= 0, 'the near leg is visible on the scan');
    const [x, y] = row[k + 2];
    const c = await page.evaluate(([a, b]) => window.__mm.clientFromSketch(a, b), [x, y]);
    const before = await page.evaluate(() => window.__mm.surfacePointNow('frontLegR', 'front', 600, 590));
    await page.mouse.move(c.x, c.y);
    await page.mouse.down();
    assert.deepEqual(await page.evaluate(() => window.__mm.pulls), ['frontLegR']);
    for (let i = 1; i <= 10; i++) { await page.mouse.move(c.x + 4 * i, c.y); await page.waitForTimeout(30); }
    await page.waitForTimeout(300);
    const during = await page.evaluate(() => window.__mm.surfacePointNow('frontLegR', 'front', 600, 590));
    await page.mouse.up();
    assert.ok(during[0] > before[0] + 10, `the leg follows the pull: ${before} → ${during}`);
    assert.deepEqual(await page.evaluate(() => window.__mm.pulls), [], 'released');
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
  }
});

test('metronome, speed, turning and scaling trajectories, recording modes, rewind', { timeout: 300_000 }, async () => {
  const { browser, page, errors } = await openApp(base, '&backend=webgl2');
  const mm = (f, arg) => page.evaluate(f, arg);
  const client = (x, y) => clientAt(page, x, y);
  try {
    await loadQuadruped(page, '3');
    for (const [x, y] of [[400, 590], [600, 590], [360, 575], [560, 575]]) { const c = await client(x, y); await page.mouse.click(c.x, c.y); }

    // Before any loop exists the metronome runs free at the tempo: 120 bpm is a click per 500 ms.
    await page.fill('#bpm', '120');
    await page.press('#bpm', 'Enter');
    await page.keyboard.press('m');
    let met = await mm(() => window.__mm.metronome);
    assert.equal(met.on, true);
    assert.equal(met.bpm, 120);
    await page.waitForTimeout(1700);
    met = await mm(() => window.__mm.metronome);
    assert.equal(met.audio, 'running');
    assert.ok(met.clicks.length >= 3, `${met.clicks.length} clicks`);
    const gaps = met.clicks.slice(1).map((c, i) => c.at - met.clicks[i].at);
    assert.ok(gaps.every((g) => Math.abs(g - 500) < 15), `free clicks every 500 ms: ${gaps}`);
    assert.ok(met.clicks.some((c) => c.index === 0) && met.clicks.every((c) => c.of === 4), JSON.stringify(met.clicks));

    // Record a loop; the clicks then fit it: a whole number of beats per loop.
    await page.keyboard.press('e');
    const start = await client(...onCircle(0));
    await page.mouse.move(start.x, start.y);
    await page.mouse.down();
    for (let k = 1; k <= 72; k++) {
      const p = await client(...onCircle((k / 72) * 2 * Math.PI));
      await page.mouse.move(p.x, p.y);
      await page.waitForTimeout(20);
    }
    await page.mouse.up();
    const m = await mm(() => window.__mm.motion);
    await page.waitForTimeout(2 * m.cycleMs);
    met = await mm(() => window.__mm.metronome);
    const beats = Math.max(1, Math.round((m.cycleMs * 120) / 60000));
    const last = met.clicks.slice(-4);
    for (const c of last) {
      assert.equal(c.of, beats);
      assert.ok(Math.abs(c.periodMs - m.cycleMs / beats) < 1e-6);
    }
    const lastGaps = last.slice(1).map((c, i) => c.at - last[i].at);
    assert.ok(lastGaps.every((g) => Math.abs(g - m.cycleMs / beats) < 15), `clicks fit the loop: ${lastGaps} vs ${m.cycleMs / beats}`);
    // The loop bar: paused, pressing at a quarter and three quarters scrubs every motion there.
    assert.equal(await page.isVisible('#timeline'), true);
    assert.equal(await page.locator('#timeline .beats i').count(), beats, 'the beats are marked');
    await page.keyboard.press(' ');
    const bar = await page.locator('#timeline').boundingBox();
    const scrubAt = async (f) => {
      await page.mouse.click(bar.x + f * bar.width, bar.y + bar.height / 2);
      await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
      return mm(() => ({ phase: window.__mm.motion.phase, to: window.__mm.pins[4].to, playing: window.__mm.motion.playing }));
    };
    const q1 = await scrubAt(0.25), q3 = await scrubAt(0.75);
    assert.ok(Math.abs(q1.phase - 0.25) < 0.02 && Math.abs(q3.phase - 0.75) < 0.02, `scrubbed to ${q1.phase}, ${q3.phase}`);
    assert.ok(Math.hypot(q3.to[0] - q1.to[0], q3.to[1] - q1.to[1]) > 20, `the pin follows the scrub: ${q1.to} → ${q3.to}`);
    assert.equal(q3.playing, false, 'scrubbing leaves a paused loop paused');
    await page.keyboard.press(' ');
    await page.keyboard.press('m');
    assert.equal((await mm(() => window.__mm.metronome)).on, false);

    // Speed: twice as fast, then half; clamped and saved with the motion.
    const head = 4;
    const motionOf = async () => JSON.parse(await sketchJson(page)).pins[head].motion;
    assert.deepEqual(await mm(() => window.__mm.selectedPins), [head]);
    await page.keyboard.press(']');
    assert.equal((await motionOf()).speed_log2, 1);
    await page.keyboard.press('[');
    await page.keyboard.press('[');
    assert.equal((await motionOf()).speed_log2, -1);

    // Turning 15° and growing by 10 % about the trajectory's centre.
    const polar = (mo) => {
      const n = mo.samples.length;
      const c = mo.samples.reduce((s, p) => [s[0] + p[0] / n, s[1] + p[1] / n], [0, 0]);
      const d = [mo.samples[0][0] - c[0], mo.samples[0][1] - c[1]];
      return { c, angle: Math.atan2(d[1], d[0]), r: Math.hypot(d[0], d[1]) };
    };
    const p0 = polar(await motionOf());
    await page.keyboard.press('.');
    const p1 = polar(await motionOf());
    const turn = ((p1.angle - p0.angle + 3 * Math.PI) % (2 * Math.PI)) - Math.PI;
    assert.ok(Math.abs(turn - Math.PI / 12) < 0.01, `turned ${(turn * 180) / Math.PI}°`);
    assert.ok(Math.hypot(p1.c[0] - p0.c[0], p1.c[1] - p0.c[1]) < 0.05);
    await page.keyboard.press('>');
    const p2 = polar(await motionOf());
    assert.ok(Math.abs(p2.r / p1.r - 1.1) < 0.01, `grew ×${p2.r / p1.r}`);
    await page.keyboard.press('Control+z');
    assert.ok(Math.abs(polar(await motionOf()).r - p1.r) < 0.01, 'undone');

    // Recording modes cycle; rewind puts the clock at the loop's start.
    for (const mode of ['average', 'time-scaled', 'overwrite']) {
      await page.keyboard.press('t');
      assert.equal((await mm(() => window.__mm.motion)).mode, mode);
    }
    await page.keyboard.press(' ');
    await page.keyboard.press('Home');
    assert.equal((await mm(() => window.__mm.motion)).timeMs, 0);

    // Deleting a leg in draw mode takes its pin; the head's motion stays with the head pin.
    await page.keyboard.press(' ');
    await page.keyboard.press('1');
    const leg = await client(400, 500);
    await page.mouse.click(leg.x, leg.y);
    await page.keyboard.press('Delete');
    assert.equal((await mm(() => window.__mm.parts)).length, 5);
    await page.keyboard.press('3');
    await page.waitForFunction(() => window.__mm.pins.length === 4, null, { timeout: 60_000 });
    assert.equal((await mm(() => window.__mm.motion)).master, 3);
    const h0 = (await mm(() => window.__mm.pins))[3].to;
    await page.waitForTimeout(Math.max(400, (await mm(() => window.__mm.motion)).cycleMs / 4));
    const h1 = (await mm(() => window.__mm.pins))[3].to;
    assert.ok(Math.hypot(h1[0] - h0[0], h1[1] - h0[1]) > 3, `the head pin still plays: ${h0} → ${h1}`);

    // The sheet lists the new keys.
    await page.keyboard.press('?');
    assert.match(await page.textContent('#sheet'), /Metronome on or off/);
    assert.deepEqual(errors, []);
    assert.equal(await mm(() => window.__mm.lastError), null);
  } finally {
    await browser.close();
  }
});

test('a take survives an edit mid-drag, undo mid-drag discards it, an interrupted take is dropped', { timeout: 300_000 }, async () => {
  const { browser, page, errors } = await openApp(base, '&backend=webgl2');
  const mm = (f, arg) => page.evaluate(f, arg);
  const client = (x, y) => clientAt(page, x, y);
  try {
    await loadQuadruped(page, '3');
    const foot = await client(400, 590), head = await client(300, 250);
    await page.mouse.click(foot.x, foot.y);
    await page.mouse.click(head.x, head.y);
    assert.equal((await mm(() => window.__mm.pins)).length, 2);

    // A press on a pin that moves nothing adds no undo step.
    const depth = await mm(() => window.__mm.undoDepth);
    await page.mouse.click(foot.x, foot.y);
    assert.equal(await mm(() => window.__mm.undoDepth), depth);

    const take = async (during) => {
      await page.keyboard.press('e');
      await page.mouse.move(head.x, head.y);
      await page.mouse.down();
      for (let k = 1; k <= 15; k++) { await page.mouse.move(head.x - 2 * k, head.y + k); await page.waitForTimeout(20); }
      assert.equal((await mm(() => window.__mm.motion)).recording, true);
      await during();
      for (let k = 1; k <= 5; k++) { await page.mouse.move(head.x + 3 * k, head.y); await page.waitForTimeout(20); }
      await page.mouse.up();
      return mm(() => ({ pins: window.__mm.pins, motion: window.__mm.motion }));
    };
    // Undo in the middle of the take discards it; the head pin is back where it was.
    let r = await take(() => page.keyboard.press('Control+z'));
    assert.equal(r.motion.recording, false);
    assert.ok(!r.pins[1]?.animated, 'nothing recorded');
    // An edit in the middle of the take (Reset pose) ends it first and keeps it.
    r = await take(() => page.keyboard.press('r'));
    assert.equal(r.motion.recording, false);
    assert.ok(r.pins[1].animated, 'the take is kept');
    const kept = r.pins[1].samples;
    assert.ok(kept >= 6, `${kept} samples`);

    // A cancelled touch (the system took the pointer) drops the take and says so.
    await page.keyboard.press('Delete'); // the head pin's motion (selected) goes first
    assert.ok(!(await mm(() => window.__mm.pins))[1].animated);
    await page.keyboard.press('e');
    const cdp = await page.context().newCDPSession(page);
    const touch = (type, p) => cdp.send('Input.dispatchTouchEvent', { type, touchPoints: p ? [{ x: p.x, y: p.y, id: 7 }] : [] });
    const at = (await mm(() => window.__mm.pins))[1].to;
    const start = await client(...at);
    await touch('touchStart', start);
    for (let k = 1; k <= 15; k++) { await touch('touchMove', { x: start.x - 2 * k, y: start.y + k }); await page.waitForTimeout(20); }
    assert.equal((await mm(() => window.__mm.motion)).recording, true);
    await touch('touchCancel');
    await cdp.detach();
    await page.waitForFunction(() => /interrupted and discarded/.test(document.getElementById('message').textContent));
    r = await mm(() => ({ pins: window.__mm.pins, motion: window.__mm.motion }));
    assert.equal(r.motion.recording, false);
    assert.ok(!r.pins[1].animated);
    assert.ok(Math.hypot(r.pins[1].to[0] - at[0], r.pins[1].to[1] - at[1]) < 1e-6, 'the pin is back');
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
  }
});
