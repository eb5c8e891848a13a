// history.js - undo/redo over snapshots of the studio's state.
//
// A snapshot is whatever capture() returns (a promise): in the studio
// {values, fixes, features (a frozen run-length map shared by identity),
// assignment (the optimiser's best, so undo shows the earlier picture
// exactly)}. record() is called just before a change (a fix, a brush stroke,
// the first motion of a slider); capture() must read the page's state
// synchronously before it awaits anything, so the snapshot is the state
// before the change. undo() captures the present onto the redo stack and
// restores the last snapshot; redo() the reverse. Steps run one at a time,
// in order. At most `limit` (50) snapshots are kept.
export function createHistory({ capture, restore, limit = 50, onChange = () => {} }) {
  const past = [],
    future = [];
  let chain = Promise.resolve();
  let busy = 0;

  // record(): snapshot now; record(snapshot): one taken earlier (before an
  // asynchronous step whose success decides whether there is a change).
  function record(snapshot) {
    past.push(snapshot || capture());
    while (past.length > limit) past.shift();
    future.length = 0;
    onChange();
  }
  function step(from, to) {
    ++busy;
    const run = chain
      .then(async () => {
        if (!from.length) return false;
        const target = await from.pop();
        to.push(capture());
        try {
          await restore(target);
        } catch (err) {
          to.pop();
          from.push(Promise.resolve(target));
          throw err;
        }
        return true;
      })
      .finally(() => {
        --busy;
        onChange();
      });
    chain = run.catch(() => {});
    return run;
  }
  return {
    record,
    capture,
    undo: () => step(past, future),
    redo: () => step(future, past),
    clear() {
      past.length = 0;
      future.length = 0;
      onChange();
    },
    canUndo: () => past.length > 0,
    canRedo: () => future.length > 0,
    isBusy: () => busy > 0,
    depth: () => past.length,
  };
}
