//! Progress of a sweep on standard error: a bar on a terminal, else a line every tenth of the
//! cases or every [`PERIOD`], whichever comes first.

use std::{
    io::IsTerminal,
    sync::Mutex,
    time::{Duration, Instant},
};

use indicatif::{ProgressBar, ProgressState, ProgressStyle};

/// Longest time between two progress lines when standard error is not a terminal.
pub const PERIOD: Duration = Duration::from_secs(10);

/// A rate as the bar shows it: whole cases per second (`2094 cases/s`).
pub fn rate(per_sec: f64) -> String {
    format!("{per_sec:.0} cases/s")
}

pub struct Progress {
    total: usize,
    bar: Option<ProgressBar>,
    /// Cases done, the start, and when and at which count the last line was printed.
    lines: Mutex<Lines>,
}

struct Lines {
    done: usize,
    start: Instant,
    last: (Instant, usize),
}

impl Progress {
    pub fn new(total: usize) -> Self {
        let bar = std::io::stderr().is_terminal().then(|| {
            ProgressBar::new(total as u64).with_style(
                ProgressStyle::with_template("{bar:40} {pos}/{len} cases, {rate}, {eta} left")
                    .expect("valid template")
                    .with_key("rate", |s: &ProgressState, w: &mut dyn std::fmt::Write| {
                        w.write_str(&rate(s.per_sec())).expect("a String sink")
                    }),
            )
        });
        let now = Instant::now();
        Self { total, bar, lines: Mutex::new(Lines { done: 0, start: now, last: (now, 0) }) }
    }

    /// One more case finished (called from the worker threads).
    pub fn done_one(&self) {
        if let Some(bar) = &self.bar {
            bar.inc(1);
            return;
        }
        let mut l = self.lines.lock().expect("no panics while printing");
        l.done += 1;
        let now = Instant::now();
        let tenth = (self.total / 10).max(1);
        if l.done == self.total || l.done >= l.last.1 + tenth || now - l.last.0 >= PERIOD {
            let elapsed = (now - l.start).as_secs_f64();
            eprintln!(
                "sweep: {}/{} cases done ({}%) in {elapsed:.1} s",
                l.done,
                self.total,
                100 * l.done / self.total.max(1)
            );
            l.last = (now, l.done);
        }
    }

    pub fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_rate_is_whole_cases_per_second() {
        assert_eq!(super::rate(2094.2427), "2094 cases/s");
        assert_eq!(super::rate(0.4), "0 cases/s");
    }
}
