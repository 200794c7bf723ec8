//! Progress of an experiment: a bar over runs and one per running run on a terminal, plain lines
//! otherwise, nothing but the summary with --quiet.

use std::sync::atomic::{AtomicUsize, Ordering};

use evolution::run::records::GenerationRecord;
use indicatif::{MultiProgress, ProgressBar, ProgressStyle};
use jobs::experiment::Planned;
use jobs::RunEnd;

/// Progress over the runs of an experiment and the generations of each.
pub struct Progress {
    multi: Option<MultiProgress>,
    overall: Option<ProgressBar>,
    quiet: bool,
    total: usize,
    done: AtomicUsize,
    successes: AtomicUsize,
}

/// Progress of one running run.
pub struct RunProgress {
    name: String,
    bar: Option<ProgressBar>,
}

fn style(template: &str) -> ProgressStyle {
    ProgressStyle::with_template(template).unwrap_or_else(|_| ProgressStyle::default_bar())
}

impl Progress {
    /// Progress over `total` runs of which `done` (`successes` of them successful) are finished.
    pub fn new(
        total: usize,
        done: usize,
        successes: usize,
        interactive: bool,
        quiet: bool,
    ) -> Progress {
        let multi = (interactive && !quiet).then(MultiProgress::new);
        let overall = multi.as_ref().map(|m| {
            let bar = m.add(ProgressBar::new(total as u64));
            bar.set_style(style("{bar:30} runs {pos}/{len} {msg} [{elapsed_precise}]"));
            bar.set_position(done as u64);
            bar.set_message(format!("{successes} succeeded"));
            bar
        });
        Progress {
            multi,
            overall,
            quiet,
            total,
            done: AtomicUsize::new(done),
            successes: AtomicUsize::new(successes),
        }
    }

    /// Prints a line (above the bars on a terminal), unless quiet.
    pub fn note(&self, text: &str) {
        match &self.multi {
            Some(m) => {
                let _ = m.println(text);
            }
            None if !self.quiet => eprintln!("{text}"),
            None => {}
        }
    }

    /// Removes the bars.
    pub fn clear(&self) {
        if let Some(overall) = &self.overall {
            overall.finish_and_clear();
        }
    }
}

impl jobs::experiment::Progress for Progress {
    type Run = RunProgress;

    /// A run starts at `generation` of at most `generations`.
    fn start(&self, name: &str, generations: usize, generation: usize) -> RunProgress {
        let bar = self.multi.as_ref().map(|m| {
            let bar = m.add(ProgressBar::new(generations as u64));
            bar.set_style(style("{prefix} {bar:20} gen {pos}/{len} {msg}"));
            bar.set_prefix(name.to_string());
            bar.set_position(generation as u64);
            bar
        });
        RunProgress {
            name: name.to_string(),
            bar,
        }
    }

    /// A run finished a generation; `line` reports it.
    fn generation(&self, run: &RunProgress, record: &GenerationRecord, line: &str) {
        match &run.bar {
            Some(bar) => {
                bar.set_position(record.generation as u64 + 1);
                bar.set_message(line.to_string());
            }
            None if !self.quiet => {
                eprintln!("{} generation {:>3}: {line}", run.name, record.generation)
            }
            None => {}
        }
    }

    /// A run reached its end.
    fn finish(&self, run: RunProgress, plan: &Planned, end: &RunEnd) {
        let success = end.population.succeeded(&end.config);
        let text = jobs::experiment::lines::finished_line(plan, end);
        if let Some(bar) = &run.bar {
            bar.finish_and_clear();
            if let Some(m) = &self.multi {
                m.remove(bar);
            }
        }
        let done = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        let successes = self
            .successes
            .fetch_add(usize::from(success), Ordering::Relaxed)
            + usize::from(success);
        if let Some(overall) = &self.overall {
            overall.set_position(done as u64);
            overall.set_message(format!("{successes} succeeded"));
        }
        self.note(&format!("{text} [{done}/{} runs done]", self.total));
    }

    /// A run stopped with an error.
    fn abandon(&self, run: RunProgress) {
        if let (Some(bar), Some(m)) = (&run.bar, &self.multi) {
            bar.finish_and_clear();
            m.remove(bar);
        }
    }
}
