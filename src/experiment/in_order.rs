//! Jobs run on a pool of threads, their results handed on in job order: what makes a batch or
//! a sweep write the same file whatever the thread count.

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc;

use crate::error::{Error, Result};

/// Runs `work` on every job on `threads` threads (default: one per core) and hands each result
/// to `take` in job order. Workers take jobs in order, so at most one per worker waits to be
/// taken. On the first error (of `work` or of `take`) the workers finish the job in hand and
/// take no other, and the error is returned.
pub fn run_in_order<J: Sync, T: Send>(
    jobs: &[J],
    threads: Option<usize>,
    work: impl Fn(&J) -> Result<T> + Sync,
    mut take: impl FnMut(usize, T) -> Result<()>,
) -> Result<()> {
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(threads) = threads {
        builder = builder.num_threads(threads);
    }
    let pool = builder.build().map_err(|e| Error::Failed(format!("starting the workers: {e}")))?;
    let (tx, rx) = mpsc::channel::<(usize, Result<T>)>();
    let next = AtomicUsize::new(0);
    let stop = AtomicBool::new(false);
    let workers = pool.current_num_threads().min(jobs.len()).max(1);
    std::thread::scope(|scope| -> Result<()> {
        scope.spawn(|| {
            pool.scope(|s| {
                for _ in 0..workers {
                    let tx = tx.clone();
                    let (next, stop, work) = (&next, &stop, &work);
                    s.spawn(move |_| {
                        while !stop.load(Ordering::Relaxed) {
                            let i = next.fetch_add(1, Ordering::Relaxed);
                            let Some(job) = jobs.get(i) else { break };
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
