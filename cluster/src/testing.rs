//! A throwaway `nats-server -js` for tests: on a free loopback port, with its store in a
//! temporary folder, stopped (killed) when dropped.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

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
