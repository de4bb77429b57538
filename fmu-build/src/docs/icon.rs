//! `model.png`, the icon importers (Dymola, SimulationX, Simulink) show: the model's
//! [`Icon`], its marks drawn on a rounded tile of its colour.

use tiny_skia::{FillRule, Paint as Brush, Path, PathBuilder, Pixmap, Stroke, Transform};
use wingrock_fmus::shipped::icon::{Icon, Paint, Segment};

const SIZE: u32 = 128;

fn brush([r, g, b]: [u8; 3]) -> Brush<'static> {
    let mut p = Brush::default();
    p.set_color_rgba8(r, g, b, 255);
    p.anti_alias = true;
    p
}

fn rounded_tile(s: f32, r: f32) -> Option<Path> {
    let mut pb = PathBuilder::new();
    pb.move_to(r, 0.0);
    pb.line_to(s - r, 0.0);
    pb.quad_to(s, 0.0, s, r);
    pb.line_to(s, s - r);
    pb.quad_to(s, s, s - r, s);
    pb.line_to(r, s);
    pb.quad_to(0.0, s, 0.0, s - r);
    pb.line_to(0.0, r);
    pb.quad_to(0.0, 0.0, r, 0.0);
    pb.close();
    pb.finish()
}

fn path(segments: &[Segment]) -> Option<Path> {
    let mut pb = PathBuilder::new();
    for s in segments {
        match *s {
            Segment::MoveTo(x, y) => pb.move_to(x, y),
            Segment::LineTo(x, y) => pb.line_to(x, y),
            Segment::QuadTo(x1, y1, x, y) => pb.quad_to(x1, y1, x, y),
            Segment::Close => pb.close(),
        }
    }
    pb.finish()
}

/// The PNG bytes of `icon`.
pub fn png(icon: &Icon) -> Result<Vec<u8>, String> {
    let err = || "model.png: could not draw the icon".to_string();
    let mut pm = Pixmap::new(SIZE, SIZE).ok_or_else(err)?;
    let tile = rounded_tile(SIZE as f32, 18.0).ok_or_else(err)?;
    pm.fill_path(&tile, &brush(icon.tile), FillRule::Winding, Transform::identity(), None);
    for mark in &icon.marks {
        let p = path(&mark.path).ok_or_else(err)?;
        let transform = mark.rotate.map_or(Transform::identity(), |(deg, x, y)| Transform::from_rotate_at(deg, x, y));
        match mark.paint {
            Paint::Fill => pm.fill_path(&p, &brush(mark.ink), FillRule::Winding, transform, None),
            Paint::Stroke(width) => {
                pm.stroke_path(&p, &brush(mark.ink), &Stroke { width, ..Stroke::default() }, transform, None)
            }
        }
    }
    pm.encode_png().map_err(|e| format!("model.png: {e}"))
}
