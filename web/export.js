// The Export dialog (Ctrl+E: the editor's `export` command gives an `exportDialog` effect).
// Files that come from the bake — animated GLB, OBJ sequence, OBJ pose — are baked and encoded
// in a worker of their own (`worker-export.js`: the core's deterministic bake, as `mm export`),
// so the page keeps drawing. Pictures come from the page's own renderer: a PNG of the view now,
// and for the WebM and the GIF the baked frames (the same bake, in the worker) drawn one by one
// offscreen, off the display clock, then encoded — WebCodecs + the vendored webm-muxer for WebM
// (MediaRecorder on a canvas stream where WebCodecs is missing), the vendored gifenc for GIF.
// Everything here is translation: options in, files out; the editor decides nothing here and
// this file decides nothing about the document.
import { Muxer, ArrayBufferTarget } from './vendor/webm-muxer.mjs';
import { GIFEncoder, quantize, applyPalette } from './vendor/gifenc.esm.js';

const FORMATS = [
  ['glb', 'Animated glTF (.glb)'],
  ['obj-sequence', 'OBJ sequence (one file per frame)'],
  ['obj-pose', 'OBJ of one pose (.obj)'],
  ['png', 'PNG of the view'],
  ['webm', 'Video (.webm)'],
  ['gif', 'Animated GIF'],
];
const PICTURES = new Set(['png', 'webm', 'gif']);
const MAX_SIDE = 2048; // the WebGL2 path's largest texture

/** Why this browser cannot make `format`, or null. */
export function missingEncoder(format) {
  if (format === 'webm' && typeof VideoEncoder === 'undefined' && typeof MediaRecorder === 'undefined') {
    return 'This browser has neither WebCodecs nor MediaRecorder, so it cannot encode video. Export a GIF or an animated glTF instead.';
  }
  if ((format === 'png' || format === 'gif' || format === 'webm') && typeof OffscreenCanvas === 'undefined') {
    return 'This browser has no OffscreenCanvas, so it cannot encode pictures.';
  }
  return null;
}

class Cancelled extends Error {}

export class ExportDialog {
  /** `app`: {editor(), scene(), canvas(), image() (the decoded tracing image or null), requestDraw(),
   *  message(text, ms, tone), download(name, blob), createScene(canvas)}. */
  constructor(app) {
    this.app = app;
    this.job = null; // {cancel()} while an export runs
    this.exportScene = null;
    // The export worker, kept between exports (and started when the dialog opens): a fresh one
    // per export instantiated the module again and ran its first bake in V8's baseline tier.
    // Dropped after an error, a panic or a Cancel it did not answer, so the next is clean.
    this.worker = null;
    this.el = document.createElement('dialog');
    this.el.id = 'export-dialog';
    this.el.innerHTML = `
      <form method="dialog">
        <h2>Export</h2>
        <label>Format <select name="format">${FORMATS.map(([v, t]) => `<option value="${v}">${t}</option>`).join('')}</select></label>
        <label data-for="loop">Frames per second <input name="fps" type="number" min="1" max="120" step="1" value="30"></label>
        <label data-for="glb obj-sequence">Cycles <input name="cycles" type="number" min="0" max="64" step="1" value="0" title="0: one whole loop of every motion"></label>
        <label data-for="webm gif">Loops <input name="loops" type="number" min="1" max="16" step="1" value="1"></label>
        <label data-for="obj-pose">Time (s) <input name="time" type="number" min="0" step="0.01" value="0"></label>
        <label data-for="png webm gif">Size <select name="scale"><option value="0.5">½ of the view</option><option value="1" selected>the view</option><option value="2">2 × the view</option></select> <output name="size"></output></label>
        <label data-for="glb obj-sequence obj-pose"><input name="texture" type="checkbox"> Texture: the tracing image, projected front and back</label>
        <label data-for="png"><input name="transparent" type="checkbox"> Transparent background</label>
        <label data-for="webm"><input name="click" type="checkbox"> Metronome click in the sound track</label>
        <label title="Off: the model holds still while this dialog is open, and the export has the processor to itself"><input name="play" type="checkbox"> Keep the model playing (the export takes longer)</label>
        <progress value="0" max="1" hidden></progress>
        <p class="export-note" role="status"></p>
        <menu>
          <button type="button" value="export" class="primary">Export</button>
          <button type="button" value="cancel">Cancel</button>
          <button type="button" value="close">Close</button>
        </menu>
      </form>`;
    document.body.append(this.el);
    this.form = this.el.querySelector('form');
    this.progress = this.el.querySelector('progress');
    this.note = this.el.querySelector('.export-note');
    this.button = (v) => this.el.querySelector(`button[value="${v}"]`);
    this.form.format.addEventListener('change', () => { this.sync(); this.explain(); });
    this.form.scale.addEventListener('change', () => this.sync());
    this.form.play.addEventListener('change', () => this.holdOrPlay());
    this.button('export').addEventListener('click', () => this.start());
    this.button('cancel').addEventListener('click', () => this.job?.cancel());
    this.button('close').addEventListener('click', () => this.close());
    this.el.addEventListener('cancel', (e) => { e.preventDefault(); if (this.job) this.job.cancel(); else this.close(); });
    this.el.addEventListener('keydown', (e) => { if (this.el.open) e.stopPropagation(); }); // keys here are not shortcuts
  }

  open() {
    const motion = JSON.parse(this.app.editor().motionJson());
    // The pose shown now: its place in the master cycle (s).
    const t = motion.cycleMs ? (motion.phase * motion.cycleMs) / 1000 : 0;
    this.form.time.value = Number.isFinite(t) ? t.toFixed(2) : '0';
    // Texture needs a tracing image; it starts as the model is shown (the texture toggle).
    const bar = JSON.parse(this.app.editor().toolbarJson());
    this.form.texture.disabled = !bar.hasImage;
    if (!this.job) this.form.texture.checked = bar.hasImage && bar.texture;
    this.sync();
    if (!this.job) this.explain();
    if (!this.el.open) this.el.showModal();
    // Its module loads and the model is built while the user picks the options.
    this.holdOrPlay();
    if (this.job) this.exportWorker(); else this.prepare();
  }

  /** Unless Keep playing is ticked, the model holds still while the dialog is open (a playing
   *  loop pauses, the solver workers wait), so that the bakes get the cores the playing model
   *  would take (measured in docs/PERFORMANCE.md, "Exports from the page"). What is
   *  exported is the project either way: playing changes the pose shown, not the project. */
  holdOrPlay() {
    if (this.form.play.checked) {
      this.resume?.();
      this.resume = null;
    } else {
      this.resume ??= this.app.holdPlayback?.() ?? null;
    }
  }

  /** Has the export worker build the open project's model ahead of the export (the slow first
   *  part of every bake, which the options do not change). */
  prepare() {
    this.exportWorker().postMessage({ type: 'prepare', project: this.app.editor().projectBytes() });
  }

  /** The kept export worker, started if there is none. */
  exportWorker() {
    if (!this.worker) this.worker = new Worker(new URL('./worker-export.js', import.meta.url), { type: 'module' });
    return this.worker;
  }

  /** Stops the kept export worker; the next export starts another. */
  dropWorker() {
    this.worker?.terminate();
    this.worker = null;
  }

  close() {
    if (this.job) return; // Cancel first
    this.el.close();
    this.resume?.();
    this.resume = null;
    // Its memory (a bake's model and frames) is given back a while after the dialog closes.
    clearTimeout(this.idleDrop);
    this.idleDrop = setTimeout(() => { if (!this.job && !this.el.open) this.dropWorker(); }, 120_000);
    // Chromium leaves the focus on the clicked button of the closed dialog when nothing had it
    // before; the shortcuts (Ctrl+E again) would then go nowhere.
    if (this.el.contains(document.activeElement)) document.activeElement.blur();
  }

  /** Shows the options of the chosen format and what the browser cannot do. */
  sync() {
    const f = this.form.format.value;
    for (const l of this.el.querySelectorAll('label[data-for]')) {
      const fors = l.dataset.for.split(' ');
      l.hidden = !(fors.includes(f) || (fors.includes('loop') && f !== 'obj-pose' && f !== 'png'));
    }
    const [w, h] = this.size();
    this.form.size.value = `${w} × ${h} px`;
    this.button('export').disabled = Boolean(missingEncoder(f)) || Boolean(this.job);
    this.button('cancel').disabled = !this.job;
  }

  /** Says what the browser cannot do for the chosen format (or clears the note). */
  explain() {
    const missing = missingEncoder(this.form.format.value);
    this.note.textContent = missing ?? '';
    this.note.dataset.tone = missing ? 'error' : 'info';
    this.progress.hidden = true;
  }

  /** Output size (px): the view's size (CSS px) times the chosen scale, even, at most MAX_SIDE. */
  size() {
    const c = this.app.canvas();
    const cw = c.clientWidth || c.width;
    const ch = c.clientHeight || c.height;
    let s = Number(this.form.scale.value) || 1;
    s = Math.min(s, MAX_SIDE / Math.max(cw, ch, 1));
    const even = (v) => Math.max(2, 2 * Math.round((v * s) / 2));
    return [even(cw), even(ch)];
  }

  options() {
    const n = (name, d) => { const v = Number(this.form[name].value); return Number.isFinite(v) ? v : d; };
    return {
      format: this.form.format.value,
      fps: Math.min(120, Math.max(1, n('fps', 30))),
      cycles: Math.max(0, Math.round(n('cycles', 0))),
      loops: Math.min(16, Math.max(1, Math.round(n('loops', 1)))),
      time: Math.max(0, n('time', 0)),
      size: this.size(),
      transparent: this.form.transparent.checked,
      texture: this.form.texture.checked && !this.form.texture.disabled,
      click: this.form.click.checked,
      bpm: Number(JSON.parse(this.app.editor().toolbarJson()).bpm) || 120,
    };
  }

  setProgress(fraction, text) {
    this.progress.hidden = false;
    this.progress.value = Math.min(1, Math.max(0, fraction));
    if (text) this.note.textContent = text;
  }

  async start() {
    if (this.job) return;
    const o = this.options();
    const missing = missingEncoder(o.format);
    if (missing) { this.note.textContent = missing; return; }
    let cancelled = false;
    const cancels = [];
    this.job = {
      cancel: () => { cancelled = true; cancels.forEach((c) => c()); this.note.textContent = 'Cancelling…'; },
      check: () => { if (cancelled) throw new Cancelled(); },
      onCancel: (c) => cancels.push(c),
    };
    this.note.dataset.tone = 'info';
    this.lastExport = { format: o.format, pending: true };
    this.sync();
    const t0 = performance.now();
    this.workerMs = null;
    try {
      let files;
      if (o.format === 'png') files = [await this.png(o)];
      else if (o.format === 'webm' || o.format === 'gif') files = [await this.animation(o)];
      else files = (await this.bake(o, o.format, 1)).files.map((f) => ({ name: f.name, blob: new Blob([f.bytes], { type: f.mime }) }));
      this.job.check();
      await this.save(files);
      const bytes = files.reduce((s, f) => s + f.blob.size, 0);
      const ms = performance.now() - t0;
      this.lastExport = { format: o.format, files: files.length, bytes, ms, workerMs: this.workerMs };
      this.setProgress(1, `Exported ${files.length === 1 ? files[0].name : `${files.length} files`} (${formatBytes(bytes)}) in ${(ms / 1000).toFixed(1)} s.`);
    } catch (err) {
      this.progress.hidden = true;
      if (cancelled || err instanceof Cancelled) {
        this.lastExport = { format: o.format, cancelled: true };
        this.note.textContent = 'Export cancelled.';
      } else {
        this.lastExport = { format: o.format, error: String(err?.message ?? err) };
        this.note.dataset.tone = 'error';
        this.note.textContent = `Export failed: ${err?.message ?? err}`;
      }
    } finally {
      this.job = null;
      this.sync();
      this.app.requestDraw();
    }
  }

  /** Bakes in the export worker; `share` of the progress bar goes to the bake. */
  bake(o, format, share) {
    const job = this.job;
    return new Promise((resolve, reject) => {
      const worker = this.exportWorker();
      let settled = false;
      // `keep`: the worker finished cleanly and serves the next export.
      const end = (f, keep = false) => {
        if (settled) return;
        settled = true;
        worker.onmessage = null;
        worker.onerror = null;
        if (!keep && this.worker === worker) this.dropWorker();
        f();
      };
      job.onCancel(() => {
        worker.postMessage({ type: 'cancel' });
        // Honoured between slices (tens of ms); the model build before the first slice is one
        // call, so stop the worker outright if it has not answered soon.
        setTimeout(() => end(() => reject(new Cancelled())), 1500);
      });
      worker.onmessage = (e) => {
        const m = e.data;
        if (m.type === 'progress') {
          const stage = { model: 'Building the model…', bake: `Baking frame ${m.done} of ${m.total}…`, encode: 'Encoding…' }[m.stage];
          this.setProgress((share * m.done) / Math.max(1, m.total), stage);
        } else if (m.type === 'done') {
          end(() => { this.workerMs = m.result.ms; resolve(m.result); }, true);
          if (this.el.open) this.prepare(); // for another export from the dialog
        }
        else if (m.type === 'cancelled') end(() => reject(new Cancelled()), true);
        else if (m.type === 'error' || m.type === 'panic') end(() => reject(new Error(m.message)));
      };
      worker.onerror = (e) => end(() => reject(new Error(e.message || 'the export worker failed to load')));
      worker.postMessage({
        type: 'export', project: this.app.editor().projectBytes(), format,
        fps: o.fps, cycles: format === 'frames' ? 0 : o.cycles, time: o.time, texture: format !== 'frames' && o.texture,
      });
    });
  }

  /** The view now, from the page's renderer: the model without pins and strokes. */
  async png(o) {
    const scene = this.app.scene();
    if (!scene) throw new Error('nothing is drawn yet');
    const [w, h] = o.size;
    const t = this.app.editor().viewTransforms();
    scene.prepareSnapshot(this.app.editor());
    scene.transparent = o.transparent;
    let px;
    try {
      px = await scene.renderPixels(t.slice(0, 16), t.slice(16), 1.0, w, h);
    } finally {
      scene.transparent = false;
    }
    return { name: `${this.stem()}.png`, blob: await toPng(px, w, h) };
  }

  /** The baked loop drawn frame by frame at the view's transforms, encoded as WebM or GIF. */
  async animation(o) {
    const clip = await this.bake(o, 'frames', 0.5);
    this.job.check();
    const scene = await this.offscreenScene();
    const [w, h] = o.size;
    const t = this.app.editor().viewTransforms();
    const clipFrom = t.slice(0, 16);
    const eyeFrom = t.slice(16);
    const n = clip.frameCount;
    const stride = clip.vertexCount * 3;
    const encoder = o.format === 'gif' ? new GifFrames(w, h, clip) : await VideoFrames.open(w, h, clip, o);
    this.job.onCancel(() => encoder.abort());
    // Frame i of the file is frame i mod n of the loop, drawn again on every loop rather than
    // kept (a frame at 2 × a large view is tens of MB).
    const total = (o.format === 'gif' ? 1 : o.loops) * n;
    // Drawn as the view draws the model: textured when it is, with its shading.
    scene.setModel(clip.positions.subarray(0, stride), clip.indices, clip.facePart);
    const image = this.app.image();
    scene.setImage(image?.w ?? 0, image?.h ?? 0, image?.rgba ?? new Uint8Array());
    scene.styleLike(this.app.editor(), clip.rest);
    for (let i = 0; i < total; i++) {
      this.job.check();
      const k = i % n;
      scene.setPositions(clip.positions.subarray(k * stride, (k + 1) * stride));
      const px = await scene.renderPixels(clipFrom, eyeFrom, 1.0, w, h);
      await encoder.add(px, i);
      this.setProgress(0.5 + (0.5 * (i + 1)) / total, `Encoding frame ${i + 1} of ${total}…`);
      await new Promise((r) => setTimeout(r, 0)); // let the page draw and Cancel arrive
    }
    const blob = await encoder.finish();
    return { name: `${this.stem()}.${o.format === 'gif' ? 'gif' : encoder.extension}`, blob };
  }

  /** A renderer of its own for the frames (on a canvas never shown), so the view is untouched. */
  async offscreenScene() {
    if (!this.exportScene) {
      const c = document.createElement('canvas');
      c.width = 1; c.height = 1;
      this.exportScene = await this.app.createScene(c);
    }
    return this.exportScene;
  }

  stem() {
    const t = (this.app.editor().projectTitle?.() ?? '').trim().replace(/[^\p{L}\p{N}_-]+/gu, '-').replace(/^-+|-+$/g, '');
    return t || 'monster-mash';
  }

  /** One file: a download. Several (an OBJ sequence): into a folder the user picks where the
   *  browser can write one, else one download each. */
  async save(files) {
    if (files.length > 1 && window.showDirectoryPicker) {
      let dir = null;
      try { dir = await window.showDirectoryPicker({ mode: 'readwrite' }); } catch (_) { dir = null; }
      if (dir) {
        for (const f of files) {
          const w = await (await dir.getFileHandle(f.name, { create: true })).createWritable();
          await w.write(f.blob);
          await w.close();
        }
        return;
      }
    }
    for (const f of files) {
      this.app.download(f.name, f.blob);
      if (files.length > 1) await new Promise((r) => setTimeout(r, 30));
    }
  }
}

function formatBytes(b) {
  return b >= 1e6 ? `${(b / 1e6).toFixed(2)} MB` : `${Math.max(1, Math.round(b / 1e3))} kB`;
}

async function toPng(rgba, w, h) {
  const c = new OffscreenCanvas(w, h);
  c.getContext('2d').putImageData(new ImageData(new Uint8ClampedArray(rgba.buffer, rgba.byteOffset, w * h * 4), w, h), 0, 0);
  return c.convertToBlob({ type: 'image/png' });
}

/** GIF frames with gifenc: a palette per frame, delays in whole centiseconds that add up to the
 *  clip's true length (frame k lasts round(100·t(k+1)) − round(100·t(k)) cs). */
class GifFrames {
  constructor(w, h, clip) {
    this.w = w; this.h = h; this.clip = clip;
    this.gif = GIFEncoder();
  }
  async add(px, k) {
    const step = this.clip.durationS / this.clip.frameCount;
    const cs = Math.max(1, Math.round(100 * step * (k + 1)) - Math.round(100 * step * k));
    const palette = quantize(px, 256);
    this.gif.writeFrame(applyPalette(px, palette), this.w, this.h, { palette, delay: cs * 10, repeat: 0 });
  }
  abort() {}
  async finish() {
    this.gif.finish();
    return new Blob([this.gif.bytes()], { type: 'image/gif' });
  }
}

/** Video: WebCodecs (VP9, else VP8) into webm-muxer, the loop repeated `loops` times with
 *  timestamps in true time; or, without WebCodecs, MediaRecorder on a canvas stream fed one
 *  frame per frame interval (real time, so it takes as long as the video). */
class VideoFrames {
  static async open(w, h, clip, o) {
    if (typeof VideoEncoder !== 'undefined') {
      for (const [codec, mux] of [['vp09.00.10.08', 'V_VP9'], ['vp8', 'V_VP8']]) {
        const config = { codec, width: w, height: h, bitrate: Math.round(w * h * clip.fps * 0.15), framerate: clip.fps };
        // eslint-disable-next-line no-await-in-loop
        const s = await VideoEncoder.isConfigSupported(config).catch(() => ({ supported: false }));
        if (s.supported) return new WebCodecsFrames(w, h, clip, o, config, mux);
      }
    }
    if (typeof MediaRecorder !== 'undefined') return new RecorderFrames(w, h, clip, o);
    throw new Error('this browser cannot encode VP8 or VP9 video');
  }
}

class WebCodecsFrames {
  constructor(w, h, clip, o, config, muxCodec) {
    this.extension = 'webm';
    this.w = w; this.h = h; this.clip = clip; this.loops = o.loops;
    const audio = o.click && typeof AudioEncoder !== 'undefined';
    this.muxer = new Muxer({
      target: new ArrayBufferTarget(),
      video: { codec: muxCodec, width: w, height: h, frameRate: clip.fps },
      audio: audio ? { codec: 'A_OPUS', sampleRate: 48000, numberOfChannels: 1 } : undefined,
      firstTimestampBehavior: 'offset',
    });
    this.error = null;
    this.encoder = new VideoEncoder({
      output: (chunk, meta) => this.muxer.addVideoChunk(chunk, meta),
      error: (e) => { this.error = e; },
    });
    this.encoder.configure(config);
    this.audio = audio ? { bpm: o.bpm } : null;
  }
  /** Frame `i` of the file, at i · duration / frames (µs) whatever the time now. */
  async add(px, i) {
    const step = (this.clip.durationS / this.clip.frameCount) * 1e6;
    const frame = new VideoFrame(px, {
      format: 'RGBA', codedWidth: this.w, codedHeight: this.h,
      timestamp: Math.round(i * step), duration: Math.round(step),
    });
    this.encoder.encode(frame, { keyFrame: i % Math.max(1, Math.round(this.clip.fps)) === 0 });
    frame.close();
    while (this.encoder.encodeQueueSize > 4 && !this.error) await new Promise((r) => setTimeout(r, 1));
    if (this.error) throw this.error;
  }
  abort() { try { this.encoder.close(); } catch (_) { /* closed */ } }
  async finish() {
    await this.encoder.flush();
    if (this.error) throw this.error;
    if (this.audio) await this.clicks(this.loops * this.clip.durationS);
    this.muxer.finalize();
    return new Blob([this.muxer.target.buffer], { type: 'video/webm' });
  }
  /** A short tick on every beat (the loop holds a whole number of beats, the first on 0). */
  async clicks(seconds) {
    const rate = 48000;
    const pcm = new Float32Array(Math.ceil(seconds * rate));
    const beats = Math.max(1, Math.round((this.clip.durationS * this.audio.bpm) / 60));
    const beat = this.clip.durationS / beats;
    for (let t = 0; t < seconds - 1e-6; t += beat) {
      const s0 = Math.round(t * rate);
      for (let i = 0; i < 1200 && s0 + i < pcm.length; i++) pcm[s0 + i] += 0.5 * Math.sin((2 * Math.PI * 1500 * i) / rate) * Math.exp(-i / 200);
    }
    let error = null;
    const enc = new AudioEncoder({ output: (chunk, meta) => this.muxer.addAudioChunk(chunk, meta), error: (e) => { error = e; } });
    enc.configure({ codec: 'opus', sampleRate: rate, numberOfChannels: 1, bitrate: 64000 });
    const block = 4800;
    for (let s = 0; s < pcm.length; s += block) {
      const data = pcm.subarray(s, Math.min(pcm.length, s + block));
      const a = new AudioData({ format: 'f32', sampleRate: rate, numberOfFrames: data.length, numberOfChannels: 1, timestamp: Math.round((s / rate) * 1e6), data });
      enc.encode(a);
      a.close();
    }
    await enc.flush();
    enc.close();
    if (error) throw error;
  }
}

class RecorderFrames {
  constructor(w, h, clip, o) {
    this.w = w; this.h = h; this.clip = clip; this.loops = o.loops;
    this.frames = [];
    this.canvas = document.createElement('canvas');
    this.canvas.width = w; this.canvas.height = h;
    const mime = ['video/webm;codecs=vp9', 'video/webm;codecs=vp8', 'video/webm', 'video/mp4'].find((m) => MediaRecorder.isTypeSupported(m));
    if (!mime) throw new Error('MediaRecorder here records neither WebM nor MP4');
    this.mime = mime;
    this.extension = mime.startsWith('video/mp4') ? 'mp4' : 'webm';
    this.aborted = false;
  }
  async add(px, i) { if (i < this.clip.frameCount) this.frames.push(px); } // one loop, replayed
  abort() { this.aborted = true; }
  async finish() {
    const g = this.canvas.getContext('2d');
    const stream = this.canvas.captureStream(0);
    const track = stream.getVideoTracks()[0];
    const rec = new MediaRecorder(stream, { mimeType: this.mime });
    const parts = [];
    rec.ondataavailable = (e) => parts.push(e.data);
    const stopped = new Promise((r) => { rec.onstop = r; });
    rec.start();
    const step = (this.clip.durationS / this.clip.frameCount) * 1000;
    const t0 = performance.now();
    for (let i = 0; i < this.loops * this.frames.length && !this.aborted; i++) {
      const px = this.frames[i % this.frames.length];
      g.putImageData(new ImageData(new Uint8ClampedArray(px.buffer, px.byteOffset, this.w * this.h * 4), this.w, this.h), 0, 0);
      track.requestFrame();
      const wait = t0 + (i + 1) * step - performance.now();
      await new Promise((r) => setTimeout(r, Math.max(0, wait)));
    }
    rec.stop();
    await stopped;
    if (this.aborted) throw new Cancelled();
    return new Blob(parts, { type: this.mime });
  }
}
