// Runs a wasm32-wasip1 build of an example under node's WASI, so that V8's code for the engine
// can be timed and inspected beside the native build (docs/PERFORMANCE.md, "wasm"):
//   rustup target add wasm32-wasip1
//   RUSTFLAGS="-C target-feature=+simd128" cargo build --release --target wasm32-wasip1 --example engine_profile
//   node pkg-scripts/wasi.mjs target/wasm32-wasip1/release/examples/engine_profile.wasm fe 10 parts
// (add `--print-wasm-code` after `node` for V8's machine code). Arguments after the module go
// to the program.
import { readFileSync } from 'node:fs';
import { WASI } from 'node:wasi';

const [file, ...args] = process.argv.slice(2);
if (!file) {
  console.error('usage: node pkg-scripts/wasi.mjs MODULE.wasm [ARGS...]');
  process.exit(2);
}
const wasi = new WASI({ version: 'preview1', args: [file, ...args], env: {}, preopens: {} });
const module = await WebAssembly.compile(readFileSync(file));
const instance = await WebAssembly.instantiate(module, wasi.getImportObject());
process.exitCode = wasi.start(instance);
