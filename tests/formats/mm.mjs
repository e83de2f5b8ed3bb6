// Runs the `mm` command line for the node tests: `MM_BIN` if set, else `cargo run` (which reuses
// the binary `cargo test` built). Returns the statistics line it printed.
import { execFileSync } from 'node:child_process';
import { mkdtempSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';

export const ROOT = fileURLToPath(new URL('../..', import.meta.url));
export const WALK = join(ROOT, 'tests/fixtures/quadruped-walk.json');

export function tempDir() {
  return mkdtempSync(join(tmpdir(), 'mm-node-'));
}

/** `mm ARGS…`; throws with mm's stderr when it fails. */
export function mm(args) {
  const [cmd, pre] = process.env.MM_BIN ? [process.env.MM_BIN, []] : ['cargo', ['run', '--quiet', '--bin', 'mm', '--']];
  const out = execFileSync(cmd, [...pre, ...args], { cwd: ROOT, encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'], maxBuffer: 64 << 20 });
  const lines = out.trim().split('\n');
  return JSON.parse(lines[lines.length - 1]);
}

/** The JSON and binary chunks of a GLB. */
export function readGlb(bytes) {
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  if (view.getUint32(0, true) !== 0x46546c67) throw new Error('not a GLB');
  let at = 12;
  let json = null;
  let bin = null;
  while (at < bytes.byteLength) {
    const len = view.getUint32(at, true);
    const type = view.getUint32(at + 4, true);
    const body = bytes.subarray(at + 8, at + 8 + len);
    if (type === 0x4e4f534a) json = JSON.parse(new TextDecoder().decode(body));
    if (type === 0x004e4942) bin = body;
    at += 8 + len;
  }
  return { json, bin };
}

/** A float accessor of a GLB (tightly packed, as the writer lays out animation data). */
export function floats({ json, bin }, index) {
  const a = json.accessors[index];
  const v = json.bufferViews[a.bufferView];
  const n = { SCALAR: 1, VEC3: 3 }[a.type];
  const start = bin.byteOffset + (v.byteOffset ?? 0) + (a.byteOffset ?? 0);
  return new Float32Array(bin.buffer.slice(start, start + a.count * n * 4));
}

/** Vertices and triangles of an OBJ that `mm` wrote. */
export function readObj(text) {
  const v = [];
  const f = [];
  for (const line of text.split('\n')) {
    const t = line.trim().split(/\s+/);
    if (t[0] === 'v') v.push([+t[1], +t[2], +t[3]]);
    if (t[0] === 'f') f.push(t.slice(1, 4).map((x) => parseInt(x, 10) - 1));
  }
  return { v, f };
}
