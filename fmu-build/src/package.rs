//! The `.fmu` archive: `modelDescription.xml`, `binaries/<platform>/<id>.<ext>` for each platform
//! built, `documentation/index.html`.

use std::{fs::File, io::Write, path::Path};

use zip::{write::SimpleFileOptions, CompressionMethod, DateTime, ZipWriter};

use crate::platforms::Binary;

/// Writes a deterministic archive (fixed timestamps, fixed order).
pub fn write_fmu(path: &Path, xml: &str, binaries: &[Binary], documentation: &str) -> Result<(), String> {
    let file = File::create(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut zip = ZipWriter::new(file);
    let options = SimpleFileOptions::default()
        .compression_method(CompressionMethod::Deflated)
        .last_modified_time(DateTime::default());
    let mut entries: Vec<(&str, &[u8])> = vec![("modelDescription.xml", xml.as_bytes())];
    entries.extend(binaries.iter().map(|b| (b.archive_path.as_str(), b.bytes.as_slice())));
    entries.push(("documentation/index.html", documentation.as_bytes()));
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    for (name, data) in entries {
        zip.start_file(name, options.unix_permissions(0o644)).map_err(|e| err(&e))?;
        zip.write_all(data).map_err(|e| err(&e))?;
    }
    zip.finish().map_err(|e| err(&e))?;
    Ok(())
}
