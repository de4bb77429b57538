//! A [`Plot`] of a documentation page (time series in panels one above the other, computed at
//! build time) as an inline SVG.

use std::fmt::Write;

use wingrock_fmus::shipped::figure::{Note, Plot};

const WIDTH: f64 = 720.0;
const PANEL: f64 = 200.0;
const LEFT: f64 = 70.0;
const RIGHT: f64 = 20.0;
const TOP: f64 = 30.0;
const GAP: f64 = 70.0;

/// A linear axis: data interval `lo..hi` onto pixels `a..b`.
struct Axis {
    lo: f64,
    hi: f64,
    a: f64,
    b: f64,
}

impl Axis {
    fn at(&self, v: f64) -> f64 {
        self.a + (v - self.lo) / (self.hi - self.lo) * (self.b - self.a)
    }

    /// Round tick values, about five over the interval.
    fn ticks(&self) -> Vec<f64> {
        let raw = (self.hi - self.lo) / 5.0;
        let mag = 10f64.powf(raw.log10().floor());
        let step = [1.0, 2.0, 5.0, 10.0].iter().map(|m| m * mag).find(|s| *s >= raw).unwrap_or(10.0 * mag);
        let first = (self.lo / step).ceil() as i64;
        let last = (self.hi / step).floor() as i64;
        (first..=last).map(|k| k as f64 * step).collect()
    }
}

/// Round `lo..hi` outwards to a multiple of a round step, with a margin.
fn padded(lo: f64, hi: f64) -> (f64, f64) {
    let span = (hi - lo).max(1e-9);
    let step = 10f64.powf((span / 4.0).log10().floor());
    ((lo / step).floor() * step, (hi / step).ceil() * step)
}

fn label(v: f64) -> String {
    let s = format!("{v:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.replace('-', "−")
    }
}

/// An SVG polyline of `(t, y)` through the axes, thinned to the extremes of each pixel column so
/// that peaks survive.
fn polyline(points: &[(f64, f64)], x: &Axis, y: &Axis, style: &str) -> String {
    let mut out = String::new();
    let mut column: Option<(i64, f64, f64, f64, f64)> = None; // (pixel, first, min, max, last)
    let flush = |c: (i64, f64, f64, f64, f64), out: &mut String| {
        let px = c.0 as f64;
        for v in [c.1, c.2, c.3, c.4] {
            let _ = write!(out, "{px:.1},{:.1} ", y.at(v));
        }
    };
    for &(t, v) in points {
        let px = x.at(t).round() as i64;
        column = match column {
            Some(c) if c.0 == px => Some((px, c.1, c.2.min(v), c.3.max(v), v)),
            Some(c) => {
                flush(c, &mut out);
                Some((px, v, v, v, v))
            }
            None => Some((px, v, v, v, v)),
        };
    }
    if let Some(c) = column {
        flush(c, &mut out);
    }
    format!("<polyline fill=\"none\" {style} points=\"{}\"/>\n", out.trim_end())
}

/// One panel: frame, ticks, labels, clip, and the series.
fn panel(svg: &mut String, top: f64, x: &Axis, y: &Axis, ylabel: &str, series: &[String], id: &str) {
    let (l, r, b) = (LEFT, WIDTH - RIGHT, top + PANEL);
    let _ = writeln!(
        svg,
        "<clipPath id=\"{id}\"><rect x=\"{l}\" y=\"{top}\" width=\"{}\" height=\"{PANEL}\"/></clipPath>",
        r - l
    );
    for t in x.ticks() {
        let px = x.at(t);
        let _ = writeln!(
            svg,
            "<line x1=\"{px:.1}\" y1=\"{top}\" x2=\"{px:.1}\" y2=\"{b}\" stroke=\"#e3e3e3\"/><text x=\"{px:.1}\" y=\"{}\" text-anchor=\"middle\">{}</text>",
            b + 16.0,
            label(t)
        );
    }
    for v in y.ticks() {
        let py = y.at(v);
        let _ = writeln!(
            svg,
            "<line x1=\"{l}\" y1=\"{py:.1}\" x2=\"{r}\" y2=\"{py:.1}\" stroke=\"#e3e3e3\"/><text x=\"{}\" y=\"{:.1}\" text-anchor=\"end\">{}</text>",
            l - 6.0,
            py + 4.0,
            label(v)
        );
    }
    let _ = writeln!(
        svg,
        "<rect x=\"{l}\" y=\"{top}\" width=\"{}\" height=\"{PANEL}\" fill=\"none\" stroke=\"#444\"/>",
        r - l
    );
    let _ = writeln!(
        svg,
        "<text transform=\"translate(18 {:.1}) rotate(-90)\" text-anchor=\"middle\">{ylabel}</text>",
        top + PANEL / 2.0
    );
    let _ =
        writeln!(svg, "<text x=\"{:.1}\" y=\"{}\" text-anchor=\"middle\">time t (s)</text>", (l + r) / 2.0, b + 34.0);
    let _ = writeln!(svg, "<g clip-path=\"url(#{id})\">{}</g>", series.concat());
}

/// The SVG of `plot`: its panels over the time from 0 to the last point, each scaled to its
/// points from its `scale_from` on, with its note above its right end.
pub fn svg(plot: &Plot) -> String {
    let ends = plot.panels.iter().flat_map(|p| &p.series).filter_map(|s| s.points.last().map(|q| q.0));
    let t_end = ends.reduce(f64::max).unwrap_or(1.0);
    let x = Axis { lo: 0.0, hi: t_end, a: LEFT, b: WIDTH - RIGHT };
    let n = plot.panels.len() as f64;
    let height = TOP + n * PANEL + (n - 1.0).max(0.0) * GAP + 45.0;
    let mut svg = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 {WIDTH} {height}\" width=\"{WIDTH}\" height=\"{height}\" \
         font-family=\"sans-serif\" font-size=\"12\" role=\"img\" aria-label=\"{}\">\n",
        plot.label
    );
    for (k, p) in plot.panels.iter().enumerate() {
        let top = TOP + k as f64 * (PANEL + GAP);
        let (lo, hi) = p
            .series
            .iter()
            .flat_map(|s| s.points.iter().filter(|q| q.0 >= p.scale_from))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), q| (a.min(q.1), b.max(q.1)));
        let (lo, hi) = padded(lo, hi);
        let y = Axis { lo, hi, a: top + PANEL, b: top };
        let lines: Vec<String> = p.series.iter().map(|s| polyline(&s.points, &x, &y, s.style)).collect();
        panel(&mut svg, top, &x, &y, p.ylabel, &lines, p.clip);
        match p.note {
            Note::Legend(entries) => {
                let spans: Vec<String> =
                    entries.iter().map(|(text, colour)| format!("<tspan fill=\"{colour}\">{text}</tspan>")).collect();
                let _ = writeln!(
                    svg,
                    "<text x=\"{}\" y=\"{}\" text-anchor=\"end\">{}</text>",
                    WIDTH - RIGHT,
                    top - 10.0,
                    spans.join("  ")
                );
            }
            Note::OffScalePeak { series, name, unit, colour } => {
                let points = p.series.get(series).map_or(&[][..], |s| &s.points[..]);
                let peak = points.iter().copied().max_by(|a, b| a.1.abs().total_cmp(&b.1.abs())).unwrap_or((0.0, 0.0));
                let _ = writeln!(
                    svg,
                    "<text x=\"{}\" y=\"{}\" text-anchor=\"end\" fill=\"{colour}\">{name}; off scale before t = {} s: peak {} {unit} at t = {} s</text>",
                    WIDTH - RIGHT,
                    top - 10.0,
                    p.scale_from,
                    label(peak.1.round()),
                    label(peak.0)
                );
            }
        }
    }
    svg.push_str("</svg>\n");
    svg
}
