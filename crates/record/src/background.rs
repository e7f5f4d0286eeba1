//! A recorder that encodes on its own thread, so the control loop only hands over samples.

use std::sync::mpsc::{Receiver, SyncSender, sync_channel};
use std::thread::JoinHandle;

use mcdcm_sim::Sample;

use crate::error::RecordError;
use crate::recorder::{McapRecorder, RecordStats};

/// Samples queued at most before [`BackgroundRecorder::write`] waits for the encoder (about
/// 4 s of a 1 kHz run, 1.5 MB).
pub const QUEUE_SAMPLES: usize = 4096;

/// An [`McapRecorder`] moved to a worker thread: [`Self::write`] copies the sample into a
/// bounded queue (it blocks only when the encoder is [`QUEUE_SAMPLES`] behind), the worker
/// encodes and compresses in order, so the file is the one the recorder would write on the
/// caller's thread. The FMU uses it for `recordPath`.
pub struct BackgroundRecorder {
    queue: Option<SyncSender<Sample>>,
    worker: Option<JoinHandle<Result<RecordStats, RecordError>>>,
}

fn encode(
    mut recorder: McapRecorder,
    samples: Receiver<Sample>,
) -> Result<RecordStats, RecordError> {
    for sample in samples {
        recorder.write(&sample)?;
    }
    recorder.finish()
}

impl BackgroundRecorder {
    /// Starts the worker on a recorder already created (so a bad path fails at once, on the
    /// caller's thread).
    pub fn start(recorder: McapRecorder) -> Result<Self, RecordError> {
        let (queue, samples) = sync_channel(QUEUE_SAMPLES);
        let worker = std::thread::Builder::new()
            .name("mcdcm-record".into())
            .spawn(move || encode(recorder, samples))
            .map_err(|source| RecordError::Io {
                path: "(recorder thread)".into(),
                source,
            })?;
        Ok(Self {
            queue: Some(queue),
            worker: Some(worker),
        })
    }

    /// Queues one sample. When the worker has stopped on an error, returns that error (the
    /// recording ends there).
    pub fn write(&mut self, sample: &Sample) -> Result<(), RecordError> {
        let Some(queue) = &self.queue else {
            return Ok(());
        };
        // Blocks only while the queue is full; fails only when the worker has stopped.
        match queue.send(*sample) {
            Ok(()) => Ok(()),
            Err(_) => self.stop(),
        }
    }

    /// Waits for the worker and returns its error, once.
    fn stop(&mut self) -> Result<(), RecordError> {
        self.queue = None;
        match self.worker.take().map(JoinHandle::join) {
            Some(Ok(Err(e))) => Err(e),
            _ => Ok(()),
        }
    }

    /// Closes the queue, waits until every sample is written and the file is finished, and
    /// returns the recorder's statistics.
    pub fn finish(mut self) -> Result<RecordStats, RecordError> {
        self.queue = None;
        match self.worker.take().map(JoinHandle::join) {
            Some(Ok(result)) => result,
            Some(Err(_)) => Err(RecordError::Io {
                path: "(recorder thread)".into(),
                source: std::io::Error::other("the recorder thread panicked"),
            }),
            None => Err(RecordError::Io {
                path: "(recorder thread)".into(),
                source: std::io::Error::other("the recording already stopped on an error"),
            }),
        }
    }
}

impl Drop for BackgroundRecorder {
    /// Finishes the file when the recorder is dropped without [`Self::finish`].
    fn drop(&mut self) {
        self.queue = None;
        if let Some(worker) = self.worker.take() {
            let _ = worker.join();
        }
    }
}
