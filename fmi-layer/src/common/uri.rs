//! Parsing `fmuResourceLocation` (a file URI) into a path.

use std::path::PathBuf;

use percent_encoding::percent_decode_str;

/// Parse a `file:` URI: `file:/p`, `file:///p`, `file://localhost/p`, with percent-encoding.
/// On Windows `file:///C:/p` yields `C:/p`. Other hosts, schemes and query/fragment parts are
/// refused.
pub fn file_uri_to_path(uri: &str) -> Result<PathBuf, String> {
    let rest = match uri.get(..5) {
        Some(s) if s.eq_ignore_ascii_case("file:") => &uri[5..],
        _ => return Err(format!("'{uri}' is not a file: URI")),
    };
    let path = if let Some(after) = rest.strip_prefix("//") {
        let slash = after.find('/').ok_or_else(|| format!("'{uri}' has no path"))?;
        let host = &after[..slash];
        if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
            return Err(format!("'{uri}' names a remote host '{host}'"));
        }
        &after[slash..]
    } else if rest.starts_with('/') {
        rest
    } else {
        return Err(format!("'{uri}' is not an absolute file URI"));
    };
    if path.contains(['?', '#']) {
        return Err(format!("'{uri}' has a query or fragment"));
    }
    let bytes: Vec<u8> = percent_decode_str(path).collect();
    if bytes.contains(&0) {
        return Err(format!("'{uri}' decodes to a path containing NUL"));
    }
    bytes_to_path(bytes).ok_or_else(|| format!("'{uri}' is not valid UTF-8"))
}

#[cfg(unix)]
fn bytes_to_path(bytes: Vec<u8>) -> Option<PathBuf> {
    use std::os::unix::ffi::OsStringExt;
    Some(PathBuf::from(std::ffi::OsString::from_vec(bytes)))
}

#[cfg(not(unix))]
fn bytes_to_path(bytes: Vec<u8>) -> Option<PathBuf> {
    let s = String::from_utf8(bytes).ok()?;
    let b = s.as_bytes();
    // "/C:/dir" -> "C:/dir"
    if b.len() >= 3 && b[0] == b'/' && b[1].is_ascii_alphabetic() && b[2] == b':' {
        return Some(PathBuf::from(&s[1..]));
    }
    Some(PathBuf::from(s))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn forms() {
        for u in ["file:/tmp/r", "file:///tmp/r", "file://localhost/tmp/r", "FILE:///tmp/r"] {
            assert_eq!(file_uri_to_path(u).unwrap(), PathBuf::from("/tmp/r"), "{u}");
        }
        assert_eq!(file_uri_to_path("file:///a%20b/c%2Fd").unwrap(), PathBuf::from("/a b/c/d"));
        assert_eq!(file_uri_to_path("file:///tmp/r/").unwrap(), PathBuf::from("/tmp/r/"));
    }

    #[test]
    fn refused() {
        for u in
            ["", "http://x/y", "file:", "file:rel/path", "file://host/p", "file:///a%00b", "file:///a?q", "file://"]
        {
            assert!(file_uri_to_path(u).is_err(), "{u}");
        }
    }
}
