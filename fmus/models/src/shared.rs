//! What the wing-rock models' pages and icons share: the citation and the wing every icon shows.

use crate::shipped::icon::{Mark, Paint, Segment};

/// The citation paragraph of every page: the paper the controller reproduces (docs/model.md §8;
/// its authors, venue and year are not in the project's copy of the text) and the plant's source.
pub const CITATION: &str = "<p>The controller and the test cases reproduce <cite>Moving-fuzzy sliding mode control of \
     aircraft wing-rock motion</cite>; the plant model is after A. H. Nayfeh, J. M. Elzebda, D. T. Mook, \
     <cite>Analytical study of the subsonic wing-rock phenomenon for slender delta wings</cite>, Journal of \
     Aircraft 26(9), 1989. The repository's\n<code>docs/model.md</code> documents the model in full (the section \
     numbers above refer to it), including where the\npaper's equations are corrected.</p>";

/// The colour of the wing.
pub const INK: [u8; 3] = [0x1f, 0x3f, 0x6e];
/// The colour of what an icon shows beside the wing.
pub const ACCENT: [u8; 3] = [0xb5, 0x45, 0x1b];

/// A delta wing seen from behind, with its fin, rolled by 18° about (64, 58).
pub fn wing() -> Mark {
    let path = vec![
        Segment::MoveTo(14.0, 62.0),
        Segment::LineTo(114.0, 62.0),
        Segment::LineTo(70.0, 52.0),
        Segment::LineTo(64.0, 26.0),
        Segment::LineTo(58.0, 52.0),
        Segment::Close,
    ];
    Mark { path, ink: INK, paint: Paint::Fill, rotate: Some((-18.0, 64.0, 58.0)) }
}
