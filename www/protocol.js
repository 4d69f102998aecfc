// The message protocol between the page (main thread) and the computing worker.
//
// Requests, page -> worker:  { type, id, ...payload }
//   specs     -> result { specs, defaults, version }: the parameter specs and Table 1 defaults
//   run       { params } -> progress*, then result info | error: the run is kept in the worker
//             (wasm memory) under the request's id; info is StoredRun.info() (summary,
//             summary_json, digest, reading, names, units, display_units, duration_s, samples,
//             engine_time_s, params) and its `run` is the id to ask about it:
//   envelope  { run, names, t0, t1, columns } -> [{name, unit, x, y}]: the channels a chart
//             draws, reduced in Rust to the min/max of each pixel column (Float64Arrays)
//   values-at { run, names, t } -> {time_s, values}: the samples nearest t (a cursor)
//   spectrum  { run, name, request } -> {frequency_hz, values, unit, …}: amplitude or PSD
//   csv       { run } -> channels.csv text (every sample); units-csv { run } -> its sidecar
//   forget    { run } -> true: frees a kept run
//   memory    -> bytes of the worker's wasm memory
//   sweep-job { params, job } -> progress*, then result row (the core's SpeedRow) | error: one
//             run of a speed sweep (pool.js hands these to a pool of workers)
//   cancel    (not sent: a request inside wasm cannot be interrupted; the page terminates the
//             worker instead, and the worker ignores a cancel message)
//   study-case   { case, options } -> progress*, then result { result, time_s, names, samples }:
//                one case of the paper's study (the Validation view, www/validation.js)
//   study-checks -> result [check]: the analytical checks
// Replies, worker -> page:
//   result    { id, value }
//   progress  { id, done, total }
//   error     { id, message }: a request failed; id null when the worker itself could not start
export const MSG = Object.freeze({
  SPECS: 'specs',
  RUN: 'run',
  ENVELOPE: 'envelope',
  VALUES_AT: 'values-at',
  SPECTRUM: 'spectrum',
  CSV: 'csv',
  UNITS_CSV: 'units-csv',
  FORGET: 'forget',
  MEMORY: 'memory',
  SWEEP_JOB: 'sweep-job',
  CANCEL: 'cancel',
  STUDY_CASE: 'study-case',
  STUDY_CHECKS: 'study-checks',
  RESULT: 'result',
  PROGRESS: 'progress',
  ERROR: 'error',
});

/** The message text of anything thrown (JsError from Rust, Error, string). */
export function messageOf(err) {
  if (err && typeof err === 'object' && 'message' in err) return String(err.message);
  return String(err);
}

/** The page's side: promises for requests, a callback for progress. */
export class WorkerClient {
  #worker;
  #next = 1;
  #pending = new Map();

  constructor(worker) {
    this.#worker = worker;
    worker.addEventListener('message', (e) => this.#receive(e.data));
    worker.addEventListener('error', (e) => {
      e.preventDefault();
      this.#failAll(`the worker failed: ${e.message || 'its script did not load'}`);
    });
    worker.addEventListener('messageerror', () => this.#failAll('a worker message could not be read'));
  }

  /** Sends a request; resolves with the result value, rejects with an Error. */
  request(type, payload = {}, onProgress = null) {
    const id = this.#next++;
    if (this.failure) return Promise.reject(new Error(this.failure)); // a dead worker answers nothing
    return new Promise((resolve, reject) => {
      this.#pending.set(id, { resolve, reject, onProgress });
      this.#worker.postMessage({ type, id, ...payload });
    });
  }

  #receive(msg) {
    if (msg.type === MSG.ERROR && msg.id == null) {
      this.#failAll(msg.message);
      return;
    }
    const p = this.#pending.get(msg.id);
    if (!p) return;
    if (msg.type === MSG.PROGRESS) {
      p.onProgress?.(msg.done, msg.total);
    } else if (msg.type === MSG.RESULT) {
      this.#pending.delete(msg.id);
      p.resolve(msg.value);
    } else if (msg.type === MSG.ERROR) {
      this.#pending.delete(msg.id);
      p.reject(new Error(msg.message));
    }
  }

  /** Stops the worker at once (a run inside wasm cannot be interrupted otherwise). */
  terminate() {
    this.#worker.terminate();
    this.#failAll(this.failure ?? 'the worker was stopped');
  }

  /** Rejects every pending request with `message` (the page terminated the worker). */
  abandon(message) {
    this.#failAll(message);
  }

  #failAll(message) {
    this.failure = message;
    for (const p of this.#pending.values()) p.reject(new Error(message));
    this.#pending.clear();
  }
}
