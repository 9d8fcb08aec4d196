//! Figures rendered and written on background threads while the caller computes on.
//!
//! A report draws dozens of figures between its computations; rasterizing and compressing
//! them is about half its time, and it needs none of them until it embeds them at the end.
//! Inside [`rendering_in_background`], [`Figure::save_png`](crate::Figure::save_png) and
//! [`ShapePlot::save_png`](crate::ShapePlot::save_png) called on the same thread check the
//! figure's data at once (so a bad figure is refused where it is made) and leave the drawing,
//! the compression and the file to worker threads; outside it they do everything before they
//! return. Either way the same bytes reach the same file.

use std::cell::RefCell;
use std::sync::{Mutex, mpsc};

use crate::FigureError;

/// A figure's rendering and writing, done by a worker.
type Job = Box<dyn FnOnce() -> Result<(), FigureError> + Send>;

thread_local! {
    /// Where this thread's figures go while a [`rendering_in_background`] call runs on it.
    static QUEUE: RefCell<Option<mpsc::Sender<Job>>> = const { RefCell::new(None) };
}

/// Puts the previous queue back when `work` ends, also when it panics: the workers stop
/// once the last sender is gone, so the scope can be joined.
struct Restore(Option<mpsc::Sender<Job>>);

impl Drop for Restore {
    fn drop(&mut self) {
        let previous = self.0.take();
        QUEUE.with(|q| *q.borrow_mut() = previous);
    }
}

/// Runs `work`, rendering and writing the PNG figures it saves (on this thread) on
/// background threads, one fewer than the machine's cores (at least one). Returns `work`'s
/// result once every figure has been written, and the first figure that failed to render or
/// to be written (its error names the figure or the file).
///
/// ```
/// use figures::{Figure, Panel, Series, rendering_in_background};
/// let dir = std::env::temp_dir().join(format!("figures-background-{}", std::process::id()));
/// std::fs::create_dir_all(&dir)?;
/// let path = dir.join("ramp.png");
/// let figure = Figure::new("Ramp", "time (s)")
///     .with(Panel::new("angle (rad)").with(Series::new("q", vec![0.0, 1.0], vec![0.0, 0.5])));
/// let (saved, written) = rendering_in_background(|| figure.save_png(&path, 600, 400));
/// saved?; // the data were valid
/// written?; // and the file is on disk
/// assert!(std::fs::read(&path)?.starts_with(b"\x89PNG"));
/// # std::fs::remove_dir_all(&dir)?;
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn rendering_in_background<R>(work: impl FnOnce() -> R) -> (R, Result<(), FigureError>) {
    // One fewer than the cores: rasterizing a supersampled figure is bound by memory
    // bandwidth, so more renderers than that only contend with the caller and each other.
    let workers = std::thread::available_parallelism().map_or(1, |n| n.get().max(2) - 1);
    let (sender, receiver) = mpsc::channel::<Job>();
    let receiver = Mutex::new(receiver);
    std::thread::scope(|scope| {
        let handles: Vec<_> = (0..workers)
            .map(|_| {
                scope.spawn(|| {
                    let mut status = Ok(());
                    loop {
                        // A poisoned lock means another worker panicked; its panic is
                        // resumed below, so this one just stops.
                        let Ok(job) = receiver.lock().map(|r| r.recv()) else {
                            break;
                        };
                        let Ok(job) = job else { break };
                        let result = job();
                        if status.is_ok() {
                            status = result;
                        }
                    }
                    status
                })
            })
            .collect();
        let result = {
            let _restore = Restore(QUEUE.with(|q| q.replace(Some(sender))));
            work()
        };
        let mut status = Ok(());
        for handle in handles {
            match handle.join() {
                Ok(Err(e)) if status.is_ok() => status = Err(e),
                Ok(_) => {}
                Err(panic) => std::panic::resume_unwind(panic),
            }
        }
        (result, status)
    })
}

/// Runs `job` now, or hands it to this thread's background workers inside
/// [`rendering_in_background`].
pub(crate) fn run_or_queue(
    job: impl FnOnce() -> Result<(), FigureError> + Send + 'static,
) -> Result<(), FigureError> {
    let job: Job = Box::new(job);
    let job = QUEUE.with(|q| match &*q.borrow() {
        Some(sender) => sender.send(job).err().map(|e| e.0),
        None => Some(job),
    });
    // No queue, or its workers are gone: do it here.
    job.map_or(Ok(()), |job| job())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Figure, Panel, Series};

    fn ramp() -> Figure {
        Figure::new("Ramp", "time (s)").with(Panel::new("angle (rad)").with(Series::new(
            "q",
            vec![0.0, 1.0, 2.0],
            vec![0.0, 0.5, 0.2],
        )))
    }

    fn temp_dir(name: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("figures-{name}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    /// The background path writes the same bytes as the direct one, for several figures.
    #[test]
    fn background_files_equal_direct_ones() {
        let dir = temp_dir("same-bytes");
        let direct = dir.join("direct.png");
        ramp().save_png(&direct, 500, 300).unwrap();
        let paths: Vec<_> = (0..4).map(|k| dir.join(format!("later{k}.png"))).collect();
        let (saved, written) = rendering_in_background(|| {
            paths
                .iter()
                .map(|p| ramp().save_png(p, 500, 300))
                .collect::<Result<Vec<()>, _>>()
        });
        saved.unwrap();
        written.unwrap();
        let want = std::fs::read(&direct).unwrap();
        for p in &paths {
            assert_eq!(std::fs::read(p).unwrap(), want, "{}", p.display());
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// Bad data are refused by `save_png` itself; a file that cannot be written is reported
    /// by `rendering_in_background`, naming it. Without the queue (the twin) the same write
    /// fails in `save_png`.
    #[test]
    fn errors_are_reported_where_they_can_be() {
        let empty = Figure::new("Empty", "time (s)");
        let dir = temp_dir("errors");
        let (saved, written) =
            rendering_in_background(|| empty.save_png(dir.join("empty.png"), 500, 300));
        assert!(
            matches!(saved, Err(FigureError::NoPanels { .. })),
            "{saved:?}"
        );
        assert!(written.is_ok());

        let missing = dir.join("no-such-directory").join("ramp.png");
        let (saved, written) = rendering_in_background(|| ramp().save_png(&missing, 500, 300));
        assert!(saved.is_ok(), "queued: {saved:?}");
        match written {
            Err(FigureError::Io { path, .. }) => assert_eq!(path, missing),
            other => panic!("{other:?}"),
        }
        assert!(matches!(
            ramp().save_png(&missing, 500, 300),
            Err(FigureError::Io { .. })
        ));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
