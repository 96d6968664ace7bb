// The build's renaming of the wasm module's imports (scripts/short-imports.mjs), on a module
// written here byte by byte, and on the built page's module: every import the glue provides
// is short, and the module still links against the glue's import object.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { pageFiles } from '../../scripts/page-files.mjs';
import { shortenImports } from '../../scripts/short-imports.mjs';
import { DIST } from './harness.mjs';

const text = (s) => [s.length, ...Buffer.from(s)];
// Unsigned LEB128 of a size under 2^14.
const size = (n) => (n < 0x80 ? [n] : [(n & 0x7f) | 0x80, n >> 7]);

// A module importing two functions of type () -> () and a memory from `glue`, and one
// function from `env`; its one own function calls both glue functions.
function module(glue) {
  const section = (id, body) => [id, ...size(body.length), ...body];
  const imports = [
    4,
    ...text(glue), ...text('__wbg_call_a410eb4b59ed5965'), 0, 0,
    ...text(glue), ...text('memory'), 2, 0, 1,
    ...text('env'), ...text('__wbg_log_0123456789abcdef'), 0, 0,
    ...text(glue), ...text('__wbg_then_656f253a5dd7d8ea'), 0, 0,
  ];
  const body = [0, 0x10, 0, 0x10, 2, 0x0b];
  return new Uint8Array([
    0, 0x61, 0x73, 0x6d, 1, 0, 0, 0,
    ...section(1, [1, 0x60, 0, 0]),
    ...section(2, imports),
    ...section(3, [1, 0]),
    ...section(7, [1, ...text('run'), 0, 3]),
    ...section(10, [1, body.length, ...body]),
  ]);
}

const GLUE = `const imports = { __proto__: null,
  __wbg_call_a410eb4b59ed5965: function() { calls.push('call'); },
  __wbg_then_656f253a5dd7d8ea: function() { calls.push('then'); },
};`;

test('the glue\'s function imports get short names in the module and the glue alike', async () => {
  const out = shortenImports(module('./x_bg.js'), GLUE, './x_bg.js');
  assert.equal(out.renamed, 2);
  const names = WebAssembly.Module.imports(new WebAssembly.Module(out.wasm)).map((i) => `${i.module} ${i.name}`);
  // The memory and the other module's import keep their names.
  assert.deepEqual(names, ['./x_bg.js _0', './x_bg.js memory', 'env __wbg_log_0123456789abcdef', './x_bg.js _1']);
  assert.doesNotMatch(out.js, /__wbg_/);
  const calls = [];
  const glue = new Function('calls', `${out.js}; return imports;`)(calls);
  const memory = new WebAssembly.Memory({ initial: 1 });
  const { instance } = await WebAssembly.instantiate(out.wasm, {
    './x_bg.js': { ...glue, memory },
    env: { __wbg_log_0123456789abcdef() {} },
  });
  instance.exports.run();
  assert.deepEqual(calls, ['call', 'then']);
});

test('a glue that does not name an import exactly once is refused', () => {
  const wasm = module('./x_bg.js');
  assert.throws(() => shortenImports(wasm, GLUE.replace(/__wbg_then_\w+/, 'other'), './x_bg.js'), /names import __wbg_then_656f253a5dd7d8ea 0 times/);
  assert.throws(() => shortenImports(wasm, `${GLUE} __wbg_call_a410eb4b59ed5965;`, './x_bg.js'), /names import __wbg_call_a410eb4b59ed5965 2 times/);
  assert.throws(() => shortenImports(wasm, `${GLUE} const _0 = 1;`, './x_bg.js'), /already uses _0/);
});

test('the built page\'s module imports nothing from its glue by a long name', () => {
  const { wasm } = pageFiles(DIST);
  const imports = WebAssembly.Module.imports(new WebAssembly.Module(fs.readFileSync(path.join(DIST, wasm))));
  const long = imports.filter((i) => i.kind === 'function' && i.name.length > 4);
  assert.ok(imports.length > 100, `${imports.length} imports`);
  assert.deepEqual(long, []);
});
