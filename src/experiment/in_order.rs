//! Jobs run on a pool of threads, their results handed on in job order: what makes a batch or
//! a sweep write the same file whatever the thread count.

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Mutex, mpsc};

use crate::error::{Error, Result};

/// Runs `work` on every job on `threads` threads (default: one per core) and hands each result
/// to `take` in job order. Workers take jobs in order, so at most one per worker waits to be
/// taken. On the first error (of `work` or of `take`) the workers finish the job in hand and
/// take no other, and the error is returned.
pub(crate) fn run_in_order<J: Sync, T: Send>(
    jobs: &[J],
    threads: Option<usize>,
    work: impl Fn(&J) -> Result<T> + Sync,
    take: impl FnMut(usize, T) -> Result<()>,
) -> Result<()> {
    run_lazily_in_order(jobs.iter(), jobs.len(), threads, work, take)
}

/// [`run_in_order`] over jobs made one at a time as workers take them, so that a long list is
/// never held whole; `most` bounds how many there are (no more workers start than that).
pub(crate) fn run_lazily_in_order<J: Send, T: Send>(
    jobs: impl Iterator<Item = J> + Send,
    most: usize,
    threads: Option<usize>,
    work: impl Fn(J) -> Result<T> + Sync,
    mut take: impl FnMut(usize, T) -> Result<()>,
) -> Result<()> {
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(threads) = threads {
        builder = builder.num_threads(threads);
    }
    let pool =
        builder.build().map_err(|e| Error::Workers { context: "starting the workers".into(), source: Box::new(e) })?;
    let (tx, rx) = mpsc::channel::<(usize, Result<T>)>();
    // The next job and its index, taken together so that jobs go out in order.
    let next = Mutex::new(jobs.enumerate());
    let stop = AtomicBool::new(false);
    let workers = pool.current_num_threads().min(most).max(1);
    std::thread::scope(|scope| -> Result<()> {
        scope.spawn(|| {
            pool.scope(|s| {
                for _ in 0..workers {
                    let tx = tx.clone();
                    let (next, stop, work) = (&next, &stop, &work);
                    s.spawn(move |_| {
                        while !stop.load(Ordering::Relaxed) {
                            let Some((i, job)) = next.lock().ok().and_then(|mut jobs| jobs.next()) else { break };
                            if tx.send((i, work(job))).is_err() {
                                break;
                            }
                        }
                    });
                }
            });
            drop(tx);
        });
        let mut early = BTreeMap::new();
        let mut taken = 0;
        let outcome = (|| -> Result<()> {
            for (i, result) in &rx {
                early.insert(i, result?);
                while let Some(value) = early.remove(&taken) {
                    take(taken, value)?;
                    taken += 1;
                }
            }
            Ok(())
        })();
        stop.store(true, Ordering::Relaxed);
        drop(rx);
        outcome
    })
}
