//! The figures of a documentation page as data, which the packer draws as inline SVG: a
//! system's wiring ([`Diagram`]) and time-series plots ([`Plot`]).

/// A wiring diagram: a box per component, drawn wires with labels; the box of the page's model
/// is emphasised.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Diagram {
    /// The picture's size (pixels).
    pub width: f64,
    pub height: f64,
    /// The picture's accessible name.
    pub label: &'static str,
    pub blocks: &'static [Block],
    /// Drawn in order, after the boxes.
    pub wires: &'static [Wire],
    /// What the caption adds after the list of connections (`dashed: optional inputs.`).
    pub note: &'static str,
}

/// A component's box: its model identifier over `title`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Block {
    /// The component (its element name in the system).
    pub component: &'static str,
    pub title: &'static str,
    /// Top-left corner, width and height.
    pub at: [f64; 4],
}

/// An arrow along an SVG path with a label.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wire {
    /// The SVG path data (`M310,95 L430,95`).
    pub path: &'static str,
    pub label: &'static str,
    /// Where the label is: centred on (x, y) for a connection, starting there for an input.
    pub label_at: (f64, f64),
    /// A connection (solid), or an optional input to drive (dashed).
    pub optional: bool,
}

/// A figure: a plot and its caption (HTML).
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    pub plot: Plot,
    pub caption: &'static str,
}

/// Panels one above the other over a common time axis.
#[derive(Clone, Debug, PartialEq)]
pub struct Plot {
    /// The picture's accessible name.
    pub label: &'static str,
    pub panels: Vec<Panel>,
}

/// One panel of a [`Plot`].
#[derive(Clone, Debug, PartialEq)]
pub struct Panel {
    pub ylabel: &'static str,
    /// Drawn in order.
    pub series: Vec<Series>,
    /// The y axis is scaled to the points from this time on (those before may be off scale).
    pub scale_from: f64,
    /// The id of the panel's clip path (unique on the page).
    pub clip: &'static str,
    /// The text above the panel, at its right end.
    pub note: Note,
}

/// A time series: (t, y) points and the SVG attributes of its line.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    pub points: Vec<(f64, f64)>,
    pub style: &'static str,
}

/// The text above a panel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Note {
    /// A legend: (text, colour) of each entry.
    Legend(&'static [(&'static str, &'static str)]),
    /// The peak of the series `series` when the axis starts only at `scale_from`: `<name>; off
    /// scale before t = …: peak … <unit> at t = … s`, in `colour`.
    OffScalePeak { series: usize, name: &'static str, unit: &'static str, colour: &'static str },
}
