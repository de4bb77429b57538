//! Attribute texts of the model description that the declarations carry: Real values (units,
//! start values) and the package attributes of a model ([`crate::Model::ABOUT`]). Below the
//! declarations, so the table and the writer ([`crate::fmi2::xml`]) share them.

/// Text of a Real attribute: shortest round-trip form; exponent notation for very large or
/// small magnitudes; xs:double spellings for non-finite values.
pub fn format_real(x: f64) -> String {
    if x.is_nan() {
        "NaN".into()
    } else if x.is_infinite() {
        if x > 0.0 {
            "INF".into()
        } else {
            "-INF".into()
        }
    } else if x == 0.0 || (1e-5..1e15).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// The package attributes of `<fmiModelDescription>` (`author`, `version`, `copyright`,
/// `license`); an empty one is not written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct About {
    pub author: &'static str,
    pub version: &'static str,
    pub copyright: &'static str,
    pub license: &'static str,
}

impl About {
    /// None of the four attributes.
    pub const NONE: About = About { author: "", version: "", copyright: "", license: "" };

    pub(crate) fn attributes(&self) -> impl Iterator<Item = (&'static str, String)> {
        [("author", self.author), ("version", self.version), ("copyright", self.copyright), ("license", self.license)]
            .into_iter()
            .filter(|(_, v)| !v.is_empty())
            .map(|(k, v)| (k, v.to_string()))
    }
}
