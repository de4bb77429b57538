//! A system's wiring ([`Diagram`] of its page) as an inline SVG: a box per component with its
//! model identifier and title, the connections as arrows and the optional inputs dashed.

use wingrock_fmus::shipped::system::System;

/// The SVG of `system`'s diagram; the box of the model `highlight` (a model identifier) is
/// drawn emphasised. Fails on a box of no component.
pub fn svg(system: &System, highlight: &str) -> Result<String, String> {
    let d = &system.page.diagram;
    let mut svg = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 {w} {h}\" width=\"{w}\" height=\"{h}\" \
         font-family=\"sans-serif\" font-size=\"13\" role=\"img\" aria-label=\"{}\">\n\
         <defs><marker id=\"arrow\" viewBox=\"0 0 10 10\" refX=\"9\" refY=\"5\" markerWidth=\"7\" markerHeight=\"7\" \
         orient=\"auto-start-reverse\"><path d=\"M0,0 L10,5 L0,10 z\" fill=\"#333\"/></marker></defs>\n",
        d.label,
        w = d.width,
        h = d.height,
    );
    for b in d.blocks {
        let id = system.component(b.component)?.model.model_identifier;
        let [x, y, width, height] = b.at;
        let (fill, stroke) = if id == highlight { ("#e4eefb", "#1f5fa8") } else { ("#f6f6f6", "#777") };
        // The identifier and the title, two lines about the middle.
        let (cx, cy) = (x + width / 2.0, y + height / 2.0);
        svg += &format!(
            "<rect x=\"{x}\" y=\"{y}\" width=\"{width}\" height=\"{height}\" rx=\"8\" fill=\"{fill}\" stroke=\"{stroke}\" stroke-width=\"2\"/>\
             <text x=\"{cx}\" y=\"{}\" text-anchor=\"middle\" font-weight=\"bold\">{id}</text>\
             <text x=\"{cx}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n",
            cy - 7.0,
            cy + 13.0,
            b.title
        );
    }
    let arrow = "stroke=\"#333\" stroke-width=\"1.6\" fill=\"none\" marker-end=\"url(#arrow)\"";
    let dashed =
        "stroke=\"#888\" stroke-width=\"1.4\" stroke-dasharray=\"5 4\" fill=\"none\" marker-end=\"url(#arrow)\"";
    for w in d.wires {
        let (x, y) = w.label_at;
        let (style, anchor) = if w.optional { (dashed, "") } else { (arrow, " text-anchor=\"middle\"") };
        svg += &format!("<path d=\"{}\" {style}/><text x=\"{x}\" y=\"{y}\"{anchor}>{}</text>\n", w.path, w.label);
    }
    svg.push_str("</svg>\n");
    Ok(svg)
}
