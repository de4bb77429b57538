//! The actuator's equations (docs/model.md §9.1, §9.4) as MathML, in the notation of
//! docs/model.md.

use crate::shipped::mathml::{big, block, call, dot, frac, i, n, o, row, sep, sub};

fn u() -> String {
    i("u")
}
fn u_cmd() -> String {
    sub("u", "cmd")
}
/// u̇max, the rate limit.
fn rate_max() -> String {
    format!("<msub>{}{}</msub>", dot(u()), i("max"))
}
fn u_max() -> String {
    sub("u", "max")
}
/// Words between formulas (after a [`sep`]), with a space after them.
fn text(x: &str) -> String {
    format!("<mtext>{x}</mtext><mspace width=\"0.4em\"></mspace>")
}
/// `f(args)` with parentheses that grow with a fraction among the arguments.
fn tall_call(f: &str, args: &[String]) -> String {
    let mut parts = vec![i(f), big("(")];
    for (k, a) in args.iter().enumerate() {
        if k > 0 {
            parts.push(o(","));
        }
        parts.push(a.clone());
    }
    parts.push(big(")"));
    row(&parts)
}
/// `u(t)`.
fn u_at(t: String) -> String {
    call("u", &[t])
}
/// c − u(t), the distance to the clipped command at a step's start.
fn distance() -> String {
    row(&[i("c"), o("−"), u_at(i("t"))])
}

/// docs/model.md §9.1 (the equation and its limits) and §9.4 (the exact step).
pub(crate) fn actuator() -> String {
    let sat = call("sat", &[u_cmd()]);
    [
        block(&[
            dot(u()),
            o("="),
            tall_call("clamp", &[frac(row(&[sat, o("−"), u()]), i("τ")), row(&[o("−"), rate_max()]), rate_max()]),
        ]),
        block(&[
            call("sat", &[i("v")]),
            o("="),
            call("clamp", &[i("v"), row(&[o("−"), u_max()]), u_max()]),
            sep(),
            call("clamp", &[i("x"), i("a"), i("b")]),
            o("="),
            call("min", &[call("max", &[i("x"), i("a")]), i("b")]),
        ]),
        block(&[u_at(n("0")), o("="), sub("u", "0"), sep(), o("|"), sub("u", "0"), o("|"), o("≤"), u_max()]),
        block(&[
            u_at(row(&[i("t"), o("+"), i("h")])),
            o("="),
            i("c"),
            o("−"),
            row(&[o("("), distance(), o(")")]),
            format!("<msup>{}{}</msup>", i("e"), row(&[o("−"), i("h"), o("/"), i("τ")])),
            sep(),
            i("c"),
            o("="),
            call("sat", &[u_cmd()]),
            sep(),
            text("if"),
            o("|"),
            distance(),
            o("|"),
            o("≤"),
            rate_max(),
            i("τ"),
        ]),
        block(&[
            u_at(row(&[i("t"), o("+"), i("s")])),
            o("="),
            u_at(i("t")),
            o("+"),
            call("sign", &[distance()]),
            rate_max(),
            i("s"),
            sep(),
            n("0"),
            o("≤"),
            i("s"),
            o("≤"),
            sub("t", "1"),
            o("="),
            o("|"),
            distance(),
            o("|"),
            o("/"),
            rate_max(),
            o("−"),
            i("τ"),
            sep(),
            text("if"),
            o("|"),
            distance(),
            o("|"),
            o("&gt;"),
            rate_max(),
            i("τ"),
        ]),
    ]
    .concat()
}
