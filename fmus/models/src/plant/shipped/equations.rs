//! The plant's equations (docs/model.md §1.1, §1.3) as MathML, in the notation of docs/model.md.

use crate::shipped::mathml::{block, call, dot, i, o, row, sep, sub, sup};

fn phi() -> String {
    i("φ")
}
fn p() -> String {
    i("p")
}

/// docs/model.md §1.1 and §1.3.
pub(crate) fn plant() -> String {
    let f = call("f", &[phi(), p()]);
    [
        block(&[
            dot(phi()),
            o("="),
            p(),
            sep(),
            dot(p()),
            o("="),
            f.clone(),
            o("+"),
            i("u"),
            o("+"),
            call("d", &[i("t")]),
        ]),
        block(&[
            f,
            o("="),
            o("−"),
            sup(i("ω"), "2"),
            phi(),
            o("+"),
            sub("μ", "1"),
            p(),
            o("+"),
            sub("b", "1"),
            sup(p(), "3"),
            o("+"),
            sub("μ", "2"),
            sup(phi(), "2"),
            p(),
            o("+"),
            sub("b", "2"),
            phi(),
            sup(p(), "2"),
        ]),
        block(&[
            sup(i("ω"), "2"),
            o("="),
            o("−"),
            i("C"),
            sub("a", "1"),
            sep(),
            sub("μ", "1"),
            o("="),
            i("C"),
            sub("a", "2"),
            o("−"),
            i("D"),
            sep(),
            sub("b", "1"),
            o("="),
            i("C"),
            sub("a", "3"),
            sep(),
            sub("μ", "2"),
            o("="),
            i("C"),
            sub("a", "4"),
            sep(),
            sub("b", "2"),
            o("="),
            i("C"),
            sub("a", "5"),
        ]),
        block(&[
            call("d", &[i("t")]),
            o("="),
            sub("A", "d"),
            call("cos", &[row(&[sub("ω", "d"), i("t")])]),
            o("+"),
            format!("<msub>{}<mtext>ext</mtext></msub>", i("d")),
            row(&[o("("), i("t"), o(")")]),
        ]),
    ]
    .concat()
}
