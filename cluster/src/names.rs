//! Streams, subjects and consumers, all derived from a prefix so that two projects (or two
//! copies of neatfield) can share one server.
//!
//! - stream `<prefix>_jobs` (work queue) on `<prefix>.jobs.>`: jobs published on
//!   `<prefix>.jobs.<run>.<attempt>`, pulled by every worker through the durable consumer
//!   `workers`;
//! - stream `<prefix>_results` on `<prefix>.results.>`: results published on
//!   `<prefix>.results.<run>.<attempt>`, read by the run's durable consumer
//!   `collector-<run>`;
//! - `<prefix>.workers`: workers' heartbeats (core NATS, not stored).

use crate::error::ClusterError;

/// The durable consumer every worker pulls jobs from.
pub const WORKERS_CONSUMER: &str = "workers";

/// The names of one prefix.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Names {
    prefix: String,
}

impl Names {
    /// The names under `prefix` (letters, digits, `-` and `_`).
    pub fn new(prefix: &str) -> Result<Self, ClusterError> {
        check_token("--nats-prefix", prefix)?;
        Ok(Self {
            prefix: prefix.to_string(),
        })
    }

    /// The prefix.
    pub fn prefix(&self) -> &str {
        &self.prefix
    }

    /// The work-queue stream of jobs.
    pub fn jobs_stream(&self) -> String {
        format!("{}_jobs", self.prefix)
    }

    /// The stream of results.
    pub fn results_stream(&self) -> String {
        format!("{}_results", self.prefix)
    }

    /// Every job subject.
    pub fn all_jobs(&self) -> String {
        format!("{}.jobs.>", self.prefix)
    }

    /// Every result subject.
    pub fn all_results(&self) -> String {
        format!("{}.results.>", self.prefix)
    }

    /// The jobs of one attempt of a run.
    pub fn jobs(&self, run: &str, attempt: &str) -> String {
        format!("{}.jobs.{run}.{attempt}", self.prefix)
    }

    /// The jobs of every attempt of a run.
    pub fn run_jobs(&self, run: &str) -> String {
        format!("{}.jobs.{run}.>", self.prefix)
    }

    /// The results of one attempt of a run.
    pub fn results(&self, run: &str, attempt: &str) -> String {
        format!("{}.results.{run}.{attempt}", self.prefix)
    }

    /// The results of every attempt of a run.
    pub fn run_results(&self, run: &str) -> String {
        format!("{}.results.{run}.>", self.prefix)
    }

    /// The durable consumer of a run's results.
    pub fn collector(&self, run: &str) -> String {
        format!("collector-{run}")
    }

    /// Workers' heartbeats.
    pub fn heartbeats(&self) -> String {
        format!("{}.workers", self.prefix)
    }
}

/// Checks a name used inside subjects and stream names.
pub fn check_token(what: &str, token: &str) -> Result<(), ClusterError> {
    let ok = !token.is_empty()
        && token.len() <= 64
        && token
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_');
    if ok {
        Ok(())
    } else {
        Err(ClusterError::Options(format!(
            "{what} must be 1 to 64 letters, digits, `-` or `_`, not `{token}`"
        )))
    }
}

/// A worker's name when none is given: `<host>-<process id>`.
pub fn default_worker_name() -> String {
    let host = std::fs::read_to_string("/etc/hostname")
        .ok()
        .or_else(|| std::env::var("HOSTNAME").ok())
        .unwrap_or_default();
    worker_name(&host, std::process::id())
}

/// `<host>-<pid>`, with anything but letters, digits, `-` and `_` left out of the host (at most
/// 40 of them kept), and `worker` for a host with none, so the name is a valid token.
pub fn worker_name(host: &str, pid: u32) -> String {
    let host: String = host
        .trim()
        .chars()
        .filter(|c| c.is_ascii_alphanumeric() || *c == '-' || *c == '_')
        .take(40)
        .collect();
    let host = if host.is_empty() {
        "worker".to_string()
    } else {
        host
    };
    format!("{host}-{pid}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_worker_name_keeps_only_token_characters_of_the_host() {
        assert_eq!(worker_name("lab-3.example.org\n", 42), "lab-3exampleorg-42");
        assert_eq!(worker_name(" \n", 7), "worker-7");
        assert!(check_token("--name", &worker_name("höst name", 1)).is_ok());
        assert_eq!(
            worker_name(&"a".repeat(50), 1),
            format!("{}-1", "a".repeat(40))
        );
    }
}
