//! Figures of merit (docs/model.md §4), over sampled signals.

use serde::Serialize;

use crate::params::ParamError;
use crate::sim::Sample;

/// The window of the RMS of e1 (s), docs/model.md §4.
pub const RMS_WINDOW: (f64, f64) = (10.0, 20.0);

/// Refuses a stop time that leaves no time of [`RMS_WINDOW`] after its start (the RMS of e1
/// would be NaN); a run stopping inside the window gets the RMS over the start to its stop.
pub fn cover_window(stop: f64) -> Result<(), ParamError> {
    let (start, end) = RMS_WINDOW;
    if stop > start {
        Ok(())
    } else {
        Err(ParamError::new(
            "stop",
            format!("must be > {start} s, the start of the RMS e1 window {start}-{end} s (got {stop})"),
        ))
    }
}

/// The part of [`RMS_WINDOW`] a run to `stop` covers, if any.
pub fn covered_window(stop: f64) -> Option<(f64, f64)> {
    cover_window(stop).ok().map(|()| (RMS_WINDOW.0, stop.min(RMS_WINDOW.1)))
}

/// Position tolerance on e1 (rad) and velocity tolerance on e2 (rad/s) for settling.
pub const POSITION_TOL: f64 = 0.01;
pub const VELOCITY_TOL: f64 = 0.05;

/// Earliest sample time after which |e| ≤ `tol` for good; None if the last sample is outside.
pub fn settling_time(t: &[f64], e: &[f64], tol: f64) -> Option<f64> {
    let last_out = e.iter().rposition(|v| v.is_nan() || v.abs() > tol);
    match last_out {
        None => t.first().copied(),
        Some(i) if i + 1 < t.len() => Some(t[i + 1]),
        Some(_) => None,
    }
}

/// Root mean square of `e` over samples with t in [t0, t1] (ends widened by 1e-9 relative, for
/// a master's accumulated clock); NaN if none.
pub fn rms_window(t: &[f64], e: &[f64], t0: f64, t1: f64) -> f64 {
    let slack = |x: f64| 1e-9 * x.abs().max(1.0);
    let (lo, hi) = (t0 - slack(t0), t1 + slack(t1));
    let (sum, n) = t
        .iter()
        .zip(e)
        .filter(|(t, _)| (lo..=hi).contains(*t))
        .fold((0.0, 0usize), |(s, n), (_, e)| (s + e * e, n + 1));
    (sum / n as f64).sqrt()
}

/// max |u|.
pub fn peak_abs(u: &[f64]) -> f64 {
    u.iter().fold(0.0, |m, v| m.max(v.abs()))
}

/// Chattering index Σ|u(k+1) − u(k)|.
pub fn chattering_index(u: &[f64]) -> f64 {
    u.windows(2).map(|w| (w[1] - w[0]).abs()).sum()
}

/// The docs/model.md §4 figures of one closed-loop run.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct RunMetrics {
    pub settling_position: Option<f64>,
    pub settling_velocity: Option<f64>,
    /// RMS of e1 over [`RMS_WINDOW`], or over the part of it the run covers ([`covered_window`]); NaN if none.
    pub rms_e1: f64,
    pub peak_u: f64,
    pub chattering: f64,
    /// max |f − f̂| over the second half of the run.
    pub max_approx_error: f64,
    pub finite: bool,
}

impl RunMetrics {
    pub fn of(samples: &[Sample]) -> Self {
        let mut running = RunningMetrics::new(samples.last().map_or(0.0, |s| s.t));
        samples.iter().for_each(|s| running.push(s));
        running.finish()
    }
}

/// [`RunMetrics`] of samples taken one at a time, in order, without keeping them: the same
/// figures, bit for bit, as [`RunMetrics::of`] the whole run, given the time of its last sample
/// up front (a grid's stop time, [`crate::sim::Grid::time`] of its last point).
#[derive(Clone, Copy, Debug)]
pub struct RunningMetrics {
    /// Where max |f − f̂| starts: half the last sample's time.
    approx_from: f64,
    /// The RMS window widened as [`rms_window`] widens it.
    rms_lo: f64,
    rms_hi: f64,
    position: Settling,
    velocity: Settling,
    rms_sum: f64,
    rms_count: usize,
    peak_u: f64,
    /// The previous u and Σ|u(k+1) − u(k)| so far.
    last_u: Option<f64>,
    chattering: f64,
    approx: f64,
    finite: bool,
}

/// [`settling_time`] one sample at a time.
#[derive(Clone, Copy, Debug)]
struct Settling {
    tol: f64,
    first: Option<f64>,
    /// Whether a sample was outside the band, and the time of the sample after the last such
    /// one (None while the last sample seen is outside).
    left: bool,
    back: Option<f64>,
}

impl Settling {
    fn new(tol: f64) -> Self {
        Settling { tol, first: None, left: false, back: None }
    }

    #[inline]
    fn push(&mut self, t: f64, e: f64) {
        self.first.get_or_insert(t);
        if e.is_nan() || e.abs() > self.tol {
            (self.left, self.back) = (true, None);
        } else if self.left && self.back.is_none() {
            self.back = Some(t);
        }
    }

    fn time(&self) -> Option<f64> {
        if self.left {
            self.back
        } else {
            self.first
        }
    }
}

impl RunningMetrics {
    /// For a run whose last sample is at `t_end`.
    pub fn new(t_end: f64) -> Self {
        let slack = |x: f64| 1e-9 * x.abs().max(1.0);
        let (t0, t1) = RMS_WINDOW;
        RunningMetrics {
            approx_from: t_end / 2.0,
            rms_lo: t0 - slack(t0),
            rms_hi: t1 + slack(t1),
            position: Settling::new(POSITION_TOL),
            velocity: Settling::new(VELOCITY_TOL),
            rms_sum: 0.0,
            rms_count: 0,
            peak_u: 0.0,
            last_u: None,
            // What `Sum` of no f64 gives (a run of one sample).
            chattering: std::iter::empty::<f64>().sum(),
            approx: 0.0,
            finite: true,
        }
    }

    /// The next sample.
    #[inline]
    pub fn push(&mut self, s: &Sample) {
        self.position.push(s.t, s.e1);
        self.velocity.push(s.t, s.e2);
        if (self.rms_lo..=self.rms_hi).contains(&s.t) {
            self.rms_sum += s.e1 * s.e1;
            self.rms_count += 1;
        }
        self.peak_u = self.peak_u.max(s.u.abs());
        if let Some(last) = self.last_u {
            self.chattering += (s.u - last).abs();
        }
        self.last_u = Some(s.u);
        if s.t >= self.approx_from {
            self.approx = self.approx.max((s.f - s.f_hat).abs());
        }
        self.finite &= [s.phi, s.p, s.u, s.e1, s.e2, s.s, s.f, s.f_hat].iter().all(|v| v.is_finite());
    }

    /// The figures of the samples pushed.
    pub fn finish(&self) -> RunMetrics {
        RunMetrics {
            settling_position: self.position.time(),
            settling_velocity: self.velocity.time(),
            rms_e1: (self.rms_sum / self.rms_count as f64).sqrt(),
            peak_u: self.peak_u,
            chattering: self.chattering,
            max_approx_error: self.approx,
            finite: self.finite,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settling_time_is_the_last_exit_from_the_band() {
        let t = [0.0, 1.0, 2.0, 3.0, 4.0];
        assert_eq!(settling_time(&t, &[1.0, 0.0, 0.5, 0.0, 0.0], 0.1), Some(3.0));
        assert_eq!(settling_time(&t, &[0.0; 5], 0.1), Some(0.0));
        assert_eq!(settling_time(&t, &[0.0, 0.0, 0.0, 0.0, 0.2], 0.1), None);
        assert_eq!(settling_time(&t, &[0.0, f64::NAN, 0.0, 0.0, 0.0], 0.1), Some(2.0));
    }

    /// [`RunMetrics::of`] as it was computed before [`RunningMetrics`]: from columns of the samples.
    fn from_columns(samples: &[Sample]) -> RunMetrics {
        let col = |f: fn(&Sample) -> f64| samples.iter().map(f).collect::<Vec<_>>();
        let (t, e1, e2, u) = (col(|s| s.t), col(|s| s.e1), col(|s| s.e2), col(|s| s.u));
        let t_end = t.last().copied().unwrap_or(0.0);
        let approx = samples.iter().filter(|s| s.t >= t_end / 2.0).fold(0.0_f64, |m, s| m.max((s.f - s.f_hat).abs()));
        let finite =
            samples.iter().all(|s| [s.phi, s.p, s.u, s.e1, s.e2, s.s, s.f, s.f_hat].iter().all(|v| v.is_finite()));
        RunMetrics {
            settling_position: settling_time(&t, &e1, POSITION_TOL),
            settling_velocity: settling_time(&t, &e2, VELOCITY_TOL),
            rms_e1: rms_window(&t, &e1, RMS_WINDOW.0, RMS_WINDOW.1),
            peak_u: peak_abs(&u),
            chattering: chattering_index(&u),
            max_approx_error: approx,
            finite,
        }
    }

    /// The bits of each figure, any NaN as one (its sign and payload are not part of a result:
    /// numbers print as `NaN` whatever they are).
    fn bits(m: &RunMetrics) -> [u64; 7] {
        let b = |v: f64| if v.is_nan() { f64::NAN.to_bits() } else { v.to_bits() };
        let settle = |t: Option<f64>| t.map_or(u64::MAX, b);
        [
            settle(m.settling_position),
            settle(m.settling_velocity),
            b(m.rms_e1),
            b(m.peak_u),
            b(m.chattering),
            b(m.max_approx_error),
            m.finite as u64,
        ]
    }

    #[test]
    fn running_figures_are_the_column_figures_bit_for_bit() {
        let mut seed = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for (n, step) in [(0, 1.0), (1, 1.0), (2, 1.0), (5, 4.0), (30, 1.0), (2001, 0.01), (20_001, 1e-3)] {
            for round in 0..6 {
                let mut samples: Vec<Sample> = (0..n)
                    .map(|k| {
                        // Errors that leave and re-enter the bands, shrinking, some exactly at a tolerance.
                        let decay = (-(k as f64) * step / 3.0).exp();
                        let mut v = || (next() - 0.5) * 0.3 * decay;
                        Sample {
                            t: k as f64 * step,
                            phi: v(),
                            p: v(),
                            u: 40.0 * v(),
                            u_applied: 0.0,
                            e1: if k % 97 == 3 { POSITION_TOL } else { v() },
                            e2: if k % 89 == 5 { -VELOCITY_TOL } else { v() },
                            s: v(),
                            f: v(),
                            f_hat: v(),
                        }
                    })
                    .collect();
                match round {
                    1 if n > 0 => samples[n / 2].e1 = f64::NAN,
                    2 if n > 0 => samples[n - 1].e2 = 1.0,
                    3 if n > 0 => samples[n / 3].u = f64::INFINITY,
                    4 if n > 0 => samples[n - 1].f_hat = f64::NAN,
                    5 => samples.iter_mut().for_each(|s| (s.e1, s.e2, s.u) = (0.0, -0.0, -0.0)),
                    _ => {}
                }
                let (running, columns) = (RunMetrics::of(&samples), from_columns(&samples));
                assert_eq!(bits(&running), bits(&columns), "{n} samples, round {round}: {running:?} vs {columns:?}");
            }
        }
    }

    #[test]
    fn rms_peak_and_chattering() {
        let t = [9.0, 10.0, 15.0, 20.0];
        assert!((rms_window(&t, &[5.0, 3.0, 4.0, 0.0], 10.0, 20.0) - (25.0f64 / 3.0).sqrt()).abs() < 1e-15);
        assert_eq!(peak_abs(&[1.0, -3.0, 2.0]), 3.0);
        assert_eq!(chattering_index(&[1.0, -1.0, 1.0]), 4.0);
    }
}
