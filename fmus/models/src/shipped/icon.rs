//! A model's icon as a drawing on the packer's tile: the tile's colour and the marks on it, in
//! pixels of the 128 × 128 image (x right, y down). The packer draws the rounded tile, then each
//! mark in order, anti-aliased.

/// The icon: a rounded tile of `tile` colour with `marks` on it.
#[derive(Clone, Debug, PartialEq)]
pub struct Icon {
    /// The tile's colour (red, green, blue).
    pub tile: [u8; 3],
    pub marks: Vec<Mark>,
}

/// One path, filled or stroked in one colour.
#[derive(Clone, Debug, PartialEq)]
pub struct Mark {
    pub path: Vec<Segment>,
    pub ink: [u8; 3],
    pub paint: Paint,
    /// A rotation (degrees, about a point `(x, y)`) of the whole path, if any.
    pub rotate: Option<(f32, f32, f32)>,
}

/// How a mark's path is painted.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Paint {
    /// The inside, non-zero winding rule.
    Fill,
    /// The outline, a line of this width.
    Stroke(f32),
}

/// A step of a path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Segment {
    MoveTo(f32, f32),
    LineTo(f32, f32),
    /// A quadratic curve through the control point (x1, y1) to (x, y).
    QuadTo(f32, f32, f32, f32),
    Close,
}

/// A polyline through `points`.
pub fn polyline(points: impl IntoIterator<Item = (f32, f32)>) -> Vec<Segment> {
    points
        .into_iter()
        .enumerate()
        .map(|(k, (x, y))| if k == 0 { Segment::MoveTo(x, y) } else { Segment::LineTo(x, y) })
        .collect()
}
