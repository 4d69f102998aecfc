// The computing worker (a module worker): loads the railvib wasm module and answers the
// requests of protocol.js. It never draws: plotters needs the main thread's document.
import init, { specs, defaults, version, runStored, sweepJob, wasmMemoryBytes } from './pkg/railvib.js';
import { runStudyCase, studyChecks } from './pkg/railvib.js';
import { MSG, messageOf } from './protocol.js';

const ready = init();
ready.catch((err) => {
  self.postMessage({ type: MSG.ERROR, id: null, message: `the railvib module did not load: ${messageOf(err)}` });
});

// The runs this worker computed and keeps (wasm memory), by the id of their run request.
const runs = new Map();
const stored = (msg) => {
  const r = runs.get(msg.run);
  if (!r) throw new Error(`this worker keeps no run ${msg.run}`);
  return r;
};
const buffers = (list) => list.flatMap((c) => [c.x.buffer, c.y.buffer]);

const handlers = {
  [MSG.SPECS]: () => ({ specs: specs(), defaults: defaults(), version: version() }),
  // A simulation: progress as the fraction of simulated time; the run stays here and the
  // page asks for what it draws.
  [MSG.RUN]: (msg) => {
    const r = runStored(msg.params, (fraction) => {
      self.postMessage({ type: MSG.PROGRESS, id: msg.id, done: fraction, total: 1 });
      return true;
    });
    runs.set(msg.id, r);
    return { ...r.info(), run: msg.id };
  },
  [MSG.ENVELOPE]: (msg) => {
    const list = stored(msg).envelope(msg.names, msg.t0, msg.t1, msg.columns);
    return { value: list, transfer: buffers(list) };
  },
  [MSG.VALUES_AT]: (msg) => stored(msg).valuesAt(msg.names, msg.t),
  [MSG.SPECTRUM]: (msg) => {
    const s = stored(msg).spectrum(msg.name, msg.request);
    return { value: s, transfer: [s.frequency_hz.buffer, s.values.buffer] };
  },
  [MSG.CSV]: (msg) => stored(msg).channelsCsv(),
  [MSG.UNITS_CSV]: (msg) => stored(msg).unitsCsv(),
  [MSG.FORGET]: (msg) => {
    runs.get(msg.run)?.free();
    return runs.delete(msg.run);
  },
  [MSG.MEMORY]: () => wasmMemoryBytes(),
  // One case of the paper's study: progress as for a run, the figures' channels transferred.
  [MSG.STUDY_CASE]: (msg) => {
    const out = runStudyCase(msg.case, msg.options, (fraction) => {
      self.postMessage({ type: MSG.PROGRESS, id: msg.id, done: fraction, total: 1 });
      return true;
    });
    return { value: out, transfer: [out.time_s.buffer, ...out.samples.map((s) => s.buffer)] };
  },
  [MSG.STUDY_CHECKS]: () => studyChecks(),
  // One job of a speed sweep (a speed and a seed), answered as its row.
  [MSG.SWEEP_JOB]: (msg) => sweepJob(msg.params, msg.job, (fraction) => {
    self.postMessage({ type: MSG.PROGRESS, id: msg.id, done: fraction, total: 1 });
    return true;
  }),
};

// Handlers that answer {value, transfer}: typed arrays handed over, not copied.
const TRANSFERRING = new Set([MSG.STUDY_CASE, MSG.ENVELOPE, MSG.SPECTRUM]);

self.onmessage = async (e) => {
  const msg = e.data;
  // A run cannot be interrupted from here (the worker is busy in wasm): the page terminates
  // and restarts the worker instead.
  if (msg.type === MSG.CANCEL) return;
  try {
    await ready;
    const handler = handlers[msg.type];
    if (!handler) throw new Error(`this build of railvib does not handle "${msg.type}" requests`);
    const answer = handler(msg);
    if (TRANSFERRING.has(msg.type)) {
      self.postMessage({ type: MSG.RESULT, id: msg.id, value: answer.value }, answer.transfer);
    } else {
      self.postMessage({ type: MSG.RESULT, id: msg.id, value: answer });
    }
  } catch (err) {
    self.postMessage({ type: MSG.ERROR, id: msg.id, message: messageOf(err) });
  }
};
