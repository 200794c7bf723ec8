//! The file a recording is written to, watched: the first write error is kept (the SDK's writer
//! only logs it) so the recorder can stop and report it, and the bytes written are counted,
//! without locks on the writing path. Rewinds (seeks to an absolute offset) are counted too:
//! the MCAP writer makes one whenever it finishes a chunk (to fill in the chunk's header), so
//! the writer thread knows when a chunk was closed without a hook into the MCAP writer.

use std::fs::File;
use std::io::{self, Seek, SeekFrom, Write};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

/// What happened to the file so far, shared between the writer and the recorder.
#[derive(Debug, Default)]
pub struct FileState {
    bytes: AtomicU64,
    rewinds: AtomicU64,
    failed: AtomicBool,
    error: Mutex<Option<String>>,
}

impl FileState {
    /// Bytes written.
    pub fn bytes(&self) -> u64 {
        self.bytes.load(Ordering::Relaxed)
    }

    /// Seeks to an absolute offset so far: one per chunk (or attachment) the MCAP writer
    /// finished.
    pub fn rewinds(&self) -> u64 {
        self.rewinds.load(Ordering::Relaxed)
    }

    /// The first write error, if any.
    pub fn error(&self) -> Option<String> {
        if !self.failed.load(Ordering::Acquire) {
            return None;
        }
        self.error.lock().unwrap_or_else(|p| p.into_inner()).clone()
    }

    /// Whether a write failed.
    pub fn failed(&self) -> bool {
        self.failed.load(Ordering::Acquire)
    }

    fn fail(&self, message: String) {
        let mut error = self.error.lock().unwrap_or_else(|p| p.into_inner());
        error.get_or_insert(message);
        self.failed.store(true, Ordering::Release);
    }
}

/// A file that records its first error and its size in a shared [`FileState`].
#[derive(Debug)]
pub struct WatchedFile {
    file: File,
    state: Arc<FileState>,
}

impl WatchedFile {
    /// Watches `file`; the state is shared with the returned handle.
    pub fn new(file: File) -> (Self, Arc<FileState>) {
        let state = Arc::new(FileState::default());
        (
            Self {
                file,
                state: state.clone(),
            },
            state,
        )
    }

    fn note<T>(&self, result: io::Result<T>) -> io::Result<T> {
        if let Err(e) = &result {
            self.state.fail(e.to_string());
        }
        result
    }
}

impl Write for WatchedFile {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        let result = self.file.write(buf);
        if let Ok(n) = &result {
            self.state.bytes.fetch_add(*n as u64, Ordering::Relaxed);
        }
        self.note(result)
    }

    fn flush(&mut self) -> io::Result<()> {
        let result = self.file.flush();
        self.note(result)
    }
}

impl Seek for WatchedFile {
    fn seek(&mut self, pos: SeekFrom) -> io::Result<u64> {
        if matches!(pos, SeekFrom::Start(_)) {
            self.state.rewinds.fetch_add(1, Ordering::Relaxed);
        }
        let result = self.file.seek(pos);
        self.note(result)
    }
}
