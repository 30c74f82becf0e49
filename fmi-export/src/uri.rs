//! `fmuResourceLocation` is a URI; FMI 2.0 masters pass `file:///path`, `file:/path` or
//! `file://host/path`, percent-encoded.

use crate::Error;
use std::path::PathBuf;

/// The local path of a `file:` URI.
pub fn file_uri_to_path(uri: &str) -> Result<PathBuf, Error> {
    let rest = uri
        .strip_prefix("file:")
        .ok_or_else(|| Error::NotFileUri(uri.into()))?;
    let path = match rest.strip_prefix("//") {
        Some(authority_and_path) => {
            let slash = authority_and_path
                .find('/')
                .unwrap_or(authority_and_path.len());
            let host = &authority_and_path[..slash];
            if !host.is_empty() && host != "localhost" {
                return Err(Error::RemoteHost(uri.into()));
            }
            &authority_and_path[slash..]
        }
        None => rest,
    };
    Ok(PathBuf::from(percent_decode(path)?))
}

fn percent_decode(s: &str) -> Result<String, Error> {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = s
                .get(i + 1..i + 3)
                .ok_or_else(|| Error::TruncatedEscape(s.into()))?;
            out.push(u8::from_str_radix(hex, 16).map_err(|_| Error::BadEscape {
                hex: hex.into(),
                path: s.into(),
            })?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).map_err(|_| Error::PathNotUtf8(s.into()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decodes_the_forms_masters_send() {
        let p = |u: &str| file_uri_to_path(u).unwrap();
        assert_eq!(
            p("file:///tmp/my%20fmu/resources"),
            PathBuf::from("/tmp/my fmu/resources")
        );
        assert_eq!(
            p("file:/tmp/x/resources/"),
            PathBuf::from("/tmp/x/resources/")
        );
        assert_eq!(p("file://localhost/tmp/%C3%A4"), PathBuf::from("/tmp/ä"));
    }

    #[test]
    fn rejects_what_is_not_a_local_file() {
        assert!(file_uri_to_path("http://x/y").is_err());
        assert!(file_uri_to_path("file://server/share").is_err());
        assert!(file_uri_to_path("file:///bad%2").is_err());
        assert!(file_uri_to_path("file:///bad%zz").is_err());
    }
}
