// `mm export` writes GLBs that the Khronos glTF-Validator passes with no error and no warning:
// the animated loop (quantized and float targets), a still pose; the clip lasts one master cycle
// and its first and last keyframes are equal.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { validateBytes } from 'gltf-validator';
import { ROOT, WALK, floats, mm, readGlb, tempDir } from './mm.mjs';

const dir = tempDir();

async function validate(file) {
  const bytes = new Uint8Array(readFileSync(file));
  const report = await validateBytes(bytes, { maxIssues: 200 });
  const issues = JSON.stringify(report.issues.messages.slice(0, 20), null, 1);
  assert.equal(report.issues.numErrors, 0, `${file}: ${issues}`);
  assert.equal(report.issues.numWarnings, 0, `${file}: ${issues}`);
  return { bytes, report };
}

test('the animated loop passes the validator, lasts one cycle and closes', async () => {
  for (const extra of [[], ['--float']]) {
    const out = join(dir, `anim${extra.join('')}.glb`);
    const stats = mm(['export', WALK, '--out', out, ...extra]);
    const { bytes, report } = await validate(out);
    assert.equal(report.info.animationCount, 1);
    assert.equal(report.info.hasMorphTargets, true);
    assert.equal(stats.bytes, bytes.byteLength);
    assert.ok(stats.bytes <= 2 << 20, `${stats.bytes} bytes`);
    const glb = readGlb(bytes);
    assert.deepEqual(glb.json.extensionsRequired ?? [], extra.length ? [] : ['KHR_mesh_quantization']);
    const sampler = glb.json.animations[0].samplers[0];
    const times = floats(glb, sampler.input);
    const fps = 30;
    // One master cycle (2 s), within one frame; keyframes for every frame and the closing one.
    assert.ok(Math.abs(times[times.length - 1] - stats.cycle_s) <= 1 / fps, `lasts ${times[times.length - 1]} s`);
    assert.equal(times.length, stats.frames + 1);
    const w = floats(glb, sampler.output);
    const k = stats.targets;
    assert.equal(w.length, times.length * k);
    assert.deepEqual(Array.from(w.subarray(0, k)), Array.from(w.subarray(w.length - k)), 'first and last keyframes');
    // Every channel animates a node's morph weights.
    for (const c of glb.json.animations[0].channels) assert.equal(c.target.path, 'weights');
  }
});

test('a still pose and canvas space pass the validator too', async () => {
  const pose = join(dir, 'pose.glb');
  mm(['export', WALK, '--out', pose, '--time', '0.5']);
  const { report } = await validate(pose);
  assert.equal(report.info.animationCount, 0);
  const canvas = join(dir, 'canvas.glb');
  mm(['export', WALK, '--out', canvas, '--space', 'canvas', '--fps', '12']);
  await validate(canvas);
});

test('a textured loop and pose (the tracing image, x-ray projected) pass the validator too', async () => {
  // A project file holding the walk and a two-colour tracing image (left red, right blue).
  const png = readFileSync(join(ROOT, 'tests/fixtures/two-colour.png'));
  const project = join(dir, 'walk.mmproj');
  writeFileSync(project, JSON.stringify({
    format: 'monster-mash-project', version: 1, title: 'walk',
    settings: { texture: true },
    sketch: JSON.parse(readFileSync(WALK, 'utf8')),
    tracing_image: { mime: 'image/png', data: png.toString('base64') },
  }));
  for (const [name, extra] of [['anim-textured.glb', []], ['pose-textured.glb', ['--time', '0.5']]]) {
    const out = join(dir, name);
    const stats = mm(['export', project, '--out', out, '--texture', ...extra]);
    assert.equal(stats.textured, true);
    const { bytes, report } = await validate(out);
    assert.equal(report.info.animationCount, extra.length ? 0 : 1);
    const glb = readGlb(bytes);
    assert.equal(glb.json.images.length, 1);
    assert.equal(glb.json.images[0].mimeType, 'image/png');
    const view = glb.json.bufferViews[glb.json.images[0].bufferView];
    assert.deepEqual(Buffer.from(glb.bin.subarray(view.byteOffset ?? 0, (view.byteOffset ?? 0) + view.byteLength)), png);
    for (const mesh of glb.json.meshes) {
      const a = mesh.primitives[0].attributes;
      assert.equal(glb.json.accessors[a.TEXCOORD_0].count, glb.json.accessors[a.POSITION].count, mesh.name);
      assert.equal(glb.json.materials[mesh.primitives[0].material].pbrMetallicRoughness.baseColorTexture.index, 0);
    }
    if (!extra.length) console.log(`textured quadruped walk GLB: ${bytes.byteLength} bytes (${stats.frames} frames, ${stats.targets} targets)`);
  }
});
