//! The controller's equations (docs/model.md §2.1–§2.5) as MathML, in the notation of
//! docs/model.md.

use crate::shipped::mathml::{big, block, call, dot, frac, hat, i, n, o, over, row, sep, sub, sup};

fn phi() -> String {
    i("φ")
}
fn p() -> String {
    i("p")
}
fn f_hat() -> String {
    hat(i("f"))
}
fn integral_s() -> String {
    row(&[o("∫"), i("s"), i("d"), i("t")])
}

/// docs/model.md §2.1–§2.5.
pub(crate) fn controller() -> String {
    let phid = sub("φ", "d");
    let k2k1 = frac(sub("k", "2"), sub("k", "1"));
    let g = |name: &str| sub("γ", name);
    let k1s = || [sub("k", "1"), i("s")].concat();
    let grad = |of: &str| frac(row(&[i("∂"), f_hat()]), row(&[i("∂"), format!("<msub>{}{}</msub>", i(of), i("ij"))]));
    [
        block(&[
            sub("e", "1"),
            o("="),
            phi(),
            o("−"),
            phid.clone(),
            sep(),
            sub("e", "2"),
            o("="),
            p(),
            o("−"),
            dot(phid.clone()),
            sep(),
            i("s"),
            o("="),
            sub("k", "1"),
            sub("e", "2"),
            o("+"),
            sub("k", "2"),
            sub("e", "1"),
        ]),
        block(&[
            format!("<msub>{}{}</msub>", i("μ"), i("ij")),
            o("="),
            i("exp"),
            row(&[
                o("("),
                o("−"),
                format!(
                    "<msup>{}{}</msup>",
                    row(&[
                        big("("),
                        frac(
                            row(&[sub("x", "i"), o("−"), format!("<msub>{}{}</msub>", i("c"), i("ij"))]),
                            format!("<msub>{}{}</msub>", i("σ"), i("ij"))
                        ),
                        big(")")
                    ]),
                    n("2")
                ),
                o(")"),
            ]),
            sep(),
        ]),
        block(&[
            sub("w", "k"),
            o("="),
            format!("<msub>{}<mrow>{}{}{}</mrow></msub>", i("μ"), n("1"), o(","), call("j₁", &[i("k")])),
            row(&[o("("), phi(), o(")")]),
            format!("<msub>{}<mrow>{}{}{}</mrow></msub>", i("μ"), n("2"), o(","), call("j₂", &[i("k")])),
            row(&[o("("), p(), o(")")]),
            sep(),
            sub("ξ", "k"),
            o("="),
            frac(sub("w", "k"), row(&[format!("<munder>{}{}</munder>", o("∑"), i("l")), sub("w", "l")])),
            sep(),
            f_hat(),
            o("="),
            format!("<msup>{}{}</msup>", i("θ"), i("T")),
            i("ξ"),
        ]),
        block(&[
            i("u"),
            o("="),
            o("−"),
            f_hat(),
            o("−"),
            k2k1.clone(),
            sub("e", "2"),
            o("+"),
            over(phid.clone(), "¨"),
            o("−"),
            row(&[o("("), sub("k", "p"), i("s"), o("+"), sub("k", "i"), integral_s(), o(")")]),
            sep(),
            o("|"),
            i("u"),
            o("|"),
            o("≤"),
            format!("<msub>{}<mtext>max</mtext></msub>", i("u")),
        ]),
        block(&[
            dot(i("θ")),
            o("="),
            g("f"),
            k1s(),
            i("ξ"),
            sep(),
            dot(format!("<msub>{}{}</msub>", i("c"), i("ij"))),
            o("="),
            g("c"),
            k1s(),
            grad("c"),
            sep(),
            dot(format!("<msub>{}{}</msub>", i("σ"), i("ij"))),
            o("="),
            g("σ"),
            k1s(),
            grad("σ"),
            sep(),
            dot(sub("k", "p")),
            o("="),
            g("PI"),
            sub("k", "1"),
            sup(i("s"), "2"),
            sep(),
            dot(sub("k", "i")),
            o("="),
            g("PI"),
            k1s(),
            integral_s(),
        ]),
        block(&[
            o("‖"),
            i("θ"),
            o("‖"),
            o("≤"),
            sub("M", "f"),
            sep(),
            o("|"),
            format!("<msub>{}{}</msub>", i("c"), i("ij")),
            o("|"),
            o("≤"),
            sub("M", "c"),
            sep(),
            format!("<msub>{}<mtext>min</mtext></msub>", i("σ")),
            o("≤"),
            format!("<msub>{}{}</msub>", i("σ"), i("ij")),
            o("≤"),
            format!("<msub>{}<mtext>max</mtext></msub>", i("σ")),
        ]),
        block(&[
            format!("<msub>{}<mtext>smc</mtext></msub>", i("u")),
            o("="),
            o("−"),
            sub("f", "m"),
            o("−"),
            k2k1,
            sub("e", "2"),
            o("+"),
            over(phid, "¨"),
            o("−"),
            frac(row(&[i("K"), i("s"), o("+"), i("η"), call("sat", &[frac(i("s"), i("Φ"))])]), sub("k", "1")),
        ]),
    ]
    .concat()
}
