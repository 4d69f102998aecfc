// Runs kept where they were computed. Each run gets a module worker of its own; when it is
// done the worker keeps the run (channels, report) in its wasm memory and answers what the
// page draws: envelopes per pixel column, cursor read-outs, spectra, the full CSV. The page's
// own memory holds only what is on screen, however long the run.
//
// At most three workers hold runs: the current run ("B" when one is kept), the kept run "A",
// and the one running. A spare worker is loaded while the page is idle, so a run starts at
// once. Cancel terminates the running worker alone: the runs shown stay answerable.
import { MSG, WorkerClient } from './protocol.js';

/** A run kept by its worker: `info` (StoredRun.info()) and questions about it. */
class RunHandle {
  #client;
  constructor(client, info) {
    this.#client = client;
    this.info = info;
  }

  #ask(type, payload = {}) {
    return this.#client.request(type, { run: this.info.run, ...payload });
  }

  /** `[{name, unit, x, y}]`: channels `names` over [t0, t1], min/max per pixel column. */
  envelope(names, t0, t1, columns) { return this.#ask(MSG.ENVELOPE, { names, t0, t1, columns }); }

  /** `{time_s, values}`: the samples of `names` nearest `t`, in the units shown. */
  valuesAt(names, t) { return this.#ask(MSG.VALUES_AT, { names, t }); }

  /** The spectrum of one channel (`StoredRun.spectrum`). */
  spectrum(name, request) { return this.#ask(MSG.SPECTRUM, { name, request }); }

  /** channels.csv (the core's writer, every sample) and its units sidecar. */
  channelsCsv() { return this.#ask(MSG.CSV); }
  unitsCsv() { return this.#ask(MSG.UNITS_CSV); }

  /** Bytes of the holding worker's wasm memory. */
  memory() { return this.#client.request(MSG.MEMORY); }

  /** Stops the worker that holds this run (its memory goes with it). */
  release() { this.#client.terminate(); }
}

/**
 * The page's runs. `makeWorker()` makes a module worker. Returns {start(params, onProgress)
 * -> Promise<RunHandle>, cancel(), keep(run), drop(run), current, kept, busy}.
 */
export function createRuns(makeWorker) {
  let spare = null; // a loaded, idle worker
  let running = null; // {client, request}
  let current = null; // the last run completed
  let kept = null; // run "A"
  const fresh = () => new WorkerClient(makeWorker());
  const warm = () => { spare ??= fresh(); };

  function retire(run) {
    if (run && run !== current && run !== kept) run.release();
  }

  async function start(params, onProgress) {
    if (running) throw new Error('a run is in progress');
    const client = spare ?? fresh();
    spare = null;
    const request = client.request(MSG.RUN, { params }, onProgress);
    running = { client, request };
    try {
      const info = await request;
      const run = new RunHandle(client, info);
      const before = current;
      current = run;
      retire(before);
      return run;
    } catch (err) {
      client.terminate();
      throw err;
    } finally {
      if (running?.request === request) running = null;
      // The next run's worker, loaded while the page draws and the user reads.
      setTimeout(warm, 0);
    }
  }

  /** Stops the running worker at once (a run inside wasm cannot be interrupted otherwise). */
  function cancel() {
    if (!running) return false;
    const { client } = running;
    running = null;
    client.abandon('cancelled');
    client.terminate();
    setTimeout(warm, 0);
    return true;
  }

  warm();
  return {
    start,
    cancel,
    /** Keeps `run` as "A" (the previous A is released unless it is the current run). */
    keep(run) {
      const before = kept;
      kept = run;
      retire(before);
    },
    /** Forgets "A". */
    forget() {
      const before = kept;
      kept = null;
      retire(before);
    },
    get current() { return current; },
    get kept() { return kept; },
    get busy() { return running !== null; },
  };
}
