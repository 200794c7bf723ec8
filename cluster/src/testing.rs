//! A throwaway `nats-server -js` for tests: on a free loopback port, with its store in a
//! temporary folder, stopped (killed) when dropped; a plain client that plays any other peer of
//! the server; and a hand-made zstd bomb.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use crate::connect::{runtime, NatsOptions};
use crate::error::ClusterError;

/// A running test server.
pub struct TestServer {
    child: Child,
    dir: PathBuf,
    url: String,
}

impl TestServer {
    /// Starts `nats-server -js` on 127.0.0.1 with a port it picks, its store under a new
    /// folder in the system's temporary folder. Panics with a clear message if `nats-server`
    /// is not installed (`apt-get install -y nats-server`).
    pub fn start() -> TestServer {
        Self::start_with(&[])
    }

    /// [`TestServer::start`] with more options for the server (authentication, TLS).
    pub fn start_with(extra: &[&str]) -> TestServer {
        let dir = std::env::temp_dir().join(format!(
            "neatfield-nats-{}-{}",
            std::process::id(),
            Instant::now().elapsed().as_nanos()
                ^ std::time::SystemTime::now()
                    .duration_since(std::time::UNIX_EPOCH)
                    .map_or(0, |d| d.as_nanos())
        ));
        std::fs::create_dir_all(&dir).expect("temporary folder for nats-server");
        let child = Command::new("nats-server")
            .args(["-js", "-a", "127.0.0.1", "-p", "-1", "--ports_file_dir"])
            .arg(&dir)
            .arg("-sd")
            .arg(dir.join("js"))
            .args(extra)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("nats-server is not installed: apt-get install -y nats-server");
        let ports = dir.join(format!("nats-server_{}.ports", child.id()));
        // Made first, so that a server that never answers is stopped by the drop.
        let mut server = TestServer {
            child,
            dir,
            url: String::new(),
        };
        server.url = wait_for_url(&ports);
        server
    }

    /// Its URL.
    pub fn url(&self) -> &str {
        &self.url
    }

    /// Its port.
    pub fn port(&self) -> &str {
        self.url.rsplit(':').next().unwrap_or_default()
    }

    /// Its temporary folder (the store is in `js/`).
    pub fn dir(&self) -> &Path {
        &self.dir
    }
}

fn wait_for_url(ports: &Path) -> String {
    let start = Instant::now();
    while start.elapsed() < Duration::from_secs(20) {
        if let Ok(text) = std::fs::read_to_string(ports) {
            if let Ok(value) = serde_json::from_str::<serde_json::Value>(&text) {
                if let Some(url) = value["nats"][0].as_str() {
                    let address = url.split_once("://").map_or(url, |(_, a)| a);
                    if std::net::TcpStream::connect(address).is_ok() {
                        return url.to_string();
                    }
                }
            }
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    panic!(
        "nats-server did not start within 20 s ({})",
        ports.display()
    );
}

impl Drop for TestServer {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

/// zstd's RLE blocks hold at most this many repeats of their byte.
const RLE_BLOCK: u64 = 128 << 10;

/// A zstd frame of `expanded` zero bytes in RLE blocks of 128 KiB, 4 bytes each (so 1 GiB
/// takes 32 KiB), its content size in the header when `declared`: a zstd bomb, built by hand
/// so that making it costs no memory.
pub fn zstd_bomb(expanded: u64, declared: bool) -> Vec<u8> {
    // Magic number; then the frame header descriptor: an 8-byte content size (flag 3) or none
    // (flag 0), no single segment (so a window descriptor follows: 2^17 bytes), no checksum.
    let mut frame = vec![0x28, 0xb5, 0x2f, 0xfd];
    frame.push(if declared { 0xc0 } else { 0x00 });
    frame.push(7 << 3);
    if declared {
        frame.extend_from_slice(&expanded.to_le_bytes());
    }
    let mut left = expanded;
    loop {
        let size = left.min(RLE_BLOCK);
        left -= size;
        let last = u32::from(left == 0);
        // Block header, 3 bytes little-endian: last-block bit, type 1 (RLE), then the size.
        let header = last | (1 << 1) | ((size as u32) << 3);
        frame.extend_from_slice(&header.to_le_bytes()[..3]);
        frame.push(0);
        if left == 0 {
            return frame;
        }
    }
}

/// A plain client for tests, without async: it stores messages on subjects as any peer of the
/// server may (a faulty or hostile one included) and watches subjects.
pub struct TestPeer {
    rt: tokio::runtime::Runtime,
    client: async_nats::Client,
    js: async_nats::jetstream::Context,
}

/// Messages on a subject, as a [`TestPeer`] saw them.
pub struct Watch {
    handle: tokio::runtime::Handle,
    subscriber: async_nats::Subscriber,
}

impl TestPeer {
    /// Connects to `url` (no credentials).
    pub fn connect(url: &str) -> Result<TestPeer, ClusterError> {
        let rt = runtime(1)?;
        let client = rt.block_on(NatsOptions::new(url).connect("neatfield test peer"))?;
        // The context starts a task of its own: in the runtime.
        let js = rt.block_on(async { async_nats::jetstream::new(client.clone()) });
        Ok(TestPeer { rt, client, js })
    }

    /// Watches `subject` (wildcards allowed) from now on.
    pub fn watch(&self, subject: &str) -> Result<Watch, ClusterError> {
        let subscriber = self
            .rt
            .block_on(self.client.subscribe(subject.to_string()))
            .map_err(ClusterError::js)?;
        Ok(Watch {
            handle: self.rt.handle().clone(),
            subscriber,
        })
    }

    /// Publishes `payload` on `subject` through JetStream, and waits for the server to have
    /// stored it (an error if no stream takes it, or the stream refuses it).
    pub fn store(&self, subject: &str, payload: Vec<u8>) -> Result<(), ClusterError> {
        self.rt.block_on(async {
            self.js
                .publish(subject.to_string(), payload.into())
                .await
                .map_err(ClusterError::js)?
                .await
                .map_err(ClusterError::js)?;
            Ok(())
        })
    }

    /// Publishes `payload` on `subject` (core NATS, as a worker's heartbeat is), and flushes.
    pub fn publish(&self, subject: &str, payload: Vec<u8>) -> Result<(), ClusterError> {
        self.rt.block_on(async {
            self.client
                .publish(subject.to_string(), payload.into())
                .await
                .map_err(ClusterError::js)?;
            self.client.flush().await.map_err(ClusterError::js)?;
            Ok(())
        })
    }
}

impl Watch {
    /// The messages that came since the last call, as (subject, payload): waits at most `wait`
    /// for the first, then takes what is there.
    pub fn take(&mut self, wait: Duration) -> Vec<(String, Vec<u8>)> {
        use futures_util::StreamExt;
        let subscriber = &mut self.subscriber;
        self.handle.block_on(async {
            let mut taken = Vec::new();
            let mut limit = wait;
            while let Ok(Some(m)) = tokio::time::timeout(limit, subscriber.next()).await {
                taken.push((m.subject.to_string(), m.payload.to_vec()));
                limit = Duration::ZERO;
            }
            taken
        })
    }
}
