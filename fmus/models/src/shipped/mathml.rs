//! MathML Core builders for the equations of the documentation pages (rendered by browsers
//! without scripts or fonts): each returns the element's markup.

/// An identifier (a variable name).
pub fn i(x: &str) -> String {
    format!("<mi>{x}</mi>")
}
/// An operator; parentheses keep their size (the stretchy ones of a fraction are [`big`]), bars
/// hug their contents.
pub fn o(x: &str) -> String {
    match x {
        "(" | ")" => format!("<mo stretchy=\"false\">{x}</mo>"),
        "|" | "‖" => format!("<mo lspace=\"0\" rspace=\"0\">{x}</mo>"),
        _ => format!("<mo>{x}</mo>"),
    }
}
/// A parenthesis that grows with its contents.
pub fn big(x: &str) -> String {
    format!("<mo>{x}</mo>")
}
/// A number.
pub fn n(x: &str) -> String {
    format!("<mn>{x}</mn>")
}
/// A group of `parts`.
pub fn row(parts: &[String]) -> String {
    format!("<mrow>{}</mrow>", parts.concat())
}
/// The identifier `base` with the subscript `index`.
pub fn sub(base: &str, index: &str) -> String {
    format!("<msub>{}{}</msub>", i(base), n_or_i(index))
}
/// `base` to the number `power`.
pub fn sup(base: String, power: &str) -> String {
    format!("<msup>{base}{}</msup>", n(power))
}
/// A subscript that is a number or a name.
pub fn n_or_i(x: &str) -> String {
    if x.chars().all(|c| c.is_ascii_digit()) {
        n(x)
    } else {
        i(x)
    }
}
/// The fraction `num` over `den`.
pub fn frac(num: String, den: String) -> String {
    format!("<mfrac>{num}{den}</mfrac>")
}
/// `base` with `mark` (˙ or ¨) over it.
pub fn over(base: String, mark: &str) -> String {
    format!("<mover accent=\"true\">{base}<mo>{mark}</mo></mover>")
}
/// The time derivative of `base`.
pub fn dot(base: String) -> String {
    over(base, "˙")
}
/// `base` with a hat (an estimate).
pub fn hat(base: String) -> String {
    over(base, "^")
}
/// The comma and space between equations on one line.
pub fn sep() -> String {
    "<mo>,</mo><mspace width=\"1.2em\"></mspace>".into()
}
/// One displayed equation.
pub fn block(parts: &[String]) -> String {
    format!("<math display=\"block\">{}</math>\n", parts.concat())
}
/// The function `f` applied to `args`.
pub fn call(f: &str, args: &[String]) -> String {
    let mut parts = vec![i(f), o("(")];
    for (k, a) in args.iter().enumerate() {
        if k > 0 {
            parts.push(o(","));
        }
        parts.push(a.clone());
    }
    parts.push(o(")"));
    row(&parts)
}
