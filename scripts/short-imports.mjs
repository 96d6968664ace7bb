// wasm-bindgen names each function the module imports from its JS glue after the function
// and a 16-digit hash (`__wbg_call_a410eb4b59ed5965`), hundreds of times, and the hashes do
// not compress: about 12 KB of the gzipped download. shortenImports renames every import of
// the glue's module to a short name, in the wasm's import section and in the glue alike.

// Unsigned LEB128 at `at`: [value, the offset after it].
function readUleb(bytes, at) {
  let value = 0;
  let shift = 0;
  for (;;) {
    const b = bytes[at++];
    value += (b & 0x7f) * 2 ** shift;
    shift += 7;
    if (b < 0x80) return [value, at];
  }
}

function uleb(value) {
  const out = [];
  do {
    let b = value % 128;
    value = Math.floor(value / 128);
    if (value > 0) b |= 0x80;
    out.push(b);
  } while (value > 0);
  return out;
}

const IMPORT_SECTION = 2;
const FUNCTION = 0;
const utf8 = new TextDecoder();
const encode = (s) => [...uleb(Buffer.byteLength(s)), ...Buffer.from(s)];

// The import section's entries, each { module, name, rest }: `rest` the descriptor's bytes.
function parseImports(bytes) {
  const entries = [];
  let [count, at] = readUleb(bytes, 0);
  const text = () => {
    const [n, start] = readUleb(bytes, at);
    at = start + n;
    return utf8.decode(bytes.subarray(start, at));
  };
  const skipLimits = () => {
    const flags = bytes[at++];
    [, at] = readUleb(bytes, at);
    if (flags & 1) [, at] = readUleb(bytes, at);
  };
  while (count-- > 0) {
    const module = text();
    const name = text();
    const start = at;
    const kind = bytes[at++];
    if (kind === FUNCTION) [, at] = readUleb(bytes, at); // its type index
    else if (kind === 1) { at++; skipLimits(); } // a table: element type, limits
    else if (kind === 2) skipLimits(); // a memory
    else if (kind === 3) at += 2; // a global: value type, mutability
    else throw new Error(`import ${module}.${name} has an unknown kind ${kind}`);
    entries.push({ module, name, kind, rest: bytes.subarray(start, at) });
  }
  return entries;
}

// Short, distinct JS property names: _0, _1, … _z, _10, …
const shortName = (i) => `_${i.toString(36)}`;

// `wasm` (bytes) and `js` (its wasm-bindgen glue, text) with every function imported from
// module `glueModule` renamed; throws where the glue does not hold a renamed name exactly once.
export function shortenImports(wasm, js, glueModule) {
  const bytes = new Uint8Array(wasm);
  let at = 8;
  while (at < bytes.length) {
    const id = bytes[at];
    const [size, body] = readUleb(bytes, at + 1);
    if (id !== IMPORT_SECTION) {
      at = body + size;
      continue;
    }
    const entries = parseImports(bytes.subarray(body, body + size));
    let renamed = 0;
    const section = [...uleb(entries.length)];
    for (const e of entries) {
      let name = e.name;
      if (e.module === glueModule && e.kind === FUNCTION) {
        name = shortName(renamed++);
        const token = new RegExp(`(?<![\\w$])${e.name.replace(/\$/g, '\\$')}(?![\\w$])`, 'g');
        const uses = js.match(token)?.length ?? 0;
        if (uses !== 1) throw new Error(`the glue names import ${e.name} ${uses} times, not once`);
        if (new RegExp(`(?<![\\w$])${name}(?![\\w$])`).test(js)) throw new Error(`the glue already uses ${name}`);
        js = js.replace(token, name);
      }
      section.push(...encode(e.module), ...encode(name), ...e.rest);
    }
    const out = Buffer.concat([
      bytes.subarray(0, at),
      Buffer.from([IMPORT_SECTION, ...uleb(section.length), ...section]),
      bytes.subarray(body + size),
    ]);
    return { wasm: out, js, renamed };
  }
  throw new Error('the module has no import section');
}
