//! A recorder that encodes on its own thread, so the control loop only hands over samples.

use std::sync::mpsc::{Receiver, SyncSender, sync_channel};
use std::thread::JoinHandle;

use mcdcm_sim::Sample;

use crate::error::RecordError;
use crate::recorder::{McapRecorder, RecordStats};

/// Samples queued at most before [`BackgroundRecorder::write`] waits for the encoder (about
/// 4 s of a 1 kHz run, 1.5 MB).
pub const QUEUE_SAMPLES: usize = 4096;

/// Samples handed to the worker at once: the worker is woken once per batch (every 64 ms at
/// 1 kHz) instead of once per tick, which costs a system call and two context switches each.
pub const BATCH_SAMPLES: usize = 64;

/// Batches in flight: the queue of full ones, and as many empty ones coming back for reuse.
const BATCHES: usize = QUEUE_SAMPLES / BATCH_SAMPLES;

/// An [`McapRecorder`] moved to a worker thread: [`Self::write`] copies the sample into the
/// current batch of [`BATCH_SAMPLES`] and queues a full batch (it blocks only when the encoder
/// is [`QUEUE_SAMPLES`] behind); the worker encodes (and compresses, if chosen) in order, so the file is the
/// one the recorder would write on the caller's thread. The batches are reused, so once
/// [`QUEUE_SAMPLES`] have been written nothing more is allocated. The FMU uses it for
/// `recordPath`, `mcdcm run` for `run.mcap`.
pub struct BackgroundRecorder {
    batch: Vec<Sample>,
    queue: Option<SyncSender<Vec<Sample>>>,
    spares: Option<Receiver<Vec<Sample>>>,
    worker: Option<JoinHandle<Result<RecordStats, RecordError>>>,
}

fn encode(
    mut recorder: McapRecorder,
    batches: Receiver<Vec<Sample>>,
    spares: SyncSender<Vec<Sample>>,
) -> Result<RecordStats, RecordError> {
    for mut batch in batches {
        for sample in &batch {
            recorder.write(sample)?;
        }
        batch.clear();
        // The caller may have stopped taking spares (finishing); a lost spare is only memory.
        let _ = spares.try_send(batch);
    }
    recorder.finish()
}

impl BackgroundRecorder {
    /// Starts the worker on a recorder already created (so a bad path fails at once, on the
    /// caller's thread).
    pub fn start(recorder: McapRecorder) -> Result<Self, RecordError> {
        let (queue, batches) = sync_channel(BATCHES);
        let (spare_queue, spares) = sync_channel(BATCHES + 1);
        let worker = std::thread::Builder::new()
            .name("mcdcm-record".into())
            .spawn(move || encode(recorder, batches, spare_queue))
            .map_err(|source| RecordError::Io {
                path: "(recorder thread)".into(),
                source,
            })?;
        Ok(Self {
            batch: Vec::with_capacity(BATCH_SAMPLES),
            queue: Some(queue),
            spares: Some(spares),
            worker: Some(worker),
        })
    }

    /// Queues one sample. When the worker has stopped on an error, returns that error (the
    /// recording ends there; it shows at the end of the batch the error happened in, at most
    /// [`BATCH_SAMPLES`] samples later).
    pub fn write(&mut self, sample: &Sample) -> Result<(), RecordError> {
        if self.queue.is_none() {
            return Ok(());
        }
        self.batch.push(*sample);
        if self.batch.len() < BATCH_SAMPLES {
            return Ok(());
        }
        self.send()
    }

    /// Sends the current batch (even a partial one) and starts a new one.
    fn send(&mut self) -> Result<(), RecordError> {
        let Some(queue) = &self.queue else {
            return Ok(());
        };
        let spare = self
            .spares
            .as_ref()
            .and_then(|s| s.try_recv().ok())
            .unwrap_or_else(|| Vec::with_capacity(BATCH_SAMPLES));
        let full = std::mem::replace(&mut self.batch, spare);
        // Blocks only while the queue is full; fails only when the worker has stopped.
        match queue.send(full) {
            Ok(()) => Ok(()),
            Err(_) => self.stop(),
        }
    }

    /// Waits for the worker and returns its error, once.
    fn stop(&mut self) -> Result<(), RecordError> {
        self.queue = None;
        self.spares = None;
        match self.worker.take().map(JoinHandle::join) {
            Some(Ok(Err(e))) => Err(e),
            _ => Ok(()),
        }
    }

    /// Queues the last batch, closes the queue, waits until every sample is written and the
    /// file is finished, and returns the recorder's statistics.
    pub fn finish(mut self) -> Result<RecordStats, RecordError> {
        if !self.batch.is_empty() {
            self.send()?;
        }
        self.queue = None;
        self.spares = None;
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
        if !self.batch.is_empty() {
            let _ = self.send();
        }
        self.queue = None;
        self.spares = None;
        if let Some(worker) = self.worker.take() {
            let _ = worker.join();
        }
    }
}
